#include "saviour/simulator/diff_drive.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::simulator {
namespace {

const SegmentIndex kEmpty({});

TEST(DiffDriveTest, AccelerationAndSpeedAreLimited) {
  DriveLimits limits;
  DriveState state;
  StepDiffDrive(limits, {5.0, 0}, 0.1, kEmpty, {}, &state);
  EXPECT_NEAR(state.linear_mps, 0.1, 1e-12);  // 1 m/s^2 for 0.1 s
  for (int i = 0; i < 20; ++i) {
    StepDiffDrive(limits, {5.0, 9.0}, 0.1, kEmpty, {}, &state);
  }
  EXPECT_NEAR(state.linear_mps, 0.7, 1e-12);
  EXPECT_NEAR(state.angular_radps, 2.0, 1e-12);
  for (int i = 0; i < 20; ++i) {
    StepDiffDrive(limits, {-5.0, -9.0}, 0.1, kEmpty, {}, &state);
  }
  EXPECT_NEAR(state.linear_mps, -0.7, 1e-12);
  EXPECT_NEAR(state.angular_radps, -2.0, 1e-12);
}

TEST(DiffDriveTest, StraightLineAtConstantSpeed) {
  DriveState state;
  state.pose = {1, 2, M_PI / 2};
  state.linear_mps = 0.5;
  for (int i = 0; i < 100; ++i) {
    StepDiffDrive({}, {0.5, 0}, 0.01, kEmpty, {}, &state);
  }
  EXPECT_NEAR(state.pose.x_m, 1.0, 1e-9);
  EXPECT_NEAR(state.pose.y_m, 2.5, 1e-9);
  EXPECT_NEAR(state.pose.yaw_rad, M_PI / 2, 1e-12);
}

TEST(DiffDriveTest, ConstantTwistFollowsTheExactCircle) {
  // v = 0.5 m/s, w = 0.5 rad/s: a circle of radius 1 m around (0, 1); after pi s, a quarter.
  DriveState state;
  state.linear_mps = 0.5;
  state.angular_radps = 0.5;
  const int steps = 1000;
  for (int i = 0; i < steps; ++i) {
    StepDiffDrive({}, {0.5, 0.5}, M_PI / steps, kEmpty, {}, &state);
  }
  EXPECT_NEAR(state.pose.x_m, 1.0, 1e-9);
  EXPECT_NEAR(state.pose.y_m, 1.0, 1e-9);
  EXPECT_NEAR(state.pose.yaw_rad, M_PI / 2, 1e-9);
}

TEST(DiffDriveTest, WallStopsTheRobotAndCountsOneCollisionPerContact) {
  const SegmentIndex wall({{{{2, -5}, {2, 5}}}});
  DriveLimits limits;
  DriveState state;
  for (int i = 0; i < 500; ++i) {
    StepDiffDrive(limits, {0.7, 0}, 0.01, wall, {}, &state);
  }
  EXPECT_EQ(state.collisions, 1u);
  EXPECT_TRUE(state.in_contact);
  EXPECT_LE(state.pose.x_m, 2 - limits.radius_m + 1e-9);
  EXPECT_GT(state.pose.x_m, 2 - limits.radius_m - 0.01);
  EXPECT_EQ(state.linear_mps, 0.0);
  // Backing off is allowed and ends the contact; driving in again is a second collision.
  for (int i = 0; i < 100; ++i) {
    StepDiffDrive(limits, {-0.5, 0}, 0.01, wall, {}, &state);
  }
  EXPECT_FALSE(state.in_contact);
  EXPECT_LT(state.pose.x_m, 1.5);
  for (int i = 0; i < 500; ++i) {
    StepDiffDrive(limits, {0.7, 0}, 0.01, wall, {}, &state);
  }
  EXPECT_EQ(state.collisions, 2u);
}

TEST(DiffDriveTest, BlockedWheelsStillReportMotion) {
  const SegmentIndex wall({{{{0.3, -5}, {0.3, 5}}}});
  DriveState state;
  state.linear_mps = 0.5;
  const WheelMotion wheels = StepDiffDrive({}, {0.5, 0}, 0.01, wall, {}, &state);
  EXPECT_TRUE(wheels.blocked);
  EXPECT_GT(wheels.forward_m, 0.0);
  EXPECT_EQ(state.pose.x_m, 0.0);
}

TEST(DiffDriveTest, OtherRobotsAreObstacles) {
  DriveState state;
  const std::vector<Circle> others{{{1.5, 0}, 0.3}};
  for (int i = 0; i < 500; ++i) {
    StepDiffDrive({}, {0.7, 0}, 0.01, kEmpty, others, &state);
  }
  EXPECT_EQ(state.collisions, 1u);
  EXPECT_NEAR(state.pose.x_m, 0.9, 0.01);
}

}  // namespace
}  // namespace saviour::simulator
