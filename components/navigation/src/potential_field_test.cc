#include "saviour/navigation/potential_field.h"

#include <gtest/gtest.h>

namespace saviour::navigation {
namespace {

PotentialFieldOptions PlainField() {
  PotentialFieldOptions options;
  options.rotational_reduction = 0;  // the paper's field
  return options;
}

Pose2 At(double x, double y, double yaw = 0) { return Pose2{Vec2(x, y), yaw}; }

TEST(RepulsiveForceTest, FollowsThePapersEquationAndVanishesBeyondInfluence) {
  const PotentialFieldOptions options = PlainField();
  const RepulsionOptions& walls = options.walls;
  // Obstacle 1.0 m from the centre: rho = 0.7 m from the disc, inside rho0 = 1.2 m.
  const Vec2 force = RepulsiveForce(At(0, 0), Vec2(1.0, 0), walls, options);
  const double rho = 0.7;
  EXPECT_NEAR(force.x(), -walls.gain * (1 / rho - 1 / walls.influence_m) / (rho * rho), 1e-12);
  EXPECT_NEAR(force.y(), 0, 1e-12);
  // Beyond rho0 (1.2 m from the disc): nothing.
  EXPECT_EQ(RepulsiveForce(At(0, 0), Vec2(1.51, 0), walls, options), Vec2::Zero());
  // It grows as the robot gets closer.
  EXPECT_GT(RepulsiveForce(At(0, 0), Vec2(0.8, 0), walls, options).norm(), force.norm());
}

TEST(RepulsiveForceTest, IsMuchStrongerInsideTheNearThreshold) {
  const PotentialFieldOptions options = PlainField();
  const RepulsionOptions& walls = options.walls;
  const double just_outside = options.robot_radius_m + walls.near_distance_m + 1e-6;
  const double just_inside = options.robot_radius_m + walls.near_distance_m - 1e-6;
  const double outside = RepulsiveForce(At(0, 0), Vec2(0, just_outside), walls, options).norm();
  const double inside = RepulsiveForce(At(0, 0), Vec2(0, just_inside), walls, options).norm();
  EXPECT_NEAR(inside / outside, walls.near_gain, 1e-3);
}

TEST(RepulsiveForceTest, RotationalFieldRepelsLessBesideThanAhead) {
  PotentialFieldOptions options;
  options.rotational_reduction = 0.6;
  const Vec2 ahead = RepulsiveForce(At(0, 0, 0), Vec2(0.9, 0), options.walls, options);
  const Vec2 beside = RepulsiveForce(At(0, 0, 0), Vec2(0, 0.9), options.walls, options);
  EXPECT_NEAR(beside.norm() / ahead.norm(), 0.4, 1e-9);
  EXPECT_LT(beside.y(), 0);  // still pushes away
}

TEST(AttractiveForceTest, IsLinearInDistanceUntilTheCap) {
  const Vec2 near = AttractiveForce(Vec2(0, 0), Vec2(0.3, 0.4), 1.0, 1.0);
  EXPECT_NEAR(near.x(), 0.3, 1e-12);
  EXPECT_NEAR(near.y(), 0.4, 1e-12);
  const Vec2 far = AttractiveForce(Vec2(0, 0), Vec2(30, 40), 1.0, 1.0);
  EXPECT_NEAR(far.norm(), 1.0, 1e-12);
  EXPECT_NEAR(far.x(), 0.6, 1e-12);
  EXPECT_EQ(AttractiveForce(Vec2(2, 2), Vec2(2, 2), 1.0, 1.0), Vec2::Zero());
}

TEST(ComputeForcesTest, EachForcePointsTheRightWayAndTheTotalIsTheirSum) {
  const PotentialFieldOptions options = PlainField();
  FieldInputs inputs;
  inputs.pose = At(0, 0);
  inputs.wall_segments = {{Vec2(-5, 0.8), Vec2(5, 0.8)}, {Vec2(-5, 50), Vec2(5, 50)}};
  inputs.goal = Vec2(10, 0);
  inputs.teammates = {Vec2(-1.0, 0)};
  inputs.uncleared = Vec2(0, -0.5);
  inputs.victims = {Vec2(0, -3)};
  inputs.repellers = {Vec2(0.3, 0.3)};
  inputs.neighbours = {{Vec2(-10, 0), -90}, {Vec2(10, 10), -95}};
  const ForceBreakdown forces = ComputeForces(inputs, options);
  EXPECT_LT(forces.walls.y(), 0);  // the near wall above pushes down; the far one not at all
  EXPECT_NEAR(forces.walls.x(), 0, 1e-9);
  EXPECT_NEAR(forces.goal.x(), options.goal_max_force, 1e-12);
  EXPECT_GT(forces.robots.x(), 0);  // the teammate behind pushes forward
  EXPECT_NEAR(forces.uncleared.y(), -0.5 * options.uncleared_gain, 1e-12);
  EXPECT_LT(forces.victims.y(), 0);
  EXPECT_LT(forces.repellers.x(), 0);
  EXPECT_LT(forces.repellers.y(), 0);
  // Accessibility pulls towards the best-heard neighbour, by how weak that link is.
  const double weakness =
      (options.access_weak_dbm + 90) / (options.access_weak_dbm - options.access_cutoff_dbm);
  EXPECT_NEAR(forces.access.x(), -options.access_gain * weakness, 1e-12);
  const Vec2 sum = forces.walls + forces.goal + forces.robots + forces.uncleared + forces.victims +
                   forces.repellers + forces.access;
  EXPECT_TRUE(forces.Total().isApprox(sum));
}

TEST(RepulsiveForceTest, MaxForceCapsTheMagnitudeNotTheDirection) {
  PotentialFieldOptions options = PlainField();
  RepulsionOptions capped = options.repellers;
  capped.max_force = 0.6;
  // A repeller just dropped beside the robot: inside the disc, at the clearance floor.
  const Vec2 force = RepulsiveForce(At(0, 0), Vec2(0.05, 0), capped, options);
  EXPECT_NEAR(force.norm(), 0.6, 1e-12);
  EXPECT_LT(force.x(), 0);
  // Far enough out the cap does not bind.
  const Vec2 weak = RepulsiveForce(At(0, 0), Vec2(1.5, 0), capped, options);
  EXPECT_GT(weak.norm(), 0);
  EXPECT_LT(weak.norm(), 0.6);
}

TEST(ComputeForcesTest, AStrongLinkAddsNoAccessibilityForce) {
  FieldInputs inputs;
  inputs.neighbours = {{Vec2(5, 0), -60}, {Vec2(-5, 0), -92}};
  EXPECT_EQ(ComputeForces(inputs, PlainField()).access, Vec2::Zero());
}

}  // namespace
}  // namespace saviour::navigation
