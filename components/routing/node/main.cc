// saviour-routing (run as `saviour routing ...`):
//
//   saviour routing node --id robot1 --team robot1,robot2 --air-domain 40 --domain 11
//       [--rules launch_configs/routing.yaml] [--state-dir DIR] [--seed S] [--air-loss 0.2]
//       [--bandwidth BYTES_PER_S] [--no-relay] [--no-link-emulation] --use-sim-time
//
// `node` takes the standard node arguments for its own domain (--dds, --qos-file, -p, ...).

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "routing_node.h"

namespace {

struct Flags {
  std::string id = "station";
  std::string team;
  int air_domain = -1;
  std::string rules = SAVIOUR_DEFAULT_ROUTING_RULES;
  std::string state_dir;
  uint64_t seed = 1;
  double air_loss = 0;
  double bandwidth = 200e3;
  bool no_relay = false;
  bool no_link_emulation = false;
};

int RunNode(const Flags& flags, const std::vector<std::string>& extras) {
  saviour::dds::NodeOptions defaults;
  defaults.name = "routing";
  auto node_options = saviour::dds::ParseNodeArguments(extras, defaults);
  if (!node_options.ok()) {
    std::cerr << "error: " << node_options.status().message() << "\n";
    return 2;
  }
  saviour::routing::RoutingNodeOptions options;
  options.node = std::move(node_options).value();
  options.air_domain = flags.air_domain;
  std::stringstream ids(flags.team);
  for (std::string id; std::getline(ids, id, ',');) {
    if (!id.empty()) options.team.push_back(id);
  }
  options.rules_file = flags.rules;
  // Under `saviour launch`, the run's folder keeps the journal unless told otherwise.
  options.state_dir = flags.state_dir;
  if (options.state_dir.empty()) {
    if (const char* run_dir = std::getenv("SAVIOUR_RUN_DIR")) {
      options.state_dir = std::string(run_dir) + "/routing";
    }
  }
  options.router.self_id = flags.id;
  options.router.seed = flags.seed;
  options.router.air_loss = flags.air_loss;
  options.router.link_bandwidth_bytes_per_s = flags.bandwidth;
  options.router.routes.relaying = !flags.no_relay;
  options.router.emulate_links = !flags.no_link_emulation;
  // A new stream epoch per start, so receivers notice the restart.
  options.router.epoch =
      static_cast<uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count() &
                            0x7fffffff);
  const std::string state_dir = options.state_dir;
  auto node = saviour::routing::RoutingNode::Create(std::move(options));
  if (!node.ok()) {
    std::cerr << "error: " << node.status().message() << "\n";
    return 1;
  }
  std::printf("routing node %s on domain %d, air domain %d%s%s, loss %.0f %%\n", flags.id.c_str(),
              node.value()->node().domain_id(), flags.air_domain,
              flags.no_relay ? ", no relaying" : "",
              node.value()->node().use_sim_time() ? " (sim time)" : "", 100 * flags.air_loss);
  std::fflush(stdout);
  node.value()->node().executor().Spin();
  std::printf("%s", node.value()->Summary().c_str());
  if (!state_dir.empty()) {
    const std::string stats_file = state_dir + "/" + flags.id + ".stats.json";
    std::ofstream stats(stats_file);
    stats << node.value()->StatsJson();
    if (!stats) std::fprintf(stderr, "warning: cannot write %s\n", stats_file.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Saviour routing: relaying over the signal-strength graph (paper section 5)"};
  app.require_subcommand(1);
  Flags flags;
  CLI::App* node = app.add_subcommand("node", "Route one robot's or the station's traffic");
  node->add_option("--id", flags.id, "Node id: a robot id, or station")->required();
  node->add_option("--team", flags.team, "Every robot of the team, comma separated")->required();
  node->add_option("--air-domain", flags.air_domain, "DDS domain of the air")
      ->required()
      ->check(CLI::Range(0, 232));
  node->add_option("--rules", flags.rules, "Forwarding rules (launch_configs/routing.yaml)");
  node->add_option("--state-dir", flags.state_dir,
                   "Keeps unacknowledged must-deliver frames here across restarts "
                   "(default: $SAVIOUR_RUN_DIR/routing, else in memory only)");
  node->add_option("--seed", flags.seed, "Seed of the emulated radio's losses");
  node->add_option("--air-loss", flags.air_loss, "Extra loss per hop on the air, 0..1")
      ->check(CLI::Range(0.0, 0.99));
  node->add_option("--bandwidth", flags.bandwidth, "Per-link cap in bytes/s (0: none)")
      ->check(CLI::NonNegativeNumber);
  node->add_flag("--no-relay", flags.no_relay, "Do not forward others' frames (comparison runs)");
  node->add_flag("--no-link-emulation", flags.no_link_emulation,
                 "Hear every frame regardless of the signal (real-network tests)");
  node->allow_extras();
  CLI11_PARSE(app, argc, argv);
  return RunNode(flags, node->remaining());
}
