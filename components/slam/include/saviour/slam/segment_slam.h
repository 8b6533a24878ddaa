// SegmentSlam: the segment-based SLAM pipeline of the SBCe_Saviour 2011 TDP behind one call.
// Each scan is split into segments, rotated (histogram of segment angle differences), shifted
// (virtual-joint candidates scored by overlap) and refined against the nearby part of the
// fused global segment map; keyframes form a pose graph whose loop closures (matches against
// old parts of the map) remove drift and re-anchor the map.
// Not thread-safe: call from one thread (the accessors included).
#ifndef SAVIOUR_SLAM_SEGMENT_SLAM_H_
#define SAVIOUR_SLAM_SEGMENT_SLAM_H_

#include <string>
#include <vector>

#include "saviour/slam/line_extractor.h"
#include "saviour/slam/odometry_calibrator.h"
#include "saviour/slam/pose_graph.h"
#include "saviour/slam/pose_refiner.h"
#include "saviour/slam/rotation_estimator.h"
#include "saviour/slam/segment_map.h"
#include "saviour/slam/translation_estimator.h"
#include "saviour/slam/types.h"

namespace saviour::slam {

struct SegmentSlamOptions {
  LineExtractorOptions line;
  RotationEstimatorOptions rotation;
  TranslationEstimatorOptions translation;
  PoseRefinerOptions refiner;
  SegmentMapOptions map;
  PoseGraphOptions graph;
  OdometryCalibratorOptions odometry;
  bool calibrate_odometry = true;  // learn distance/turn scale and drift from matched steps
  // Odometry noise per step (1 sigma) for the motion prior of the adjustment; <= 0 for
  // use_motion_prior = false behaviour. Fractions of the step's distance / turn.
  bool use_motion_prior = true;
  double odometry_sigma_along = 0.03;
  double odometry_sigma_side = 0.015;
  double odometry_sigma_turn = 0.1;
  double odometry_sigma_floor_m = 0.01;
  double odometry_sigma_floor_deg = 0.2;
  double odometry_sigma_deg_per_m = 1.0;

  Pose2 robot_from_laser;  // sensor mounting; identity: the laser is the robot origin
  double submap_radius_m = 15.0;
  double index_cell_m = 0.5;  // cell of the spatial index the adjustment searches
  // Map segments seen fewer than this many times are not matched against once they are older
  // than map_confirm_keyframes (moving people, clutter). 1 disables.
  int map_min_observations = 1;
  int map_confirm_keyframes = 10;  // map segments this close to the prior are matched against
  // > 0: match against the raw segments of this many latest keyframes instead of the fused
  // map (an experiment switch).
  int recent_keyframes = 0;
  // The adjustment aligns every valid beam (not only segment points) to the map segments.
  bool refine_all_points = true;
  double keyframe_distance_m = 0.3;
  // A keyframe segment counts as novel (ScanResult::novel_segments) unless a map segment
  // spans it to within this at both ends.
  double novel_margin_m = 0.05;
  double keyframe_angle_deg = 8.0;
  double min_match_fraction = 0.1;  // else the scan is placed by odometry
  // Below this match fraction the adjustment is retried from these heading offsets.
  double retry_below_fraction = 0.4;
  std::vector<double> retry_rotations_deg = {-5.0, -2.5, 2.5, 5.0};
  double max_correction_m = 1.0;  // a match moving the prior farther is rejected
  double max_correction_deg = 20.0;
  // Relative-pose edge noise (1 sigma) between consecutive keyframes and for loop closures.
  double edge_sigma_m = 0.005;
  double edge_sigma_per_m = 0.03;
  double edge_sigma_deg = 0.1;
  double edge_sigma_deg_per_m = 0.3;
  double edge_sigma_turn = 0.01;  // degrees of sigma per degree turned
  double loop_sigma_m = 0.03;
  double loop_sigma_deg = 0.5;
  // Plausibility of a closure: correction <= max + per_m * path since the candidate. 2 % of
  // the path keeps every closure of the six real logs (1 % loses one of aces') and refuses
  // most of the office world's false ones between its rows of desks (docs/PERFORMANCE.md).
  double loop_max_shift_m = 0.3;
  double loop_max_shift_per_m = 0.02;
  double loop_max_turn_deg = 1.0;
  double loop_max_turn_deg_per_m = 0.1;
  double loop_max_turn_cap_deg = 8.0;

  bool loop_closure = true;
  int loop_every_keyframes = 3;       // try a closure at most this often
  int loop_min_keyframe_gap = 40;     // candidates are at least this many keyframes old
  double loop_min_path_m = 8.0;       // and at least this far back along the path
  double loop_search_radius_m = 2.0;  // candidate keyframes within this of the estimate
  double loop_search_growth = 0.04;   // plus this fraction of the path since the candidate
  int loop_candidates_per_try = 2;
  int loop_max_candidates = 150;   // translation candidates scored per closure attempt
  int loop_window_keyframes = 12;  // keyframes each side of the candidate form its map
  double loop_rotation_window_deg = 12.0;
  double loop_translation_radius_m = 4.0;
  double loop_min_match_fraction = 0.55;
  // A closure that would move the robot far needs more of its scan to agree: a similar-looking
  // place (the office's twin corridors) matches partly at an offset. The fraction needed grows
  // by this much per metre of shift, up to the cap.
  double loop_min_match_fraction_per_m = 0.2;
  double loop_min_match_fraction_cap = 0.75;
  double loop_max_rms_m = 0.04;
  // Closures that would move the keyframe less than this are not added (nothing to correct).
  double loop_min_correction_m = 0.05;
  double loop_min_correction_deg = 0.5;
  // Loop edges are collected and the graph optimised at most every this many keyframes (or
  // at once when a closure would move the current keyframe more than loop_urgent_m).
  int loop_optimize_every_keyframes = 25;
  double loop_urgent_m = 0.3;
  // Optimise only keyframes from the oldest pending closure on (older ones held fixed).
  bool loop_local_optimization = true;
  int loop_local_margin_keyframes = 60;  // free keyframes before the oldest closure too
};

// Returns options with the defaults above.
SegmentSlamOptions CreateSegmentSlamOptions();

// Wall-clock milliseconds spent per stage for one scan.
struct StageTimings {
  double extract_ms = 0.0;
  double rotation_ms = 0.0;
  double translation_ms = 0.0;
  double refine_ms = 0.0;
  double map_ms = 0.0;
  double loop_ms = 0.0;
  double total_ms = 0.0;
  double total_cpu_ms = 0.0;  // process CPU time of the call: unaffected by preemption
};

struct ScanResult {
  bool matched = false;  // false: the pose is the odometry prediction (see `error`)
  std::string error;     // why the scan was not matched
  Pose2 pose;            // world_from_robot, as estimated now
  bool keyframe = false;
  bool loop_closed = false;           // a closure moved the trajectory and the map this call
  std::vector<Segment> new_segments;  // world frame, added to the map by this call
  // The subset of new_segments the map did not already cover (SegmentMap::Covers with
  // novel_margin_m): what a receiver rebuilding the map from increments needs.
  std::vector<Segment> novel_segments;
  int num_segments = 0;         // extracted from the scan
  double match_fraction = 0.0;  // scan points matched to the map
  double match_rms_m = 0.0;
  bool degenerate = false;  // the match left a direction to odometry (e.g. a corridor)
  StageTimings timings;
};

struct TrajectoryPoint {
  double time_s = 0.0;
  Pose2 pose;  // world_from_robot with every correction so far applied
  bool matched = false;
};

// Whether a loop closure's correction of the current keyframe (shift and turn, from a match of
// `match_fraction` of its scan) is believable `path_m` along the path since the candidate:
// drift stays within a few percent of the path, and the farther a closure would move the
// robot, the more of the scan must agree (a similar-looking place matches partly at an offset).
bool PlausibleLoopCorrection(const SegmentSlamOptions& options, double shift_m, double turn_deg,
                             double path_m, double match_fraction);

class SegmentSlam {
 public:
  explicit SegmentSlam(const SegmentSlamOptions& options);

  // Processes one scan taken at `odometry_pose` (odometry frame; only differences matter)
  // at `time_s`. The first scan defines the world frame (it is placed at its odometry pose).
  // Never throws: unusable scans are placed by odometry and reported in `error`.
  ScanResult AddScan(const LaserScan& scan, const Pose2& odometry_pose, double time_s);

  // Applies loop closures still waiting for the next batched optimisation (same local window
  // as during the run) and re-anchors the map. For the end of a run or before handing the map
  // over; a no-op when nothing is pending.
  void OptimizeAll();

  const SegmentMap& map() const { return map_; }
  // Every scan so far, with the latest loop-closure corrections applied.
  std::vector<TrajectoryPoint> Trajectory() const;
  const std::vector<StageTimings>& timings() const { return timings_; }
  int num_keyframes() const { return static_cast<int>(graph_.nodes().size()); }
  int num_loop_closures() const { return loop_closures_; }
  const OdometryCalibrator& odometry_calibration() const { return calibrator_; }
  const SegmentSlamOptions& options() const { return options_; }

 private:
  struct Match {
    bool ok = false;
    Pose2 pose;
    double match_fraction = 0.0;
    double rms_m = 0.0;
    bool degenerate = false;
    double rotation_rad = 0.0;
    Eigen::Vector2d translation = Eigen::Vector2d::Zero();
    std::string error;
  };
  // Rotation, translation and refinement of `extraction` against `reference` from `prior`.
  // `prior_information` zero: no motion prior.
  Match MatchScan(const ExtractionResult& extraction, const std::vector<Segment>& reference,
                  const Pose2& prior, const Eigen::Matrix3d& prior_information,
                  const RotationEstimator& rotation, const TranslationEstimator& translation,
                  StageTimings* timings) const;
  Eigen::Matrix3d MotionPriorInformation(const Pose2& odometry_delta, double heading) const;
  // Adds a loop edge for `keyframe` if one is found; returns true if the graph was optimised
  // (the trajectory and the map moved).
  bool TryLoopClosure(int keyframe, const ExtractionResult& extraction);
  // Matches keyframe k against old keyframe `candidate`'s neighbourhood; adds an edge if good.
  bool TryLoopEdge(int k, int candidate, const ExtractionResult& extraction);
  bool AfterLoopEdge(int k);
  void OptimizeAndReanchor(bool full = false);
  void AddKeyframe(const Pose2& pose, const ExtractionResult& extraction, ScanResult* result);

  SegmentSlamOptions options_;
  LineExtractor extractor_;
  RotationEstimator rotation_;
  TranslationEstimator translation_;
  RotationEstimator loop_rotation_;
  TranslationEstimator loop_translation_;
  PoseRefiner refiner_;
  SegmentMap map_;
  PoseGraph graph_;
  OdometryCalibrator calibrator_;

  struct ScanRecord {
    double time_s;
    int anchor;  // keyframe the pose is stored relative to
    Pose2 anchor_T_scan;
    bool matched;
  };
  std::vector<ScanRecord> scans_;
  std::vector<std::vector<Segment>> keyframe_segments_;  // robot frame
  std::vector<double> keyframe_path_m_;                  // path length at each keyframe
  std::vector<int> keyframe_scan_;                       // scan index of each keyframe
  std::vector<StageTimings> timings_;
  bool initialized_ = false;
  Pose2 last_pose_;
  Pose2 last_odometry_;
  double path_m_ = 0.0;
  int keyframes_since_loop_try_ = 0;
  int keyframes_since_optimize_ = 0;
  int pending_loop_edges_ = 0;
  double last_loop_shift_m_ = 0.0;
  int oldest_pending_loop_node_ = 0;
  int loop_closures_ = 0;
  bool debug_ = false;  // SAVIOUR_SLAM_DEBUG set: per-scan diagnostics on stderr
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_SEGMENT_SLAM_H_
