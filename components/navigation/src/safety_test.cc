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

TEST(LimitSpeedTest, FromAMovingObstacleTheRobotKeepsTwiceItsBrakingDistance) {
  const SafetyOptions options;
  const SafetyOptions moving = ForMovingObstacles(options);
  const double clearance = options.robot_radius_m + options.margin_m;
  auto braking = [&](double v) {
    return v * options.reaction_time_s + v * v / (2 * options.deceleration_mps2);
  };
  const double still = LimitSpeed(0.6, 0.0, {Vec2(0.8, 0)}, options);
  const double closing = LimitSpeed(0.6, 0.0, {Vec2(0.8, 0)}, moving);
  EXPECT_LT(closing, still);
  // Both robots braking from that speed stop before they meet; within 2 cm of the limit.
  EXPECT_LE(2 * braking(closing), 0.8 - clearance + 1e-9);
  EXPECT_GT(2 * braking(closing), 0.8 - clearance - 0.02);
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
