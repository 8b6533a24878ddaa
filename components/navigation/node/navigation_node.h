// NavigationNode: the Navigator on DDS for one robot. In: its scan, SLAM pose and map
// segments, battery, the operator's commands and teleop stream, its links, teammates' status
// and every victim report. Out: cmd_vel at control_rate_hz (sim time), its RobotStatus, the
// permanent repellers and one arrow per force for viewers. Every callback runs on the node's
// executor thread.
#ifndef SAVIOUR_NAVIGATION_NODE_NAVIGATION_NODE_H_
#define SAVIOUR_NAVIGATION_NODE_NAVIGATION_NODE_H_

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "navigation_node_options.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "saviour/navigation/navigator.h"

namespace saviour::navigation {

struct NavigationNodeCounters {
  int scans = 0;
  int poses = 0;
  int bad_inputs = 0;  // non-finite poses, unknown commands, ...
  int commands = 0;
  int cmd_vel_sent = 0;
  int safety_stops = 0;  // control steps the safety layer cut the speed in
  uint32_t collisions = 0;
  // How old the newest scan was when a command was computed (sim time): the latency the
  // safety layer's reaction time must cover.
  double max_scan_age_s = 0;
  int stale_scan_controls = 0;  // control steps whose scan was older than the reaction time
};

class NavigationNode {
 public:
  static Result<std::unique_ptr<NavigationNode>> Create(const NavigationNodeOptions& options);

  dds::Node& node() { return *node_; }
  const Navigator& navigator() const { return navigator_; }
  const NavigationNodeCounters& counters() const { return counters_; }
  std::string Summary() const;

 private:
  explicit NavigationNode(const NavigationNodeOptions& options);
  Status Init();
  template <class T, class F>
  Status Subscribe(std::shared_ptr<void>* keep, const std::string& topic, const char* qos, F on);
  void OnScan(const sensor_msgs::msg::LaserScan& msg);
  void OnPose(const geometry_msgs::msg::PoseStamped& msg);
  void OnCommand(const saviour_msgs::msg::OperatorCommand& msg);
  void OnVictim(const saviour_msgs::msg::VictimReport& msg);
  void OnVictimCue(const saviour_msgs::msg::VictimReport& msg);
  void OnTeammate(const saviour_msgs::msg::RobotStatus& msg);
  void Control();
  void PublishStatus();
  double Now() const;
  void Bad(const std::string& what);
  void Report(const Status& status, const char* topic);

  NavigationNodeOptions options_;
  Navigator navigator_;
  std::unique_ptr<dds::Node> node_;
  std::vector<std::shared_ptr<void>> subscriptions_;
  std::shared_ptr<dds::Publisher<geometry_msgs::msg::Twist>> cmd_vel_pub_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::RobotStatus>> status_pub_;
  std::shared_ptr<dds::Publisher<geometry_msgs::msg::PoseArray>> repellers_pub_;
  std::shared_ptr<dds::Publisher<visualization_msgs::msg::MarkerArray>> markers_pub_;
  std::vector<std::shared_ptr<dds::Timer>> timers_;
  NavigationNodeCounters counters_;
  std::optional<Pose2> pose_;
  NavigationOutput last_output_;
  std::map<std::string, Vec2> positions_;  // node id -> last known map position
  float battery_fraction_ = std::nanf("");
  float battery_voltage_ = std::nanf("");
  uint32_t last_command_id_ = 0;
  bool in_contact_ = false;
  double scan_stamp_s_ = std::nan("");  // of the newest scan
};

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_NODE_NAVIGATION_NODE_H_
