// SlamNode: SegmentSlam on DDS for one robot. Takes /<robot>/scan and /<robot>/odom, gives
// each scan the odometry pose at its stamp (OdometryBuffer), and publishes the corrected pose
// (PoseStamped and Odometry in "map"), the new map segments (MapSegment, sequenced), the full
// segment map (SegmentMap, transient-local), the trajectory (Path) and markers for viewers.
// Periodic outputs follow the scans' stamps (data time), not a timer, so they need no clock
// and keep going across a simulator restart, which starts a new map (time went back).
// Every callback runs on the node's executor thread; not thread-safe otherwise.
#ifndef SAVIOUR_SLAM_NODE_SLAM_NODE_H_
#define SAVIOUR_SLAM_NODE_SLAM_NODE_H_

#include <array>
#include <chrono>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "conversion.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "saviour/slam/odometry_buffer.h"
#include "saviour/slam/segment_slam.h"
#include "slam_node_options.h"

namespace saviour::slam {

// What the node did, for logs and tests.
struct SlamNodeCounters {
  int scans_received = 0;
  int scans_processed = 0;  // handed to SegmentSlam
  int scans_matched = 0;    // of those, matched against the map (else placed by odometry)
  // Scans skipped, per ScanProblem (index kNone unused).
  std::array<int, static_cast<int>(ScanProblem::kCount)> scans_rejected{};
  int scans_without_odometry = 0;  // no odometry around the scan's stamp
  int scans_out_of_order = 0;      // stamp not after the previous scan's
  int odometry_received = 0;
  int odometry_rejected = 0;          // not finite, bad quaternion, or not after the previous one
  uint32_t map_segment_messages = 0;  // = last sequence_number
  int map_segments_sent = 0;          // segments in those messages
  int segment_maps_published = 0;
  int loop_closures = 0;
  int restarts = 0;  // time went back by more than time_jump_s: a new map was started
};

class SlamNode {
 public:
  // Creates the DDS node (namespace /<robot_id>), its subscriptions and publishers.
  static Result<std::unique_ptr<SlamNode>> Create(const SlamNodeOptions& options);

  dds::Node& node() { return *node_; }
  const SlamNodeCounters& counters() const { return counters_; }
  const SegmentSlam& slam() const { return *slam_; }

  // Publishes the segment map now (the final map before exit, or on request).
  void PublishSegmentMap();
  // One line per counter, for the log at exit.
  std::string Summary() const;

 private:
  struct PendingScan {
    int64_t stamp_ns;
    LaserScan scan;
  };
  explicit SlamNode(const SlamNodeOptions& options);
  Status Init();
  void OnScan(const sensor_msgs::msg::LaserScan& msg);
  void OnOdometry(const nav_msgs::msg::Odometry& msg);
  // Runs every waiting scan whose odometry has arrived; drops those that waited too long.
  void ProcessPending();
  void Process(const PendingScan& scan, const Pose2& odometry_pose);
  void PublishTrajectory();
  // Drops the map, the odometry and the waiting scans and starts over, after `what`'s time
  // went from `from_s` back to `to_s`; publishes the (empty) segment map so receivers drop
  // theirs.
  void Restart(const char* what, double from_s, double to_s, int64_t stamp_ns);
  // Counts a problem and logs it at most once per warn_period_s per kind, with the count
  // since the last warning.
  void Problem(const std::string& kind, const std::string& detail);
  void Report(const Status& status, const char* topic);

  SlamNodeOptions options_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<SegmentSlam> slam_;
  OdometryBuffer odometry_;
  std::deque<PendingScan> pending_;
  geometry_msgs::msg::Twist last_twist_;
  int64_t last_scan_ns_ = std::numeric_limits<int64_t>::min();
  int64_t last_pose_ns_ = 0;
  Pose2 last_pose_;
  bool have_pose_ = false;
  bool map_changed_ = false;
  int64_t last_map_publish_ns_ = std::numeric_limits<int64_t>::min();
  int64_t last_trajectory_ns_ = std::numeric_limits<int64_t>::min();
  SlamNodeCounters counters_;
  struct WarnState {
    std::chrono::steady_clock::time_point last;
    int since_last = 0;
    bool warned = false;
  };
  std::map<std::string, WarnState> warnings_;

  std::shared_ptr<dds::Subscription<sensor_msgs::msg::LaserScan>> scan_sub_;
  std::shared_ptr<dds::Subscription<nav_msgs::msg::Odometry>> odom_sub_;
  std::shared_ptr<dds::Publisher<geometry_msgs::msg::PoseStamped>> pose_pub_;
  std::shared_ptr<dds::Publisher<nav_msgs::msg::Odometry>> map_odom_pub_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::MapSegment>> segments_pub_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::SegmentMap>> segment_map_pub_;
  std::shared_ptr<dds::Publisher<nav_msgs::msg::Path>> trajectory_pub_;
  std::shared_ptr<dds::Publisher<visualization_msgs::msg::MarkerArray>> markers_pub_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_NODE_SLAM_NODE_H_
