#include "saviour/slam/odometry_buffer.h"

#include <algorithm>
#include <cmath>

namespace saviour::slam {

bool OdometryBuffer::Add(double time_s, const Pose2& pose) {
  if (!std::isfinite(time_s) || !std::isfinite(pose.x) || !std::isfinite(pose.y) ||
      !std::isfinite(pose.theta)) {
    return false;
  }
  if (!samples_.empty() && time_s <= samples_.back().time_s) return false;
  samples_.push_back({time_s, pose});
  while (samples_.size() > 2 && samples_.front().time_s < time_s - options_.history_s) {
    samples_.pop_front();
  }
  return true;
}

OdometryBuffer::Lookup OdometryBuffer::PoseAt(double time_s, Pose2* pose) const {
  if (samples_.empty() || time_s > samples_.back().time_s + options_.tolerance_s) {
    return Lookup::kTooNew;
  }
  if (time_s < samples_.front().time_s - options_.tolerance_s) return Lookup::kTooOld;
  if (time_s >= samples_.back().time_s) {
    *pose = samples_.back().pose;
    return Lookup::kOk;
  }
  if (time_s <= samples_.front().time_s) {
    *pose = samples_.front().pose;
    return Lookup::kOk;
  }
  // First sample after time_s; the one before it exists because time_s > front.
  auto after = std::upper_bound(samples_.begin(), samples_.end(), time_s,
                                [](double t, const Sample& s) { return t < s.time_s; });
  const Sample& b = *after;
  const Sample& a = *(after - 1);
  const double f = (time_s - a.time_s) / (b.time_s - a.time_s);
  pose->x = a.pose.x + f * (b.pose.x - a.pose.x);
  pose->y = a.pose.y + f * (b.pose.y - a.pose.y);
  pose->theta = NormalizeAngle(a.pose.theta + f * NormalizeAngle(b.pose.theta - a.pose.theta));
  return Lookup::kOk;
}

}  // namespace saviour::slam
