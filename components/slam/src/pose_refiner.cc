#include "saviour/slam/pose_refiner.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

namespace saviour::slam {

PoseRefinerOptions CreatePoseRefinerOptions() { return PoseRefinerOptions(); }

RefineResult PoseRefiner::Refine(const std::vector<ScanPoint>& points,
                                 const SegmentIndex& reference, const Pose2& initial) const {
  return Refine(points, reference, initial, initial, Eigen::Matrix3d::Zero());
}

RefineResult PoseRefiner::Refine(const std::vector<ScanPoint>& points,
                                 const SegmentIndex& reference, const Pose2& initial,
                                 const Pose2& prior,
                                 const Eigen::Matrix3d& prior_information) const {
  const bool has_prior = prior_information.squaredNorm() > 0.0;
  const PoseRefinerOptions& o = options_;
  const std::vector<Segment>& segs = reference.segments();
  RefineResult result;
  result.pose = initial;
  result.points = static_cast<int>(points.size());
  const double sin_tol = std::sin(DegToRad(o.angle_tolerance_deg));
  Pose2 pose = initial;

  for (int it = 0; it < o.iterations; ++it) {
    const double frac = o.iterations > 1 ? std::min(1.0, it / (0.5 * (o.iterations - 1))) : 1.0;
    const double gate = o.initial_distance_m + frac * (o.final_distance_m - o.initial_distance_m);
    const Eigen::Matrix2d rot = pose.rotation();
    const Eigen::Vector2d trans = pose.translation();
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    int matches = 0;
    double ss = 0.0;
    double range2 = 0.0;
    for (const ScanPoint& sp : points) {
      const Eigen::Vector2d rp = rot * sp.point;
      const Eigen::Vector2d p = rp + trans;
      const Eigen::Vector2d d = rot * sp.direction;
      const bool has_dir = sp.direction.squaredNorm() > 0.25;
      // The nearest segment facing the sensor: of a wall seen from both sides only the face
      // towards the sensor can have returned the beam (segments face their observer,
      // LineExtraction::segments). A face turned away stands in only when none faces the
      // sensor and the point is within behind_face_m of it: a wall that thin is one line.
      double best = gate, behind_best = std::min(gate, o.behind_face_m);
      int best_id = -1, behind_id = -1;
      for (int id : reference.Near(p)) {
        const Segment& s = segs[id];
        const Eigen::Vector2d& u = reference.direction(id);
        if (has_dir && std::abs(u.x() * d.y() - u.y() * d.x()) > sin_tol) continue;
        const Eigen::Vector2d as = trans - s.start;
        const Eigen::Vector2d ap = p - s.start;
        const double t = ap.dot(u);
        if (t < -o.overlap_margin_m || t > reference.length(id) + o.overlap_margin_m) continue;
        const double dist = std::abs(u.x() * ap.y() - u.y() * ap.x());
        if (u.x() * as.y() - u.y() * as.x() <= 0) {
          if (dist < behind_best) {
            behind_best = dist;
            behind_id = id;
          }
          continue;
        }
        if (dist < best) {
          best = dist;
          best_id = id;
        }
      }
      if (best_id < 0) best_id = behind_id;
      if (best_id < 0) continue;
      const Segment& s = segs[best_id];
      const Eigen::Vector2d n(-reference.direction(best_id).y(), reference.direction(best_id).x());
      const double r = n.dot(p - s.start);
      const Eigen::Vector3d j(n.x(), n.y(), n.dot(Eigen::Vector2d(-rp.y(), rp.x())));
      const double ar = std::abs(r);
      double w = ar <= o.huber_m ? 1.0 : o.huber_m / ar;
      if (!has_dir) w *= o.off_segment_weight;
      // Far points are noisier (beam width, angular quantisation): down-weight them.
      if (o.range_weight_scale_m > 0.0) {
        const double q = sp.point.squaredNorm() / (o.range_weight_scale_m * o.range_weight_scale_m);
        w /= 1.0 + q;
      }
      h += w * j * j.transpose();
      g += w * r * j;
      ss += r * r;
      range2 += rp.squaredNorm();
      ++matches;
    }
    result.matches = matches;
    if (matches < o.min_matches) {
      result.ok = false;
      result.pose = initial;
      return result;
    }
    result.rms_m = std::sqrt(ss / matches);
    result.information = h;
    // Observability is judged with theta scaled by the rms point range, so that metres and
    // radians-times-lever-arm compare: in a corridor the along-axis eigenvalue is ~0.
    const double lever = std::max(0.5, std::sqrt(range2 / matches));
    const Eigen::Vector3d scale(1.0, 1.0, 1.0 / lever);
    const Eigen::Matrix3d hs = scale.asDiagonal() * h * scale.asDiagonal();
    const Eigen::Vector3d gs = scale.asDiagonal() * g;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(hs);
    const Eigen::Vector3d lambda = es.eigenvalues();
    const double lmax = lambda.maxCoeff();
    Eigen::Vector3d dxs = Eigen::Vector3d::Zero();
    result.degenerate = false;
    for (int k = 0; k < 3; ++k) {
      if (lambda[k] <= o.degenerate_ratio * lmax || lambda[k] <= 1e-9) {
        result.degenerate = true;
        continue;
      }
      const Eigen::Vector3d v = es.eigenvectors().col(k);
      dxs -= (v.dot(gs) / lambda[k]) * v;
    }
    Eigen::Vector3d dx = scale.asDiagonal() * dxs;
    if (has_prior) {
      // Fuse with the motion prior: the normalised scan term plus the prior term, full solve.
      // A scan that matches only in part says less: its weight falls with the matched fraction.
      const double fraction = static_cast<double>(matches) / std::max<size_t>(1, points.size());
      const double trust =
          o.full_trust_fraction > 0.0 ? std::min(1.0, fraction / o.full_trust_fraction) : 1.0;
      const double k = trust / (o.match_sigma_m * o.match_sigma_m * matches);
      const Eigen::Vector3d e(pose.x - prior.x, pose.y - prior.y,
                              NormalizeAngle(pose.theta - prior.theta));
      const Eigen::Matrix3d ht = k * h + prior_information;
      const Eigen::Vector3d gt = k * g + prior_information * e;
      dx = -ht.ldlt().solve(gt);
      result.information = ht;
    }
    pose = Pose2(pose.x + dx.x(), pose.y + dx.y(), NormalizeAngle(pose.theta + dx.z()));
    if (dx.head<2>().norm() < 1e-5 && std::abs(dx.z()) < 1e-6 && frac >= 1.0) break;
  }
  result.ok = true;
  result.pose = pose;
  return result;
}

}  // namespace saviour::slam
