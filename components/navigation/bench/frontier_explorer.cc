#include "frontier_explorer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace saviour::navigation {
namespace {

constexpr int kHitWeight = 3;
constexpr int kLimit = 10;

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

void OccupancyGrid::Observe(int index, int delta) {
  const bool was_occupied = Occupied(index);
  known_[index] = 1;
  value_[index] = static_cast<int8_t>(std::clamp(value_[index] + delta, -kLimit, kLimit));
  const bool occupied = Occupied(index);
  if (occupied != was_occupied) Inflate(index, occupied ? 1 : -1);
}

void OccupancyGrid::AddScan(const Pose2& pose, double angle_min, double angle_increment,
                            const std::vector<float>& ranges, double range_max) {
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw)) return;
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

FrontierExplorer::FrontierExplorer(FrontierExplorerOptions options)
    : options_(options), grid_(options.grid) {}

bool FrontierExplorer::IsFrontier(int index) const {
  if (!grid_.Free(index) || grid_.Blocked(index)) return false;
  const int x = index % grid_.width(), y = index / grid_.width();
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  for (int k = 0; k < 4; ++k) {
    const int nx = x + dx[k], ny = y + dy[k];
    if (grid_.Inside(nx, ny) && !grid_.Known(grid_.Index(nx, ny))) return true;
  }
  return false;
}

int FrontierExplorer::ClusterSize(int index, int limit) const {
  std::vector<int> stack{index}, seen{index};
  int size = 0;
  while (!stack.empty() && size < limit) {
    const int cell = stack.back();
    stack.pop_back();
    ++size;
    const int x = cell % grid_.width(), y = cell / grid_.width();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if (!grid_.Inside(nx, ny)) continue;
        const int neighbour = grid_.Index(nx, ny);
        if (std::find(seen.begin(), seen.end(), neighbour) != seen.end()) continue;
        if (!IsFrontier(neighbour)) continue;
        seen.push_back(neighbour);
        stack.push_back(neighbour);
      }
    }
  }
  return size;
}

bool FrontierExplorer::Blacklisted(const Vec2& point) const {
  for (const Vec2& b : blacklist_) {
    if ((b - point).norm() < options_.blacklist_radius_m) return true;
  }
  return false;
}

bool FrontierExplorer::Plan(const Vec2& start) {
  ++replans_;
  int sx, sy;
  path_.clear();
  if (!grid_.CellOf(start, &sx, &sy)) return false;
  const size_t cells = static_cast<size_t>(grid_.width()) * grid_.height();
  if (cost_.size() != cells) {
    cost_.assign(cells, std::numeric_limits<float>::infinity());
    parent_.assign(cells, -1);
  }
  for (int cell : touched_) {  // only what the last search wrote
    cost_[cell] = std::numeric_limits<float>::infinity();
    parent_[cell] = -1;
  }
  touched_.clear();
  std::vector<float>& cost = cost_;
  std::vector<int>& parent = parent_;
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int begin = grid_.Index(sx, sy);
  cost[begin] = 0;
  touched_.push_back(begin);
  open.push({0.0f, begin});
  int target = -1;
  while (!open.empty()) {
    const auto [c, cell] = open.top();
    open.pop();
    if (c > cost[cell]) continue;
    if (cell != begin && IsFrontier(cell) && !Blacklisted(grid_.Centre(cell)) &&
        ClusterSize(cell, options_.min_frontier_cells) >= options_.min_frontier_cells) {
      target = cell;
      break;
    }
    const int x = cell % grid_.width(), y = cell / grid_.width();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx, ny = y + dy;
        if (!grid_.Inside(nx, ny)) continue;
        const int neighbour = grid_.Index(nx, ny);
        if (!grid_.Free(neighbour)) continue;  // unknown and occupied cells are not planned on
        float step = (dx != 0 && dy != 0) ? 1.4142f : 1.0f;
        if (grid_.Near(neighbour)) step += static_cast<float>(options_.near_cost);
        // Inflated cells only to get out of them (the robot may start inside one).
        if (grid_.Blocked(neighbour)) step += 50.0f;
        const float next = c + step;
        if (next < cost[neighbour]) {
          if (std::isinf(cost[neighbour])) touched_.push_back(neighbour);
          cost[neighbour] = next;
          parent[neighbour] = cell;
          open.push({next, neighbour});
        }
      }
    }
  }
  if (target < 0) {
    goal_.reset();
    return false;
  }
  for (int cell = target; cell != -1; cell = parent[cell]) path_.push_back(grid_.Centre(cell));
  std::reverse(path_.begin(), path_.end());
  const Vec2 goal = grid_.Centre(target);
  const double goal_cost = cost[target] * grid_.options().cell_m;
  // explore_lite's progress rule: a new goal, or the same one come closer, is progress.
  if (!goal_ || (*goal_ - goal).norm() > options_.blacklist_radius_m ||
      goal_cost < goal_cost_ - 0.2) {
    last_progress_s_ = last_plan_s_;
    goal_cost_ = goal_cost;
  }
  goal_ = goal;
  return true;
}

FrontierCommand FrontierExplorer::Update(const Pose2& pose, double angle_min,
                                         double angle_increment, const std::vector<float>& ranges,
                                         double range_max, double time_s) {
  FrontierCommand command;
  if (!pose.position.allFinite() || !std::isfinite(pose.yaw)) return command;
  grid_.AddScan(pose, angle_min, angle_increment, ranges, range_max);
  int gx, gy;
  const bool goal_gone =
      goal_ && (!grid_.CellOf(*goal_, &gx, &gy) || !IsFrontier(grid_.Index(gx, gy)));
  if (time_s - last_plan_s_ >= options_.replan_period_s || goal_gone || (!goal_ && !done_)) {
    last_plan_s_ = time_s;
    done_ = !Plan(pose.position);
  }
  if (goal_ && time_s - last_progress_s_ > options_.progress_timeout_s) {
    blacklist_.push_back(*goal_);
    goal_.reset();
    last_plan_s_ = time_s;
    done_ = !Plan(pose.position);
  }
  command.done = done_;
  if (!goal_ || path_.empty()) return command;

  // Pure pursuit: the first path point at least lookahead_m away, after the nearest one.
  size_t nearest = 0;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < path_.size(); ++i) {
    const double d = (path_[i] - pose.position).norm();
    if (d < nearest_distance) {
      nearest_distance = d;
      nearest = i;
    }
  }
  Vec2 target = path_.back();
  for (size_t i = nearest; i < path_.size(); ++i) {
    if ((path_[i] - pose.position).norm() >= options_.lookahead_m) {
      target = path_[i];
      break;
    }
  }
  const Vec2 towards = target - pose.position;
  if (towards.norm() < 1e-6) return command;
  const double error = WrapAngle(std::atan2(towards.y(), towards.x()) - pose.yaw);
  command.angular_rps =
      std::clamp(options_.turn_gain * error, -options_.max_turn_rps, options_.max_turn_rps);
  const bool arrived = (*goal_ - pose.position).norm() < options_.goal_reached_m;
  const double alignment = std::max(0.0, std::cos(error));
  const double linear = arrived ? 0.0 : options_.max_speed_mps * alignment * alignment;
  std::vector<Vec2> points;
  points.reserve(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    const double range = ranges[i];
    if (!std::isfinite(range) || range <= 0 || range >= range_max * 0.999) continue;
    const double angle = angle_min + angle_increment * static_cast<double>(i);
    points.emplace_back(range * std::cos(angle), range * std::sin(angle));
  }
  // As move_base's local planner checks its costmap, not only the latest scan: occupied cells
  // close by count too (a zero-thickness wall seen edge-on gives the laser no return).
  int rx, ry;
  if (grid_.CellOf(pose.position, &rx, &ry)) {
    const int reach = static_cast<int>(std::ceil(options_.memory_radius_m / options_.grid.cell_m));
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    for (int y = ry - reach; y <= ry + reach; ++y) {
      for (int x = rx - reach; x <= rx + reach; ++x) {
        if (!grid_.Inside(x, y) || !grid_.Occupied(grid_.Index(x, y))) continue;
        // The cell's point nearest to the robot: the wall is somewhere in the cell.
        const Vec2 centre = grid_.Centre(grid_.Index(x, y));
        const double half = options_.grid.cell_m / 2;
        const Vec2 closest(std::clamp(pose.position.x(), centre.x() - half, centre.x() + half),
                           std::clamp(pose.position.y(), centre.y() - half, centre.y() + half));
        const Vec2 d = closest - pose.position;
        points.emplace_back(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      }
    }
  }
  command.linear_mps = LimitSpeed(linear, command.angular_rps, points, options_.safety);
  command.safety_limited = command.linear_mps < linear - 1e-9;
  return command;
}

}  // namespace saviour::navigation
