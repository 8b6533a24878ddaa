#include "saviour/slam/segment_slam.h"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include "saviour/slam/segment_index.h"

namespace saviour::slam {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::vector<Segment> TransformAll(const Pose2& pose, const std::vector<Segment>& segs) {
  std::vector<Segment> out;
  out.reserve(segs.size());
  for (const Segment& s : segs) out.push_back(TransformSegment(pose, s));
  return out;
}

std::vector<ScanPoint> ScanPoints(const ExtractionResult& e, bool all_points) {
  std::vector<ScanPoint> out;
  if (all_points) {
    // Every valid beam; those on a segment carry its direction for the association test.
    out.reserve(e.valid_points.size());
    for (const Eigen::Vector2d& p : e.valid_points) out.push_back({p, Eigen::Vector2d::Zero()});
    // Segment points are a subsequence of the valid points, in the same order.
    for (size_t i = 0, j = 0; i < e.points.size(); ++i) {
      while (j < out.size() && out[j].point != e.points[i]) ++j;
      if (j < out.size()) out[j].direction = e.segments[e.point_segment[i]].direction();
    }
    return out;
  }
  out.reserve(e.points.size());
  for (size_t i = 0; i < e.points.size(); ++i) {
    out.push_back({e.points[i], e.segments[e.point_segment[i]].direction()});
  }
  return out;
}

Eigen::Matrix3d EdgeInformation(double sigma_m, double sigma_deg) {
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  info(0, 0) = info(1, 1) = 1.0 / (sigma_m * sigma_m);
  const double sr = DegToRad(sigma_deg);
  info(2, 2) = 1.0 / (sr * sr);
  return info;
}

RotationEstimatorOptions LoopRotationOptions(const SegmentSlamOptions& o) {
  RotationEstimatorOptions r = o.rotation;
  r.search_window_deg = o.loop_rotation_window_deg;
  r.proximity_scale_m = std::max(r.proximity_scale_m, o.loop_translation_radius_m);
  return r;
}

TranslationEstimatorOptions LoopTranslationOptions(const SegmentSlamOptions& o) {
  TranslationEstimatorOptions t = o.translation;
  t.search_radius_m = o.loop_translation_radius_m;
  t.max_candidates = o.loop_max_candidates;
  return t;
}

}  // namespace

SegmentSlamOptions CreateSegmentSlamOptions() { return SegmentSlamOptions(); }

SegmentSlam::SegmentSlam(const SegmentSlamOptions& options)
    : options_(options),
      extractor_(options.line),
      rotation_(options.rotation),
      translation_(options.translation),
      loop_rotation_(LoopRotationOptions(options)),
      loop_translation_(LoopTranslationOptions(options)),
      refiner_(options.refiner),
      map_(options.map),
      graph_(options.graph),
      calibrator_(options.odometry),
      debug_(std::getenv("SAVIOUR_SLAM_DEBUG") != nullptr) {}

Eigen::Matrix3d SegmentSlam::MotionPriorInformation(const Pose2& delta, double heading) const {
  const SegmentSlamOptions& o = options_;
  const double d = delta.translation().norm();
  const double sa = o.odometry_sigma_floor_m + o.odometry_sigma_along * d;
  const double ss = o.odometry_sigma_floor_m + o.odometry_sigma_side * d;
  const double st = DegToRad(o.odometry_sigma_floor_deg + o.odometry_sigma_deg_per_m * d) +
                    o.odometry_sigma_turn * std::abs(delta.theta);
  // Along/side axes follow the direction of travel in the world frame.
  const double dir = d > 1e-3 ? heading + std::atan2(delta.y, delta.x) : heading;
  const Eigen::Matrix2d r = Pose2(0, 0, dir).rotation();
  const Eigen::Matrix2d cov = r * Eigen::Vector2d(sa * sa, ss * ss).asDiagonal() * r.transpose();
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  info.block<2, 2>(0, 0) = cov.inverse();
  info(2, 2) = 1.0 / (st * st);
  return info;
}

SegmentSlam::Match SegmentSlam::MatchScan(const ExtractionResult& extraction,
                                          const std::vector<Segment>& reference, const Pose2& prior,
                                          const Eigen::Matrix3d& prior_information,
                                          const RotationEstimator& rotation,
                                          const TranslationEstimator& translation,
                                          StageTimings* timings) const {
  Match m;
  m.pose = prior;
  if (reference.empty()) {
    m.error = "empty reference map";
    return m;
  }
  auto t0 = Clock::now();
  Pose2 pose = prior;
  const RotationResult rot = rotation.Estimate(TransformAll(prior, extraction.segments), reference);
  if (rot.ok) pose.theta = NormalizeAngle(pose.theta + rot.rotation_rad);
  if (timings) timings->rotation_ms += MsSince(t0);

  t0 = Clock::now();
  const std::vector<Segment> placed = TransformAll(pose, extraction.segments);
  // Only reference segments near the placed scan can form matching joints.
  std::vector<Segment> nearby;
  const double reach = translation.options().search_radius_m + 0.6;
  for (const Segment& r : reference) {
    const Eigen::Vector2d rm = r.midpoint();
    const double rl = r.length();
    for (const Segment& c : placed) {
      const double bound = reach + 0.5 * (c.length() + rl);
      if ((c.midpoint() - rm).squaredNorm() > bound * bound) continue;
      if (PointToSegmentDistance(c.midpoint(), r.start, r.end) <= reach + 0.5 * c.length()) {
        nearby.push_back(r);
        break;
      }
    }
  }
  const TranslationResult tr = translation.Estimate(placed, nearby);
  pose.x += tr.translation.x();
  pose.y += tr.translation.y();
  if (timings) timings->translation_ms += MsSince(t0);

  t0 = Clock::now();
  const SegmentIndex index(
      reference, options_.index_cell_m,
      std::hypot(options_.refiner.initial_distance_m, options_.refiner.overlap_margin_m) + 0.02);
  const std::vector<ScanPoint> points = ScanPoints(extraction, options_.refine_all_points);
  // Two starts: the rotation/translation detection result and the plain prior. The detectors
  // can lock onto a wrong peak when a scan has few segments; keep whichever aligns more points.
  // The prior start wins unless the detected start aligns clearly more points: odometry
  // over one step is rarely far off, while a wrong joint pair can look plausible.
  RefineResult rr = refiner_.Refine(points, index, prior, prior, prior_information);
  const bool moved = (pose.translation() - prior.translation()).norm() > 0.01 ||
                     std::abs(NormalizeAngle(pose.theta - prior.theta)) > DegToRad(0.2);
  // A clean match from the prior needs no second opinion.
  const bool clean = rr.ok && rr.matches >= 0.8 * rr.points && rr.rms_m < 0.03;
  if (moved && !clean) {
    const RefineResult detected = refiner_.Refine(points, index, pose, prior, prior_information);
    if (detected.ok && (!rr.ok || detected.matches > 1.1 * rr.matches + 5)) rr = detected;
  }
  // A poor match may be a heading error beyond the detectors' reach (odometry turns do slip by
  // a few degrees now and then): try a few rotated starts and keep the one aligning most.
  const double frac = rr.ok && rr.points > 0 ? static_cast<double>(rr.matches) / rr.points : 0.0;
  const bool loop_match = &translation == &loop_translation_;
  if (frac < options_.retry_below_fraction && !loop_match) {
    for (double off_deg : options_.retry_rotations_deg) {
      const Pose2 start(prior.x, prior.y, NormalizeAngle(prior.theta + DegToRad(off_deg)));
      const RefineResult alt = refiner_.Refine(points, index, start, prior, prior_information);
      if (alt.ok && (!rr.ok || alt.matches > 1.2 * rr.matches + 5)) rr = alt;
    }
  }
  if (timings) timings->refine_ms += MsSince(t0);
  m.rotation_rad = NormalizeAngle(pose.theta - prior.theta);
  m.translation = tr.translation;
  if (!rr.ok) {
    m.error = "too few matched points";
    return m;
  }
  m.match_fraction = rr.points > 0 ? static_cast<double>(rr.matches) / rr.points : 0.0;
  m.rms_m = rr.rms_m;
  m.degenerate = rr.degenerate;
  if (m.match_fraction < options_.min_match_fraction) {
    m.error = "match fraction too low";
    return m;
  }
  const double dist = (rr.pose.translation() - prior.translation()).norm();
  const double dth = std::abs(NormalizeAngle(rr.pose.theta - prior.theta));
  const bool loop = loop_match;
  const double max_m = loop ? options_.loop_translation_radius_m + 0.5 : options_.max_correction_m;
  const double max_deg =
      loop ? options_.loop_rotation_window_deg + 2.0 : options_.max_correction_deg;
  if (dist > max_m || dth > DegToRad(max_deg)) {
    m.error = "correction too large";
    return m;
  }
  m.ok = true;
  m.pose = rr.pose;
  return m;
}

void SegmentSlam::AddKeyframe(const Pose2& pose, const ExtractionResult& extraction,
                              ScanResult* result) {
  const int id = graph_.AddNode(pose);
  if (id > 0) {
    PoseGraphEdge e;
    e.from = id - 1;
    e.to = id;
    e.from_T_to = graph_.nodes()[id - 1].inverse() * pose;
    // Consecutive keyframes: the matcher's error grows with the step.
    const double d = e.from_T_to.translation().norm();
    e.information =
        EdgeInformation(options_.edge_sigma_m + options_.edge_sigma_per_m * d,
                        options_.edge_sigma_deg + options_.edge_sigma_deg_per_m * d +
                            options_.edge_sigma_turn * RadToDeg(std::abs(e.from_T_to.theta)));
    graph_.AddEdge(e);
  }
  keyframe_segments_.push_back(extraction.segments);
  keyframe_scan_.push_back(static_cast<int>(scans_.size()));
  keyframe_path_m_.push_back(path_m_);
  for (const Segment& s : extraction.segments) {
    const Segment w = TransformSegment(pose, s);
    if (!map_.Covers(w, options_.novel_margin_m)) result->novel_segments.push_back(w);
    map_.Insert(w, id);
    result->new_segments.push_back(w);
  }
  result->keyframe = true;
}

bool SegmentSlam::TryLoopClosure(int k, const ExtractionResult& extraction) {
  const SegmentSlamOptions& o = options_;
  const std::vector<Pose2>& nodes = graph_.nodes();
  const Pose2 current = nodes[k];
  // Candidates: old keyframes within a radius that grows with the path travelled since them
  // (drift grows with it), closest first relative to that radius.
  std::vector<std::pair<double, int>> candidates;
  for (int i = 0; i + o.loop_min_keyframe_gap <= k; ++i) {
    const double path = keyframe_path_m_[k] - keyframe_path_m_[i];
    if (path < o.loop_min_path_m) continue;
    const double radius =
        std::min(o.loop_search_radius_m + o.loop_search_growth * path, o.loop_translation_radius_m);
    const double d = (nodes[i].translation() - current.translation()).norm();
    if (d < radius) candidates.emplace_back(d / radius, i);
  }
  if (candidates.empty()) return false;
  std::sort(candidates.begin(), candidates.end());
  // Keep candidates that are not next to each other (different visits or places).
  std::vector<int> tries;
  for (const auto& c : candidates) {
    bool near_tried = false;
    for (int t : tries) near_tried |= std::abs(t - c.second) < o.loop_window_keyframes;
    if (!near_tried) tries.push_back(c.second);
    if (static_cast<int>(tries.size()) >= o.loop_candidates_per_try) break;
  }
  for (int best : tries) {
    if (TryLoopEdge(k, best, extraction)) return AfterLoopEdge(k);
  }
  return false;
}

bool PlausibleLoopCorrection(const SegmentSlamOptions& o, double shift_m, double turn_deg,
                             double path_m, double match_fraction) {
  const double fraction_needed =
      std::min(o.loop_min_match_fraction_cap,
               o.loop_min_match_fraction + o.loop_min_match_fraction_per_m * shift_m);
  return shift_m <= o.loop_max_shift_m + o.loop_max_shift_per_m * path_m &&
         turn_deg <= std::min(o.loop_max_turn_cap_deg,
                              o.loop_max_turn_deg + o.loop_max_turn_deg_per_m * path_m) &&
         match_fraction >= fraction_needed;
}

bool SegmentSlam::TryLoopEdge(int k, int best, const ExtractionResult& extraction) {
  const SegmentSlamOptions& o = options_;
  const std::vector<Pose2>& nodes = graph_.nodes();
  const Pose2 current = nodes[k];
  // The candidate's neighbourhood, as it was mapped back then.
  std::vector<Segment> reference;
  const int lo = std::max(0, best - o.loop_window_keyframes);
  const int hi = std::min(k - o.loop_min_keyframe_gap, best + o.loop_window_keyframes);
  for (int i = lo; i <= hi; ++i) {
    for (const Segment& s : keyframe_segments_[i]) {
      reference.push_back(TransformSegment(nodes[i], s));
    }
  }
  const Match m = MatchScan(extraction, reference, current, Eigen::Matrix3d::Zero(), loop_rotation_,
                            loop_translation_, nullptr);
  if (!m.ok || m.degenerate || m.match_fraction < o.loop_min_match_fraction ||
      m.rms_m > o.loop_max_rms_m) {
    return false;
  }
  const double shift = (m.pose.translation() - current.translation()).norm();
  const double turn_deg = RadToDeg(std::abs(NormalizeAngle(m.pose.theta - current.theta)));
  const double path = keyframe_path_m_[k] - keyframe_path_m_[best];
  if (!PlausibleLoopCorrection(o, shift, turn_deg, path, m.match_fraction)) {
    if (debug_)
      std::fprintf(stderr, "loop reject %d-%d shift %.2f turn %.2f frac %.2f\n", best, k, shift,
                   turn_deg, m.match_fraction);
    return false;
  }
  if (shift < o.loop_min_correction_m && std::abs(NormalizeAngle(m.pose.theta - current.theta)) <
                                             DegToRad(o.loop_min_correction_deg)) {
    return false;  // already consistent: local matching against the map holds it
  }
  PoseGraphEdge e;
  e.from = best;
  e.to = k;
  e.from_T_to = nodes[best].inverse() * m.pose;
  e.information = EdgeInformation(o.loop_sigma_m, o.loop_sigma_deg);
  e.loop = true;
  last_loop_shift_m_ = shift;
  if (debug_) {
    std::fprintf(stderr,
                 "loop edge %d-%d shift %.3f m turn %.2f deg scans %d-%d rel %.3f %.3f %.3f frac "
                 "%.2f rms %.3f\n",
                 best, k, shift, turn_deg, keyframe_scan_[best], keyframe_scan_[k], e.from_T_to.x,
                 e.from_T_to.y, RadToDeg(e.from_T_to.theta), m.match_fraction, m.rms_m);
  }
  graph_.AddEdge(e);
  oldest_pending_loop_node_ =
      pending_loop_edges_ == 0 ? best : std::min(oldest_pending_loop_node_, best);
  ++pending_loop_edges_;
  ++loop_closures_;
  return true;
}

bool SegmentSlam::AfterLoopEdge(int /*k*/) {
  if (last_loop_shift_m_ >= options_.loop_urgent_m ||
      keyframes_since_optimize_ >= options_.loop_optimize_every_keyframes) {
    OptimizeAndReanchor();
    return true;
  }
  return false;
}

void SegmentSlam::OptimizeAll() {
  if (pending_loop_edges_ == 0) return;
  OptimizeAndReanchor();
  if (!graph_.nodes().empty()) {
    last_pose_ = graph_.nodes().back() * scans_.back().anchor_T_scan;
  }
}

void SegmentSlam::OptimizeAndReanchor(bool full) {
  const std::vector<Pose2> before = graph_.nodes();
  const auto t_opt = Clock::now();
  // Only the part of the graph inside the newest loops moves: keyframes before the oldest
  // pending closure stay fixed, which keeps small local loops cheap.
  graph_.Optimize(
      options_.loop_local_optimization && !full
          ? std::max(1, oldest_pending_loop_node_ - options_.loop_local_margin_keyframes)
          : 0);
  const double opt_ms = MsSince(t_opt);
  std::vector<Pose2> correction(before.size());
  for (size_t i = 0; i < before.size(); ++i) {
    correction[i] = graph_.nodes()[i] * before[i].inverse();
  }
  const auto t_map = Clock::now();
  map_.Reanchor(correction);
  if (debug_) {
    std::fprintf(stderr, "optimise %zu nodes %.2f ms, reanchor %.2f ms\n", before.size(), opt_ms,
                 MsSince(t_map));
  }
  pending_loop_edges_ = 0;
  keyframes_since_optimize_ = 0;
}

ScanResult SegmentSlam::AddScan(const LaserScan& scan, const Pose2& odometry, double time_s) {
  const auto t_start = Clock::now();
  const std::clock_t cpu_start = std::clock();
  ScanResult result;
  auto t0 = Clock::now();
  ExtractionResult extraction = extractor_.Extract(scan);
  const Pose2& mount = options_.robot_from_laser;
  if (mount.x != 0.0 || mount.y != 0.0 || mount.theta != 0.0) {
    for (Segment& s : extraction.segments) s = TransformSegment(mount, s);
    for (Eigen::Vector2d& p : extraction.points) p = mount * p;
    for (Eigen::Vector2d& p : extraction.valid_points) p = mount * p;
  }
  result.timings.extract_ms = MsSince(t0);
  result.num_segments = static_cast<int>(extraction.segments.size());

  Pose2 prior = odometry;
  Pose2 odometry_delta;
  if (initialized_) {
    odometry_delta = last_odometry_.inverse() * odometry;
    prior = last_pose_ *
            (options_.calibrate_odometry ? calibrator_.Correct(odometry_delta) : odometry_delta);
    path_m_ += odometry_delta.translation().norm();
  }
  last_odometry_ = odometry;

  Pose2 pose = prior;
  if (!extraction.ok) {
    result.error = "scan rejected: " + extraction.error;
  } else if (!initialized_) {
    result.matched = true;
  } else {
    std::vector<Segment> submap;
    if (options_.recent_keyframes > 0) {
      const int n = static_cast<int>(keyframe_segments_.size());
      for (int i = std::max(0, n - options_.recent_keyframes); i < n; ++i) {
        for (const Segment& s : keyframe_segments_[i]) {
          submap.push_back(TransformSegment(graph_.nodes()[i], s));
        }
      }
    } else {
      const int kf = static_cast<int>(graph_.nodes().size());
      submap = map_.Query(prior.translation(), options_.submap_radius_m,
                          options_.map_min_observations, kf - options_.map_confirm_keyframes);
    }
    const Eigen::Matrix3d prior_info =
        options_.use_motion_prior ? MotionPriorInformation(odometry_delta, last_pose_.theta)
                                  : Eigen::Matrix3d::Zero();
    const Match m =
        MatchScan(extraction, submap, prior, prior_info, rotation_, translation_, &result.timings);
    result.match_fraction = m.match_fraction;
    result.match_rms_m = m.rms_m;
    result.degenerate = m.degenerate;
    if (debug_) {
      std::fprintf(
          stderr,
          "scan %zu segs %zu submap %zu rot %.2f tr %.3f %.3f frac %.2f rms %.3f deg %d %s\n",
          scans_.size(), extraction.segments.size(), submap.size(), RadToDeg(m.rotation_rad),
          m.translation.x(), m.translation.y(), m.match_fraction, m.rms_m, m.degenerate ? 1 : 0,
          m.error.c_str());
    }
    if (m.ok) {
      pose = m.pose;
      result.matched = true;
      if (!m.degenerate) calibrator_.AddSample(odometry_delta, last_pose_.inverse() * pose);
    } else {
      result.error = "not matched: " + m.error;
    }
  }

  t0 = Clock::now();
  bool make_keyframe = false;
  if (extraction.ok) {
    if (graph_.nodes().empty()) {
      make_keyframe = true;
    } else {
      // Unmatched scans still extend the map (placed by odometry), or a stretch the map does
      // not cover could never be matched again.
      const Pose2 rel = graph_.nodes().back().inverse() * pose;
      make_keyframe = rel.translation().norm() >= options_.keyframe_distance_m ||
                      std::abs(rel.theta) >= DegToRad(options_.keyframe_angle_deg);
    }
  }
  if (make_keyframe) AddKeyframe(pose, extraction, &result);
  result.timings.map_ms = MsSince(t0);

  if (make_keyframe && options_.loop_closure) {
    t0 = Clock::now();
    const int k = static_cast<int>(graph_.nodes().size()) - 1;
    ++keyframes_since_optimize_;
    bool optimized = false;
    if (++keyframes_since_loop_try_ >= options_.loop_every_keyframes) {
      keyframes_since_loop_try_ = 0;
      optimized = TryLoopClosure(k, extraction);
    }
    if (!optimized && pending_loop_edges_ > 0 &&
        keyframes_since_optimize_ >= options_.loop_optimize_every_keyframes) {
      OptimizeAndReanchor();
      optimized = true;
    }
    if (optimized) {
      result.loop_closed = true;
      pose = graph_.nodes()[k];
    }
    result.timings.loop_ms = MsSince(t0);
    if (debug_ && result.timings.loop_ms > 0.01) {
      std::fprintf(stderr, "loopms %.3f optimized %d\n", result.timings.loop_ms, optimized ? 1 : 0);
    }
  }

  initialized_ = true;
  last_pose_ = pose;
  result.pose = pose;
  ScanRecord rec;
  rec.time_s = time_s;
  rec.matched = result.matched;
  if (graph_.nodes().empty()) {
    rec.anchor = -1;
    rec.anchor_T_scan = pose;
  } else {
    rec.anchor = static_cast<int>(graph_.nodes().size()) - 1;
    rec.anchor_T_scan = graph_.nodes().back().inverse() * pose;
  }
  scans_.push_back(rec);
  result.timings.total_ms = MsSince(t_start);
  result.timings.total_cpu_ms =
      1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  timings_.push_back(result.timings);
  return result;
}

std::vector<TrajectoryPoint> SegmentSlam::Trajectory() const {
  std::vector<TrajectoryPoint> out;
  out.reserve(scans_.size());
  for (const ScanRecord& r : scans_) {
    TrajectoryPoint p;
    p.time_s = r.time_s;
    p.matched = r.matched;
    p.pose = r.anchor >= 0 ? graph_.nodes()[r.anchor] * r.anchor_T_scan : r.anchor_T_scan;
    out.push_back(p);
  }
  return out;
}

}  // namespace saviour::slam
