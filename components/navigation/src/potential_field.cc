#include "saviour/navigation/potential_field.h"

#include <algorithm>

namespace saviour::navigation {

Vec2 RepulsiveForce(const Pose2& pose, const Vec2& obstacle, const RepulsionOptions& repulsion,
                    const PotentialFieldOptions& options) {
  const Vec2 away = pose.position - obstacle;
  const double centre_distance = away.norm();
  if (centre_distance < 1e-9) return Vec2::Zero();
  const double rho = std::max(centre_distance - options.robot_radius_m, options.min_distance_m);
  if (rho >= repulsion.influence_m) return Vec2::Zero();
  double magnitude = repulsion.gain * (1.0 / rho - 1.0 / repulsion.influence_m) / (rho * rho);
  if (rho < repulsion.near_distance_m) magnitude *= repulsion.near_gain;
  // Rotational field: full force for an obstacle ahead or behind, less beside.
  const Vec2 direction = away / centre_distance;
  const double alignment = std::abs(direction.dot(pose.Heading()));
  magnitude *= 1.0 - options.rotational_reduction * (1.0 - alignment);
  return std::min(magnitude, repulsion.max_force) * direction;
}

Vec2 AttractiveForce(const Vec2& position, const Vec2& target, double gain, double max_force) {
  Vec2 force = -gain * (position - target);
  const double norm = force.norm();
  if (norm > max_force) force *= max_force / norm;
  return force;
}

ForceBreakdown ComputeForces(const FieldInputs& inputs, const PotentialFieldOptions& options) {
  ForceBreakdown forces;
  const Pose2& pose = inputs.pose;
  const double wall_reach = options.walls.influence_m + options.robot_radius_m;
  for (const Segment2& segment : inputs.wall_segments) {
    const Vec2 nearest = ClosestPoint(segment, pose.position);
    if ((nearest - pose.position).squaredNorm() > wall_reach * wall_reach) continue;
    forces.walls += RepulsiveForce(pose, nearest, options.walls, options);
  }
  for (const Vec2& point : inputs.obstacle_points) {
    forces.walls += RepulsiveForce(pose, point, options.walls, options);
  }
  if (forces.walls.norm() > options.walls_max_total) {
    forces.walls *= options.walls_max_total / forces.walls.norm();
  }
  if (inputs.goal) {
    forces.goal =
        AttractiveForce(pose.position, *inputs.goal, options.goal_gain, options.goal_max_force);
  }
  for (const Vec2& teammate : inputs.teammates) {
    forces.robots += RepulsiveForce(pose, teammate, options.robots, options);
  }
  forces.uncleared = options.uncleared_gain * inputs.uncleared;
  for (const Vec2& victim : inputs.victims) {
    forces.victims +=
        AttractiveForce(pose.position, victim, options.victim_gain, options.victim_max_force);
  }
  for (const Vec2& repeller : inputs.repellers) {
    forces.repellers += RepulsiveForce(pose, repeller, options.repellers, options);
  }
  // Accessibility: only the best link counts; below "weak" it pulls towards that neighbour.
  const Neighbour* best = nullptr;
  for (const Neighbour& neighbour : inputs.neighbours) {
    if (!best || neighbour.signal_dbm > best->signal_dbm) best = &neighbour;
  }
  if (best && best->signal_dbm < options.access_weak_dbm) {
    const Vec2 towards = best->position - pose.position;
    if (towards.norm() > 1e-6) {
      const double weakness = std::clamp((options.access_weak_dbm - best->signal_dbm) /
                                             (options.access_weak_dbm - options.access_cutoff_dbm),
                                         0.0, 1.0);
      forces.access = options.access_gain * weakness * towards.normalized();
    }
  }
  return forces;
}

}  // namespace saviour::navigation
