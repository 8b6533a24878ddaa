#include "saviour/slam/translation_estimator.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace saviour::slam {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// For each current segment, the reference segments parallel to it: the rotation is fixed
// across candidates, so this is computed once per Estimate().
std::vector<std::vector<int>> ParallelPairs(const std::vector<Segment>& current,
                                            const std::vector<Segment>& reference,
                                            double angle_tol_rad) {
  const double sin_tol = std::sin(angle_tol_rad);
  std::vector<std::vector<int>> out(current.size());
  std::vector<Eigen::Vector2d> ref_dirs;
  ref_dirs.reserve(reference.size());
  for (const Segment& r : reference) ref_dirs.push_back(r.direction());
  for (size_t i = 0; i < current.size(); ++i) {
    const Eigen::Vector2d di = current[i].direction();
    for (size_t j = 0; j < reference.size(); ++j) {
      if (std::abs(Cross(di, ref_dirs[j])) <= sin_tol) {
        out[i].push_back(static_cast<int>(j));
      }
    }
  }
  return out;
}

double FitnessWithPairs(const std::vector<Segment>& current, const std::vector<Segment>& reference,
                        const std::vector<std::vector<int>>& pairs, const Eigen::Vector2d& shift,
                        double max_distance) {
  double total = 0.0;
  for (size_t i = 0; i < current.size(); ++i) {
    const Eigen::Vector2d a = current[i].start + shift;
    const Eigen::Vector2d b = current[i].end + shift;
    const Eigen::Vector2d mid = 0.5 * (a + b);
    double best = 0.0;
    for (int j : pairs[i]) {
      const Segment& r = reference[j];
      const Eigen::Vector2d u = r.direction();
      const Eigen::Vector2d n(-u.y(), u.x());
      if (std::abs((mid - r.start).dot(n)) > max_distance) continue;
      const double len = r.length();
      double ta = (a - r.start).dot(u), tb = (b - r.start).dot(u);
      if (ta > tb) std::swap(ta, tb);
      const double overlap = std::min(tb, len) - std::max(ta, 0.0);
      best = std::max(best, overlap);
    }
    total += best;
  }
  return total;
}

bool SameLine(double a, double b, double tol) { return std::abs(NormalizeLineAngle(a - b)) <= tol; }

}  // namespace

TranslationEstimatorOptions CreateTranslationEstimatorOptions() {
  return TranslationEstimatorOptions();
}

std::vector<Joint> TranslationEstimator::FindJoints(const std::vector<Segment>& segs) const {
  const TranslationEstimatorOptions& o = options_;
  const double sin_min = std::sin(DegToRad(o.min_joint_angle_deg));
  // Long-enough segments with their direction, line angle and bounding box, computed once.
  struct Long {
    const Segment* s;
    Eigen::Vector2d dir, lo, hi;
    double line_angle;
  };
  std::vector<Long> longs;
  longs.reserve(segs.size());
  for (const Segment& s : segs) {
    if (s.length() < o.min_segment_length_m) continue;
    const Eigen::Vector2d lo = s.start.cwiseMin(s.end).array() - o.max_joint_extension_m;
    const Eigen::Vector2d hi = s.start.cwiseMax(s.end).array() + o.max_joint_extension_m;
    longs.push_back({&s, s.direction(), lo, hi, NormalizeLineAngle(s.angle())});
  }
  std::vector<Joint> joints;
  for (size_t i = 0; i < longs.size(); ++i) {
    const Long& a = longs[i];
    for (size_t j = i + 1; j < longs.size(); ++j) {
      const Long& b = longs[j];
      // Extended bounding boxes must overlap for the joint to be near both segments.
      if (a.lo.x() > b.hi.x() || b.lo.x() > a.hi.x() || a.lo.y() > b.hi.y() ||
          b.lo.y() > a.hi.y()) {
        continue;
      }
      const double cr = Cross(a.dir, b.dir);
      if (std::abs(cr) < sin_min) continue;
      // start_a + s * dir_a = start_b + t * dir_b
      const Eigen::Vector2d w = b.s->start - a.s->start;
      const double s = Cross(w, b.dir) / cr;
      const Eigen::Vector2d p = a.s->start + s * a.dir;
      if (PointToSegmentDistance(p, a.s->start, a.s->end) > o.max_joint_extension_m ||
          PointToSegmentDistance(p, b.s->start, b.s->end) > o.max_joint_extension_m) {
        continue;
      }
      Joint jt;
      jt.position = p;
      jt.line_angle_a_rad = a.line_angle;
      jt.line_angle_b_rad = b.line_angle;
      joints.push_back(jt);
    }
  }
  return joints;
}

double TranslationEstimator::Fitness(const std::vector<Segment>& current,
                                     const std::vector<Segment>& reference,
                                     const Eigen::Vector2d& shift) const {
  const auto pairs = ParallelPairs(current, reference, DegToRad(options_.fitness_angle_deg));
  return FitnessWithPairs(current, reference, pairs, shift, options_.fitness_distance_m);
}

TranslationResult TranslationEstimator::Estimate(const std::vector<Segment>& current,
                                                 const std::vector<Segment>& reference) const {
  return Estimate(current, reference, FindJoints(reference));
}

TranslationResult TranslationEstimator::Estimate(const std::vector<Segment>& current,
                                                 const std::vector<Segment>& reference,
                                                 const std::vector<Joint>& ref_joints) const {
  const TranslationEstimatorOptions& o = options_;
  TranslationResult result;
  const auto pairs = ParallelPairs(current, reference, DegToRad(o.fitness_angle_deg));
  result.prior_fitness =
      FitnessWithPairs(current, reference, pairs, Eigen::Vector2d::Zero(), o.fitness_distance_m);
  result.fitness = result.prior_fitness;

  const std::vector<Joint> cur_joints = FindJoints(current);
  const double tol = DegToRad(o.joint_angle_tolerance_deg);
  const double r2 = o.search_radius_m * o.search_radius_m;
  std::unordered_set<long long> seen;
  std::vector<Eigen::Vector2d> candidates;
  auto key = [&](const Eigen::Vector2d& t) {
    const long long qx = std::llround(t.x() / o.candidate_merge_m);
    const long long qy = std::llround(t.y() / o.candidate_merge_m);
    return qx * 1000003LL + qy;
  };
  seen.insert(key(Eigen::Vector2d::Zero()));
  for (const Joint& c : cur_joints) {
    for (const Joint& r : ref_joints) {
      const bool match = (SameLine(c.line_angle_a_rad, r.line_angle_a_rad, tol) &&
                          SameLine(c.line_angle_b_rad, r.line_angle_b_rad, tol)) ||
                         (SameLine(c.line_angle_a_rad, r.line_angle_b_rad, tol) &&
                          SameLine(c.line_angle_b_rad, r.line_angle_a_rad, tol));
      if (!match) continue;
      const Eigen::Vector2d t = r.position - c.position;
      if (t.squaredNorm() > r2) continue;
      if (!seen.insert(key(t)).second) continue;
      candidates.push_back(t);
      if (static_cast<int>(candidates.size()) >= o.max_candidates) break;
    }
    if (static_cast<int>(candidates.size()) >= o.max_candidates) break;
  }
  result.num_candidates = static_cast<int>(candidates.size());
  if (candidates.empty()) return result;
  result.used_joints = true;
  // Shifts far from the prior must earn it: the score loses shift_penalty of the overlap per
  // metre of shift, and a shift has to beat the prior's overlap by a margin.
  double best_score = result.prior_fitness;
  for (const Eigen::Vector2d& t : candidates) {
    const double f = FitnessWithPairs(current, reference, pairs, t, o.fitness_distance_m);
    const double score = f * (1.0 - o.shift_penalty_per_m * t.norm());
    if (score > best_score) {
      best_score = score;
      result.fitness = f;
      result.translation = t;
    }
  }
  if (result.fitness < o.min_gain * result.prior_fitness + o.min_gain_m) {
    result.fitness = result.prior_fitness;
    result.translation.setZero();
  }
  return result;
}

}  // namespace saviour::slam
