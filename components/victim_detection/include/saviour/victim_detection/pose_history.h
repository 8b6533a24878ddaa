// PoseHistory: the robot's recent poses by time stamp, so that a camera image is localised
// with the pose of its own time. SLAM publishes a pose per scan, the camera runs at its own
// rate, and the detector may take longer than either: the latest pose is often not the
// image's. Not thread-safe.
#ifndef SAVIOUR_VICTIM_DETECTION_POSE_HISTORY_H_
#define SAVIOUR_VICTIM_DETECTION_POSE_HISTORY_H_

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "saviour/victim_detection/localisation.h"

namespace saviour::victims {

class PoseHistory {
 public:
  explicit PoseHistory(size_t capacity = 100) : capacity_(capacity) {}

  // Keeps `pose` at `stamp_ns`, dropping the oldest beyond the capacity. A stamp older than
  // the newest means time went backwards (a restarted simulation): the history starts anew,
  // and Add returns false.
  bool Add(int64_t stamp_ns, const Pose2D& pose);

  // The pose at `stamp_ns`: interpolated between the poses either side of it (yaw the short
  // way round), or the nearest one when the stamp is outside the history. None when the
  // nearest pose is more than `max_gap_ns` away.
  std::optional<Pose2D> At(int64_t stamp_ns, int64_t max_gap_ns) const;

  // The newest pose's stamp; none while empty.
  std::optional<int64_t> newest_stamp() const;

 private:
  size_t capacity_;
  std::deque<std::pair<int64_t, Pose2D>> poses_;  // oldest first, stamps non-decreasing
};

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_POSE_HISTORY_H_
