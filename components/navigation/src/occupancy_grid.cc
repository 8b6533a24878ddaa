#include "saviour/navigation/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace saviour::navigation {
namespace {

constexpr int kHitWeight = 3;
constexpr int kLimit = 10;
// GrowToCover stops here (400 m at 0.1 m cells, some 200 MB with a planner's scratch): a
// pose estimate thrown kilometres off must not take the memory with it.
constexpr int kMaxSideCells = 4000;

std::vector<int> DiscOffsets(double radius_m, double cell_m) {
  std::vector<int> offsets;
  const int r = static_cast<int>(std::ceil(radius_m / cell_m));
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (std::hypot(dx, dy) * cell_m <= radius_m) {
        offsets.push_back(dx);
        offsets.push_back(dy);
      }
    }
  }
  return offsets;
}

}  // namespace

OccupancyGrid::OccupancyGrid(OccupancyGridOptions options)
    : opt_(options),
      value_(static_cast<size_t>(std::max(0, opt_.width * opt_.height)), 0),
      known_(value_.size(), 0),
      blocked_(value_.size(), 0),
      near_(value_.size(), 0),
      occupied_since_(value_.size(), 0),
      inflation_offsets_(DiscOffsets(opt_.inflation_m, opt_.cell_m)),
      near_offsets_(DiscOffsets(opt_.near_m, opt_.cell_m)) {}

bool OccupancyGrid::CellOf(const Vec2& point, int* x, int* y) const {
  if (!point.allFinite()) return false;
  const Vec2 p = (point - opt_.origin) / opt_.cell_m;
  if (std::abs(p.x()) > 1e9 || std::abs(p.y()) > 1e9) return false;
  *x = static_cast<int>(std::floor(p.x()));
  *y = static_cast<int>(std::floor(p.y()));
  return Inside(*x, *y);
}

Vec2 OccupancyGrid::Centre(int index) const {
  return opt_.origin + opt_.cell_m * Vec2(index % opt_.width + 0.5, index / opt_.width + 0.5);
}

void OccupancyGrid::Inflate(int index, int sign) {
  const int x = index % opt_.width, y = index / opt_.width;
  auto apply = [&](const std::vector<int>& offsets, std::vector<uint16_t>& counts) {
    for (size_t i = 0; i < offsets.size(); i += 2) {
      const int nx = x + offsets[i], ny = y + offsets[i + 1];
      if (Inside(nx, ny)) counts[Index(nx, ny)] += sign;
    }
  };
  apply(inflation_offsets_, blocked_);
  apply(near_offsets_, near_);
}

bool OccupancyGrid::OccupiedNear(const Vec2& point, int scans) const {
  int x, y;
  if (!CellOf(point, &x, &y)) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (!Inside(x + dx, y + dy)) continue;
      const int index = Index(x + dx, y + dy);
      if (Occupied(index) && static_cast<int64_t>(scans_) - occupied_since_[index] >= scans) {
        return true;
      }
    }
  }
  return false;
}

void OccupancyGrid::Observe(int index, int delta) {
  const bool was_occupied = Occupied(index);
  if (!known_[index]) known_sums_stale_ = true;
  known_[index] = 1;
  value_[index] = static_cast<int8_t>(std::clamp(value_[index] + delta, -kLimit, kLimit));
  const bool occupied = Occupied(index);
  if (occupied != was_occupied) Inflate(index, occupied ? 1 : -1);
  if (occupied && !was_occupied) occupied_since_[index] = scans_;
}

bool OccupancyGrid::GrowToCover(const Vec2& lo, const Vec2& hi) {
  if (!lo.allFinite() || !hi.allFinite()) return false;
  const auto cells_below = [&](double from, double to) {
    return to < from ? static_cast<int>(std::ceil((from - to) / opt_.cell_m)) : 0;
  };
  const int left = cells_below(opt_.origin.x(), lo.x());
  const int bottom = cells_below(opt_.origin.y(), lo.y());
  const int right = cells_below(hi.x(), opt_.origin.x() + opt_.width * opt_.cell_m);
  const int top = cells_below(hi.y(), opt_.origin.y() + opt_.height * opt_.cell_m);
  if (left + bottom + right + top == 0) return false;
  OccupancyGridOptions grown = opt_;
  grown.origin -= opt_.cell_m * Vec2(left, bottom);
  grown.width += left + right;
  grown.height += bottom + top;
  if (grown.width > kMaxSideCells || grown.height > kMaxSideCells) return false;
  OccupancyGrid next(grown);
  for (int y = 0; y < opt_.height; ++y) {
    for (int x = 0; x < opt_.width; ++x) {
      const int from = Index(x, y), to = next.Index(x + left, y + bottom);
      next.known_[to] = known_[from];
      next.value_[to] = value_[from];
      next.occupied_since_[to] = occupied_since_[from];
      if (Occupied(from)) next.Inflate(to, 1);  // again: some of it fell outside before
    }
  }
  next.scans_ = scans_;
  *this = std::move(next);
  return true;
}

void OccupancyGrid::AddScan(const Pose2& pose, double angle_min, double angle_increment,
                            const std::vector<float>& ranges, double range_max) {
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw)) return;
  ++scans_;
  for (size_t i = 0; i < ranges.size(); ++i) {
    const double range = ranges[i];
    if (!std::isfinite(range) || range <= 0) continue;
    const bool hit = range < range_max * 0.999;
    const double length = std::min(range, range_max);
    const double angle = pose.yaw + angle_min + angle_increment * static_cast<double>(i);
    const Vec2 direction(std::cos(angle), std::sin(angle));
    int last = -1, x, y;
    for (double d = 0; d < length - (hit ? opt_.cell_m * 0.5 : 0.0); d += opt_.cell_m) {
      if (!CellOf(pose.position + d * direction, &x, &y)) break;
      const int index = Index(x, y);
      if (index != last) Observe(index, -1);
      last = index;
    }
    if (hit && CellOf(pose.position + length * direction, &x, &y)) {
      Observe(Index(x, y), kHitWeight);
    }
  }
}

bool OccupancyGrid::UnknownNear(int index, double radius_m, double fraction) const {
  const int reach = static_cast<int>(std::ceil(radius_m / opt_.cell_m));
  const int at_least = static_cast<int>(std::ceil(fraction * (2 * reach + 1) * (2 * reach + 1)));
  const int cx = index % opt_.width, cy = index / opt_.width;
  int unknown = 0;
  for (int y = cy - reach; y <= cy + reach; ++y) {
    for (int x = cx - reach; x <= cx + reach; ++x) {
      if ((!Inside(x, y) || !Known(Index(x, y))) && ++unknown >= at_least) return true;
    }
  }
  return false;
}

double OccupancyGrid::UnknownFraction(int index, double radius_m) const {
  const int w = opt_.width, h = opt_.height, stride = w + 1;
  if (known_sums_stale_) {
    known_sums_.assign(static_cast<size_t>(stride) * (h + 1), 0);
    for (int y = 0; y < h; ++y) {
      int32_t row = 0;
      for (int x = 0; x < w; ++x) {
        row += known_[Index(x, y)];
        known_sums_[(y + 1) * stride + x + 1] = known_sums_[y * stride + x + 1] + row;
      }
    }
    known_sums_stale_ = false;
  }
  const int reach = static_cast<int>(std::ceil(radius_m / opt_.cell_m));
  const int cx = index % w, cy = index / w;
  const int x0 = std::max(0, cx - reach), x1 = std::min(w, cx + reach + 1);
  const int y0 = std::max(0, cy - reach), y1 = std::min(h, cy + reach + 1);
  const int32_t known = known_sums_[y1 * stride + x1] - known_sums_[y0 * stride + x1] -
                        known_sums_[y1 * stride + x0] + known_sums_[y0 * stride + x0];
  const double side = 2.0 * reach + 1.0;
  return 1.0 - static_cast<double>(known) / (side * side);
}

void OccupancyGrid::AppendOccupiedNear(const Pose2& pose, double radius_m,
                                       std::vector<Vec2>* points) const {
  int rx, ry;
  if (!CellOf(pose.position, &rx, &ry)) return;
  const int reach = static_cast<int>(std::ceil(radius_m / opt_.cell_m));
  const double half = opt_.cell_m / 2;
  // The cells the points already given (the live scan) fall in.
  std::vector<int> seen;
  seen.reserve(points->size());
  for (const Vec2& p : *points) {
    int x, y;
    if (CellOf(pose.Apply(p), &x, &y)) {
      seen.push_back(Index(x, y));
    }
  }
  std::sort(seen.begin(), seen.end());
  auto seen_near = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (Inside(x + dx, y + dy) &&
            std::binary_search(seen.begin(), seen.end(), Index(x + dx, y + dy))) {
          return true;
        }
      }
    }
    return false;
  };
  for (int y = ry - reach; y <= ry + reach; ++y) {
    for (int x = rx - reach; x <= rx + reach; ++x) {
      if (!Inside(x, y) || !Occupied(Index(x, y))) continue;
      if (seen_near(x, y)) continue;  // the scan sees this wall: its returns are more exact
      // The wall is somewhere in the cell: take the cell's point nearest to the robot.
      const Vec2 centre = Centre(Index(x, y));
      const Vec2 closest(std::clamp(pose.position.x(), centre.x() - half, centre.x() + half),
                         std::clamp(pose.position.y(), centre.y() - half, centre.y() + half));
      points->push_back(pose.ApplyInverse(closest));
    }
  }
}

int PlanToNearest(const OccupancyGrid& grid, const Vec2& start,
                  const std::function<bool(int index)>& is_target, double near_cost,
                  PlannerScratch* scratch, std::vector<Vec2>* path, double* path_length_m) {
  return PlanToCheapest(
      grid, start,
      [&](int index) { return is_target(index) ? 0.0 : std::numeric_limits<double>::infinity(); },
      near_cost, scratch, path, path_length_m);
}

int PlanToCheapest(const OccupancyGrid& grid, const Vec2& start,
                   const std::function<double(int index)>& extra_cost_m, double near_cost,
                   PlannerScratch* scratch, std::vector<Vec2>* path, double* path_length_m,
                   bool through_unknown) {
  path->clear();
  int sx, sy;
  if (!grid.CellOf(start, &sx, &sy)) return -1;
  const size_t cells = static_cast<size_t>(grid.width()) * grid.height();
  std::vector<float>& cost = scratch->cost;
  std::vector<int>& parent = scratch->parent;
  if (cost.size() != cells) {
    cost.assign(cells, std::numeric_limits<float>::infinity());
    parent.assign(cells, -1);
    scratch->touched.clear();
  }
  for (int cell : scratch->touched) {  // only what the last search wrote
    cost[cell] = std::numeric_limits<float>::infinity();
    parent[cell] = -1;
  }
  scratch->touched.clear();
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int begin = grid.Index(sx, sy);
  cost[begin] = 0;
  scratch->touched.push_back(begin);
  open.push({0.0f, begin});
  // Costs in the search are in cells; the extra is converted once per candidate.
  const double cells_per_m = 1.0 / grid.options().cell_m;
  int target = -1;
  double best = std::numeric_limits<double>::infinity();
  while (!open.empty()) {
    const auto [c, cell] = open.top();
    open.pop();
    if (c >= best) break;  // every cell still open costs at least this much
    if (c > cost[cell]) continue;
    if (cell != begin) {
      const double total = c + extra_cost_m(cell) * cells_per_m;
      if (total < best) {
        best = total;
        target = cell;
      }
    }
    const int x = cell % grid.width(), y = cell / grid.width();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx, ny = y + dy;
        if (!grid.Inside(nx, ny)) continue;
        const int neighbour = grid.Index(nx, ny);
        // Occupied cells are never planned on, unknown ones only if asked.
        if (!grid.Free(neighbour) && (grid.Known(neighbour) || !through_unknown)) continue;
        // Inflated cells only on the way out of them: each step nearer fewer occupied cells.
        // A gap the robot does not fit is no way through, however short.
        if (grid.Blocked(neighbour) && !(grid.BlockedBy(neighbour) < grid.BlockedBy(cell))) {
          continue;
        }
        float step = (dx != 0 && dy != 0) ? 1.4142f : 1.0f;
        if (grid.Near(neighbour)) step += static_cast<float>(near_cost);
        if (grid.Blocked(neighbour)) step += 50.0f;
        const float next = c + step;
        if (next < cost[neighbour]) {
          if (std::isinf(cost[neighbour])) scratch->touched.push_back(neighbour);
          cost[neighbour] = next;
          parent[neighbour] = cell;
          open.push({next, neighbour});
        }
      }
    }
  }
  if (target < 0) return -1;
  for (int cell = target; cell != -1; cell = parent[cell]) path->push_back(grid.Centre(cell));
  std::reverse(path->begin(), path->end());
  *path_length_m = cost[target] * grid.options().cell_m;
  return target;
}

Vec2 LookaheadPoint(const std::vector<Vec2>& path, const Vec2& position, double lookahead_m) {
  if (path.empty()) return position;
  size_t nearest = 0;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path.size(); ++i) {
    const double d = (path[i] - position).norm();
    if (d < nearest_distance) {
      nearest_distance = d;
      nearest = i;
    }
  }
  for (size_t i = nearest; i < path.size(); ++i) {
    if ((path[i] - position).norm() >= lookahead_m) return path[i];
  }
  return path.back();
}

}  // namespace saviour::navigation
