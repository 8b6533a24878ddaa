// One exploration run in-process, for the benchmark: the simulator library steps the world;
// every robot has its own SLAM (components/slam, on its own scans and odometry, started at the
// true start pose as the node's --initial-pose does) or the ground-truth pose (a labelled
// second variant), and its own explorer: the potential-field Navigator or the frontier
// baseline. Commands are computed at the scan rate (10 Hz, as the node's timer). Robots do not
// hear each other (as in today's missions: no routing yet); they see each other in the laser.
// Deterministic: a pure function of the world, the options and the seed.
#ifndef SAVIOUR_NAVIGATION_BENCH_EXPLORATION_RUN_H_
#define SAVIOUR_NAVIGATION_BENCH_EXPLORATION_RUN_H_

#include <optional>
#include <string>
#include <vector>

#include "frontier_explorer.h"
#include "saviour/dds/status.h"
#include "saviour/navigation/navigator.h"
#include "saviour/simulator/world.h"
#include "saviour/slam/segment_slam.h"

namespace saviour::navigation {

enum class Explorer { kField, kFrontier };
enum class PoseSource { kSlam, kTruth };

struct ExplorationOptions {
  Explorer explorer = Explorer::kField;
  PoseSource pose = PoseSource::kSlam;
  int robots = 1;
  uint64_t seed = 1;
  double duration_s = 600;
  std::vector<double> sample_times_s = {60, 120, 300, 600};
  NavigatorOptions navigator;
  slam::SegmentSlamOptions slam = slam::CreateSegmentSlamOptions();  // with PoseSource::kSlam
  // Set: the field's robots are ordered to this goal (GOAL order) instead of exploring, and
  // the run ends when robot 1 is within goal_tolerance_m of it (truth).
  std::optional<Vec2> goal;
  double goal_tolerance_m = 0.5;
  double trace_period_s = 0;  // > 0: every robot's true pose (and field mode) to stderr
  // As routing delivers RobotStatus in a mission: every second each field hears its
  // teammates' estimated positions (robot repulsion, shared exploration).
  bool hear_teammates = true;
  // How long after its scan a command reaches the base. 0: at once, as nothing real does; in
  // real processes the newest scan is 0-0.1 s old when the 10 Hz control step runs, plus the
  // transport both ways (NavigationNodeCounters::max_scan_age_s measures it).
  double command_latency_s = 0;
  FrontierExplorerOptions frontier;  // grid bounds are filled in from the world
};

struct ExplorationSample {
  double time_s = 0;
  double explored_m2 = 0;  // swept by a laser beam (Simulation::explored_area_m2)
  double searched_m2 = 0;  // also in a camera's view within reach (searched_area_m2)
  int collisions = 0;      // summed over robots, so far
};

struct ExplorationResult {
  std::vector<ExplorationSample> samples;
  double free_area_m2 = 0;  // simulator::ExplorableArea
  int collisions = 0;
  double goal_reached_s = -1;     // with a goal: when robot 1 got there; -1: never
  double max_pose_error_m = 0;    // SLAM estimate vs truth, worst over robots and scans
  double final_pose_error_m = 0;  // worst over robots at the end
  double wall_s = 0;              // wall-clock time of the run
  // One line per contact: sim time, robot, true pose, the command it was driving.
  std::vector<std::string> collision_events;
};

Result<ExplorationResult> RunExploration(simulator::World world, const ExplorationOptions& options);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_BENCH_EXPLORATION_RUN_H_
