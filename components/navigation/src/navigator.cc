#include "saviour/navigation/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saviour::navigation {

Navigator::Navigator(NavigatorOptions options)
    : options_(options), mode_(options.initial_mode), coverage_(options.coverage) {}

void Navigator::SetPose(const Pose2& pose, double time_s) {
  pose_ = pose;
  last_pose_time_ = time_s;
  progress_.emplace_back(time_s, pose.position);
  while (progress_.size() > 2 && progress_[1].first <= time_s - options_.stuck_window_s) {
    progress_.erase(progress_.begin());
  }
}

void Navigator::SetScan(double angle_min, double angle_increment, const std::vector<float>& ranges,
                        double range_max, double stamp_s) {
  scan_points_.clear();
  moving_points_.clear();
  scan_stamp_s_ = stamp_s;
  std::vector<Beam> beams;
  beams.reserve(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) {
    const double range = ranges[i];
    if (!std::isfinite(range) || range <= 0) continue;
    const double angle = angle_min + angle_increment * static_cast<double>(i);
    const bool hit = range < range_max * 0.999;
    if (hit) scan_points_.emplace_back(range * std::cos(angle), range * std::sin(angle));
    if (pose_) beams.push_back({pose_->yaw + angle, std::min(range, range_max), hit});
  }
  if (pose_) coverage_.AddScan(*pose_, beams);
  if (pose_ && options_.exploration.enabled) {
    if (!grid_) {
      OccupancyGridOptions grid = options_.exploration.grid;
      const double half = options_.exploration.extent_m / 2;
      grid.origin = pose_->position - Vec2(half, half);
      grid.width = grid.height = static_cast<int>(std::ceil(2 * half / grid.cell_m));
      grid_.emplace(grid);
    }
    // A building larger than the first extent: grow by twice the margin, so growing is rare.
    const Vec2 room = Vec2::Constant(options_.exploration.grow_margin_m);
    int x, y;
    if (!grid_->CellOf(pose_->position - room, &x, &y) ||
        !grid_->CellOf(pose_->position + room, &x, &y)) {
      grid_->GrowToCover(pose_->position - 2 * room, pose_->position + 2 * room);
    }
    // Before this scan enters the grid: which returns stand where no wall was known.
    for (const Vec2& p : scan_points_) {
      if (!grid_->OccupiedNear(pose_->Apply(p), options_.static_after_scans)) {
        moving_points_.push_back(p);
      }
    }
    grid_->AddScan(*pose_, angle_min, angle_increment, ranges, range_max);
  }
  if (options_.scan_memory_s > 0 && pose_) {
    std::vector<Vec2> world;
    world.reserve(scan_points_.size());
    for (const Vec2& p : scan_points_) world.push_back(pose_->Apply(p));
    scan_memory_.emplace_back(last_pose_time_, std::move(world));
    while (!scan_memory_.empty() &&
           (scan_memory_.front().first < last_pose_time_ - options_.scan_memory_s ||
            scan_memory_.front().first > last_pose_time_)) {
      scan_memory_.erase(scan_memory_.begin());
    }
  }
}

void Navigator::AddWalls(const std::vector<Segment2>& segments) {
  walls_.insert(walls_.end(), segments.begin(), segments.end());
}

void Navigator::SetWalls(std::vector<Segment2> segments) { walls_ = std::move(segments); }

void Navigator::SetTeammate(const std::string& id, const Vec2& position, bool stopped_at_victim) {
  teammates_[id] = {position, stopped_at_victim};
}

void Navigator::SetVictim(const std::string& id, const Victim& victim) { victims_[id] = victim; }

void Navigator::SetVictimCue(const Vec2& position, double time_s) {
  victim_cues_.erase(std::remove_if(victim_cues_.begin(), victim_cues_.end(),
                                    [&](const VictimCue& cue) {
                                      return (cue.position - position).norm() <
                                             options_.victim_cue_known_m;
                                    }),
                     victim_cues_.end());
  victim_cues_.push_back({position, time_s});
}

void Navigator::SetNeighbours(std::vector<Neighbour> neighbours) {
  neighbours_ = std::move(neighbours);
}

void Navigator::SetTeleop(double linear_mps, double angular_rps, double time_s) {
  teleop_linear_ = linear_mps;
  teleop_angular_ = angular_rps;
  teleop_time_ = time_s;
}

void Navigator::SwitchTo(Mode mode) {
  if (mode == Mode::kEmergencyStop && mode_ != Mode::kEmergencyStop) mode_before_stop_ = mode_;
  mode_ = mode;
  progress_.clear();  // a new task gets a fresh stuck window
  goal_planned_ = false;
}

void Navigator::HandleOrder(const Order& order) {
  // Ordered on from a victim (anything but an emergency stop and its resume): the operator
  // has seen to it, or explore would stop the robot there again at once.
  if (mode_ == Mode::kStoppedAtVictim && order.kind != Order::Kind::kStop &&
      order.kind != Order::Kind::kResume) {
    ReleaseVictimsHere();
  }
  switch (order.kind) {
    case Order::Kind::kStop:
      SwitchTo(Mode::kEmergencyStop);
      break;
    case Order::Kind::kResume:
      if (mode_ == Mode::kEmergencyStop) SwitchTo(mode_before_stop_);
      break;
    case Order::Kind::kGoal:
      goal_ = order.goal;
      SwitchTo(Mode::kGoal);
      break;
    case Order::Kind::kPath:
      path_ = order.path;
      next_waypoint_ = 0;
      SwitchTo(path_.empty() ? Mode::kIdle : Mode::kPath);
      break;
    case Order::Kind::kTeleop:
      SwitchTo(Mode::kTeleop);
      break;
    case Order::Kind::kMode:
      SwitchTo(order.mode);
      break;
  }
}

void Navigator::ReleaseVictimsHere() {
  if (!pose_) return;
  for (const auto& [id, victim] : victims_) {
    if ((victim.position - pose_->position).norm() < options_.victim_stop_distance_m) {
      released_victims_.push_back(victim.position);
    }
  }
}

bool Navigator::Autonomous() const {
  return mode_ == Mode::kExplore || mode_ == Mode::kGoal || mode_ == Mode::kPath ||
         mode_ == Mode::kStuck;
}

std::optional<Vec2> Navigator::CurrentTarget() {
  const Vec2& here = pose_->position;
  if (mode_ == Mode::kGoal && goal_) {
    if ((*goal_ - here).norm() < options_.goal_tolerance_m) {
      SwitchTo(Mode::kIdle);
      return std::nullopt;
    }
    return goal_;
  }
  if (mode_ == Mode::kPath) {
    while (next_waypoint_ < path_.size()) {
      const bool last = next_waypoint_ + 1 == path_.size();
      const double tolerance = last ? options_.goal_tolerance_m : options_.waypoint_tolerance_m;
      if ((path_[next_waypoint_] - here).norm() >= tolerance) return path_[next_waypoint_];
      ++next_waypoint_;
    }
    SwitchTo(Mode::kIdle);
  }
  return std::nullopt;
}

bool Navigator::Attracts(const Victim& victim) const {
  if (victim.confidence < options_.victim_min_confidence) return false;
  for (const Vec2& released : released_victims_) {
    if ((released - victim.position).norm() < 1.5 * options_.victim_stop_distance_m) return false;
  }
  for (const auto& [id, teammate] : teammates_) {
    const auto& [position, stopped_at_victim] = teammate;
    if (stopped_at_victim &&
        (position - victim.position).norm() < 1.5 * options_.victim_stop_distance_m) {
      return false;
    }
  }
  return true;
}

std::vector<Vec2> Navigator::ObstaclePoints() const {
  // The nearest return per angular sector, so a wall counts about as often as its extent and
  // not as often as the beams that hit it.
  const int sectors = options_.obstacle_sectors;
  std::vector<double> nearest(sectors, std::numeric_limits<double>::infinity());
  std::vector<Vec2> chosen(sectors);
  std::vector<Vec2> candidates = scan_points_;
  if (options_.scan_memory_s > 0) {
    const double c = std::cos(pose_->yaw), s = std::sin(pose_->yaw);
    for (const auto& [time, world] : scan_memory_) {
      for (const Vec2& w : world) {
        const Vec2 d = w - pose_->position;
        candidates.emplace_back(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      }
    }
  }
  for (const Vec2& point : candidates) {
    const double angle = std::atan2(point.y(), point.x());
    const int sector =
        std::clamp(static_cast<int>((angle + M_PI) / (2 * M_PI) * sectors), 0, sectors - 1);
    const double distance = point.norm();
    if (distance < nearest[sector]) {
      nearest[sector] = distance;
      chosen[sector] = point;
    }
  }
  std::vector<Vec2> points;
  for (int i = 0; i < sectors; ++i) {
    if (std::isfinite(nearest[i])) points.push_back(pose_->Apply(chosen[i]));
  }
  return points;
}

NavigationOutput Navigator::Update(double time_s) {
  NavigationOutput output = Decide(time_s);
  while (commands_.size() > 1 && commands_[1].time_s <= time_s - options_.scan_timeout_s) {
    commands_.pop_front();
  }
  commands_.push_back({time_s, output.linear_mps, output.angular_rps});
  return output;
}

Pose2 Navigator::MotionSinceScan(double time_s) const {
  constexpr double kStep = 0.01;  // s
  Pose2 moved;
  if (commands_.empty()) return moved;
  // The base is driven from the oldest command kept, taken as reached (it had been given it
  // for a while), towards each next one at its acceleration limits.
  const double from = std::max(commands_.front().time_s, time_s - 2 * options_.scan_timeout_s);
  size_t next = 0;  // the first command given after t
  while (next < commands_.size() && commands_[next].time_s <= from + 1e-9) ++next;
  if (next == 0) return moved;
  double linear = commands_[next - 1].linear_mps, angular = commands_[next - 1].angular_rps;
  const SafetyOptions& base = options_.safety;
  for (double t = from; t < time_s - 1e-9; t += kStep) {
    while (next < commands_.size() && commands_[next].time_s <= t + 1e-9) ++next;
    const Command& command = commands_[next - 1];
    const double dt = std::min(kStep, time_s - t);
    const double dv = base.deceleration_mps2 * dt, dw = base.angular_acceleration_rps2 * dt;
    linear += std::clamp(command.linear_mps - linear, -dv, dv);
    angular += std::clamp(command.angular_rps - angular, -dw, dw);
    if (t + 1e-9 < scan_stamp_s_) continue;  // before the scan: the scan shows where that led
    moved.position += linear * dt * moved.Heading();
    moved.yaw += angular * dt;
  }
  return moved;
}

NavigationOutput Navigator::Decide(double time_s) {
  NavigationOutput output;
  if (!pose_) {
    output.mode = mode_;
    return output;
  }
  const Vec2& here = pose_->position;
  scan_age_s_ = time_s - scan_stamp_s_;
  scan_fresh_ = scan_age_s_ <= options_.scan_timeout_s;
  safety_points_ = scan_points_;
  if (grid_ && options_.safety_memory_m > 0) {
    grid_->AppendOccupiedNear(*pose_, options_.safety_memory_m, &safety_points_);
  }
  // The scan (and the pose it came with) show the world from where the robot was when the
  // scan was taken; since then it has driven on the commands given meanwhile. The safety
  // layer judges from where that leaves it.
  moving_safety_points_ = moving_points_;
  const Pose2 moved = MotionSinceScan(time_s);
  for (std::vector<Vec2>* points : {&safety_points_, &moving_safety_points_}) {
    for (Vec2& p : *points) p = moved.ApplyInverse(p);
  }
  // Rule 5: close enough to a victim, stop and stay.
  if (mode_ == Mode::kExplore) {
    for (const auto& [id, victim] : victims_) {
      if (Attracts(victim) && (victim.position - here).norm() < options_.victim_stop_distance_m) {
        SwitchTo(Mode::kStoppedAtVictim);
        stopped_at_victim_s_ = time_s;
        break;
      }
    }
  } else if (mode_ == Mode::kStoppedAtVictim && options_.victim_stay_s > 0 &&
             time_s - stopped_at_victim_s_ >= options_.victim_stay_s) {
    ReleaseVictimsHere();
    SwitchTo(Mode::kExplore);
  }
  if (Autonomous()) {
    // Rule 6: every repeller_period_s the current position becomes a permanent repeller.
    if (last_repeller_time_ < 0) last_repeller_time_ = time_s;
    if (time_s - last_repeller_time_ >= options_.repeller_period_s) {
      repellers_.push_back(here);
      output.new_repeller = here;
      last_repeller_time_ = time_s;
    }
    // No progress over the window: drop a repeller. The first time on the way to a goal or
    // waypoint, plan the rest of the way on the grid: the straight attraction led into this
    // pocket and would lead back into it. Otherwise turn towards the most open side a while.
    const bool stalled =
        mode_ != Mode::kStuck && progress_.size() >= 2 &&
        progress_.back().first - progress_.front().first >= options_.stuck_window_s &&
        (progress_.back().second - progress_.front().second).norm() < options_.stuck_distance_m;
    if (stalled) {
      repellers_.push_back(here);
      output.new_repeller = here;
    }
    if (stalled && (mode_ == Mode::kGoal || mode_ == Mode::kPath) && grid_ && !goal_planned_) {
      goal_planned_ = true;
      goal_planned_s_ = -1e9;
      progress_.clear();
    } else if (stalled) {
      double best_free = -1;
      for (const Vec2& point : scan_points_) {
        if (point.norm() > best_free) {
          best_free = point.norm();
          escape_turn_ = WrapAngle(pose_->yaw + std::atan2(point.y(), point.x()));
        }
      }
      if (best_free < 0) escape_turn_ = WrapAngle(pose_->yaw + M_PI);
      mode_before_escape_ = mode_;
      escape_until_ = time_s + options_.escape_duration_s;
      mode_ = Mode::kStuck;
      progress_.clear();
    }
    if (mode_ == Mode::kStuck && time_s >= escape_until_) {
      mode_ = mode_before_escape_;
      progress_.clear();
    }
  }
  output.mode = mode_;
  switch (mode_) {
    case Mode::kTeleop: {
      if (time_s - teleop_time_ <= options_.teleop_timeout_s) {
        output.linear_mps = scan_fresh_ ? SafeSpeed(teleop_linear_, teleop_angular_) : 0;
        output.safety_limited = output.linear_mps != teleop_linear_;
        output.angular_rps = teleop_angular_;
      }
      return output;
    }
    case Mode::kExplore:
    case Mode::kGoal:
    case Mode::kPath:
    case Mode::kStuck:
      return FollowField(output, time_s);
    default:
      return output;  // idle, stopped: no motion
  }
}

std::optional<Vec2> Navigator::PlannedExploration(double time_s) {
  const ExplorationPlanOptions& plan = options_.exploration;
  if (!plan.enabled || !grid_) return std::nullopt;
  const Vec2 here = pose_->position;
  const bool cleared = explore_target_ && !coverage_.Uncleared(*explore_target_);
  if (time_s - explore_planned_s_ >= plan.replan_period_s || cleared || !explore_target_) {
    explore_planned_s_ = time_s;
    auto wanted = [&](int cell) {
      const Vec2 centre = grid_->Centre(cell);
      if (grid_->Blocked(cell) || !coverage_.Uncleared(centre) ||
          (centre - here).norm() < options_.coverage.min_target_distance_m) {
        return false;
      }
      for (const Vec2& given_up : explore_blacklist_) {
        if ((given_up - centre).norm() < plan.blacklist_radius_m) return false;
      }
      return true;
    };
    constexpr double kNotATarget = std::numeric_limits<double>::infinity();
    // A target off the robot's heading costs the turn to it: without that the nearest cell
    // flips from one side to the other as the camera clears them, and the robot zigzags.
    const double turn_cost_m_per_rad =
        options_.team_size > 1 ? plan.turn_cost_m_per_rad : plan.solo_turn_cost_m_per_rad;
    auto turn_cost = [&](const Vec2& centre) {
      const Vec2 d = centre - here;
      return turn_cost_m_per_rad * std::abs(WrapAngle(std::atan2(d.y(), d.x()) - pose_->yaw));
    };
    auto any = [&](int cell) {
      if (!wanted(cell)) return kNotATarget;
      const double interior =
          plan.interior_cost_m > 0 &&
                  !grid_->UnknownNear(cell, plan.frontier_radius_m, plan.frontier_unknown_fraction)
              ? plan.interior_cost_m
              : 0.0;
      const double gain =
          plan.gain_radius_m > 0 && plan.gain_cost_m > 0
              ? plan.gain_cost_m * (1.0 - grid_->UnknownFraction(cell, plan.gain_radius_m))
              : 0.0;
      return turn_cost(grid_->Centre(cell)) + interior + gain;
    };
    auto mine = [&](int cell) {
      const double cost = any(cell);
      if (cost == kNotATarget) return cost;
      const Vec2 centre = grid_->Centre(cell);
      const double own = (centre - here).norm() - plan.teammate_margin_m;
      for (const auto& [id, teammate] : teammates_) {
        const auto& [position, stopped_at_victim] = teammate;
        if (!stopped_at_victim && (centre - position).norm() < own) return kNotATarget;
      }
      return cost;
    };
    double length = 0;
    int target = PlanToCheapest(*grid_, here, mine, plan.near_cost, &planner_scratch_,
                                &explore_path_, &length);
    if (target < 0 && !teammates_.empty()) {
      target = PlanToCheapest(*grid_, here, any, plan.near_cost, &planner_scratch_, &explore_path_,
                              &length);
    }
    if (target < 0) {
      explore_target_.reset();
      explore_path_.clear();
    } else {
      const Vec2 centre = grid_->Centre(target);
      // A new target, or the same one come 0.2 m closer along the path, is progress.
      if (!explore_target_ || (*explore_target_ - centre).norm() > plan.blacklist_radius_m ||
          length < explore_length_m_ - 0.2) {
        explore_progress_s_ = time_s;
        explore_length_m_ = length;
      }
      explore_target_ = centre;
    }
  }
  if (explore_target_ && time_s - explore_progress_s_ > plan.progress_timeout_s) {
    explore_blacklist_.push_back(*explore_target_);
    explore_target_.reset();
    explore_path_.clear();
    explore_planned_s_ = -1e9;  // plan anew next update
  }
  if (!explore_target_ || explore_path_.empty()) return std::nullopt;
  const Vec2 towards = LookaheadPoint(explore_path_, here, plan.lookahead_m) - here;
  if (towards.norm() < 1e-6) return std::nullopt;
  return Vec2(towards.normalized());
}

std::optional<Vec2> Navigator::PlannedTowards(const Vec2& target, double time_s) {
  const ExplorationPlanOptions& plan = options_.exploration;
  const Vec2 here = pose_->position;
  if (time_s - goal_planned_s_ >= plan.replan_period_s || target != goal_path_target_) {
    goal_planned_s_ = time_s;
    goal_path_target_ = target;
    // Through unknown cells too: the target is often behind what trapped the robot. To the
    // cells within goal tolerance of it; if none is reachable (it is inside an obstacle), to
    // the reachable cell nearest it.
    const double inf = std::numeric_limits<double>::infinity();
    auto at_target = [&](int cell) {
      return (grid_->Centre(cell) - target).norm() <= options_.goal_tolerance_m ? 0.0 : inf;
    };
    auto remaining = [&](int cell) {
      return grid_->Blocked(cell) ? inf : (grid_->Centre(cell) - target).norm();
    };
    double length = 0;
    if (PlanToCheapest(*grid_, here, at_target, plan.near_cost, &planner_scratch_, &goal_path_,
                       &length, /*through_unknown=*/true) < 0 &&
        PlanToCheapest(*grid_, here, remaining, plan.near_cost, &planner_scratch_, &goal_path_,
                       &length, /*through_unknown=*/true) < 0) {
      goal_path_.clear();
    }
  }
  if (goal_path_.empty()) return std::nullopt;
  const Vec2 towards = LookaheadPoint(goal_path_, here, plan.lookahead_m) - here;
  if (towards.norm() < 1e-6) return std::nullopt;
  return Vec2(towards.normalized());
}

double Navigator::SafeSpeed(double requested_mps, double angular_rps) const {
  const double around = LimitSpeed(requested_mps, angular_rps, safety_points_, options_.safety);
  if (moving_safety_points_.empty()) return around;
  const double moving = LimitSpeedAmongMoving(requested_mps, angular_rps, moving_safety_points_,
                                              options_.safety, scan_age_s_);
  return std::abs(moving) < std::abs(around) ? moving : around;
}

NavigationOutput Navigator::FollowField(NavigationOutput output, double time_s) {
  FieldInputs inputs;
  inputs.pose = *pose_;
  inputs.wall_segments = walls_;
  inputs.obstacle_points = ObstaclePoints();
  for (const auto& [id, teammate] : teammates_) inputs.teammates.push_back(teammate.first);
  inputs.repellers = repellers_;
  std::optional<Vec2> target = CurrentTarget();
  output.mode = mode_;
  if (mode_ == Mode::kIdle) return output;  // just arrived
  std::optional<Vec2> planned;
  if (mode_ == Mode::kExplore) {
    planned = PlannedExploration(time_s);
    inputs.uncleared = planned ? *planned : coverage_.Attraction(pose_->position);
    for (const auto& [id, victim] : victims_) {
      if (Attracts(victim)) inputs.victims.push_back(victim.position);
    }
    victim_cues_.erase(std::remove_if(victim_cues_.begin(), victim_cues_.end(),
                                      [&](const VictimCue& cue) {
                                        return time_s - cue.time_s > options_.victim_cue_timeout_s;
                                      }),
                       victim_cues_.end());
    bool cued = false;
    for (const VictimCue& cue : victim_cues_) {
      const bool known = std::any_of(victims_.begin(), victims_.end(), [&](const auto& entry) {
        return (entry.second.position - cue.position).norm() < options_.victim_cue_known_m;
      });
      if (!known) inputs.victims.push_back(cue.position);
      cued = cued || !known;
    }
    // A cue is a victim in sight but too far to report: go and look rather than explore on,
    // or the pull towards uncleared floor turns the camera away from it (seen in missions).
    if (cued) {
      planned.reset();
      inputs.uncleared = Vec2::Zero();
    }
    inputs.neighbours = neighbours_;
  } else if (mode_ == Mode::kStuck) {
    inputs.goal = pose_->position + 2.0 * Vec2(std::cos(escape_turn_), std::sin(escape_turn_));
  }
  if (target) {
    inputs.goal = target;
    // Planned: the same pull, turned along the path.
    if (goal_planned_ && grid_ && (planned = PlannedTowards(*target, time_s))) {
      inputs.goal = pose_->position + *planned * (*target - pose_->position).norm();
    }
  }
  output.forces = ComputeForces(inputs, options_.field);
  const Vec2 repulsion = output.forces.walls + output.forces.repellers;
  if (planned && repulsion.norm() > options_.exploration.path_repulsion_max) {
    const double scale = options_.exploration.path_repulsion_max / repulsion.norm();
    output.forces.walls *= scale;
    output.forces.repellers *= scale;
  }

  const Vec2 total = output.forces.Total();
  double linear = 0, angular = 0;
  if (total.norm() < options_.min_force) {
    angular = 0.5;  // no direction: look around
  } else {
    const double error = WrapAngle(std::atan2(total.y(), total.x()) - pose_->yaw);
    angular = std::clamp(options_.turn_gain * error, -options_.max_turn_rps, options_.max_turn_rps);
    // A force nearly behind flips the sign of the error from one update to the next (and the
    // rotational field turns the force with the robot): keep turning the way it was turning.
    if (std::abs(error) > options_.turn_hysteresis_rad && last_turn_sign_ != 0) {
      angular = last_turn_sign_ * options_.max_turn_rps;
    }
    const double alignment = std::max(0.0, std::cos(error));
    linear = options_.max_speed_mps * alignment * alignment *
             std::min(1.0, total.norm() / options_.force_for_full_speed);
  }
  output.linear_mps = SafeSpeed(linear, angular);
  output.safety_limited = output.linear_mps < linear - 1e-9;
  if (output.safety_limited && options_.blocked_steering &&
      output.linear_mps < options_.blocked_fraction * linear) {
    // The field points into what the safety layer forbids (a wall grazed at a door jamb, the
    // inside of a trap): a deadlock if the robot only turns by the small heading error.
    // Steer to the nearest heading, either side of the field's, that is free to drive.
    const double error = WrapAngle(std::atan2(total.y(), total.x()) - pose_->yaw);
    const double speed = std::max(linear, 0.2);
    std::vector<Vec2> rotated(safety_points_.size());
    for (int k = 1; k * options_.blocked_step_rad <= M_PI / 2 + 1e-9; ++k) {
      bool found = false;
      for (double sign : {1.0, -1.0}) {
        const double heading = WrapAngle(error + sign * k * options_.blocked_step_rad);
        const double c = std::cos(heading), s = std::sin(heading);
        for (size_t i = 0; i < safety_points_.size(); ++i) {
          const Vec2& p = safety_points_[i];
          rotated[i] = Vec2(c * p.x() + s * p.y(), -s * p.x() + c * p.y());
        }
        if (LimitSpeed(speed, 0, rotated, options_.safety) >= 0.5 * speed) {
          angular = std::clamp(options_.turn_gain * heading, -options_.max_turn_rps,
                               options_.max_turn_rps);
          const double alignment = std::max(0.0, std::cos(heading));
          output.linear_mps = SafeSpeed(speed * alignment * alignment, angular);
          found = true;
          break;
        }
      }
      if (found) break;
    }
  }
  if (!scan_fresh_) {  // blind: turning on the spot is all that cannot hit anything
    output.safety_limited = output.safety_limited || output.linear_mps != 0;
    output.linear_mps = 0;
  }
  if (std::abs(angular) > 0.1) last_turn_sign_ = angular > 0 ? 1 : -1;
  output.angular_rps = angular;
  return output;
}

}  // namespace saviour::navigation
