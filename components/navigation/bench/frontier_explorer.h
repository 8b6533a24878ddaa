// The exploration baseline the potential field is measured against: frontier exploration as
// explore_lite (ROS) does it. An occupancy grid is built from the robot's own scans at its
// estimated pose; every replan the nearest reachable frontier (a known free cell next to an
// unknown one, in a cluster of at least min_frontier_cells) is found by a Dijkstra wavefront
// over the inflated grid, which also yields the shortest path to it (navfn, move_base's
// default global planner, is that same Dijkstra; A* with an admissible heuristic returns the
// same path); a pure-pursuit follower drives the path under the same safety layer as the
// field (safety.h), fed with the scan and the grid's occupied cells nearby. A goal with no
// progress for progress_timeout_s is blacklisted, as explore_lite does; held by the safety
// layer, the robot backs up and replans (Nav2's BackUp recovery). Not thread-safe.
#ifndef SAVIOUR_NAVIGATION_BENCH_FRONTIER_EXPLORER_H_
#define SAVIOUR_NAVIGATION_BENCH_FRONTIER_EXPLORER_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "saviour/navigation/occupancy_grid.h"
#include "saviour/navigation/safety.h"
#include "saviour/navigation/types.h"

namespace saviour::navigation {

struct FrontierExplorerOptions {
  OccupancyGridOptions grid;
  SafetyOptions safety;
  double max_speed_mps = 0.6;
  double max_turn_rps = 1.5;
  double turn_gain = 2.0;
  double lookahead_m = 0.6;
  double replan_period_s = 1.0;  // explore_lite's planner_frequency 1 Hz
  int min_frontier_cells = 5;    // a frontier cluster smaller than this is ignored
  double goal_reached_m = 0.3;
  double progress_timeout_s = 15.0;  // no 0.2 m closer to the goal in this long: blacklist it
  double blacklist_radius_m = 0.5;
  double near_cost = 3.0;  // extra cost per step next to obstacles
  // Occupied grid cells this close join the scan in the safety check (move_base's local
  // planner avoids what its costmap remembers, not only the latest scan).
  double memory_radius_m = 1.2;
  // Nav2's BackUp recovery: held by the safety layer this long while it wants to drive, the
  // robot backs up this far at this speed (under the safety layer too), then replans.
  double recovery_after_s = 2.0;
  double backup_m = 0.3;
  double backup_mps = 0.15;
};

struct FrontierCommand {
  double linear_mps = 0;
  double angular_rps = 0;
  bool done = false;  // no reachable frontier left
  bool safety_limited = false;
};

class FrontierExplorer {
 public:
  explicit FrontierExplorer(FrontierExplorerOptions options);

  // The robot's pose estimate and its scan (robot frame) at `time_s`: updates the grid,
  // replans when due and returns the velocity command.
  FrontierCommand Update(const Pose2& pose, double angle_min, double angle_increment,
                         const std::vector<float>& ranges, double range_max, double time_s);

  const OccupancyGrid& grid() const { return grid_; }
  const std::vector<Vec2>& path() const { return path_; }
  std::optional<Vec2> goal() const { return goal_; }
  int replans() const { return replans_; }
  int blacklisted() const { return static_cast<int>(blacklist_.size()); }
  int recoveries() const { return recoveries_; }

 private:
  // Nearest frontier by Dijkstra from `start`; fills path_ and goal_; false if none.
  bool Plan(const Vec2& start);
  bool IsFrontier(int index) const;
  int ClusterSize(int index, int limit) const;
  bool Blacklisted(const Vec2& point) const;

  FrontierExplorerOptions options_;
  OccupancyGrid grid_;
  std::vector<Vec2> path_;
  std::optional<Vec2> goal_;
  std::vector<Vec2> blacklist_;
  double last_plan_s_ = -1e9;
  double best_goal_distance_ = 1e9;
  double last_progress_s_ = 0;
  bool done_ = false;
  PlannerScratch scratch_;          // Dijkstra's, kept between plans
  double goal_cost_ = 0;            // path length to goal_ at the last replan
  double held_since_s_ = -1;        // held by the safety layer since (-1: not held)
  double backing_up_until_s_ = -1;  // recovering until
  int recoveries_ = 0;
  int replans_ = 0;
};

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_BENCH_FRONTIER_EXPLORER_H_
