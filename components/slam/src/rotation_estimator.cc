#include "saviour/slam/rotation_estimator.h"

#include <algorithm>
#include <cmath>

namespace saviour::slam {

RotationEstimatorOptions CreateRotationEstimatorOptions() { return RotationEstimatorOptions(); }

RotationResult RotationEstimator::Estimate(const std::vector<Segment>& current,
                                           const std::vector<Segment>& reference,
                                           double prior_rad) const {
  const RotationEstimatorOptions& o = options_;
  RotationResult result;
  const double window = DegToRad(o.search_window_deg);
  const double bin = DegToRad(o.bin_deg);
  const int nbins = 2 * static_cast<int>(std::ceil(window / bin)) + 1;
  const int center = nbins / 2;
  std::vector<double> hist(nbins, 0.0);

  struct Vote {
    double offset;  // relative to the prior
    double weight;
  };
  std::vector<Vote> votes;
  votes.reserve(current.size() * 8);
  const double inv_scale2 = 1.0 / (o.proximity_scale_m * o.proximity_scale_m);
  struct Ref {
    double length, angle;
    Eigen::Vector2d mid;
  };
  std::vector<Ref> refs;
  refs.reserve(reference.size());
  for (const Segment& r : reference) refs.push_back({r.length(), r.angle(), r.midpoint()});
  // Beyond this many length scales a pair's weight is negligible (exp(-12.5) ~ 4e-6).
  const double cutoff = 5.0 * o.proximity_scale_m;
  for (const Segment& c : current) {
    const double lc = c.length();
    if (lc < o.min_segment_length_m) continue;
    const double ac = c.angle();
    const Eigen::Vector2d mc = c.midpoint();
    for (size_t k = 0; k < reference.size(); ++k) {
      const Segment& r = reference[k];
      const double lr = refs[k].length;
      if (lr < o.min_segment_length_m) continue;
      const double reach = 0.5 * (lc + lr) + cutoff;
      if ((refs[k].mid - mc).squaredNorm() > reach * reach) continue;
      const double offset = NormalizeLineAngle(refs[k].angle - ac - prior_rad);
      if (std::abs(offset) > window) continue;
      // The paper's weight (average length), damped for pairs that are far apart.
      const double d = std::min(PointToSegmentDistance(mc, r.start, r.end),
                                std::min(PointToSegmentDistance(c.start, r.start, r.end),
                                         PointToSegmentDistance(c.end, r.start, r.end)));
      double w = 0.5 * (lc + lr) * std::exp(-0.5 * d * d * inv_scale2);
      // Similar lengths suggest the same wall seen twice.
      w *= std::sqrt(std::min(lc, lr) / std::max(lc, lr));
      if (w < 1e-6) continue;
      votes.push_back({offset, w});
      const int b = std::clamp(center + static_cast<int>(std::lround(offset / bin)), 0, nbins - 1);
      hist[b] += w;
      result.total_weight += w;
    }
  }
  if (votes.empty()) return result;

  // Gaussian smoothing of the histogram.
  const int radius =
      std::max(1, static_cast<int>(std::ceil(3.0 * o.smoothing_sigma_deg / o.bin_deg)));
  std::vector<double> kernel(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) {
    const double u = k * o.bin_deg / o.smoothing_sigma_deg;
    kernel[k + radius] = std::exp(-0.5 * u * u);
  }
  int best = -1;
  double best_score = -1.0;
  double best_value = 0.0;
  for (int b = 0; b < nbins; ++b) {
    double s = 0.0;
    for (int k = -radius; k <= radius; ++k) {
      const int j = b + k;
      if (j >= 0 && j < nbins) s += kernel[k + radius] * hist[j];
    }
    double score = s;
    if (o.prior_sigma_deg > 0.0) {
      const double u = (b - center) * o.bin_deg / o.prior_sigma_deg;
      score *= std::exp(-0.5 * u * u);
    }
    if (score > best_score) {
      best_score = score;
      best = b;
      best_value = s;
    }
  }

  // Refine: weighted mean of the raw votes near the peak.
  const double peak = (best - center) * bin;
  const double half = DegToRad(o.refine_halfwidth_deg);
  double sw = 0.0, swx = 0.0;
  for (const Vote& v : votes) {
    if (std::abs(v.offset - peak) <= half) {
      sw += v.weight;
      swx += v.weight * v.offset;
    }
  }
  result.ok = true;
  result.rotation_rad = prior_rad + (sw > 0.0 ? swx / sw : peak);
  result.peak_weight = best_value;
  return result;
}

}  // namespace saviour::slam
