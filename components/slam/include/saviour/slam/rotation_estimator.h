// Rotation detection (section 2.2 of the SBCe_Saviour 2011 TDP): every pair of a current and a
// reference segment votes for its angle difference, normalised to [-90, 90) degrees, with a
// weight from the pair's average length; the strongest peak of the smoothed, weighted
// histogram near the prior is the rotation, refined by the weighted mean of its neighbourhood.
// RotationEstimator is immutable after construction; Estimate() is const and thread-safe.
#ifndef SAVIOUR_SLAM_ROTATION_ESTIMATOR_H_
#define SAVIOUR_SLAM_ROTATION_ESTIMATOR_H_

#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct RotationEstimatorOptions {
  double search_window_deg = 20.0;  // only rotations within +- this of the prior are considered
  double bin_deg = 0.25;
  double smoothing_sigma_deg = 0.75;
  double refine_halfwidth_deg = 1.0;  // neighbourhood of the peak averaged for refinement
  double min_segment_length_m = 0.3;
  // Pairs whose current segment lies far from the reference segment (in the prior frame) are
  // unlikely to be the same wall: their weight decays with this length scale.
  double proximity_scale_m = 1.5;
  // Gentle preference for rotations near the prior (Gaussian, degrees). <= 0 disables.
  double prior_sigma_deg = 10.0;
};

RotationEstimatorOptions CreateRotationEstimatorOptions();

struct RotationResult {
  bool ok = false;
  double rotation_rad = 0.0;  // rotate the current segments by this (about `pivot`)
  double peak_weight = 0.0;   // smoothed histogram weight at the peak
  double total_weight = 0.0;  // all votes inside the window
};

class RotationEstimator {
 public:
  explicit RotationEstimator(const RotationEstimatorOptions& options) : options_(options) {}

  // `current` and `reference` are in the same frame, `current` already placed by the prior,
  // so the answer is a small correction near `prior_rad` (usually 0). Returns !ok if no pair
  // votes inside the window.
  [[nodiscard]] RotationResult Estimate(const std::vector<Segment>& current,
                                        const std::vector<Segment>& reference,
                                        double prior_rad = 0.0) const;

 private:
  RotationEstimatorOptions options_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_ROTATION_ESTIMATOR_H_
