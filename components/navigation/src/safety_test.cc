#include "saviour/navigation/safety.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::navigation {
namespace {

TEST(LimitSpeedTest, FreeSpaceKeepsTheRequestedSpeed) {
  SafetyOptions options;
  EXPECT_DOUBLE_EQ(LimitSpeed(0.6, 0.0, {Vec2(10, 0), Vec2(0.5, 2)}, options), 0.6);
  EXPECT_DOUBLE_EQ(LimitSpeed(0.6, 0.0, {}, options), 0.6);
}

TEST(LimitSpeedTest, StopsBeforeAnObstacleInTheCorridor) {
  SafetyOptions options;
  // The disc's front is 0.05 m from the point: only a crawl is allowed.
  const double v = LimitSpeed(0.6, 0.0, {Vec2(0.43, 0)}, options);
  EXPECT_GT(v, 0);
  EXPECT_LT(v, 0.2);
  // Braking from the allowed speed ends before the point.
  const double travelled = v * options.reaction_time_s + v * v / (2 * options.deceleration_mps2);
  EXPECT_LE(travelled, 0.43 - (options.robot_radius_m + options.margin_m) + 1e-9);
  // Touching: nothing forward, but backing away is allowed.
  EXPECT_EQ(LimitSpeed(0.6, 0.0, {Vec2(0.3, 0)}, options), 0);
  EXPECT_DOUBLE_EQ(LimitSpeed(-0.3, 0.0, {Vec2(0.3, 0)}, options), -0.3);
}

TEST(LimitSpeedAmongMovingTest, AheadTheRobotStopsBeforeWhatMayComeTowardsItCould) {
  const SafetyOptions options;
  const double clearance = options.robot_radius_m + options.margin_m;
  const double v = LimitSpeedAmongMoving(0.6, 0.0, {Vec2(0.9, 0)}, options, 0.0);
  EXPECT_LT(v, LimitSpeed(0.6, 0.0, {Vec2(0.9, 0)}, options));
  // Braking from v, plus what the other covers at full speed until the robot stands: the
  // point 0.9 m ahead, to within 2 cm.
  const double braking = v * options.reaction_time_s + v * v / (2 * options.deceleration_mps2);
  const double stopping_time = options.reaction_time_s + v / options.deceleration_mps2;
  const double closed = braking + options.moving_obstacle_speed_mps * stopping_time;
  EXPECT_LE(closed, 0.9 - clearance + 1e-9);
  EXPECT_GT(closed, 0.9 - clearance - 0.02);
  // Far enough, full speed.
  EXPECT_DOUBLE_EQ(LimitSpeedAmongMoving(0.6, 0.0, {Vec2(1.2, 0)}, options, 0.0), 0.6);
}

TEST(LimitSpeedAmongMovingTest, WhatStandsBesideTheCorridorLimitsToo) {
  const SafetyOptions options;
  // 0.6 m to the left of the path: clear of the disc, but it may step in while the robot
  // brakes.
  const std::vector<Vec2> beside = {Vec2(0.5, 0.6)};
  EXPECT_DOUBLE_EQ(LimitSpeed(0.6, 0.0, beside, options), 0.6);
  const double v = LimitSpeedAmongMoving(0.6, 0.0, beside, options, 0.0);
  EXPECT_GT(v, 0);
  EXPECT_LT(v, 0.6);
  // Behind the robot it does not limit: driving on takes the robot away from it.
  EXPECT_DOUBLE_EQ(LimitSpeedAmongMoving(0.6, 0.0, {Vec2(-0.6, 0.3)}, options, 0.0), 0.6);
  EXPECT_DOUBLE_EQ(LimitSpeedAmongMoving(0.6, 0.0, {}, options, 0.0), 0.6);
}

TEST(LimitSpeedAmongMovingTest, AnOlderScanLeavesLessRoom) {
  const SafetyOptions options;
  const std::vector<Vec2> ahead = {Vec2(1.0, 0)};
  const double fresh = LimitSpeedAmongMoving(0.6, 0.0, ahead, options, 0.0);
  const double old = LimitSpeedAmongMoving(0.6, 0.0, ahead, options, 0.2);
  EXPECT_LT(old, fresh);
  EXPECT_GT(old, 0);
  // Backing up is limited the same way, with the sign kept.
  EXPECT_LT(LimitSpeedAmongMoving(-0.6, 0.0, {Vec2(-0.9, 0)}, options, 0.0), 0);
  EXPECT_GT(LimitSpeedAmongMoving(-0.6, 0.0, {Vec2(-0.9, 0)}, options, 0.0), -0.6);
}

TEST(LimitSpeedTest, ATurningArcIsCheckedNotJustTheCorridorAhead) {
  SafetyOptions options;
  // A post ahead-left, outside the straight corridor: fine straight on, but a hard left turn
  // at speed would sweep the disc into it.
  const std::vector<Vec2> post = {Vec2(0.2, 0.42)};
  EXPECT_DOUBLE_EQ(LimitSpeed(0.6, 0.0, post, options), 0.6);
  const double turning = LimitSpeed(0.6, 1.5, post, options);
  EXPECT_LT(turning, 0.6);
  // Turning the other way is free.
  EXPECT_DOUBLE_EQ(LimitSpeed(0.6, -1.5, post, options), 0.6);
}

TEST(LimitSpeedTest, PointsBesideTheCorridorOrBehindDoNotLimit) {
  SafetyOptions options;
  EXPECT_DOUBLE_EQ(LimitSpeed(0.5, 0.0, {Vec2(0.5, 0.4), Vec2(-0.35, 0)}, options), 0.5);
  EXPECT_LT(LimitSpeed(-0.5, 0.0, {Vec2(-0.45, 0)}, options), 0);
  EXPECT_GT(LimitSpeed(-0.5, 0.0, {Vec2(-0.45, 0)}, options), -0.5);
  EXPECT_DOUBLE_EQ(LimitSpeed(0.5, 0.0, {Vec2(NAN, 0)}, options), 0.5);
}

}  // namespace
}  // namespace saviour::navigation
