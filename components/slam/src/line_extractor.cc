#include "saviour/slam/line_extractor.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace saviour::slam {
namespace {

// Running sums for an O(1) incremental total-least-squares fit.
struct RunningFit {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  void Add(const Eigen::Vector2d& p) {
    n += 1;
    sx += p.x();
    sy += p.y();
    sxx += p.x() * p.x();
    sxy += p.x() * p.y();
    syy += p.y() * p.y();
  }
  void Clear() { *this = RunningFit(); }
  // |cos| of the angle between a beam direction and the line normal (needs n >= 2).
  double CosIncidence(const Eigen::Vector2d& beam) const {
    const double cx = sx / n, cy = sy / n;
    const double cxx = sxx / n - cx * cx, cxy = sxy / n - cx * cy, cyy = syy / n - cy * cy;
    const double phi = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
    return std::abs(-std::sin(phi) * beam.x() + std::cos(phi) * beam.y());
  }
  // Orthogonal distance of p to the current best line (needs n >= 2).
  double Distance(const Eigen::Vector2d& p) const {
    const double cx = sx / n, cy = sy / n;
    const double cxx = sxx / n - cx * cx, cxy = sxy / n - cx * cy, cyy = syy / n - cy * cy;
    const double phi = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
    const double nx = -std::sin(phi), ny = std::cos(phi);
    return std::abs((p.x() - cx) * nx + (p.y() - cy) * ny);
  }
};

// Linear falling membership: 1 up to `full`, 0 from `zero` on.
double Falling(double v, double full, double zero) {
  if (v <= full) return 1.0;
  if (v >= zero) return 0.0;
  return (zero - v) / (zero - full);
}

}  // namespace

LineExtractorOptions CreateLineExtractorOptions() { return LineExtractorOptions(); }

double FitLine(const std::vector<Eigen::Vector2d>& pts, size_t begin, size_t end,
               Eigen::Vector2d* centroid, Eigen::Vector2d* direction) {
  const double n = static_cast<double>(end - begin);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = begin; i < end; ++i) c += pts[i];
  c /= n;
  double cxx = 0, cxy = 0, cyy = 0;
  for (size_t i = begin; i < end; ++i) {
    const Eigen::Vector2d d = pts[i] - c;
    cxx += d.x() * d.x();
    cxy += d.x() * d.y();
    cyy += d.y() * d.y();
  }
  const double phi = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);
  const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
  const Eigen::Vector2d nrm(-dir.y(), dir.x());
  double ss = 0;
  for (size_t i = begin; i < end; ++i) {
    const double r = (pts[i] - c).dot(nrm);
    ss += r * r;
  }
  *centroid = c;
  *direction = dir;
  return std::sqrt(ss / n);
}

ExtractionResult LineExtractor::Extract(const LaserScan& scan) const {
  const LineExtractorOptions& o = options_;
  ExtractionResult result;
  const double max_range = std::min(o.max_range_m, scan.max_range_m - 1e-3);
  const double inc = std::abs(scan.angle_increment_rad);

  // Valid points in beam order, with their range and beam index.
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> ranges;
  std::vector<int> beams;
  pts.reserve(scan.ranges_m.size());
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= o.min_range_m || r >= max_range) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
    ranges.push_back(r);
    beams.push_back(static_cast<int>(i));
  }
  result.valid_beams = static_cast<int>(pts.size());
  result.valid_points = pts;
  if (result.valid_beams < o.min_valid_points) {
    result.error = "too few valid beams (" + std::to_string(result.valid_beams) + " < " +
                   std::to_string(o.min_valid_points) + ")";
    return result;
  }

  // One segmentation pass with the given minimum run length.
  auto segment_pass = [&](int min_points) {
    result.segments.clear();
    result.points.clear();
    result.point_segment.clear();
    // Emits the run [begin, end) as a segment if it qualifies.
    auto emit = [&](size_t begin, size_t end) {
      if (end - begin < static_cast<size_t>(min_points)) return;
      Eigen::Vector2d c, d;
      const double rms = FitLine(pts, begin, end, &c, &d);
      Segment s;
      s.start = c + d * (pts[begin] - c).dot(d);
      s.end = c + d * (pts[end - 1] - c).dot(d);
      // The side it was seen from on the left, whichever way the beams turn (header).
      if (s.start.x() * s.end.y() - s.start.y() * s.end.x() < 0) std::swap(s.start, s.end);
      s.rms_m = rms;
      s.num_points = static_cast<int>(end - begin);
      if (s.length() < o.min_length_m || rms > o.max_rms_m) return;
      s.weight = s.length() / (rms + 0.01);
      const int id = static_cast<int>(result.segments.size());
      result.segments.push_back(s);
      for (size_t i = begin; i < end; ++i) {
        result.points.push_back(pts[i]);
        result.point_segment.push_back(id);
      }
    };

    RunningFit fit;
    size_t run_begin = 0;
    fit.Add(pts[0]);
    for (size_t i = 1; i < pts.size(); ++i) {
      const double gap = (pts[i] - pts[i - 1]).norm();
      const int beam_step = beams[i] - beams[i - 1];
      const double expected = ranges[i] * inc * beam_step;
      bool accept;
      if (fit.n >= 3) {
        // On an established line the spacing grows as the beams graze it: allow for incidence.
        const double tol = o.line_distance_m + o.line_distance_per_m * ranges[i];
        const Eigen::Vector2d beam = pts[i] / ranges[i];
        const double cos_inc = std::max(0.15, fit.CosIncidence(beam));
        const double gap_full = std::max(o.min_gap_m, o.gap_factor * expected / cos_inc);
        const double membership =
            Falling(gap, gap_full, 2.0 * gap_full) * Falling(fit.Distance(pts[i]), tol, 2.0 * tol);
        accept = membership >= o.accept_membership;
      } else {
        const double gap_full = std::max(o.min_gap_m, o.gap_factor * expected);
        accept = std::abs(ranges[i] - ranges[i - 1]) <= o.max_range_jump_m + 2.0 * expected &&
                 Falling(gap, gap_full, 2.0 * gap_full) >= o.accept_membership;
        if (accept && fit.n >= 2) {
          const double tol = o.line_distance_m + o.line_distance_per_m * ranges[i];
          accept = Falling(fit.Distance(pts[i]), tol, 2.0 * tol) >= o.accept_membership;
        }
      }
      if (accept) {
        fit.Add(pts[i]);
        continue;
      }
      // The run broke. Points near a corner pass the test for a while before the deviation
      // shows, so hand trailing points that do not fit the final line over to the new run.
      size_t run_end = i;
      if (run_end - run_begin > static_cast<size_t>(min_points)) {
        Eigen::Vector2d c, d;
        FitLine(pts, run_begin, run_end, &c, &d);
        const Eigen::Vector2d nrm(-d.y(), d.x());
        while (run_end - run_begin > static_cast<size_t>(min_points)) {
          const size_t last = run_end - 1;
          const double tol = 0.5 * (o.line_distance_m + o.line_distance_per_m * ranges[last]);
          if (std::abs((pts[last] - c).dot(nrm)) <= tol) break;
          --run_end;
        }
      }
      emit(run_begin, run_end);
      fit.Clear();
      // Restart from the handed-over points only if they are contiguous with point i.
      run_begin = i;
      for (size_t k = run_end; k < i; ++k) {
        if ((pts[k + 1] - pts[k]).norm() <= std::max(o.min_gap_m, o.gap_factor * ranges[k] * inc)) {
          if (run_begin == i) run_begin = k;
        } else {
          run_begin = i;
        }
      }
      for (size_t k = run_begin; k <= i; ++k) fit.Add(pts[k]);
    }
    emit(run_begin, pts.size());
  };
  segment_pass(o.min_points);
  // Cluttered scenes (few points on lines): short runs carry most of the structure there, so
  // accept them rather than matching on a handful of segments.
  if (o.clutter_min_points > 0 && o.clutter_min_points < o.min_points &&
      static_cast<double>(result.points.size()) < o.clutter_fraction * pts.size()) {
    segment_pass(o.clutter_min_points);
  }

  if (static_cast<int>(result.segments.size()) < o.min_segments) {
    result.error = "too few segments (" + std::to_string(result.segments.size()) + ")";
    return result;
  }
  result.ok = true;
  return result;
}

}  // namespace saviour::slam
