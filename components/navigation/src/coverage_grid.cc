#include "saviour/navigation/coverage_grid.h"

#include <algorithm>
#include <cmath>
#include <vector>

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
  // Breadth-first over traversable cells (8-connected) from the robot's cell.
  const int64_t start = Key(position);
  const int64_t row = 2 * kOffset;
  const int64_t steps[8] = {1, -1, row, -row, row + 1, row - 1, -row + 1, -row - 1};
  const int max_depth = static_cast<int>(options_.search_radius_m / options_.cell_m);
  const int min_depth =
      static_cast<int>(std::ceil(options_.min_target_distance_m / options_.cell_m));
  std::unordered_map<int64_t, int64_t> parent{{start, start}};
  std::vector<int64_t> frontier{start}, next;
  int64_t target = start;
  for (int depth = 0; depth < max_depth && !frontier.empty() && target == start; ++depth) {
    next.clear();
    for (int64_t cell : frontier) {
      for (int64_t step : steps) {
        const int64_t neighbour = cell + step;
        auto it = cells_.find(neighbour);
        if (it == cells_.end() || !(it->second & kTraversable) || parent.count(neighbour)) {
          continue;
        }
        parent[neighbour] = cell;
        if (it->second == kTraversable && depth + 1 >= min_depth) {
          target = neighbour;  // uncleared
          break;
        }
        next.push_back(neighbour);
      }
      if (target != start) break;
    }
    frontier.swap(next);
  }
  if (target == start) return Vec2::Zero();
  // Walk back from the target to the cell lookahead_m from the robot along the path.
  std::vector<int64_t> path;
  for (int64_t cell = target; cell != start; cell = parent.at(cell)) path.push_back(cell);
  const size_t ahead = std::min(
      path.size(), static_cast<size_t>(std::max(1.0, options_.lookahead_m / options_.cell_m)));
  const Vec2 towards = Centre(path[path.size() - ahead]) - position;
  return towards.norm() > 1e-9 ? Vec2(towards.normalized()) : Vec2::Zero();
}

bool CoverageGrid::Uncleared(const Vec2& point) const {
  const auto it = cells_.find(Key(point));
  return it != cells_.end() && it->second == kTraversable;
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
