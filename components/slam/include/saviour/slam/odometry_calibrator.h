// Online calibration of systematic odometry errors (distance scale, turn scale, curvature drift)
// from the motion that scan matching observed: the corrected odometry is what a scan inherits
// where the map cannot constrain it (along a corridor, or when matching fails).
// Not thread-safe.
#ifndef SAVIOUR_SLAM_ODOMETRY_CALIBRATOR_H_
#define SAVIOUR_SLAM_ODOMETRY_CALIBRATOR_H_

#include "saviour/slam/types.h"

namespace saviour::slam {

struct OdometryCalibratorOptions {
  double min_samples_distance_m = 5.0;  // no correction before this much matched travel
  double max_scale_error = 0.1;         // scales are clamped to 1 +- this
  double max_curvature_rad_per_m = 0.02;
  int scale_window_steps = 10;  // the distance scale is fitted on sums of this many steps
  double forgetting = 0.995;    // per sample, so the estimate follows slow changes
};

class OdometryCalibrator {
 public:
  explicit OdometryCalibrator(const OdometryCalibratorOptions& options) : options_(options) {}

  // Records one step: `odometry_delta` as reported, `matched_delta` as scan matching found it
  // (both in the frame of the earlier pose). Only call for well-constrained matches.
  void AddSample(const Pose2& odometry_delta, const Pose2& matched_delta);

  // Returns `odometry_delta` with the estimated systematic errors removed.
  Pose2 Correct(const Pose2& odometry_delta) const;

  double distance_scale() const;
  double turn_scale() const;
  double curvature_rad_per_m() const;

 private:
  OdometryCalibratorOptions options_;
  double distance_m_ = 0.0;
  // Distance scale: least squares of matched = s * odometry over windows of forward (x) travel.
  double sdd_ = 0.0, sdm_ = 0.0;
  // The window being filled: forward travel by odometry and by matching, and its steps.
  double window_odometry_m_ = 0.0, window_matched_m_ = 0.0;
  int window_steps_ = 0;
  // Turn: matched_theta = a * odo_theta + k * odo_distance, normal equations.
  double stt_ = 0.0, std_ = 0.0, sll_ = 0.0, smt_ = 0.0, sml_ = 0.0;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_ODOMETRY_CALIBRATOR_H_
