// Translation detection (section 2.3 of the SBCe_Saviour 2011 TDP): "virtual joints" are the
// intersections of non-parallel segment pairs; every pair of a current and a reference joint
// with matching line directions proposes a translation, scored by how much segment length of
// the shifted current set overlaps the reference. With no joints (a corridor) the prior is
// kept: the along-axis shift is unobservable and is left to the odometry.
// TranslationEstimator is immutable after construction; its methods are const, thread-safe.
#ifndef SAVIOUR_SLAM_TRANSLATION_ESTIMATOR_H_
#define SAVIOUR_SLAM_TRANSLATION_ESTIMATOR_H_

#include <Eigen/Core>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct TranslationEstimatorOptions {
  double min_joint_angle_deg = 30.0;   // lines closer to parallel than this make no joint
  double max_joint_extension_m = 0.6;  // the joint must lie this close to both segments
  double min_segment_length_m = 0.4;
  double joint_angle_tolerance_deg = 4.0;  // line directions of two matching joints
  double search_radius_m = 1.0;            // candidates farther from the prior are dropped
  double candidate_merge_m = 0.03;         // candidates closer than this are one
  double fitness_distance_m = 0.12;        // overlap counts within this normal distance
  double fitness_angle_deg = 4.0;          // and this angle
  int max_candidates = 400;
  double shift_penalty_per_m = 0.3;  // score = overlap * (1 - penalty * |shift|)
  double min_gain = 1.1;             // a shift must reach min_gain * prior overlap + min_gain_m
  double min_gain_m = 0.3;
};

TranslationEstimatorOptions CreateTranslationEstimatorOptions();

// The intersection of two non-parallel segment lines.
struct Joint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double line_angle_a_rad = 0.0;  // undirected line angles in [-pi/2, pi/2)
  double line_angle_b_rad = 0.0;
};

struct TranslationResult {
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  // add to the current segments
  double fitness = 0.0;        // overlap length (m) at the chosen translation
  double prior_fitness = 0.0;  // overlap length with no shift
  int num_candidates = 0;
  bool used_joints = false;  // false: no joint pair matched, the prior was kept
};

class TranslationEstimator {
 public:
  explicit TranslationEstimator(const TranslationEstimatorOptions& options) : options_(options) {}

  // Returns the joints of `segments` (all pairs; O(n^2) in the segment count).
  std::vector<Joint> FindJoints(const std::vector<Segment>& segments) const;

  // `current` is already rotated and placed by the prior in the frame of `reference`.
  // Returns the best shift among the joint candidates and the zero shift.
  [[nodiscard]] TranslationResult Estimate(const std::vector<Segment>& current,
                                           const std::vector<Segment>& reference) const;
  // As above with precomputed reference joints.
  [[nodiscard]] TranslationResult Estimate(const std::vector<Segment>& current,
                                           const std::vector<Segment>& reference,
                                           const std::vector<Joint>& reference_joints) const;

  // Overlap length (m) of `current` shifted by `shift` with `reference`.
  double Fitness(const std::vector<Segment>& current, const std::vector<Segment>& reference,
                 const Eigen::Vector2d& shift) const;

  const TranslationEstimatorOptions& options() const { return options_; }

 private:
  TranslationEstimatorOptions options_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_TRANSLATION_ESTIMATOR_H_
