// VictimNode: the detector on DDS for one robot. Subscribes /<robot>/camera/image,
// /<robot>/scan and /<robot>/pose (map frame, from SLAM), runs VictimDetector on each image,
// localises each hypothesis with the pose and scan of the image's time (below), fuses detections
// (VictimTracker, also with /<peer>/victims and /station/victims) and publishes /<robot>/victims
// VictimReports (events QoS). All callbacks run on the node's executor thread; not thread-safe
// otherwise.
//
// An image is localised with the robot's pose and scan at the image's own time: the pose
// interpolated between those either side of its stamp (images newer than every pose wait
// for theirs), the scan nearest in time. The detector can take longer than a pose
// period, so the pose subscription keeps a history rather than only the latest sample.
#ifndef SAVIOUR_VICTIM_DETECTION_NODE_VICTIM_NODE_H_
#define SAVIOUR_VICTIM_DETECTION_NODE_VICTIM_NODE_H_

#include <CLI/CLI.hpp>
#include <deque>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "saviour/victim_detection/localisation.h"
#include "saviour/victim_detection/pose_history.h"
#include "saviour/victim_detection/victim_detector.h"
#include "saviour/victim_detection/victim_tracker.h"

namespace saviour::victims {

struct VictimNodeOptions {
  std::string robot = "robot1";
  std::string models_dir, haar_dir, lbp_dir;
  std::vector<std::string> peers;  // other robots whose reports we fuse with
  DetectorOptions detector;
  TrackerOptions tracker;
  // Farther detections are dropped. Beyond about 3.7 m an upright victim is narrower than the
  // trained window's smallest box, which then fits it loosely and places it too near: with a
  // 4 m limit, the process test's sitting victim seen from 4-5 m was reported 0.8-1.5 m short.
  // A moving robot sees the victim nearer soon.
  LocalisationOptions localisation = [] {
    LocalisationOptions o;
    o.max_range_m = 2.8;
    return o;
  }();
  // Detections beyond localisation.max_range_m up to this range are not tracked or reported
  // but published as cues on /<robot>/victim_cues, which draw the navigation near enough for
  // a report (the detector finds 72 % of victims at 4-5 m, placed 0.3 m off on average). 0:
  // no cues.
  double cue_range_m = 4.5;
  double horizontal_fov_rad = 1.0471975511965976;  // the simulator camera's
  double camera_height_m = 0.8;
  double camera_forward_m = 0.2;
  double laser_forward_m = 0.0;
  // An image whose nearest pose is farther than this in time is skipped.
  double max_pose_gap_s = 0.25;
  // Images newer than every pose wait for theirs, at most this many (about 1 s of camera).
  int max_waiting_images = 5;
  int jpeg_quality = 80;
  dds::NodeOptions node;
};

// Fills the tuning parameters (-p name:=value) into `options`; unknown names are an error.
Status ApplyParameters(const dds::Parameters& parameters, VictimNodeOptions* options);

class VictimNode {
 public:
  static Result<std::unique_ptr<VictimNode>> Create(const VictimNodeOptions& options);

  dds::Node& node() { return *node_; }
  const VictimTracker& tracker() const { return tracker_; }
  int images() const { return images_; }
  int rejected_images() const { return rejected_images_; }
  int images_without_pose() const { return images_without_pose_; }
  int reports() const { return reports_; }
  int cues() const { return cues_; }

  // The callbacks (public for tests on the fake backend).
  void OnImage(const sensor_msgs::msg::Image& image);
  void OnPose(const geometry_msgs::msg::PoseStamped& pose);
  void OnScan(const sensor_msgs::msg::LaserScan& scan);
  void OnForeignReport(const saviour_msgs::msg::VictimReport& report);

 private:
  struct StampedImage {
    int64_t stamp_ns;
    cv::Mat rgb;
  };
  explicit VictimNode(const VictimNodeOptions& options);
  Status Init();
  // Detects, localises and tracks the victims in `image`, or counts it as without a pose.
  void Process(const StampedImage& image);
  const ScanView* ScanNearest(int64_t stamp_ns) const;

  VictimNodeOptions options_;
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<VictimDetector> detector_;
  VictimTracker tracker_;
  PoseHistory poses_;
  std::deque<std::pair<int64_t, ScanView>> scans_;  // (stamp, scan), oldest first
  std::deque<StampedImage> waiting_;                // newer than every pose so far, oldest first
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::VictimReport>> reports_publisher_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::VictimReport>> cues_publisher_;
  std::vector<std::shared_ptr<void>> subscriptions_;
  int images_ = 0, rejected_images_ = 0, images_without_pose_ = 0, reports_ = 0, cues_ = 0;
};

// The `node` subcommand: its options on `app`, and running it with the remaining arguments
// (the standard node arguments). Returns the process exit code.
void add_node_options(CLI::App* app);
int RunVictimNode(const std::vector<std::string>& remaining);

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_NODE_VICTIM_NODE_H_
