// The exploration baseline the potential field is measured against: frontier exploration as
// explore_lite (ROS) does it. An occupancy grid is built from the robot's own scans at its
// estimated pose; every replan the nearest reachable frontier (a known free cell next to an
// unknown one, in a cluster of at least min_frontier_cells) is found by a Dijkstra wavefront
// over the inflated grid, which also yields the shortest path to it (navfn, move_base's
// default global planner, is that same Dijkstra; A* with an admissible heuristic returns the
// same path); a pure-pursuit follower drives the path under the same safety layer as the
// field (safety.h), fed with the scan and the grid's occupied cells nearby. A goal with no
// progress for progress_timeout_s is blacklisted, as explore_lite does. Not thread-safe.
#ifndef SAVIOUR_NAVIGATION_BENCH_FRONTIER_EXPLORER_H_
#define SAVIOUR_NAVIGATION_BENCH_FRONTIER_EXPLORER_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "saviour/navigation/safety.h"
#include "saviour/navigation/types.h"

namespace saviour::navigation {

struct OccupancyGridOptions {
  double cell_m = 0.1;
  Vec2 origin = Vec2::Zero();  // lower-left corner of the grid
  int width = 0, height = 0;   // cells; scan parts outside are ignored
  double inflation_m = 0.35;   // cells this close to an occupied one cannot be planned through
  double near_m = 0.7;  // cells this close cost near_cost more per step (keeps to the middle)
};

// Occupancy counts per cell: a return adds hit_weight, a beam crossing subtracts 1, clamped to
// [-limit, limit]; unknown until a beam has crossed or ended in the cell.
class OccupancyGrid {
 public:
  explicit OccupancyGrid(OccupancyGridOptions options);

  // One scan in the robot frame (x forward) from `pose` (map frame); non-finite or
  // non-positive ranges are skipped, ranges >= range_max mean no return (free up to it).
  void AddScan(const Pose2& pose, double angle_min, double angle_increment,
               const std::vector<float>& ranges, double range_max);

  bool Inside(int x, int y) const { return x >= 0 && y >= 0 && x < opt_.width && y < opt_.height; }
  int Index(int x, int y) const { return y * opt_.width + x; }
  bool CellOf(const Vec2& point, int* x, int* y) const;
  Vec2 Centre(int index) const;
  bool Known(int index) const { return known_[index] != 0; }
  bool Occupied(int index) const { return known_[index] && value_[index] > 0; }
  bool Free(int index) const { return known_[index] && value_[index] <= 0; }
  bool Blocked(int index) const { return blocked_[index] > 0; }  // within inflation of occupied
  bool Near(int index) const { return near_[index] > 0; }
  const OccupancyGridOptions& options() const { return opt_; }
  int width() const { return opt_.width; }
  int height() const { return opt_.height; }

 private:
  void Observe(int index, int delta);
  void Inflate(int index, int sign);

  OccupancyGridOptions opt_;
  std::vector<int8_t> value_;
  std::vector<uint8_t> known_;
  std::vector<uint16_t> blocked_, near_;
  std::vector<int> inflation_offsets_, near_offsets_;  // (dx, dy) pairs within the radii
};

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
  std::vector<float> cost_;  // Dijkstra's, kept between plans
  std::vector<int> parent_;
  std::vector<int> touched_;  // cells the last plan wrote
  double goal_cost_ = 0;      // path length to goal_ at the last replan
  int replans_ = 0;
};

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_BENCH_FRONTIER_EXPLORER_H_
