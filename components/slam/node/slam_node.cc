#include "slam_node.h"

#include <limits>
#include <sstream>

namespace saviour::slam {
namespace {

std::chrono::nanoseconds Period(double s) {  // for the warning rate limit
  return std::chrono::nanoseconds(static_cast<int64_t>(s * 1e9));
}

}  // namespace

SlamNode::SlamNode(const SlamNodeOptions& options)
    : options_(options), slam_(std::make_unique<SegmentSlam>(options.slam)) {}

Result<std::unique_ptr<SlamNode>> SlamNode::Create(const SlamNodeOptions& options) {
  std::unique_ptr<SlamNode> node(new SlamNode(options));
  if (Status s = node->Init(); !s.ok()) return s;
  return node;
}

Status SlamNode::Init() {
  dds::NodeOptions node_options = options_.node;
  if (node_options.name.empty()) node_options.name = "slam";
  node_options.namespace_ = "/" + options_.robot_id;
  auto node = dds::Node::Create(node_options);
  if (!node.ok()) return node.status();
  node_ = std::move(node).value();

  auto pose = node_->CreatePublisher<geometry_msgs::msg::PoseStamped>("pose", "state");
  if (!pose.ok()) return pose.status();
  pose_pub_ = pose.value();
  auto map_odom = node_->CreatePublisher<nav_msgs::msg::Odometry>("slam/odom", "sensor_data");
  if (!map_odom.ok()) return map_odom.status();
  map_odom_pub_ = map_odom.value();
  auto segments = node_->CreatePublisher<saviour_msgs::msg::MapSegment>("map_segments", "segments");
  if (!segments.ok()) return segments.status();
  segments_pub_ = segments.value();
  auto segment_map = node_->CreatePublisher<saviour_msgs::msg::SegmentMap>("segment_map", "state");
  if (!segment_map.ok()) return segment_map.status();
  segment_map_pub_ = segment_map.value();
  auto trajectory = node_->CreatePublisher<nav_msgs::msg::Path>("trajectory", "state");
  if (!trajectory.ok()) return trajectory.status();
  trajectory_pub_ = trajectory.value();
  auto markers =
      node_->CreatePublisher<visualization_msgs::msg::MarkerArray>("slam/markers", "state");
  if (!markers.ok()) return markers.status();
  markers_pub_ = markers.value();

  auto scan = node_->CreateSubscription<sensor_msgs::msg::LaserScan>(
      "scan", "sensor_data",
      [this](const sensor_msgs::msg::LaserScan& msg, const dds::SampleInfo&) { OnScan(msg); });
  if (!scan.ok()) return scan.status();
  scan_sub_ = scan.value();
  auto odom = node_->CreateSubscription<nav_msgs::msg::Odometry>(
      "odom", "sensor_data",
      [this](const nav_msgs::msg::Odometry& msg, const dds::SampleInfo&) { OnOdometry(msg); });
  if (!odom.ok()) return odom.status();
  odom_sub_ = odom.value();

  return Status();
}

void SlamNode::Report(const Status& status, const char* topic) {
  // A failed publish is logged and the node goes on; the next sample tries again.
  if (!status.ok()) Problem(std::string("publish ") + topic, status.message());
}

void SlamNode::Problem(const std::string& kind, const std::string& detail) {
  WarnState& w = warnings_[kind];
  ++w.since_last;
  const auto now = std::chrono::steady_clock::now();
  if (w.warned && now - w.last < Period(options_.warn_period_s)) return;
  if (w.since_last == 1) {
    node_->logger().Warn("skipped: {} ({})", kind, detail);
  } else {
    node_->logger().Warn("skipped {} times since the last warning: {} (latest: {})", w.since_last,
                         kind, detail);
  }
  w.last = now;
  w.warned = true;
  w.since_last = 0;
}

void SlamNode::OnOdometry(const nav_msgs::msg::Odometry& msg) {
  ++counters_.odometry_received;
  Pose2 pose;
  std::string detail;
  if (!FromOdometry(msg, &pose, &detail)) {
    ++counters_.odometry_rejected;
    Problem("bad odometry", detail);
    return;
  }
  const int64_t stamp_ns = StampToNs(msg.header().stamp());
  const double t = static_cast<double>(stamp_ns) * 1e-9;
  if (!odometry_.empty() && t < odometry_.newest_time_s() - options_.time_jump_s) {
    Restart("odometry", odometry_.newest_time_s(), t, stamp_ns);
  }
  if (!odometry_.Add(t, pose)) {
    ++counters_.odometry_rejected;
    Problem("odometry out of order", "stamp " + std::to_string(t) + " s is not after " +
                                         std::to_string(odometry_.newest_time_s()) + " s");
    return;
  }
  last_twist_ = msg.twist().twist();
  ProcessPending();
}

void SlamNode::OnScan(const sensor_msgs::msg::LaserScan& msg) {
  ++counters_.scans_received;
  PendingScan pending;
  pending.stamp_ns = StampToNs(msg.header().stamp());
  std::string detail;
  const ScanProblem problem = FromLaserScan(msg, options_.scan_check, &pending.scan, &detail);
  if (problem != ScanProblem::kNone) {
    ++counters_.scans_rejected[static_cast<int>(problem)];
    Problem(std::string("bad scan: ") + ScanProblemName(problem), detail);
    return;
  }
  int64_t newest = pending_.empty() ? last_scan_ns_ : pending_.back().stamp_ns;
  if (newest != std::numeric_limits<int64_t>::min() &&
      static_cast<double>(newest - pending.stamp_ns) * 1e-9 > options_.time_jump_s) {
    Restart("scan", static_cast<double>(newest) * 1e-9,
            static_cast<double>(pending.stamp_ns) * 1e-9, pending.stamp_ns);
    newest = std::numeric_limits<int64_t>::min();
  }
  if (pending.stamp_ns <= newest) {
    ++counters_.scans_out_of_order;
    Problem("scan out of order",
            "stamp " + std::to_string(pending.stamp_ns) + " ns is not after the previous scan's");
    return;
  }
  // From the first good scan on, every scan must have its beam count.
  if (options_.scan_check.expected_beams == 0) {
    options_.scan_check.expected_beams = static_cast<int>(pending.scan.ranges_m.size());
  }
  pending_.push_back(std::move(pending));
  ProcessPending();
}

void SlamNode::ProcessPending() {
  while (!pending_.empty()) {
    const PendingScan& scan = pending_.front();
    const double t = static_cast<double>(scan.stamp_ns) * 1e-9;
    Pose2 odometry_pose;
    const auto lookup = odometry_.PoseAt(t, &odometry_pose);
    if (lookup == OdometryBuffer::Lookup::kOk) {
      Process(scan, odometry_pose);
      last_scan_ns_ = scan.stamp_ns;
      pending_.pop_front();
      continue;
    }
    const bool too_old = lookup == OdometryBuffer::Lookup::kTooOld;
    // kTooNew: wait, unless the scans behind it show odometry is not coming for it.
    const double waited_s = static_cast<double>(pending_.back().stamp_ns - scan.stamp_ns) * 1e-9;
    if (too_old || waited_s > options_.odometry_wait_s ||
        static_cast<int>(pending_.size()) > options_.max_pending_scans) {
      ++counters_.scans_without_odometry;
      Problem("no odometry for scan",
              too_old ? "scan is older than the odometry kept"
                      : "no odometry at or after " + std::to_string(t) + " s arrived in time");
      last_scan_ns_ = scan.stamp_ns;
      pending_.pop_front();
      continue;
    }
    break;
  }
}

void SlamNode::Process(const PendingScan& pending, const Pose2& odometry_pose) {
  const double t = static_cast<double>(pending.stamp_ns) * 1e-9;
  const ScanResult r = slam_->AddScan(pending.scan, options_.map_from_odom * odometry_pose, t);
  ++counters_.scans_processed;
  if (r.matched) ++counters_.scans_matched;
  last_pose_ = r.pose;
  last_pose_ns_ = pending.stamp_ns;
  have_pose_ = true;
  Report(pose_pub_->Publish(ToPoseStamped(r.pose, pending.stamp_ns)), "pose");
  Report(map_odom_pub_->Publish(
             ToMapOdometry(r.pose, pending.stamp_ns, options_.robot_id, last_twist_)),
         "slam/odom");
  if (r.keyframe) map_changed_ = true;
  if (!r.novel_segments.empty()) {
    const uint32_t sequence = counters_.map_segment_messages + 1;
    Report(segments_pub_->Publish(ToMapSegment(options_.robot_id, sequence, pending.stamp_ns,
                                               r.pose, r.novel_segments)),
           "map_segments");
    // Counted even if the publish failed: a receiver sees the gap and uses the SegmentMap.
    counters_.map_segment_messages = sequence;
    counters_.map_segments_sent += static_cast<int>(r.novel_segments.size());
  }
  if (r.loop_closed) {
    ++counters_.loop_closures;
    // The map moved: segments sent before no longer fit; the snapshot replaces them.
    PublishSegmentMap();
  }
  auto due = [&](int64_t last_ns, double period_s) {
    return last_ns == std::numeric_limits<int64_t>::min() ||
           static_cast<double>(pending.stamp_ns - last_ns) * 1e-9 >= period_s;
  };
  if (map_changed_ && due(last_map_publish_ns_, options_.segment_map_period_s)) {
    PublishSegmentMap();
  }
  if (due(last_trajectory_ns_, options_.trajectory_period_s)) PublishTrajectory();
}

void SlamNode::Restart(const char* what, double from_s, double to_s, int64_t stamp_ns) {
  ++counters_.restarts;
  node_->logger().Warn(
      "{} time went back from {:.3f} s to {:.3f} s (simulator restarted?): starting a new map",
      what, from_s, to_s);
  slam_ = std::make_unique<SegmentSlam>(options_.slam);
  odometry_.Clear();
  pending_.clear();
  last_scan_ns_ = std::numeric_limits<int64_t>::min();
  have_pose_ = false;
  last_trajectory_ns_ = std::numeric_limits<int64_t>::min();
  last_pose_ns_ = stamp_ns;
  PublishSegmentMap();  // empty, with the sequence number so far: receivers drop the old map
}

void SlamNode::PublishSegmentMap() {
  Report(segment_map_pub_->Publish(ToSegmentMap(options_.robot_id, counters_.map_segment_messages,
                                                last_pose_ns_, slam_->map())),
         "segment_map");
  ++counters_.segment_maps_published;
  map_changed_ = false;
  last_map_publish_ns_ = last_pose_ns_;
}

void SlamNode::PublishTrajectory() {
  if (!have_pose_) return;
  const nav_msgs::msg::Path path =
      ToPath(slam_->Trajectory(), last_pose_ns_, options_.trajectory_min_spacing_m);
  Report(trajectory_pub_->Publish(path), "trajectory");
  Report(markers_pub_->Publish(
             ToMarkers(options_.robot_id, last_pose_ns_, slam_->map(), last_pose_, path)),
         "slam/markers");
  last_trajectory_ns_ = last_pose_ns_;
}

std::string SlamNode::Summary() const {
  const SlamNodeCounters& c = counters_;
  std::ostringstream out;
  out << "scans_received " << c.scans_received << "\nscans_processed " << c.scans_processed
      << "\nscans_matched " << c.scans_matched;
  for (int p = 1; p < static_cast<int>(ScanProblem::kCount); ++p) {
    out << "\nscans_rejected_" << ScanProblemName(static_cast<ScanProblem>(p)) << " "
        << c.scans_rejected[p];
  }
  out << "\nscans_without_odometry " << c.scans_without_odometry << "\nscans_out_of_order "
      << c.scans_out_of_order << "\nodometry_received " << c.odometry_received
      << "\nodometry_rejected " << c.odometry_rejected << "\nmap_segment_messages "
      << c.map_segment_messages << "\nmap_segments_sent " << c.map_segments_sent
      << "\nsegment_maps_published " << c.segment_maps_published << "\nmap_segments "
      << slam_->map().alive_count() << "\nkeyframes " << slam_->num_keyframes()
      << "\nloop_closures " << slam_->num_loop_closures() << "\nrestarts " << c.restarts << "\n";
  return out.str();
}

}  // namespace saviour::slam
