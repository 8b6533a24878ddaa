// The adjustment step after rotation and translation detection: Gauss-Newton over
// (x, y, theta) minimising the normal distances of the scan's segment points to matching
// reference segments (same direction, overlapping, close), re-associating every iteration.
// Directions the reference does not constrain (the axis of a corridor) are left at the initial
// guess instead of drifting. PoseRefiner is immutable; Refine() is const and thread-safe.
#ifndef SAVIOUR_SLAM_POSE_REFINER_H_
#define SAVIOUR_SLAM_POSE_REFINER_H_

#include <Eigen/Core>
#include <vector>

#include "saviour/slam/segment_index.h"
#include "saviour/slam/types.h"

namespace saviour::slam {

struct PoseRefinerOptions {
  int iterations = 8;
  double initial_distance_m = 0.25;  // association gate, first iteration
  double final_distance_m = 0.10;    // association gate, shrinks to this
  double angle_tolerance_deg = 8.0;  // point's own segment vs reference segment direction
  double overlap_margin_m = 0.3;     // a point may project this far beyond a segment's end
  // Beams match the faces turned towards the sensor; one turned away only if none is within
  // the gate and the point is this close to it (the faces of so thin a wall are one line).
  double behind_face_m = 0.03;
  double huber_m = 0.03;
  // An eigen-direction of the normal matrix weaker than this fraction of the strongest is
  // treated as unobservable and not updated.
  double degenerate_ratio = 0.02;
  int min_matches = 12;
  // Weight of beams that are on no scan segment (clutter, corners) relative to segment points.
  double off_segment_weight = 1.0;
  // Points are weighted 1 / (1 + (range / scale)^2); <= 0 disables.
  double range_weight_scale_m = 0.0;
  // With a motion prior, the scan term is normalised to this overall standard deviation (per
  // matched point sqrt(N) times larger): neighbouring residuals are strongly correlated, so
  // N points are not N independent measurements.
  double match_sigma_m = 0.01;
  // Below this matched fraction the scan term's weight is scaled down proportionally.
  double full_trust_fraction = 0.5;
};

PoseRefinerOptions CreatePoseRefinerOptions();

// A scan point with the direction of the segment it belongs to, both in the robot frame. A
// zero direction means the point is on no segment: only distance and overlap gate it.
struct ScanPoint {
  Eigen::Vector2d point;
  Eigen::Vector2d direction;
};

struct RefineResult {
  bool ok = false;
  Pose2 pose;               // world_from_robot
  int matches = 0;          // points associated in the last iteration
  int points = 0;           // points offered
  double rms_m = 0.0;       // rms normal distance of the matched points
  bool degenerate = false;  // some direction was unobservable
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // J^T W J at the solution
};

class PoseRefiner {
 public:
  explicit PoseRefiner(const PoseRefinerOptions& options) : options_(options) {}

  // Refines `initial` (world_from_robot) aligning `points` to the segments of `reference`
  // (world frame). Returns !ok (and the initial pose) if fewer than min_matches points match.
  [[nodiscard]] RefineResult Refine(const std::vector<ScanPoint>& points,
                                    const SegmentIndex& reference, const Pose2& initial) const;

  // As above with a Gaussian motion prior: `prior` (world_from_robot) with `prior_information`
  // over (x, y, theta) in the world frame. Directions the scan does not constrain follow the
  // prior instead of staying at `initial`.
  [[nodiscard]] RefineResult Refine(const std::vector<ScanPoint>& points,
                                    const SegmentIndex& reference, const Pose2& initial,
                                    const Pose2& prior,
                                    const Eigen::Matrix3d& prior_information) const;

 private:
  PoseRefinerOptions options_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_POSE_REFINER_H_
