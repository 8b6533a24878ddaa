#include "exploration_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>

#include "saviour/simulator/explorable_area.h"
#include "saviour/simulator/simulation.h"
#include "saviour/slam/segment_slam.h"

namespace saviour::navigation {
namespace {

std::vector<Segment2> AliveSegments(const slam::SegmentMap& map) {
  std::vector<Segment2> segments;
  for (const slam::MapSegment& m : map.segments()) {
    if (m.alive) segments.push_back({m.segment.start, m.segment.end});
  }
  return segments;
}

// Every robot's estimator and explorer, driven from the simulator's callbacks.
class Team : public simulator::SimulationListener {
 public:
  Team(const simulator::Simulation& sim, const ExplorationOptions& options)
      : sim_(sim),
        hear_teammates_(options.hear_teammates),
        command_latency_s_(options.command_latency_s) {
    const int n = sim.robot_count();
    commands_.resize(n);
    command_counts_.resize(n, 0);
    for (int k = 0; k < n; ++k) {
      Robot robot;
      const simulator::Pose2& start = sim.start_pose(k);
      robot.map_from_odom = slam::Pose2(start.x_m, start.y_m, start.yaw_rad);
      if (options.pose == PoseSource::kSlam) {
        robot.slam = std::make_unique<slam::SegmentSlam>(options.slam);
      }
      if (options.explorer == Explorer::kField) {
        NavigatorOptions navigator = options.navigator;
        navigator.team_size = n;
        robot.navigator = std::make_unique<Navigator>(navigator);
        if (options.goal) {
          Order order;
          order.kind = Order::Kind::kGoal;
          order.goal = *options.goal;
          robot.navigator->HandleOrder(order);
        }
      } else {
        robot.frontier = std::make_unique<FrontierExplorer>(options.frontier);
      }
      robots_.push_back(std::move(robot));
    }
  }

  void OnScan(int k, int64_t stamp_ns, const std::vector<float>& ranges) override {
    Robot& robot = robots_[k];
    const double t = static_cast<double>(stamp_ns) * 1e-9;
    const simulator::Laser& laser = sim_.laser();
    const double angle_min = laser.angle_min_rad(), increment = laser.angle_increment_rad();
    const double range_max = laser.options().range_max_m;
    const simulator::Pose2& truth = sim_.truth(k).pose;
    Pose2 pose;
    std::optional<slam::ScanResult> slam_result;
    if (robot.slam) {
      slam::LaserScan scan;
      scan.angle_min_rad = angle_min;
      scan.angle_increment_rad = increment;
      scan.max_range_m = range_max;
      scan.ranges_m = ranges;
      const simulator::Pose2& odom = sim_.odometry(k).pose();
      slam_result = robot.slam->AddScan(
          scan, robot.map_from_odom * slam::Pose2(odom.x_m, odom.y_m, odom.yaw_rad), t);
      pose.position = slam_result->pose.translation();
      pose.yaw = slam_result->pose.theta;
      const double error = (pose.position - truth.position()).norm();
      max_pose_error_ = std::max(max_pose_error_, error);
      robot.pose_error = error;
    } else {
      pose.position = truth.position();
      pose.yaw = truth.yaw_rad;
    }
    if (robot.navigator) {
      Navigator& navigator = *robot.navigator;
      if (slam_result) {
        // As the SLAM node sends them: novel segments with every scan, the whole fused map
        // after a loop closure and every 5 s when a keyframe changed it (segment_map).
        if (slam_result->keyframe) robot.map_changed = true;
        if (slam_result->loop_closed || (robot.map_changed && t - robot.last_map_s >= 5.0)) {
          navigator.SetWalls(AliveSegments(robot.slam->map()));
          robot.map_changed = false;
          robot.last_map_s = t;
        } else if (!slam_result->novel_segments.empty()) {
          std::vector<Segment2> added;
          for (const slam::Segment& s : slam_result->novel_segments) {
            added.push_back({s.start, s.end});
          }
          navigator.AddWalls(added);
        }
      }
      robot.estimate = pose.position;
      if (hear_teammates_ && t - robot.last_heard_s >= 1.0) {
        robot.last_heard_s = t;
        for (size_t other = 0; other < robots_.size(); ++other) {
          if (static_cast<int>(other) == k || !robots_[other].estimate) continue;
          navigator.SetTeammate(sim_.robot_id(static_cast<int>(other)), *robots_[other].estimate,
                                false);
        }
      }
      navigator.SetPose(pose, t);
      navigator.SetScan(angle_min, increment, ranges, range_max, t);
      // Its command reaches the base command_latency_s later: as if computed then.
      const NavigationOutput out = navigator.Update(t + command_latency_s_);
      commands_[k] = {out.linear_mps, out.angular_rps};
      ++command_counts_[k];
      robot.mode = static_cast<int>(out.mode);
      robot.forces = out.forces;
    } else {
      const FrontierCommand out =
          robot.frontier->Update(pose, angle_min, increment, ranges, range_max, t);
      commands_[k] = {out.linear_mps, out.angular_rps};
      ++command_counts_[k];
    }
  }

  const std::vector<simulator::VelocityCommand>& commands() const { return commands_; }
  // How many commands robot k has computed so far (one per scan).
  uint64_t command_count(int k) const { return command_counts_[k]; }
  int mode(int k) const { return robots_[k].mode; }
  const ForceBreakdown& forces(int k) const { return robots_[k].forces; }
  double max_pose_error() const { return max_pose_error_; }
  double pose_error(int k) const { return robots_[k].pose_error; }
  double final_pose_error() const {
    double worst = 0;
    for (const Robot& robot : robots_) worst = std::max(worst, robot.pose_error);
    return worst;
  }

 private:
  struct Robot {
    slam::Pose2 map_from_odom;
    std::unique_ptr<slam::SegmentSlam> slam;
    std::unique_ptr<Navigator> navigator;
    std::unique_ptr<FrontierExplorer> frontier;
    double pose_error = 0;
    std::optional<Vec2> estimate;  // the last pose estimate's position
    double last_heard_s = -1e9;    // when it last heard its teammates
    int mode = -1;                 // the field's last Mode
    bool map_changed = false;
    double last_map_s = -1e9;
    ForceBreakdown forces;
  };
  const simulator::Simulation& sim_;
  bool hear_teammates_;
  double command_latency_s_;
  std::vector<Robot> robots_;
  std::vector<simulator::VelocityCommand> commands_;
  std::vector<uint64_t> command_counts_;
  double max_pose_error_ = 0;
};

}  // namespace

Result<ExplorationResult> RunExploration(simulator::World world,
                                         const ExplorationOptions& options) {
  if (options.robots < 1) return Status::Error("robots must be at least 1");
  if (options.goal && options.explorer != Explorer::kField) {
    return Status::Error("a goal is for the field's GOAL order only");
  }
  if (!(options.duration_s > 0) || !std::isfinite(options.duration_s)) {
    return Status::Error("duration must be a positive number of seconds");
  }
  if (!(options.command_latency_s >= 0) || !(options.command_latency_s < 1)) {
    return Status::Error("command latency must be in [0, 1) s");
  }
  simulator::SimulationOptions sim_options;
  sim_options.robots = options.robots;
  sim_options.seed = options.seed;
  sim_options.camera_enabled = false;  // the field's coverage uses the laser within the FOV
  sim_options.radio_enabled = false;
  ExplorationResult result;
  result.free_area_m2 =
      simulator::ExplorableArea(world, sim_options.coverage_cell_m, sim_options.laser.range_max_m);

  ExplorationOptions run = options;
  simulator::Vec2 lo, hi;
  world.Bounds(&lo, &hi);
  const double margin = 5.0;  // room for a drifting estimate
  OccupancyGridOptions& grid = run.frontier.grid;
  grid.origin = Vec2(lo.x() - margin, lo.y() - margin);
  grid.width = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin) / grid.cell_m));
  grid.height = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin) / grid.cell_m));

  auto created = simulator::Simulation::Create(std::move(world), sim_options);
  if (!created.ok()) return created.status();
  simulator::Simulation& sim = *created.value();
  Team team(sim, run);
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<double> due = run.sample_times_s;
  std::sort(due.begin(), due.end());
  size_t next = 0;
  std::vector<uint32_t> seen_collisions(static_cast<size_t>(sim.robot_count()), 0);
  // Commands on their way to each base: when they arrive, and what they say.
  std::vector<std::deque<std::pair<double, simulator::VelocityCommand>>> in_flight(
      static_cast<size_t>(sim.robot_count()));
  std::vector<uint64_t> sent(static_cast<size_t>(sim.robot_count()), 0);
  const int64_t end_ns = static_cast<int64_t>(std::llround(run.duration_s * 1e9));
  while (sim.time_ns() < end_ns) {
    sim.Step(&team);
    const double t = static_cast<double>(sim.time_ns()) * 1e-9;
    for (int k = 0; k < sim.robot_count(); ++k) {
      const simulator::DriveState& drive = sim.truth(k);
      if (drive.collisions > seen_collisions[k]) {
        seen_collisions[k] = drive.collisions;
        char line[160];
        std::snprintf(line, sizeof(line), "t=%.2f s %s at (%.2f, %.2f, %.2f rad) cmd (%.2f, %.2f)",
                      t, sim.robot_id(k).c_str(), drive.pose.x_m, drive.pose.y_m,
                      drive.pose.yaw_rad, team.commands()[k].linear_mps,
                      team.commands()[k].angular_radps);
        result.collision_events.push_back(line);
      }
      if (team.command_count(k) != sent[k]) {
        sent[k] = team.command_count(k);
        in_flight[k].emplace_back(t + run.command_latency_s, team.commands()[k]);
      }
      while (!in_flight[k].empty() && in_flight[k].front().first <= t + 1e-9) {
        sim.SetCommand(k, in_flight[k].front().second);
        in_flight[k].pop_front();
      }
    }
    if (run.goal && result.goal_reached_s < 0 &&
        (sim.truth(0).pose.position() - *run.goal).norm() < run.goal_tolerance_m) {
      result.goal_reached_s = t;
      break;
    }
    if (run.trace_period_s > 0 && sim.time_ns() % static_cast<int64_t>(run.trace_period_s * 1e9) <
                                      sim_options.step_s * 1e9 - 1) {
      for (int k = 0; k < sim.robot_count(); ++k) {
        const simulator::Pose2& p = sim.truth(k).pose;
        const ForceBreakdown& f = team.forces(k);
        std::fprintf(stderr,
                     "t=%.1f %s (%.2f, %.2f, %.2f) mode %d cmd (%.2f, %.2f) walls (%.2f, %.2f) "
                     "uncleared (%.2f, %.2f) repellers (%.2f, %.2f) goal (%.2f, %.2f) "
                     "pose_error %.2f\n",
                     t, sim.robot_id(k).c_str(), p.x_m, p.y_m, p.yaw_rad, team.mode(k),
                     team.commands()[k].linear_mps, team.commands()[k].angular_radps, f.walls.x(),
                     f.walls.y(), f.uncleared.x(), f.uncleared.y(), f.repellers.x(),
                     f.repellers.y(), f.goal.x(), f.goal.y(), team.pose_error(k));
      }
    }
    while (next < due.size() && t >= due[next] - 1e-9) {
      ExplorationSample sample;
      sample.time_s = due[next];
      sample.explored_m2 = sim.explored_area_m2();
      sample.searched_m2 = sim.searched_area_m2();
      for (int k = 0; k < sim.robot_count(); ++k) {
        sample.collisions += static_cast<int>(sim.truth(k).collisions);
      }
      result.samples.push_back(sample);
      ++next;
    }
  }
  for (int k = 0; k < sim.robot_count(); ++k) {
    result.collisions += static_cast<int>(sim.truth(k).collisions);
  }
  result.max_pose_error_m = team.max_pose_error();
  result.final_pose_error_m = team.final_pose_error();
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace saviour::navigation
