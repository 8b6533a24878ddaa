// saviour: the project's command line. `topic` and `interface` are built in; any other
// command runs the program saviour-COMMAND next to this one (saviour slam ... runs
// saviour-slam), so each component ships its own tool.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "topic_tools.h"

namespace {

std::string SelfDirectory() {
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  if (n <= 0) return ".";
  std::string self(path, n);
  return self.substr(0, self.rfind('/'));
}

int DefaultDomain() {
  const char* env = std::getenv("SAVIOUR_DOMAIN_ID");
  return env != nullptr ? std::atoi(env) : 0;
}

void AddCommon(CLI::App* app, saviour::tools::CommonOptions* common) {
  common->domain = DefaultDomain();
  app->add_option("--domain,-d", common->domain, "DDS domain id (default $SAVIOUR_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app->add_option("--dds", common->backend, "DDS vendor: fastdds (default $SAVIOUR_DDS)");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2) {
    const std::string command = argv[1];
    if (command != "topic" && command != "interface" && command[0] != '-') {
      const std::string program = SelfDirectory() + "/saviour-" + command;
      if (access(program.c_str(), X_OK) == 0) {
        std::vector<char*> args{const_cast<char*>(program.c_str())};
        for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
        args.push_back(nullptr);
        execv(program.c_str(), args.data());
        std::perror(("saviour: cannot run " + program).c_str());
        return 1;
      }
      std::cerr << "saviour: unknown command '" << command << "' (built in: topic, interface; no "
                << program << ")\n";
      return 2;
    }
  }

  CLI::App app{"Saviour: multi-robot search and rescue on DDS"};
  app.require_subcommand(1);
  int rc = 0;

  auto* topic = app.add_subcommand("topic", "Inspect and publish topics")->require_subcommand(1);

  saviour::tools::ListOptions list;
  auto* list_cmd = topic->add_subcommand("list", "Topics seen through discovery");
  AddCommon(list_cmd, &list.common);
  list_cmd->add_flag("-t,--show-types", list.show_types, "Print each topic's type");
  list_cmd->add_flag("-v,--verbose", list.verbose, "Types and publisher/subscriber counts");
  list_cmd->add_option("--wait", list.wait_s, "Seconds of discovery before printing (default 2)");
  list_cmd->callback([&] { rc = saviour::tools::TopicList(list); });

  saviour::tools::EchoOptions echo;
  int echo_count = -1;
  auto* echo_cmd = topic->add_subcommand("echo", "Print samples field by field");
  AddCommon(echo_cmd, &echo.common);
  echo_cmd->add_option("topic", echo.topic, "Topic name, e.g. /robot1/scan")->required();
  echo_cmd->add_option("--count,-n", echo_count, "Exit after this many samples");
  echo_cmd->add_flag("--json", echo.json, "One JSON object per sample per line");
  echo_cmd->add_flag("--raw", echo.raw, "Hex of the serialised CDR payload");
  echo_cmd->add_option("--truncate", echo.truncate, "Longest array shown in full (text mode)");
  echo_cmd->add_option("--type", echo.type, "Type, if no publisher is up yet");
  echo_cmd->add_option("--qos", echo.qos, "QoS profile (default: adapt to the publishers)");
  echo_cmd->add_option("--timeout", echo.timeout_s, "Give up after this many seconds");
  echo_cmd->callback([&] {
    if (echo_count >= 0) echo.count = echo_count;
    rc = saviour::tools::TopicEcho(echo);
  });

  saviour::tools::HzOptions hz;
  int hz_reports = -1;
  auto* hz_cmd = topic->add_subcommand("hz", "Measure a topic's publishing rate");
  AddCommon(hz_cmd, &hz.common);
  hz_cmd->add_option("topic", hz.topic, "Topic name")->required();
  hz_cmd->add_option("--window,-w", hz.window, "Samples in the moving window");
  hz_cmd->add_option("--reports", hz_reports, "Exit after this many reports");
  hz_cmd->add_option("--timeout", hz.timeout_s, "Seconds to wait for a publisher");
  hz_cmd->callback([&] {
    if (hz_reports >= 0) hz.reports = hz_reports;
    rc = saviour::tools::TopicHz(hz);
  });

  saviour::tools::PubOptions pub;
  int pub_count = -1;
  auto* pub_cmd = topic->add_subcommand("pub", "Publish a message (1 Hz until stopped)");
  AddCommon(pub_cmd, &pub.common);
  pub_cmd->add_option("topic", pub.topic, "Topic name")->required();
  pub_cmd->add_option("type", pub.type, "Type, e.g. geometry_msgs/msg/Twist")->required();
  pub_cmd->add_option("values", pub.yaml, "Fields in YAML, e.g. '{linear: {x: 1.5}}'");
  pub_cmd->add_option("--rate,-r", pub.rate_hz, "Publishing rate in Hz (default 1)");
  pub_cmd->add_option("--count,-t,--times", pub_count, "Publish this many samples, then exit");
  pub_cmd->add_option("--qos", pub.qos, "QoS profile (default 'default')");
  pub_cmd->add_option("--wait-matched,-w", pub.wait_matched,
                      "Wait for this many subscribers before publishing");
  pub_cmd->callback([&] {
    if (pub_count >= 0) pub.count = pub_count;
    rc = saviour::tools::TopicPub(pub);
  });

  auto* interface = app.add_subcommand("interface", "The message types")->require_subcommand(1);
  interface->add_subcommand("list", "Every type")->callback([&] {
    rc = saviour::tools::InterfaceList();
  });
  std::string show_type;
  auto* show = interface->add_subcommand("show", "A type's IDL");
  show->add_option("type", show_type, "e.g. sensor_msgs/msg/LaserScan")->required();
  show->callback([&] { rc = saviour::tools::InterfaceShow(show_type); });

  CLI11_PARSE(app, argc, argv);
  return rc;
}
