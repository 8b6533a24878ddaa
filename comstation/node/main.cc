// saviour-station (run as `saviour station ...`): the operator station.
//
//   saviour station run --domain 10 --robots robot1,robot2 [--http 127.0.0.1:8080]
//       [--token T] [--photos-dir DIR] [--unknown-start robot2] [--use-sim-time]
//       [--direct robot1=11,robot2=12]   # debugging: bypasses the radio (see below)
//
// `run` takes the standard node arguments too (--dds, --qos-file, -p, --log-level).
// --direct reads and writes each listed robot's topics on its onboard domain instead of the
// station domain: a debugging bypass of the radio until routing carries the station's topics.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "saviour/comstation/web_server.h"
#include "station_node.h"

namespace {

using saviour::comstation::HttpFile;
using saviour::comstation::StationNode;
using saviour::comstation::WebServer;

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool ParseDirect(const std::string& text, std::map<std::string, int>* out, std::string* error) {
  for (const std::string& item : SplitList(text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      *error = "--direct wants robot=domain pairs, got '" + item + "'";
      return false;
    }
    try {
      size_t used = 0;
      const int domain = std::stoi(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1 || domain < 0 || domain > 232) throw std::out_of_range("");
      (*out)[item.substr(0, eq)] = domain;
    } catch (const std::exception&) {
      *error = "--direct: '" + item.substr(eq + 1) + "' is not a domain id (0..232)";
      return false;
    }
  }
  return true;
}

bool ParseHttp(const std::string& text, std::string* address, uint16_t* port, std::string* error) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) {
    *error = "--http wants ADDRESS:PORT, got '" + text + "'";
    return false;
  }
  *address = text.substr(0, colon);
  try {
    size_t used = 0;
    const int p = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1 || p < 0 || p > 65535) throw std::out_of_range("");
    *port = static_cast<uint16_t>(p);
  } catch (const std::exception&) {
    *error = "--http: bad port in '" + text + "'";
    return false;
  }
  return true;
}

struct RunArguments {
  std::string robots, http = "127.0.0.1:8080", token, photos_dir = "station_photos", direct,
                      unknown_start, web_root = SAVIOUR_STATION_WEB_ROOT;
  std::vector<double> station_position;
  double push_rate_hz = 5.0;
};

int Run(const RunArguments& args, const std::vector<std::string>& extras) {
  saviour::dds::NodeOptions defaults;
  defaults.name = "station";
  auto node_options = saviour::dds::ParseNodeArguments(extras, defaults);
  if (!node_options.ok()) {
    std::cerr << "error: " << node_options.status().message() << "\n";
    return 2;
  }
  saviour::comstation::StationNodeOptions options;
  options.node = std::move(node_options).value();
  options.state.robots = SplitList(args.robots);
  options.state.unknown_start = SplitList(args.unknown_start);
  options.state.victims.photos_dir = args.photos_dir;
  if (args.station_position.size() == 2) {
    if (!std::isfinite(args.station_position[0]) || !std::isfinite(args.station_position[1])) {
      std::cerr << "error: --station-position must be finite\n";
      return 2;
    }
    options.state.station_position =
        saviour::comstation::Vec2(args.station_position[0], args.station_position[1]);
  }
  std::string error;
  if (!ParseDirect(args.direct, &options.direct, &error)) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  saviour::comstation::WebServerOptions web;
  web.web_root = args.web_root;
  web.photos_dir = args.photos_dir;
  web.token = args.token;
  web.push_rate_hz = args.push_rate_hz;
  if (!ParseHttp(args.http, &web.address, &web.port, &error)) {
    std::cerr << "error: " << error << "\n";
    return 2;
  }
  auto station = StationNode::Create(options);
  if (!station.ok()) {
    std::cerr << "error: " << station.status().message() << "\n";
    return 1;
  }
  StationNode& node = *station.value();
  WebServer::Handlers handlers;
  handlers.hello = [&node](bool allowed) { return node.state().Hello(allowed); };
  handlers.update = [&node](saviour::comstation::Cursor* c) { return node.state().Update(c); };
  handlers.order = [&node](const nlohmann::json& m) { return node.HandleOrder(m); };
  handlers.log = [&node](const std::string& line) { node.node().logger().Warn("web: {}", line); };
  handlers.file = [&node](const std::string& path) -> std::optional<HttpFile> {
    auto& state = node.state();
    auto bytes = [](const std::vector<uint8_t>& v) { return std::string(v.begin(), v.end()); };
    if (path == "/state.json") return HttpFile{"application/json", state.Snapshot().dump()};
    if (path == "/map.png") return HttpFile{"image/png", bytes(state.MapPng())};
    if (path == "/grid.png") return HttpFile{"image/png", bytes(state.OverlayPng())};
    if (path == "/map.svg") return HttpFile{"image/svg+xml", state.MapSvg()};
    const std::string camera = "/camera/";
    if (path.rfind(camera, 0) == 0 && path.size() > camera.size() + 4 &&
        path.compare(path.size() - 4, 4, ".jpg") == 0) {
      const std::string robot = path.substr(camera.size(), path.size() - camera.size() - 4);
      if (auto jpeg = state.Camera(robot)) return HttpFile{"image/jpeg", bytes(*jpeg)};
    }
    return std::nullopt;
  };
  auto server = WebServer::Start(web, handlers);
  if (!server.ok()) {
    std::cerr << "error: " << server.status().message() << "\n";
    return 1;
  }
  if (!server.value()->orders_allowed()) {
    std::fprintf(
        stderr, "warning: bound to %s without --token: the page is read-only, orders are refused\n",
        web.address.c_str());
  }
  std::printf("station on domain %d%s for %zu robots; web interface at http://%s:%u/\n",
              node.node().domain_id(), node.node().use_sim_time() ? " (sim time)" : "",
              options.state.robots.size(), web.address.c_str(), server.value()->port());
  for (const auto& [robot, domain] : options.direct) {
    std::printf("--direct (debugging): %s read on its onboard domain %d (bypasses the radio)\n",
                robot.c_str(), domain);
  }
  std::fflush(stdout);
  node.node().executor().Spin();
  server.value().reset();  // stop serving before the node goes
  std::printf("%s", node.Summary().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Saviour operator station: merged map, victim registry and web interface"};
  app.require_subcommand(1);
  RunArguments args;
  CLI::App* run = app.add_subcommand("run", "Run the station on DDS with its web interface");
  run->add_option("--robots", args.robots, "Robot ids, comma separated")->required();
  run->add_option("--http", args.http, "Address and port of the web interface (127.0.0.1:8080)");
  run->add_option("--token", args.token,
                  "Orders must carry this token (required for orders when --http is not loopback)");
  run->add_option("--photos-dir", args.photos_dir, "Where victim snapshots are saved");
  run->add_option("--unknown-start", args.unknown_start,
                  "Robots whose start pose is unknown: aligned to the others' map");
  run->add_option(
      "--direct", args.direct,
      "Radio bypass for debugging: robot=domain,... read each robot on its onboard domain");
  run->add_option("--web-root", args.web_root, "Folder of the web page");
  run->add_option("--station-position", args.station_position,
                  "X Y of the station in the map frame (to draw its radio links)")
      ->expected(2);
  run->add_option("--push-rate", args.push_rate_hz, "WebSocket updates per second")
      ->check(CLI::Range(0.2, 30.0));
  run->allow_extras();
  CLI11_PARSE(app, argc, argv);
  return Run(args, run->remaining());
}
