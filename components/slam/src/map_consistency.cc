#include "saviour/slam/map_consistency.h"

#include <algorithm>
#include <cmath>

namespace saviour::slam {
namespace {

// Running second moments of a cell's points, and how many scans hit it.
struct CellMoments {
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int scans = 0;
  int last_scan = -1;
};

ConsistencyCell Pack(int64_t x, int64_t y, int64_t window) {
  // 24 bits per cell coordinate (8.4e6 cells of 0.5 m either way), 16 for the window.
  constexpr int64_t kCellMask = (int64_t{1} << 24) - 1;
  return (static_cast<uint64_t>(x & kCellMask) << 40) |
         (static_cast<uint64_t>(y & kCellMask) << 16) | static_cast<uint64_t>(window & 0xffff);
}

}  // namespace

std::unordered_map<ConsistencyCell, double> WallThickness(const std::vector<LaserScan>& scans,
                                                          const std::vector<Pose2>& poses,
                                                          const MapConsistencyOptions& options) {
  std::unordered_map<ConsistencyCell, CellMoments> cells;
  const size_t n = std::min(scans.size(), poses.size());
  for (size_t i = 0; i < n; ++i) {
    const LaserScan& scan = scans[i];
    const Pose2& pose = poses[i];
    const double max_range = std::min(options.max_range_m, scan.max_range_m);
    const int window = static_cast<int>(i) / std::max(1, options.window_scans);
    for (size_t b = 0; b < scan.ranges_m.size(); ++b) {
      const double r = scan.ranges_m[b];
      if (!std::isfinite(r) || r <= options.min_range_m || r >= max_range) continue;
      const double a = scan.angle_min_rad + static_cast<double>(b) * scan.angle_increment_rad;
      const Eigen::Vector2d p = pose * Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
      const auto cx = static_cast<int64_t>(std::floor(p.x() / options.cell_m));
      const auto cy = static_cast<int64_t>(std::floor(p.y() / options.cell_m));
      CellMoments& m = cells[Pack(cx, cy, window)];
      m.n += 1;
      m.sx += p.x();
      m.sy += p.y();
      m.sxx += p.x() * p.x();
      m.syy += p.y() * p.y();
      m.sxy += p.x() * p.y();
      if (m.last_scan != static_cast<int>(i)) {
        m.last_scan = static_cast<int>(i);
        ++m.scans;
      }
    }
  }
  std::unordered_map<ConsistencyCell, double> thickness;
  for (const auto& [key, m] : cells) {
    if (m.scans < options.min_scans) continue;
    const double mx = m.sx / m.n, my = m.sy / m.n;
    const double cxx = m.sxx / m.n - mx * mx, cyy = m.syy / m.n - my * my;
    const double cxy = m.sxy / m.n - mx * my;
    const double half_gap = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
    const double major = 0.5 * (cxx + cyy) + half_gap, minor = 0.5 * (cxx + cyy) - half_gap;
    if (std::sqrt(std::max(major, 0.0)) < options.min_spread_m) continue;
    thickness.emplace(key, std::sqrt(std::max(minor, 0.0)));
  }
  return thickness;
}

std::vector<ConsistencySummary> CompareConsistency(
    const std::vector<LaserScan>& scans, const std::vector<std::vector<Pose2>>& trajectories,
    const MapConsistencyOptions& options) {
  std::vector<std::unordered_map<ConsistencyCell, double>> per;
  per.reserve(trajectories.size());
  for (const std::vector<Pose2>& poses : trajectories) {
    per.push_back(WallThickness(scans, poses, options));
  }
  std::vector<ConsistencySummary> out(trajectories.size());
  if (per.empty()) return out;
  std::vector<ConsistencyCell> common;
  for (const auto& [key, value] : per.front()) {
    bool everywhere = true;
    for (size_t t = 1; t < per.size() && everywhere; ++t) everywhere = per[t].count(key) > 0;
    if (everywhere) common.push_back(key);
  }
  for (size_t t = 0; t < per.size(); ++t) {
    std::vector<double> values;
    values.reserve(common.size());
    for (ConsistencyCell key : common) values.push_back(per[t].at(key));
    ConsistencySummary& s = out[t];
    s.cells = static_cast<int>(values.size());
    if (values.empty()) continue;
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    s.median_m = values[values.size() / 2];
    double sum = 0;
    for (double v : values) sum += v;
    s.mean_m = sum / static_cast<double>(values.size());
  }
  return out;
}

}  // namespace saviour::slam
