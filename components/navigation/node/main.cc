// saviour-navigation (run as `saviour navigation ...`):
//
//   saviour navigation node --robot robot1 [--team robot1,robot2,robot3] [--mode explore]
//       [--station X Y] [--stall-timeout 60] --domain 11 --use-sim-time
//       [-p field.walls.gain:=0.6 ...]
//
// `node` takes the standard node arguments (--dds, --qos-file, --params-file, -p, --log-level).

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "navigation_node.h"
#include "saviour/dds/stall_watchdog.h"

namespace {

using saviour::navigation::Mode;

int RunNode(const std::string& robot, const std::string& team, const std::string& mode,
            const std::vector<double>& station, int stall_timeout_s,
            const std::vector<std::string>& extras) {
  saviour::dds::NodeOptions defaults;
  defaults.name = "navigation";
  auto node_options = saviour::dds::ParseNodeArguments(extras, defaults);
  if (!node_options.ok()) {
    std::cerr << "error: " << node_options.status().message() << "\n";
    return 2;
  }
  saviour::navigation::NavigationNodeOptions options;
  options.robot_id = robot;
  std::stringstream ids(team);
  for (std::string id; std::getline(ids, id, ',');) {
    if (!id.empty()) options.teammates.push_back(id);
  }
  options.navigator.initial_mode = mode == "idle" ? Mode::kIdle : Mode::kExplore;
  if (station.size() == 2) {
    options.station_x_m = station[0];
    options.station_y_m = station[1];
  }
  auto navigator = saviour::navigation::NavigatorOptionsFromParameters(
      node_options.value().parameters, options.navigator);
  if (!navigator.ok()) {
    std::cerr << "error: " << navigator.status().message() << "\n";
    return 2;
  }
  options.navigator = navigator.value();
  options.node = std::move(node_options).value();
  auto node = saviour::navigation::NavigationNode::Create(options);
  if (!node.ok()) {
    std::cerr << "error: " << node.status().message() << "\n";
    return 1;
  }
  std::printf("navigation node for %s on domain %d%s, mode %s, %zu teammates\n", robot.c_str(),
              node.value()->node().domain_id(),
              node.value()->node().use_sim_time() ? " (sim time)" : "", mode.c_str(),
              options.teammates.size());
  std::fflush(stdout);
  // SLAM restarts itself sooner (30 s) when its own inputs stall: one restart at a time.
  const bool went_on = saviour::dds::SpinUnlessStalled(
      node.value()->node(), std::chrono::seconds(stall_timeout_s), "SLAM pose",
      [&] { return node.value()->counters().poses > 0; });
  std::printf("%s", node.value()->Summary().c_str());
  return went_on ? 0 : saviour::dds::kExitStalled;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Saviour navigation: the potential field of the paper's section 3"};
  app.require_subcommand(1);
  std::string robot = "robot1", team, mode = "explore";
  std::vector<double> station;
  int stall_timeout_s = 60;
  CLI::App* node = app.add_subcommand("node", "Navigate one robot on DDS");
  node->add_option("--robot", robot, "Robot id: topics /<robot>/scan, /<robot>/pose, ...");
  node->add_option("--team", team,
                   "Every robot of the team, comma separated (teammates' status "
                   "and victims)");
  node->add_option("--mode", mode, "Initial mode: explore or idle")
      ->check(CLI::IsMember({"explore", "idle"}));
  node->add_option("--station", station,
                   "Station position X Y (map frame) for the "
                   "accessibility force")
      ->expected(2);
  node->add_option("--stall-timeout", stall_timeout_s,
                   "Secured only: wall seconds to wait for the first SLAM pose before exiting "
                   "with 75, for the launcher to restart it (docs/SECURITY.md); 0 = no limit")
      ->check(CLI::NonNegativeNumber);
  node->allow_extras();
  CLI11_PARSE(app, argc, argv);
  return RunNode(robot, team, mode, station, stall_timeout_s, node->remaining());
}
