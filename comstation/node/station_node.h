// StationNode: the operator station on DDS. It reads the station domain as docs/TOPICS.md's
// "Station domain" table says (every robot's pose, map_segments, segment_map, victims, status,
// camera/image/compressed and links, /station/routes), feeds the StationState, and publishes
// the operator's orders (/<robot>/command, /<robot>/teleop), victim decisions
// (/station/victims), the merged map (/station/map, 0.5 Hz) and markers (/station/markers).
//
// Radio bypass (`direct`): instead of the station domain, where routing delivers these topics,
// the station may join each robot's onboard domain with one extra dds::Node per robot and
// read/write that robot's topics there. It is a debugging aid that skips the radio model
// entirely; the code for it is AttachRobot() on a per-robot node, nothing else.
//
// DDS callbacks and timers run on the station node's executor; HandleOrder() is called from
// the web server's thread (it only publishes and touches the locked StationState).
#ifndef SAVIOUR_COMSTATION_NODE_STATION_NODE_H_
#define SAVIOUR_COMSTATION_NODE_STATION_NODE_H_

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "saviour/comstation/station_state.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"

namespace saviour::comstation {

struct StationNodeOptions {
  dds::NodeOptions node;  // the station domain
  StationStateOptions state;
  std::map<std::string, int> direct;  // radio bypass for debugging: robot -> onboard domain;
                                      // links then come from /sim/signal_matrix
  double map_rate_hz = 0.5;
  double markers_rate_hz = 1.0;
  double teleop_deadman_s = 0.5;  // no teleop sample for this long: the robot gets a zero twist
};

struct StationCounters {
  std::atomic<uint64_t> poses{0}, segments{0}, segment_maps{0}, victims{0}, statuses{0}, images{0},
      links{0}, bad_inputs{0}, commands{0}, teleop{0}, maps_published{0};
};

class StationNode {
 public:
  static Result<std::unique_ptr<StationNode>> Create(const StationNodeOptions& options);

  dds::Node& node() { return *node_; }
  StationState& state() { return state_; }
  const StationCounters& counters() const { return counters_; }

  // One message from the browser (already JSON); returns the reply fields. Thread-safe.
  nlohmann::json HandleOrder(const nlohmann::json& message);
  std::string Summary() const;

 private:
  struct RobotLink {  // where a robot's orders go
    std::shared_ptr<dds::Publisher<saviour_msgs::msg::OperatorCommand>> command;
    std::shared_ptr<dds::Publisher<geometry_msgs::msg::Twist>> teleop;
  };
  explicit StationNode(const StationNodeOptions& options);
  Status Init();
  Status AttachRobot(dds::Node& node, const std::string& robot);
  Status AttachNetwork(dds::Node& node);
  void Bad(const std::string& what);
  void PublishMap();
  void PublishMarkers();
  void CheckTeleop();
  Status SendCommand(const Order& order, const std::string& robot);
  Status PublishDecision(const std::string& victim);

  StationNodeOptions options_;
  StationState state_;
  std::unique_ptr<dds::Node> node_;
  std::vector<std::unique_ptr<dds::Node>> direct_nodes_;  // the radio bypass (debugging)
  std::vector<std::shared_ptr<void>> subscriptions_;
  std::map<std::string, RobotLink> links_;
  std::vector<std::shared_ptr<dds::Publisher<saviour_msgs::msg::VictimReport>>> victim_pubs_;
  std::shared_ptr<dds::Publisher<nav_msgs::msg::OccupancyGrid>> map_pub_;
  std::shared_ptr<dds::Publisher<visualization_msgs::msg::MarkerArray>> markers_pub_;
  std::vector<std::shared_ptr<dds::Timer>> timers_;
  StationCounters counters_;
  std::atomic<uint32_t> next_command_id_{1};
  std::mutex teleop_mutex_;
  std::map<std::string, int64_t> teleop_last_ns_;  // robot -> wall time of the last sample
};

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_NODE_STATION_NODE_H_
