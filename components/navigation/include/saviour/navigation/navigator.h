// Navigator: one robot's navigation, from what it knows (pose, scan, map, teammates, victims,
// links, orders) to a velocity command, by the potential field (potential_field.h), under the
// safety layer (safety.h). Also the paper's rules around the field: a permanent repeller
// every 15 s, stop and stay at a victim; and beyond it: stuck detection with an escape, and
// the operator's orders (explore, goal, path, teleop with a dead-man timeout, stop/resume).
// Times are seconds on one clock (sim time in missions). Not thread-safe.
#ifndef SAVIOUR_NAVIGATION_NAVIGATOR_H_
#define SAVIOUR_NAVIGATION_NAVIGATOR_H_

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "saviour/navigation/coverage_grid.h"
#include "saviour/navigation/occupancy_grid.h"
#include "saviour/navigation/potential_field.h"
#include "saviour/navigation/safety.h"

namespace saviour::navigation {

// The modes of saviour_msgs/RobotStatus (same values).
enum class Mode : uint8_t {
  kIdle = 0,
  kExplore = 1,
  kGoal = 2,
  kPath = 3,
  kTeleop = 4,
  kStoppedAtVictim = 5,
  kEmergencyStop = 6,
  kStuck = 7,
};

struct Order {
  enum class Kind { kStop, kGoal, kPath, kTeleop, kMode, kResume };
  Kind kind = Kind::kStop;
  Vec2 goal = Vec2::Zero();
  std::vector<Vec2> path;
  Mode mode = Mode::kIdle;  // for kMode
};

// Force 4 planned on a fine grid: the nearest uncleared cell (CoverageGrid) and the path to it
// are found by Dijkstra on an occupancy grid of the robot's own scans, inflated by its size, so
// the path leads through doors the robot fits and around what it does not; the force points
// at the path lookahead_m ahead. Without a path the coverage grid's own breadth-first one is
// used. Targets without progress for progress_timeout_s are given up for good.
struct ExplorationPlanOptions {
  bool enabled = true;
  OccupancyGridOptions grid;     // cell, inflation and near radius; origin and size are set here
  double extent_m = 120.0;       // the grid's first side, centred on the first pose; it grows
  double grow_margin_m = 20.0;   // to keep this much room around the robot (past laser range)
  double replan_period_s = 1.0;  // and whenever the target is cleared
  double lookahead_m = 0.8;
  double near_cost = 3.0;  // extra cost per step next to obstacles: keeps to the middle
  double progress_timeout_s = 15.0;
  double blacklist_radius_m = 1.0;
  // While following such a path, walls and repellers together push at most this hard (|F|;
  // force 4 pulls with field.uncleared_gain): the path already keeps the robot clear of them
  // and the safety layer stops short of anything in the way, while the paper's full
  // repulsion (|F| 50 from each jamb of a 1.2 m door) holds the robot out of every door it
  // fits through. 0.4 measured best (docs/PERFORMANCE.md); infinite: the paper's field.
  double path_repulsion_max = 0.4;
  // Teammates share the work: a cell that a moving teammate (heard over the radio) is
  // closer to, straight-line, by more than this is left to it, unless nothing else is left
  // (a Voronoi split of the frontier, as in multi-robot exploration). 1e12: off.
  double teammate_margin_m = 1.0;
  // Target choice: path length plus this much per radian the target lies off the heading,
  // for a robot in a team; alone (NavigatorOptions::team_size 1), the solo cost instead.
  // Measured (docs/PERFORMANCE.md): a lone robot clears more at 0.5 (the office at 2 min: 82 %
  // at 0.5, 71 % at 2); in teams 2 is better by 3-5 points at 2 min (each keeps to its way).
  double turn_cost_m_per_rad = 2.0;
  double solo_turn_cost_m_per_rad = 0.5;
  // And this much more for a cell inside the map: an uncleared cell at its edge clears it and
  // shows new ground on the way, one inside clears only itself. 0: every uncleared cell alike.
  // 30, more than most paths: the edge first, then what the camera missed inside; with the
  // gain cost below it explores faster than the frontier baseline (docs/PERFORMANCE.md).
  double interior_cost_m = 30.0;
  // A cell is at the edge when at least this fraction of the grid cells within
  // frontier_radius_m (a square) is unknown: the unknown cells between diverging beams far
  // from the scanner, or behind a wall the target keeps its inflation distance from, are
  // fewer than that.
  double frontier_radius_m = 0.5;
  double frontier_unknown_fraction = 0.25;
  // And up to gain_cost_m more for a cell with little unknown within gain_radius_m (a square):
  // gain_cost_m times the known fraction there, so a frontier onto a large unseen area comes
  // before a pocket behind a box. 0: off (20 m within 3 m measured best, with the interior
  // cost at 30).
  double gain_radius_m = 3.0;
  double gain_cost_m = 20.0;
};

struct NavigatorOptions {
  PotentialFieldOptions field;
  SafetyOptions safety;
  CoverageOptions coverage;
  ExplorationPlanOptions exploration;
  Mode initial_mode = Mode::kExplore;
  // Robots in the team, this one included (the node's --team): 1 is alone, whether or not it
  // ever hears anyone; a team that cannot hear each other is still a team.
  int team_size = 1;
  double max_speed_mps = 0.6;
  double max_turn_rps = 1.5;
  double turn_gain = 2.0;             // rad/s per rad of heading error
  double force_for_full_speed = 0.4;  // |F| at which the robot drives at max_speed
  double min_force = 0.05;            // below it, the field gives no direction
  double repeller_period_s = 15.0;    // rule 6
  double goal_tolerance_m = 0.35;
  double waypoint_tolerance_m = 0.5;
  double victim_stop_distance_m = 1.0;  // rule 5: closer than this, stop and stay
  // How long it stays: 0 for good (the paper's rule), else this many seconds and then it
  // explores on, released from that victim as by an order (HandleOrder).
  double victim_stay_s = 0.0;
  double victim_min_confidence = 0.5;  // probable (>= 0.5) and definite victims attract
  // A victim cue (the detector's sighting too far off to report) attracts like a victim, and
  // in place of the uncleared floor, so the robot goes near enough for the detector to decide,
  // for this long after it was last seen; it never stops the robot. Cues within
  // victim_cue_known_m of a known victim do not attract: that one is found or being seen to.
  double victim_cue_timeout_s = 3.0;
  double victim_cue_known_m = 1.5;
  double teleop_timeout_s = 0.5;   // dead-man: no teleop message for this long, stop
  double stuck_window_s = 8.0;     // progress is judged over this window ...
  double stuck_distance_m = 0.25;  // ... and must exceed this
  double escape_duration_s = 3.0;
  int obstacle_sectors = 24;  // the live scan enters the field as one point per sector
  // Returns of the scans in the last scan_memory_s (map frame) join the live scan in the
  // field: the laser covers 180 degrees, so a wall the robot turns away from would otherwise
  // stop repelling the moment it leaves the view, and the robot turns back to it. 0: off.
  double scan_memory_s = 0;
  // When the safety layer cuts the field's speed below blocked_fraction, steer to the nearest
  // heading (in blocked_step_rad steps, up to 90 degrees either side) it lets the robot drive.
  bool blocked_steering = true;
  // A force more than this far behind the heading: keep turning the same way (no flip-flop).
  double turn_hysteresis_rad = 2.6;
  double blocked_fraction = 0.25;
  double blocked_step_rad = 0.17453292519943295;  // 10 degrees
  // Occupied cells of the exploration grid this close (in x and y) join the live scan in the
  // safety layer: something thin seen edge-on (a bare-line wall's end in a world without
  // wall_thickness_m) gives the laser few returns or none.
  // 0: the live scan only.
  double safety_memory_m = 1.2;
  // The safety layer takes a return for a wall only in or next to a cell of the grid occupied
  // for this many scans (1 s of the simulator's 10 Hz); anything else may move
  // (LimitSpeedAmongMoving): a teammate it cannot hear, closing in.
  int static_after_scans = 10;
  // The safety layer judges from where the robot is at Update's time: from the newest scan's
  // pose on, it drove on the commands Update gave since (the scan was on its way meanwhile).
  // A scan older than scan_timeout_s is none at all: the robot only turns on the spot.
  double scan_timeout_s = 0.5;
};

struct Victim {
  Vec2 position = Vec2::Zero();
  double confidence = 0;  // [0, 1]
};

struct NavigationOutput {
  double linear_mps = 0;
  double angular_rps = 0;
  Mode mode = Mode::kIdle;
  ForceBreakdown forces;
  bool safety_limited = false;  // the safety layer cut the forces' speed
  std::optional<Vec2> new_repeller;
};

class Navigator {
 public:
  explicit Navigator(NavigatorOptions options);

  void SetPose(const Pose2& pose, double time_s);
  // Laser scan in the robot frame (x forward) taken at `stamp_s` (the clock Update runs on):
  // angle_min, increment, ranges; `range_max` and beyond mean no return. NaN ranges are
  // skipped.
  void SetScan(double angle_min, double angle_increment, const std::vector<float>& ranges,
               double range_max, double stamp_s);
  void AddWalls(const std::vector<Segment2>& segments);
  void SetWalls(std::vector<Segment2> segments);  // a full map replaces what was added
  void SetTeammate(const std::string& id, const Vec2& position, bool stopped_at_victim);
  void SetVictim(const std::string& id, const Victim& victim);
  // A cue seen at `time_s` (the clock Update runs on); the newest replaces one within
  // victim_cue_known_m of it.
  void SetVictimCue(const Vec2& position, double time_s);
  void SetNeighbours(std::vector<Neighbour> neighbours);
  void HandleOrder(const Order& order);
  void SetTeleop(double linear_mps, double angular_rps, double time_s);

  // The command for now; the next Update takes it as driven from then on.
  NavigationOutput Update(double time_s);

  Mode mode() const { return mode_; }
  const std::vector<Vec2>& repellers() const { return repellers_; }
  const CoverageGrid& coverage() const { return coverage_; }
  const std::vector<Vec2>& path() const { return path_; }

 private:
  struct Command {
    double time_s, linear_mps, angular_rps;
  };
  NavigationOutput Decide(double time_s);
  // The robot's motion (in the frame it had then) from the newest scan's stamp to time_s,
  // driving the commands given meanwhile through the base's acceleration limits.
  Pose2 MotionSinceScan(double time_s) const;
  void SwitchTo(Mode mode);
  bool Autonomous() const;
  // Releases the victims within victim_stop_distance_m of the robot (released_victims_).
  void ReleaseVictimsHere();
  std::optional<Vec2> CurrentTarget();
  NavigationOutput FollowField(NavigationOutput output, double time_s);
  // Force 4's direction along the planned path (ExplorationPlanOptions); nullopt: no path.
  std::optional<Vec2> PlannedExploration(double time_s);
  // The direction along a path planned on the grid, through unknown cells too, towards
  // `target` (replanned every replan_period_s); nullopt: no path.
  std::optional<Vec2> PlannedTowards(const Vec2& target, double time_s);
  std::vector<Vec2> ObstaclePoints() const;  // live scan, map frame, one per sector
  // LimitSpeed over the safety points, and LimitSpeedAmongMoving over the returns that may
  // be moving.
  double SafeSpeed(double requested_mps, double angular_rps) const;
  // Probable or definite, no teammate already stopped at it, and not released (by an order
  // or after victim_stay_s).
  bool Attracts(const Victim& victim) const;

  NavigatorOptions options_;
  Mode mode_;
  Mode mode_before_stop_ = Mode::kIdle;       // what RESUME returns to
  Mode mode_before_escape_ = Mode::kExplore;  // what a finished escape returns to
  std::optional<Pose2> pose_;
  std::vector<Vec2> scan_points_;  // robot frame, valid returns only
  // Those of them where the grid knew no wall (static_after_scans): perhaps a teammate
  // closing in.
  std::vector<Vec2> moving_points_;
  double scan_stamp_s_ = -1e18;             // no scan yet: as old as can be
  std::vector<Vec2> moving_safety_points_;  // moving_points_ as seen from the robot now
  std::deque<Command> commands_;            // those given within scan_timeout_s
  bool scan_fresh_ = false;                 // this update's scan is within scan_timeout_s
  double scan_age_s_ = 0;                   // this update's
  std::vector<Vec2> safety_points_;  // what the safety layer sees: the scan and the grid nearby
  std::vector<std::pair<double, std::vector<Vec2>>> scan_memory_;  // (time, map-frame returns)
  double last_pose_time_ = 0;
  std::vector<Segment2> walls_;
  std::map<std::string, std::pair<Vec2, bool>> teammates_;
  std::map<std::string, Victim> victims_;
  // Victims this robot stopped at and was then ordered on from (HandleOrder) or left after
  // victim_stay_s: they, and reports within 1.5 victim_stop_distance_m of them, neither stop
  // nor attract it again.
  std::vector<Vec2> released_victims_;
  double stopped_at_victim_s_ = 0;  // when rule 5 last stopped it
  struct VictimCue {
    Vec2 position;
    double time_s;
  };
  std::vector<VictimCue> victim_cues_;
  std::vector<Neighbour> neighbours_;
  std::vector<Vec2> repellers_;
  CoverageGrid coverage_;
  std::optional<OccupancyGrid> grid_;  // made at the first scan with a pose
  PlannerScratch planner_scratch_;
  std::vector<Vec2> explore_path_;
  std::optional<Vec2> explore_target_;
  double explore_planned_s_ = -1e9, explore_progress_s_ = 0, explore_length_m_ = 0;
  std::vector<Vec2> explore_blacklist_;
  // Set once the field stalls on the way to the current goal or waypoint: from then on the
  // goal attracts along a planned path (PlannedTowards), not in a straight line.
  bool goal_planned_ = false;
  std::vector<Vec2> goal_path_;
  Vec2 goal_path_target_ = Vec2::Zero();  // what goal_path_ leads to: a new waypoint replans
  double goal_planned_s_ = -1e9;
  std::optional<Vec2> goal_;
  std::vector<Vec2> path_;
  size_t next_waypoint_ = 0;
  double teleop_linear_ = 0, teleop_angular_ = 0, teleop_time_ = -1e9;
  double last_repeller_time_ = -1;
  std::vector<std::pair<double, Vec2>> progress_;  // recent (time, position)
  double escape_until_ = -1;
  double escape_turn_ = 0;
  int last_turn_sign_ = 0;
};

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_NAVIGATOR_H_
