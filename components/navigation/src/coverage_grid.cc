#include "saviour/navigation/coverage_grid.h"

#include <cmath>

namespace saviour::navigation {
namespace {

constexpr int64_t kOffset = 1 << 20;  // cell indices may be negative

}  // namespace

int64_t CoverageGrid::Key(const Vec2& point) const {
  const int64_t ix = static_cast<int64_t>(std::floor(point.x() / options_.cell_m)) + kOffset;
  const int64_t iy = static_cast<int64_t>(std::floor(point.y() / options_.cell_m)) + kOffset;
  return ix * (2 * kOffset) + iy;
}

Vec2 CoverageGrid::Centre(int64_t key) const {
  const int64_t ix = key / (2 * kOffset) - kOffset;
  const int64_t iy = key % (2 * kOffset) - kOffset;
  return Vec2((ix + 0.5) * options_.cell_m, (iy + 0.5) * options_.cell_m);
}

void CoverageGrid::AddScan(const Pose2& pose, const std::vector<Beam>& beams) {
  const double step = options_.cell_m * 0.5;
  for (const Beam& beam : beams) {
    if (!std::isfinite(beam.range_m) || beam.range_m <= 0) continue;
    const Vec2 direction(std::cos(beam.angle_rad), std::sin(beam.angle_rad));
    const double free_until = beam.hit ? beam.range_m - options_.wall_margin_m : beam.range_m;
    const bool in_view =
        std::abs(WrapAngle(beam.angle_rad - pose.yaw)) <= options_.camera_fov_rad / 2;
    const double clear_until = in_view ? std::min(free_until, options_.clear_range_m) : 0;
    for (double d = 0; d <= free_until; d += step) {
      uint8_t& cell = cells_[Key(pose.position + d * direction)];
      cell |= kTraversable;
      if (d <= clear_until) cell |= kCleared;
    }
  }
}

Vec2 CoverageGrid::Attraction(const Vec2& position) const {
  Vec2 sum = Vec2::Zero();
  double total_weight = 0;
  const double radius_squared = options_.attraction_radius_m * options_.attraction_radius_m;
  for (const auto& [key, flags] : cells_) {
    if (flags != kTraversable) continue;  // traversable and not cleared
    const Vec2 towards = Centre(key) - position;
    const double distance_squared = towards.squaredNorm();
    if (distance_squared > radius_squared || distance_squared < 1e-6) continue;
    const double distance = std::sqrt(distance_squared);
    const double weight = std::exp(-distance / options_.attraction_length_m);
    sum += weight * towards / distance;
    total_weight += weight;
  }
  return total_weight > 0 ? Vec2(sum / total_weight) : Vec2::Zero();
}

size_t CoverageGrid::traversable_cells() const { return cells_.size(); }

size_t CoverageGrid::cleared_cells() const {
  size_t cleared = 0;
  for (const auto& [key, flags] : cells_) cleared += (flags & kCleared) ? 1 : 0;
  return cleared;
}

double CoverageGrid::cleared_fraction() const {
  return cells_.empty() ? 0.0 : static_cast<double>(cleared_cells()) / cells_.size();
}

}  // namespace saviour::navigation
