#include "frontier_explorer.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace saviour::navigation {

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
  double goal_cost = 0;
  const int target = PlanToNearest(
      grid_, start,
      [&](int cell) {
        return IsFrontier(cell) && !Blacklisted(grid_.Centre(cell)) &&
               ClusterSize(cell, options_.min_frontier_cells) >= options_.min_frontier_cells;
      },
      options_.near_cost, &scratch_, &path_, &goal_cost);
  if (target < 0) {
    goal_.reset();
    return false;
  }
  const Vec2 goal = grid_.Centre(target);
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
  std::vector<Vec2> points;
  points.reserve(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    const double range = ranges[i];
    if (!std::isfinite(range) || range <= 0 || range >= range_max * 0.999) continue;
    const double angle = angle_min + angle_increment * static_cast<double>(i);
    points.emplace_back(range * std::cos(angle), range * std::sin(angle));
  }
  // As move_base's local planner checks its costmap, not only the latest scan: occupied cells
  // close by count too.
  grid_.AppendOccupiedNear(pose, options_.memory_radius_m, &points);
  if (time_s < backing_up_until_s_) {
    command.linear_mps = LimitSpeed(-options_.backup_mps, 0, points, options_.safety);
    command.safety_limited = command.linear_mps > -options_.backup_mps + 1e-9;
    return command;
  }

  const Vec2 target = LookaheadPoint(path_, pose.position, options_.lookahead_m);
  const Vec2 towards = target - pose.position;
  if (towards.norm() < 1e-6) return command;
  const double error = WrapAngle(std::atan2(towards.y(), towards.x()) - pose.yaw);
  command.angular_rps =
      std::clamp(options_.turn_gain * error, -options_.max_turn_rps, options_.max_turn_rps);
  const bool arrived = (*goal_ - pose.position).norm() < options_.goal_reached_m;
  const double alignment = std::max(0.0, std::cos(error));
  const double linear = arrived ? 0.0 : options_.max_speed_mps * alignment * alignment;
  command.linear_mps = LimitSpeed(linear, command.angular_rps, points, options_.safety);
  command.safety_limited = command.linear_mps < linear - 1e-9;
  const bool held = linear > 0.1 && command.linear_mps < 0.02;
  if (!held) {
    held_since_s_ = -1;
  } else if (held_since_s_ < 0) {
    held_since_s_ = time_s;
  } else if (time_s - held_since_s_ >= options_.recovery_after_s) {
    held_since_s_ = -1;
    ++recoveries_;
    backing_up_until_s_ = time_s + options_.backup_m / options_.backup_mps;
    last_plan_s_ = backing_up_until_s_ - options_.replan_period_s;  // replan once backed up
  }
  return command;
}

}  // namespace saviour::navigation
