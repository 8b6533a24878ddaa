#include "saviour/slam/odometry_calibrator.h"

#include <algorithm>
#include <cmath>

namespace saviour::slam {

void OdometryCalibrator::AddSample(const Pose2& odo, const Pose2& matched) {
  const double f = options_.forgetting;
  const double d = odo.translation().norm();
  sdd_ *= f;
  sdm_ *= f;
  stt_ *= f;
  std_ *= f;
  sll_ *= f;
  smt_ *= f;
  sml_ *= f;
  // The distance scale is fitted on sums over scale_window_steps steps, not on single steps:
  // at 20 Hz a step is a few centimetres and its noise a large part of it, which would bias a
  // fit low (noise in the regressor). Keeping only steps that read long, or closing a window
  // once odometry reads far enough, would keep what noise lengthened and bias it too: every
  // step counts and windows have a fixed count. Forward components (x in the earlier pose's
  // frame), so sideways noise adds no length and reversing counts with its sign.
  window_odometry_m_ += odo.x;
  window_matched_m_ += matched.x;
  if (++window_steps_ >= options_.scale_window_steps) {
    sdd_ += window_odometry_m_ * window_odometry_m_;
    sdm_ += window_odometry_m_ * window_matched_m_;
    window_odometry_m_ = window_matched_m_ = 0.0;
    window_steps_ = 0;
  }
  stt_ += odo.theta * odo.theta;
  std_ += odo.theta * d;
  sll_ += d * d;
  smt_ += matched.theta * odo.theta;
  sml_ += matched.theta * d;
  distance_m_ += d;
}

double OdometryCalibrator::distance_scale() const {
  if (distance_m_ < options_.min_samples_distance_m || sdd_ <= 0.0) return 1.0;
  return std::clamp(sdm_ / sdd_, 1.0 - options_.max_scale_error, 1.0 + options_.max_scale_error);
}

double OdometryCalibrator::turn_scale() const {
  if (distance_m_ < options_.min_samples_distance_m) return 1.0;
  const double det = stt_ * sll_ - std_ * std_;
  if (std::abs(det) < 1e-9) return 1.0;
  const double a = (smt_ * sll_ - sml_ * std_) / det;
  return std::clamp(a, 1.0 - options_.max_scale_error, 1.0 + options_.max_scale_error);
}

double OdometryCalibrator::curvature_rad_per_m() const {
  if (distance_m_ < options_.min_samples_distance_m) return 0.0;
  const double det = stt_ * sll_ - std_ * std_;
  if (std::abs(det) < 1e-9) return 0.0;
  const double k = (stt_ * sml_ - std_ * smt_) / det;
  return std::clamp(k, -options_.max_curvature_rad_per_m, options_.max_curvature_rad_per_m);
}

Pose2 OdometryCalibrator::Correct(const Pose2& odo) const {
  const double s = distance_scale();
  const double d = odo.translation().norm();
  return Pose2(odo.x * s, odo.y * s, odo.theta * turn_scale() + curvature_rad_per_m() * d);
}

}  // namespace saviour::slam
