#include "saviour/comstation/map_alignment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>

namespace saviour::comstation {
namespace {

constexpr int kBins = 180;  // 1 degree per bin over [0, pi)

std::vector<double> DirectionHistogram(const std::vector<Segment>& segments) {
  std::vector<double> h(kBins, 0.0);
  for (const Segment& s : segments) {
    const Vec2 d = s.end - s.start;
    double a = std::atan2(d.y(), d.x());
    a = std::fmod(a + 2 * M_PI, M_PI);
    const int bin = std::min(kBins - 1, static_cast<int>(a / M_PI * kBins));
    // Spread over neighbours so nearly equal directions still correlate.
    for (int k = -2; k <= 2; ++k) {
      h[(bin + k + kBins) % kBins] += s.Length() * (3 - std::abs(k));
    }
  }
  return h;
}

std::vector<Vec2> SamplePoints(const std::vector<Segment>& segments, double step) {
  std::vector<Vec2> points;
  for (const Segment& s : segments) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.Length() / step)));
    for (int i = 0; i <= n; ++i) points.push_back(s.start + (s.end - s.start) * (double(i) / n));
  }
  return points;
}

// The reference map as a distance field (m to the nearest wall), truncated.
struct DistanceField {
  Vec2 origin;
  double resolution;
  double truncate;
  cv::Mat distance;  // CV_32F, metres

  double At(const Vec2& p) const {
    const int x = static_cast<int>(std::floor((p.x() - origin.x()) / resolution));
    const int y = static_cast<int>(std::floor((p.y() - origin.y()) / resolution));
    if (x < 0 || y < 0 || x >= distance.cols || y >= distance.rows) return truncate;
    return std::min<double>(truncate, distance.at<float>(y, x));
  }
};

DistanceField BuildField(const std::vector<Segment>& segments, const AlignmentOptions& o,
                         double margin) {
  Vec2 lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const Segment& s : segments) {
    lo = lo.cwiseMin(s.start).cwiseMin(s.end);
    hi = hi.cwiseMax(s.start).cwiseMax(s.end);
  }
  lo -= Vec2(margin, margin);
  hi += Vec2(margin, margin);
  DistanceField f{lo, o.resolution_m, o.truncate_m, {}};
  const int w = static_cast<int>(std::ceil((hi.x() - lo.x()) / o.resolution_m)) + 1;
  const int h = static_cast<int>(std::ceil((hi.y() - lo.y()) / o.resolution_m)) + 1;
  cv::Mat walls(h, w, CV_8U, cv::Scalar(255));
  auto cell = [&](const Vec2& p) {
    return cv::Point(static_cast<int>((p.x() - lo.x()) / o.resolution_m),
                     static_cast<int>((p.y() - lo.y()) / o.resolution_m));
  };
  for (const Segment& s : segments) cv::line(walls, cell(s.start), cell(s.end), cv::Scalar(0), 1);
  cv::distanceTransform(walls, f.distance, cv::DIST_L2, 3);
  f.distance *= o.resolution_m;
  return f;
}

double Score(const DistanceField& field, const std::vector<Vec2>& points, const Rigid2& t) {
  double sum = 0;
  for (const Vec2& p : points) sum += field.At(t * p);
  return sum / static_cast<double>(points.size());
}

// Best translation for a fixed rotation: grid search over [lo, hi] at `step`, then finer.
Rigid2 SearchTranslation(const DistanceField& field, const std::vector<Vec2>& points, double yaw,
                         const Vec2& lo, const Vec2& hi, double* best_score) {
  Rigid2 best{Vec2::Zero(), yaw};
  double best_s = 1e18;
  // Coarse: 0.4 m over the whole range with a subsample of the points (every 4th).
  std::vector<Vec2> coarse_points;
  for (size_t i = 0; i < points.size(); i += 4) coarse_points.push_back(points[i]);
  for (double x = lo.x(); x <= hi.x(); x += 0.4) {
    for (double y = lo.y(); y <= hi.y(); y += 0.4) {
      const Rigid2 t{Vec2(x, y), yaw};
      const double s = Score(field, coarse_points, t);
      if (s < best_s) {
        best_s = s;
        best = t;
      }
    }
  }
  for (double step : {0.1, 0.025}) {
    const Vec2 centre = best.translation;
    const double range = step * 4;
    for (double dx = -range; dx <= range + 1e-9; dx += step) {
      for (double dy = -range; dy <= range + 1e-9; dy += step) {
        const Rigid2 t{centre + Vec2(dx, dy), yaw};
        const double s = Score(field, points, t);
        if (s < best_s) {
          best_s = s;
          best = t;
        }
      }
    }
  }
  *best_score = best_s;
  return best;
}

}  // namespace

Result<Alignment> AlignSegments(const std::vector<Segment>& robot,
                                const std::vector<Segment>& reference,
                                const AlignmentOptions& options) {
  double robot_length = 0, reference_length = 0;
  for (const Segment& s : robot) {
    if (!IsFinite(s)) return Status::Error("robot map has a non-finite segment");
    robot_length += s.Length();
  }
  for (const Segment& s : reference) {
    if (!IsFinite(s)) return Status::Error("reference map has a non-finite segment");
    reference_length += s.Length();
  }
  if (robot_length < options.min_overlap_length_m ||
      reference_length < options.min_overlap_length_m) {
    return Status::Error("too little map to align: robot " + std::to_string(robot_length) +
                         " m, reference " + std::to_string(reference_length) + " m of walls");
  }
  // Rotation candidates from the direction histograms.
  const std::vector<double> hr = DirectionHistogram(robot), hm = DirectionHistogram(reference);
  std::vector<std::pair<double, int>> correlation;
  for (int shift = 0; shift < kBins; ++shift) {
    double c = 0;
    for (int i = 0; i < kBins; ++i) c += hr[i] * hm[(i + shift) % kBins];
    correlation.emplace_back(c, shift);
  }
  std::vector<int> peaks;
  std::sort(correlation.rbegin(), correlation.rend());
  for (const auto& [c, shift] : correlation) {
    bool near = false;
    for (int p : peaks) {
      const int d = std::abs(p - shift);
      near = near || std::min(d, kBins - d) < 5;
    }
    if (!near) peaks.push_back(shift);
    if (static_cast<int>(peaks.size()) >= options.rotation_candidates) break;
  }

  const std::vector<Vec2> points = SamplePoints(robot, options.sample_step_m);
  // The robot's map may lie anywhere over the reference: search translations that keep the
  // robot's centroid within the reference's extent.
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  const DistanceField field = BuildField(reference, options, 1.0);
  const Vec2 ref_lo = field.origin;
  const Vec2 ref_hi =
      field.origin + Vec2(field.distance.cols, field.distance.rows) * field.resolution;

  Alignment best;
  double best_score = 1e18;
  std::vector<std::pair<double, Rigid2>> candidates;  // best placement per rotation tried
  for (int shift : peaks) {
    for (double flip : {0.0, M_PI}) {
      const double yaw = WrapAngle(shift * M_PI / kBins + flip);
      const Rigid2 rot{Vec2::Zero(), yaw};
      const Vec2 c = rot * centroid;
      double score = 0;
      Rigid2 t = SearchTranslation(field, points, yaw, ref_lo - c, ref_hi - c, &score);
      // Joint refinement of rotation and translation.
      for (double step_yaw : {0.01, 0.0025}) {
        for (int k = -4; k <= 4; ++k) {
          const double y2 = t.yaw_rad + k * step_yaw;
          double s2 = 0;
          // Rotating about the robot map's centroid keeps the translation nearly right.
          const Vec2 moved = t * centroid;
          const Rigid2 base{moved - Rigid2{Vec2::Zero(), y2} * centroid, y2};
          Rigid2 t2 = base;
          s2 = Score(field, points, t2);
          for (double step : {0.025}) {
            for (double dx = -2 * step; dx <= 2 * step + 1e-9; dx += step) {
              for (double dy = -2 * step; dy <= 2 * step + 1e-9; dy += step) {
                const Rigid2 t3{base.translation + Vec2(dx, dy), y2};
                const double s3 = Score(field, points, t3);
                if (s3 < s2) {
                  s2 = s3;
                  t2 = t3;
                }
              }
            }
          }
          if (s2 < score) {
            score = s2;
            t = t2;
          }
        }
      }
      candidates.emplace_back(score, t);
      if (score < best_score) {
        best_score = score;
        best.reference_from_robot = t;
      }
    }
  }
  // A map seen from a few walls often fits as well turned by 90 or 180 degrees (rooms are
  // alike): a placement elsewhere that scores nearly as well means "not yet", not a guess.
  for (const auto& [score, t] : candidates) {
    const double moved = (t.translation - best.reference_from_robot.translation).norm();
    const double turned = std::abs(WrapAngle(t.yaw_rad - best.reference_from_robot.yaw_rad));
    if ((moved > options.distinct_translation_m || turned > options.distinct_rotation_rad) &&
        score < best_score * options.ambiguity_ratio + options.resolution_m * 0.5) {
      char reason[200];
      std::snprintf(reason, sizeof reason,
                    "ambiguous alignment yet: placements %.1f m / %.2f rad apart fit about as "
                    "well (%.3f against %.3f m)",
                    moved, turned, score, best_score);
      return Status::Error(reason);
    }
  }
  best.reference_from_robot.yaw_rad = WrapAngle(best.reference_from_robot.yaw_rad);
  best.mean_distance_m = best_score;
  size_t inliers = 0;
  for (const Vec2& p : points) {
    if (field.At(best.reference_from_robot * p) <= 2 * options.resolution_m) ++inliers;
  }
  best.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(points.size());
  if (best.inlier_fraction < options.min_inlier_fraction ||
      best_score > options.max_mean_distance_m) {
    char reason[200];
    std::snprintf(reason, sizeof reason,
                  "no good alignment yet: best has %.0f %% of the points on walls (need %.0f %%), "
                  "mean distance %.3f m (limit %.3f m)",
                  100 * best.inlier_fraction, 100 * options.min_inlier_fraction, best_score,
                  options.max_mean_distance_m);
    return Status::Error(reason);
  }
  return best;
}

}  // namespace saviour::comstation
