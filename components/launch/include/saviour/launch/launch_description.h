// What a launch file describes once it has been read, substituted and checked: the processes to
// start, where, and how to watch them. Plain data; LoadLaunchFile (launch_file.h) builds it and
// the Supervisor (supervisor.h) runs it.
#ifndef SAVIOUR_LAUNCH_LAUNCH_DESCRIPTION_H_
#define SAVIOUR_LAUNCH_LAUNCH_DESCRIPTION_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace saviour::launch {

// Where something was written, for error messages: "file.yaml:12:5".
struct SourceLocation {
  std::string file;
  int line = 0;  // 1-based; 0 when unknown
  int column = 0;
  std::string ToString() const;
};

// "Do not start this component before a writer of `topic` is visible in `domain`."
struct TopicCondition {
  std::string topic;  // ROS name, e.g. "/clock"
  int domain = 0;
  double timeout_s = 30;
};

enum class OutputMode { kScreen, kLog, kBoth };

struct ComponentSpec {
  std::string name;        // unique in the launch, e.g. "robot1/slam"
  std::string executable;  // absolute path after resolution
  std::vector<std::string> arguments;
  std::string namespace_;  // "/robot1" or ""; passed as --namespace only if the node asks
  std::optional<int> domain;
  std::vector<std::string> parameter_files;  // absolute paths; inline ones are written out
  std::string inline_parameters_yaml;        // ROS 2 layout, "" when none
  std::map<std::string, std::string> environment;
  std::string dds;       // "fastdds" / "cyclonedds"; "" = inherit
  std::string qos_file;  // "" = the built-in profiles
  std::string enclave;   // DDS Security identity when the launch is secured: "/robot1/slam"
  OutputMode output = OutputMode::kBoth;
  bool required = false;  // its exit ends the launch
  // Starts only once every other component has ended (after a time limit, a required exit or
  // Ctrl-C alike), e.g. a report over the run's recording; the launch waits for it.
  bool on_shutdown = false;
  bool respawn = false;
  double respawn_delay_s = 1.0;
  int respawn_max = 5;  // restarts allowed; -1 = no limit
  std::string host;     // "" = every host
  std::vector<TopicCondition> wait_for;
  SourceLocation location;
};

struct HostSpec {
  std::string name;
  std::string address;  // IPv4 the other hosts reach it at; "" when unknown
};

// How participants find each other across hosts.
struct DiscoverySpec {
  enum class Mode { kMulticast, kStaticPeers, kServer };
  Mode mode = Mode::kMulticast;
  std::vector<std::string> peers;  // kStaticPeers: addresses (default: every host's)
  std::string server_host;         // kServer: the host running the discovery server
  int server_port = 11811;
  bool udp_only = false;  // no shared-memory transport (hosts that share a kernel)
  // Fast DDS's shared-memory transport: each participant's segment (MB) and each port's queue
  // (descriptors); 0 = Fast DDS's defaults (0.5 MB, 512). Heavy recording needs both bigger
  // (docs/PERFORMANCE.md, recorder).
  int shm_segment_mb = 0;
  int shm_port_queue = 0;
  bool SizesSharedMemory() const { return shm_segment_mb > 0 || shm_port_queue > 0; }
};

// DDS Security for the whole launch (docs/SECURITY.md): every component authenticates as its
// enclave of `keystore`.
struct SecuritySpec {
  bool enabled = false;
  std::string keystore;  // absolute path
  bool create = false;   // make the keystore and missing enclaves before starting
  std::string policy;    // topic policy for a new keystore; "" = the built-in one
};

struct LaunchDescription {
  std::string file;                              // absolute path of the top-level file
  std::map<std::string, std::string> arguments;  // resolved values
  std::vector<HostSpec> hosts;
  DiscoverySpec discovery;
  SecuritySpec security;
  double shutdown_timeout_s = 5;          // per escalation step: SIGINT, then SIGTERM, then SIGKILL
  std::vector<ComponentSpec> components;  // in start order
};

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_LAUNCH_DESCRIPTION_H_
