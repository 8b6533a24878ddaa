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

int CellAt(const OccupancyGrid& grid, double x, double y) {
  int cx, cy;
  EXPECT_TRUE(grid.CellOf(Vec2(x, y), &cx, &cy));
  return grid.Index(cx, cy);
}

TEST(OccupancyGridTest, BeamsClearTheirPathAndMarkTheirReturn) {
  OccupancyGrid grid(SmallGrid());
  // One beam straight ahead hitting a wall at 2 m.
  grid.AddScan(Pose2{}, 0.0, 0.01, {2.0f}, 20.0);
  EXPECT_TRUE(grid.Free(CellAt(grid, 1.0, 0.05)));
  EXPECT_TRUE(grid.Occupied(CellAt(grid, 2.0, 0.05)));
  EXPECT_FALSE(grid.Known(CellAt(grid, 2.5, 0.05)));
  EXPECT_FALSE(grid.Known(CellAt(grid, 1.0, 1.0)));
  // Inflation: within 0.35 m of the return blocked, beyond not.
  EXPECT_TRUE(grid.Blocked(CellAt(grid, 1.75, 0.05)));
  EXPECT_FALSE(grid.Blocked(CellAt(grid, 1.5, 0.05)));
  // Seen free often enough, the return is forgotten (a robot that drove away).
  for (int i = 0; i < 10; ++i) grid.AddScan(Pose2{}, 0.0, 0.01, {3.0f}, 20.0);
  EXPECT_TRUE(grid.Free(CellAt(grid, 2.0, 0.05)));
  EXPECT_FALSE(grid.Blocked(CellAt(grid, 1.75, 0.05)));
}

TEST(OccupancyGridTest, BadInputIsIgnored) {
  OccupancyGrid grid(SmallGrid());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  grid.AddScan(Pose2{}, 0.0, 0.01, {nan, -1.0f, 0.0f}, 20.0);
  Pose2 bad;
  bad.position = Vec2(std::nan(""), 0);
  grid.AddScan(bad, 0.0, 0.01, {2.0f}, 20.0);
  Pose2 far;
  far.position = Vec2(1e12, 1e12);
  grid.AddScan(far, 0.0, 0.01, {2.0f}, 20.0);
  for (int i = 0; i < grid.width() * grid.height(); ++i) ASSERT_FALSE(grid.Known(i));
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

}  // namespace
}  // namespace saviour::navigation
