#include "frontier_explorer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace saviour::navigation {
namespace {

OccupancyGridOptions SmallGrid() {
  OccupancyGridOptions options;
  options.cell_m = 0.1;
  options.origin = Vec2(-10, -10);
  options.width = 200;
  options.height = 200;
  return options;
}

// A scan of 181 beams over 180 degrees from the origin facing +x, of a corridor: walls at
// y = +-1, open ahead (no return within `range_max`).
std::vector<float> CorridorScan(double range_max) {
  std::vector<float> ranges;
  for (int i = 0; i < 181; ++i) {
    const double angle = -M_PI / 2 + i * M_PI / 180;
    const double s = std::abs(std::sin(angle));
    ranges.push_back(static_cast<float>(s > 1e-6 ? std::min(range_max, 1.0 / s) : range_max));
  }
  return ranges;
}

TEST(FrontierExplorerTest, DrivesTowardsTheOpenEndOfACorridor) {
  FrontierExplorerOptions options;
  options.grid = SmallGrid();
  FrontierExplorer explorer(options);
  const std::vector<float> scan = CorridorScan(5.0);
  const FrontierCommand command = explorer.Update(Pose2{}, -M_PI / 2, M_PI / 180, scan, 5.0, 0.0);
  ASSERT_TRUE(explorer.goal());
  EXPECT_FALSE(command.done);
  // The unknown behind the robot is the nearest frontier, or the open end ahead; either way a
  // path exists and the command follows it.
  EXPECT_GT(explorer.path().size(), 1u);
  EXPECT_TRUE(command.linear_mps > 0 || std::abs(command.angular_rps) > 0);
}

TEST(FrontierExplorerTest, DoneWhenTheRoomIsFullySeen) {
  FrontierExplorerOptions options;
  options.grid = SmallGrid();
  FrontierExplorer explorer(options);
  // A 4 x 4 m room around the robot seen from the middle in every direction.
  FrontierCommand command;
  for (int turn = 0; turn < 8; ++turn) {
    Pose2 pose;
    pose.yaw = turn * M_PI / 4;
    std::vector<float> ranges;
    for (int i = 0; i < 361; ++i) {
      const double angle = pose.yaw - M_PI / 2 + i * M_PI / 360;
      const double c = std::abs(std::cos(angle)), s = std::abs(std::sin(angle));
      ranges.push_back(
          static_cast<float>(std::min(2.0 / std::max(c, 1e-9), 2.0 / std::max(s, 1e-9))));
    }
    command = explorer.Update(pose, -M_PI / 2, M_PI / 360, ranges, 20.0, turn * 2.0);
  }
  EXPECT_TRUE(command.done);
  EXPECT_FALSE(explorer.goal());
  EXPECT_EQ(command.linear_mps, 0);
}

TEST(FrontierExplorerTest, SafetyLayerStopsBeforeAnObstacleOnThePath) {
  FrontierExplorerOptions options;
  options.grid = SmallGrid();
  FrontierExplorer explorer(options);
  std::vector<float> scan = CorridorScan(5.0);
  FrontierCommand command = explorer.Update(Pose2{}, -M_PI / 2, M_PI / 180, scan, 5.0, 0.0);
  // Something appears 0.35 m straight ahead: no forward motion, whatever the plan says.
  for (int i = 85; i <= 95; ++i) scan[i] = 0.35f;
  command = explorer.Update(Pose2{}, -M_PI / 2, M_PI / 180, scan, 5.0, 0.1);
  EXPECT_LE(command.linear_mps, 0.0);
}

TEST(FrontierExplorerTest, HeldByTheSafetyLayerItBacksUp) {
  FrontierExplorerOptions options;
  options.grid = SmallGrid();
  FrontierExplorer explorer(options);
  // All round: a corridor (walls at y = +-1) closed 1 m behind the robot, open ahead, so the
  // one frontier is ahead; then something 0.35 m ahead that the plan does not know of yet.
  std::vector<float> scan;
  for (int i = 0; i < 360; ++i) {
    const double angle = -M_PI + i * M_PI / 180;
    const double c = std::cos(angle), s = std::abs(std::sin(angle));
    double range = s > 1e-6 ? 1.0 / s : 20.0;
    if (c < -1e-6) range = std::min(range, -1.0 / c);
    scan.push_back(static_cast<float>(std::min(range, 20.0)));
  }
  explorer.Update(Pose2{}, -M_PI, M_PI / 180, scan, 20.0, 0.0);
  ASSERT_TRUE(explorer.goal());
  EXPECT_GT(explorer.goal()->x(), 0);
  for (int i = 178; i <= 182; ++i) scan[i] = 0.35f;
  FrontierCommand command;
  double t = 0.1;
  for (; t < 1.9; t += 0.1) {
    command = explorer.Update(Pose2{}, -M_PI, M_PI / 180, scan, 20.0, t);
    EXPECT_LE(command.linear_mps, 0.0);
  }
  EXPECT_EQ(explorer.recoveries(), 0);
  for (; t < 2.5; t += 0.1) command = explorer.Update(Pose2{}, -M_PI, M_PI / 180, scan, 20.0, t);
  EXPECT_EQ(explorer.recoveries(), 1);
  EXPECT_LT(command.linear_mps, 0.0);  // backing up, under the safety layer too
  EXPECT_GE(command.linear_mps, -options.backup_mps);
}

}  // namespace
}  // namespace saviour::navigation
