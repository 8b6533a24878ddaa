#include "conversion.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace saviour::victims {

int64_t StampNs(const builtin_interfaces::msg::Time& t) {
  return static_cast<int64_t>(t.sec()) * 1'000'000'000 + t.nanosec();
}

builtin_interfaces::msg::Time TimeFromNs(int64_t time_ns) {
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<int32_t>(time_ns / 1'000'000'000));
  t.nanosec(static_cast<uint32_t>(time_ns % 1'000'000'000));
  return t;
}

Result<cv::Mat> ImageToRgb(const sensor_msgs::msg::Image& image) {
  const std::string& encoding = image.encoding();
  if (encoding != "rgb8" && encoding != "bgr8") {
    return Status::Error("image: encoding '" + encoding + "' is not rgb8 or bgr8");
  }
  const uint64_t w = image.width(), h = image.height(), step = image.step();
  if (w == 0 || h == 0 || w > 8192 || h > 8192) {
    return Status::Error("image: size " + std::to_string(w) + "x" + std::to_string(h) +
                         " out of range");
  }
  if (step < w * 3 || image.data().size() < step * h) {
    return Status::Error("image: " + std::to_string(image.data().size()) + " bytes do not hold " +
                         std::to_string(h) + " rows of step " + std::to_string(step));
  }
  const cv::Mat view(static_cast<int>(h), static_cast<int>(w), CV_8UC3,
                     const_cast<uint8_t*>(image.data().data()), static_cast<size_t>(step));
  cv::Mat rgb;
  if (encoding == "bgr8") {
    cv::cvtColor(view, rgb, cv::COLOR_BGR2RGB);
  } else {
    rgb = view.clone();
  }
  return rgb;
}

Result<Pose2D> PoseFromMessage(const geometry_msgs::msg::PoseStamped& msg) {
  const auto& p = msg.pose().position();
  const auto& q = msg.pose().orientation();
  const double yaw =
      std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()));
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(yaw)) {
    return Status::Error("pose: not finite");
  }
  return Pose2D{p.x(), p.y(), yaw};
}

ScanView ScanFromMessage(const sensor_msgs::msg::LaserScan& scan, double mount_forward_m) {
  ScanView view;
  view.angle_min_rad = scan.angle_min();
  view.angle_increment_rad = scan.angle_increment();
  view.range_min_m = scan.range_min();
  view.range_max_m = scan.range_max();
  view.mount_forward_m = mount_forward_m;
  view.ranges_m = scan.ranges();
  return view;
}

saviour_msgs::msg::VictimReport ToVictimReport(const TrackedVictim& victim,
                                               const std::string& robot_id, int64_t stamp_ns,
                                               const cv::Mat& rgb, int jpeg_quality) {
  saviour_msgs::msg::VictimReport report;
  report.victim_id(victim.id);
  report.robot_id(robot_id);
  report.header().stamp(TimeFromNs(stamp_ns));
  report.header().frame_id("map");
  report.position().x(victim.position.x);
  report.position().y(victim.position.y);
  report.position().z(0);
  std::array<double, 9> covariance{};
  // The spread of the fused detections, and never less than the detector's typical error.
  const double variance = std::max(victim.variance_m2 / 2, 0.2 * 0.2);
  covariance[0] = covariance[4] = variance;
  report.position_covariance(covariance);
  report.confidence(static_cast<float>(victim.confidence));
  report.evidence(victim.evidence);
  report.detector(fmt::format("{} after {} frame(s); best: {}",
                              victim.state == VictimState::kDefinite ? "definite" : "probable",
                              victim.hits, victim.summary));
  report.snapshot().header().stamp(TimeFromNs(stamp_ns));
  report.snapshot().header().frame_id(robot_id + "/camera");
  report.snapshot().format("jpeg");
  if (!rgb.empty()) {
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    std::vector<uint8_t> jpeg;
    cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, std::clamp(jpeg_quality, 1, 100)});
    report.snapshot().data(std::move(jpeg));
  }
  return report;
}

saviour_msgs::msg::VictimReport ToVictimCue(const Observation& observation,
                                            const std::string& robot_id, int64_t stamp_ns) {
  saviour_msgs::msg::VictimReport cue;
  cue.victim_id(robot_id + "/cue");
  cue.robot_id(robot_id);
  cue.header().stamp(TimeFromNs(stamp_ns));
  cue.header().frame_id("map");
  cue.position().x(observation.map.x);
  cue.position().y(observation.map.y);
  cue.confidence(static_cast<float>(observation.confidence));
  cue.evidence(observation.evidence);
  cue.detector(fmt::format("cue at {:.1f} m: {}", observation.range_m, observation.summary));
  return cue;
}

}  // namespace saviour::victims
