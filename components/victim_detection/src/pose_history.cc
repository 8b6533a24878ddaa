#include "saviour/victim_detection/pose_history.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace saviour::victims {

bool PoseHistory::Add(int64_t stamp_ns, const Pose2D& pose) {
  const bool in_order = poses_.empty() || stamp_ns >= poses_.back().first;
  if (!in_order) poses_.clear();
  poses_.push_back({stamp_ns, pose});
  while (poses_.size() > capacity_) poses_.pop_front();
  return in_order;
}

std::optional<Pose2D> PoseHistory::At(int64_t stamp_ns, int64_t max_gap_ns) const {
  const auto after =
      std::lower_bound(poses_.begin(), poses_.end(), stamp_ns,
                       [](const std::pair<int64_t, Pose2D>& p, int64_t t) { return p.first < t; });
  const bool has_after = after != poses_.end(), has_before = after != poses_.begin();
  const int64_t gap_after = has_after ? after->first - stamp_ns : INT64_MAX;
  const int64_t gap_before = has_before ? stamp_ns - std::prev(after)->first : INT64_MAX;
  if (std::min(gap_after, gap_before) > max_gap_ns) return std::nullopt;
  if (!has_before || gap_after == 0) return after->second;
  if (!has_after) return std::prev(after)->second;
  const Pose2D& a = std::prev(after)->second;
  const Pose2D& b = after->second;
  const double s = static_cast<double>(gap_before) / static_cast<double>(gap_before + gap_after);
  const double turn = std::remainder(b.yaw - a.yaw, 2 * M_PI);
  return Pose2D{a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
                std::remainder(a.yaw + s * turn, 2 * M_PI)};
}

std::optional<int64_t> PoseHistory::newest_stamp() const {
  if (poses_.empty()) return std::nullopt;
  return poses_.back().first;
}

}  // namespace saviour::victims
