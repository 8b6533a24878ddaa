// Trajectory accuracy metrics, the same as /work/shared/data/slam/score_traj.py: relative pose
// error over relations `step` poses apart (Kuemmerle et al. 2009) and the absolute trajectory
// error after the best SE(2) alignment. Pure functions, thread-safe.
#ifndef SAVIOUR_SLAM_TRAJECTORY_METRICS_H_
#define SAVIOUR_SLAM_TRAJECTORY_METRICS_H_

#include <string>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct TimedPose {
  double time_s = 0.0;
  Pose2 pose;
};

struct RelativeError {
  double translation_mean_m = 0.0;
  double rotation_mean_deg = 0.0;
  int relations = 0;
};

// Poses are paired by index; both vectors must have the same length.
RelativeError RelativePoseError(const std::vector<Pose2>& reference,
                                const std::vector<Pose2>& estimate, int step);
double AbsoluteTrajectoryError(const std::vector<Pose2>& reference,
                               const std::vector<Pose2>& estimate);
// `estimate` moved by the rigid SE(2) transform that best aligns its positions with the
// reference's (least squares, as the ATE uses); headings turn with it. Paired by index; the
// result has the estimate's length, and the pairs beyond the reference's length do not count.
std::vector<Pose2> AlignTrajectory(const std::vector<Pose2>& reference,
                                   const std::vector<Pose2>& estimate);

// Parses TUM lines `t x y z qx qy qz qw` (yaw from qz, qw); '#' lines and short lines skipped.
std::vector<TimedPose> ParseTum(const std::string& text);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_TRAJECTORY_METRICS_H_
