#include "navigation_node_options.h"

namespace saviour::navigation {
namespace {

void BindRepulsion(dds::ParameterBindings* bindings, const std::string& prefix,
                   RepulsionOptions* repulsion) {
  bindings->Bind(prefix + ".gain", &repulsion->gain);
  bindings->Bind(prefix + ".influence_m", &repulsion->influence_m);
  bindings->Bind(prefix + ".near_distance_m", &repulsion->near_distance_m);
  bindings->Bind(prefix + ".near_gain", &repulsion->near_gain);
  bindings->Bind(prefix + ".max_force", &repulsion->max_force);
}

}  // namespace

Result<NavigatorOptions> NavigatorOptionsFromParameters(const dds::Parameters& parameters,
                                                        NavigatorOptions o) {
  dds::ParameterBindings b;
  PotentialFieldOptions& f = o.field;
  b.Bind("field.robot_radius_m", &f.robot_radius_m);
  BindRepulsion(&b, "field.walls", &f.walls);
  BindRepulsion(&b, "field.robots", &f.robots);
  BindRepulsion(&b, "field.repellers", &f.repellers);
  b.Bind("field.goal_gain", &f.goal_gain);
  b.Bind("field.goal_max_force", &f.goal_max_force);
  b.Bind("field.victim_gain", &f.victim_gain);
  b.Bind("field.victim_max_force", &f.victim_max_force);
  b.Bind("field.uncleared_gain", &f.uncleared_gain);
  b.Bind("field.walls_max_total", &f.walls_max_total);
  b.Bind("field.access_gain", &f.access_gain);
  b.Bind("field.access_weak_dbm", &f.access_weak_dbm);
  b.Bind("field.access_cutoff_dbm", &f.access_cutoff_dbm);
  b.Bind("field.rotational_reduction", &f.rotational_reduction);
  b.Bind("safety.robot_radius_m", &o.safety.robot_radius_m);
  b.Bind("safety.margin_m", &o.safety.margin_m);
  b.Bind("safety.deceleration_mps2", &o.safety.deceleration_mps2);
  b.Bind("safety.reaction_time_s", &o.safety.reaction_time_s);
  b.Bind("safety.angular_acceleration_rps2", &o.safety.angular_acceleration_rps2);
  b.Bind("safety.moving_obstacle_speed_mps", &o.safety.moving_obstacle_speed_mps);
  b.Bind("coverage.cell_m", &o.coverage.cell_m);
  b.Bind("coverage.camera_fov_rad", &o.coverage.camera_fov_rad);
  b.Bind("coverage.clear_range_m", &o.coverage.clear_range_m);
  b.Bind("coverage.wall_margin_m", &o.coverage.wall_margin_m);
  b.Bind("coverage.min_target_distance_m", &o.coverage.min_target_distance_m);
  b.Bind("coverage.lookahead_m", &o.coverage.lookahead_m);
  b.Bind("coverage.search_radius_m", &o.coverage.search_radius_m);
  b.Bind("max_speed_mps", &o.max_speed_mps);
  b.Bind("max_turn_rps", &o.max_turn_rps);
  b.Bind("turn_gain", &o.turn_gain);
  b.Bind("force_for_full_speed", &o.force_for_full_speed);
  b.Bind("min_force", &o.min_force);
  b.Bind("repeller_period_s", &o.repeller_period_s);
  b.Bind("goal_tolerance_m", &o.goal_tolerance_m);
  b.Bind("waypoint_tolerance_m", &o.waypoint_tolerance_m);
  b.Bind("victim_stop_distance_m", &o.victim_stop_distance_m);
  b.Bind("victim_stay_s", &o.victim_stay_s);
  b.Bind("victim_min_confidence", &o.victim_min_confidence);
  b.Bind("victim_cue_timeout_s", &o.victim_cue_timeout_s);
  b.Bind("victim_cue_known_m", &o.victim_cue_known_m);
  b.Bind("teleop_timeout_s", &o.teleop_timeout_s);
  b.Bind("stuck_window_s", &o.stuck_window_s);
  b.Bind("stuck_distance_m", &o.stuck_distance_m);
  b.Bind("escape_duration_s", &o.escape_duration_s);
  b.Bind("obstacle_sectors", &o.obstacle_sectors);
  b.Bind("blocked_steering", &o.blocked_steering);
  b.Bind("blocked_fraction", &o.blocked_fraction);
  b.Bind("blocked_step_rad", &o.blocked_step_rad);
  b.Bind("turn_hysteresis_rad", &o.turn_hysteresis_rad);
  b.Bind("scan_memory_s", &o.scan_memory_s);
  b.Bind("exploration.enabled", &o.exploration.enabled);
  b.Bind("exploration.grid.cell_m", &o.exploration.grid.cell_m);
  b.Bind("exploration.grid.inflation_m", &o.exploration.grid.inflation_m);
  b.Bind("exploration.extent_m", &o.exploration.extent_m);
  b.Bind("exploration.grow_margin_m", &o.exploration.grow_margin_m);
  b.Bind("exploration.lookahead_m", &o.exploration.lookahead_m);
  b.Bind("exploration.progress_timeout_s", &o.exploration.progress_timeout_s);
  b.Bind("exploration.path_repulsion_max", &o.exploration.path_repulsion_max);
  b.Bind("exploration.teammate_margin_m", &o.exploration.teammate_margin_m);
  b.Bind("exploration.interior_cost_m", &o.exploration.interior_cost_m);
  b.Bind("exploration.frontier_radius_m", &o.exploration.frontier_radius_m);
  b.Bind("exploration.frontier_unknown_fraction", &o.exploration.frontier_unknown_fraction);
  b.Bind("exploration.gain_radius_m", &o.exploration.gain_radius_m);
  b.Bind("exploration.gain_cost_m", &o.exploration.gain_cost_m);
  b.Bind("safety_memory_m", &o.safety_memory_m);
  b.Bind("static_after_scans", &o.static_after_scans);
  b.Bind("exploration.turn_cost_m_per_rad", &o.exploration.turn_cost_m_per_rad);
  b.Bind("exploration.solo_turn_cost_m_per_rad", &o.exploration.solo_turn_cost_m_per_rad);
  if (Status s = b.Apply(parameters, "navigation"); !s.ok()) return s;
  if (o.max_speed_mps <= 0 || o.repeller_period_s <= 0 || o.obstacle_sectors < 4 ||
      o.field.walls.influence_m <= 0 || o.coverage.cell_m <= 0 || !(o.blocked_step_rad > 0) ||
      o.static_after_scans < 0 || !(o.safety.moving_obstacle_speed_mps >= 0)) {
    return Status::Error(
        "navigation parameters: max_speed_mps, repeller_period_s, field.walls.influence_m and "
        "coverage.cell_m, blocked_step_rad must be > 0, obstacle_sectors >= 4, "
        "static_after_scans and safety.moving_obstacle_speed_mps >= 0");
  }
  return o;
}

}  // namespace saviour::navigation
