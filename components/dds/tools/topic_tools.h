// `saviour topic ...` and `saviour interface ...`: inspect and drive a live system from the
// command line, like `ros2 topic`. Each function runs one subcommand and returns the process
// exit code (0 success, 1 runtime failure, 2 usage error).
#ifndef SAVIOUR_DDS_TOOLS_TOPIC_TOOLS_H_
#define SAVIOUR_DDS_TOOLS_TOPIC_TOOLS_H_

#include <optional>
#include <string>

namespace saviour::tools {

struct CommonOptions {
  int domain = 0;
  std::string backend;  // "" = $SAVIOUR_DDS or fastdds
};

struct ListOptions {
  CommonOptions common;
  double wait_s = 2.0;  // discovery time before printing
  bool show_types = false;
  bool verbose = false;  // publisher/subscriber counts and QoS
};

struct EchoOptions {
  CommonOptions common;
  std::string topic;
  std::optional<int> count;  // stop after this many samples
  bool json = false;         // one JSON object per line
  bool raw = false;          // hex of the CDR payload
  int truncate = 32;         // text mode: longest array printed in full
  std::string type;          // skip type discovery
  std::string qos;           // a profile name; default adapts to the publishers
  double timeout_s = 0;      // give up after this long (0 = never)
};

struct HzOptions {
  CommonOptions common;
  std::string topic;
  int window = 10000;
  std::optional<int> reports;  // stop after this many reports (one per second)
  double timeout_s = 0;
};

struct PubOptions {
  CommonOptions common;
  std::string topic;
  std::string type;
  std::string yaml;
  double rate_hz = 1.0;
  std::optional<int> count;
  std::string qos = "default";
  int wait_matched = 0;  // wait until this many subscribers matched before publishing
};

int TopicList(const ListOptions& options);
int TopicEcho(const EchoOptions& options);
int TopicHz(const HzOptions& options);
int TopicPub(const PubOptions& options);
int InterfaceList();
int InterfaceShow(const std::string& type);

}  // namespace saviour::tools

#endif  // SAVIOUR_DDS_TOOLS_TOPIC_TOOLS_H_
