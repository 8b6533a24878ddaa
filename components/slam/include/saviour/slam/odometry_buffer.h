// OdometryBuffer: the recent odometry poses of one robot, so a scan can be given the
// odometry pose at its own timestamp (interpolated between the two samples around it).
// Odometry and scans arrive on separate topics, in any order and at different rates.
// Not thread-safe: one owner.
#ifndef SAVIOUR_SLAM_ODOMETRY_BUFFER_H_
#define SAVIOUR_SLAM_ODOMETRY_BUFFER_H_

#include <deque>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct OdometryBufferOptions {
  double history_s = 10.0;  // samples older than the newest minus this are dropped
  // A scan this close to a sample (before the first or after the last) takes that sample's
  // pose: the two streams' stamps can differ by a little jitter.
  double tolerance_s = 0.005;
};

class OdometryBuffer {
 public:
  explicit OdometryBuffer(const OdometryBufferOptions& options = {}) : options_(options) {}

  // Adds a sample. Returns false (and ignores it) if `time_s` is not after the newest sample
  // or is not finite; the buffer keeps strictly increasing times.
  bool Add(double time_s, const Pose2& odometry_pose);

  enum class Lookup {
    kOk,      // *pose is set
    kTooNew,  // no sample at or after time_s yet: wait for more odometry
    kTooOld,  // time_s lies before the oldest sample kept
  };
  // The odometry pose at `time_s`: linear in x, y and (shortest-way) heading between the
  // samples around it.
  Lookup PoseAt(double time_s, Pose2* pose) const;

  bool empty() const { return samples_.empty(); }
  double newest_time_s() const { return samples_.empty() ? 0.0 : samples_.back().time_s; }
  double oldest_time_s() const { return samples_.empty() ? 0.0 : samples_.front().time_s; }
  size_t size() const { return samples_.size(); }
  void Clear() { samples_.clear(); }

 private:
  struct Sample {
    double time_s;
    Pose2 pose;
  };
  OdometryBufferOptions options_;
  std::deque<Sample> samples_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_ODOMETRY_BUFFER_H_
