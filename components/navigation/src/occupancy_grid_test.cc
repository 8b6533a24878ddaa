#include "saviour/navigation/occupancy_grid.h"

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

// 20 x 20 cells of 0.1 m from the origin: small enough to count cells by hand.
OccupancyGridOptions TwoMetreGrid() {
  OccupancyGridOptions options = SmallGrid();
  options.origin = Vec2(0, 0);
  options.width = 20;
  options.height = 20;
  return options;
}

int CellAt(const OccupancyGrid& grid, double x, double y) {
  int cx, cy;
  EXPECT_TRUE(grid.CellOf(Vec2(x, y), &cx, &cy));
  return grid.Index(cx, cy);
}

// 360 beams from `from` (robot facing +x) against a wall along y = 1 with a gap for |x| < gap/2.
std::vector<float> WallWithGapScan(const Vec2& from, double gap) {
  std::vector<float> ranges;
  for (int i = 0; i < 360; ++i) {
    const double angle = -M_PI + i * M_PI / 180;
    const double dy = std::sin(angle), dx = std::cos(angle);
    float range = 20.0f;
    if (dy > 1e-6) {
      const double t = (1.0 - from.y()) / dy;
      const double x = from.x() + t * dx;
      if (std::abs(x) >= gap / 2 && t < 20) range = static_cast<float>(t);
    }
    ranges.push_back(range);
  }
  return ranges;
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

TEST(OccupancyGridTest, OccupiedNearIsAWallThatHasStoodThatManyScans) {
  OccupancyGrid grid(SmallGrid());
  // One beam along y = 0.05 to a wall at 2 m.
  grid.AddScan(Pose2{}, 0.0, 0.01, {2.0f}, 20.0);
  EXPECT_TRUE(grid.OccupiedNear(Vec2(2.0, 0.05), 0));
  EXPECT_TRUE(grid.OccupiedNear(Vec2(1.95, 0.05), 0));  // next to it
  EXPECT_FALSE(grid.OccupiedNear(Vec2(2.0, 0.05), 1));  // not yet for one scan before
  for (int i = 0; i < 3; ++i) grid.AddScan(Pose2{}, 0.0, 0.01, {2.0f}, 20.0);
  EXPECT_TRUE(grid.OccupiedNear(Vec2(2.0, 0.05), 3));
  EXPECT_FALSE(grid.OccupiedNear(Vec2(2.0, 0.05), 4));
  // The floor crossed, the unknown, and nonsense are no wall.
  EXPECT_FALSE(grid.OccupiedNear(Vec2(1.0, 0.05), 0));
  EXPECT_FALSE(grid.OccupiedNear(Vec2(1.0, 1.0), 0));
  EXPECT_FALSE(grid.OccupiedNear(Vec2(1.0, std::nan("")), 0));
  // Something that stood at 2 m moves 10 cm closer: its new cell is next to the old, which
  // has stood long, so it is taken for the wall; once the old cell is seen through (the
  // robot moved on), its time starts again.
  EXPECT_TRUE(grid.OccupiedNear(Vec2(1.9, 0.05), 3));
  for (int i = 0; i < 10; ++i) grid.AddScan(Pose2{}, 0.0, 0.01, {3.0f}, 20.0);
  grid.AddScan(Pose2{}, 0.0, 0.01, {2.0f}, 20.0);
  EXPECT_FALSE(grid.OccupiedNear(Vec2(2.0, 0.05), 1));
  // It survives the grid growing.
  for (int i = 0; i < 2; ++i) grid.AddScan(Pose2{}, 0.0, 0.01, {2.0f}, 20.0);
  ASSERT_TRUE(grid.GrowToCover(Vec2(-15, -15), Vec2(5, 5)));
  EXPECT_TRUE(grid.OccupiedNear(Vec2(2.0, 0.05), 2));
  EXPECT_FALSE(grid.OccupiedNear(Vec2(2.0, 0.05), 3));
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

TEST(OccupancyGridTest, UnknownNearCountsTheSquareAroundACellAndTheOutsideAsUnknown) {
  OccupancyGrid grid(TwoMetreGrid());
  // One beam along y = 0.55 leaves the row of cells at y index 5 known and free, x 0-9.
  grid.AddScan(Pose2{Vec2(0.05, 0.55), 0}, 0.0, 1.0, {0.9f}, 5.0);
  const int inside = grid.Index(5, 5), at_the_border = grid.Index(0, 5);
  // 0.1 m around a known cell: 9 cells, 6 of them unknown (the rows above and below).
  EXPECT_TRUE(grid.UnknownNear(inside, 0.1, 0.6));   // 6 needed
  EXPECT_FALSE(grid.UnknownNear(inside, 0.1, 0.7));  // 7 needed
  // At the grid's edge the three cells outside it count too: 7 of 9.
  EXPECT_TRUE(grid.UnknownNear(at_the_border, 0.1, 0.75));
  EXPECT_FALSE(grid.UnknownNear(at_the_border, 0.1, 0.8));
  // The same squares as fractions.
  EXPECT_DOUBLE_EQ(grid.UnknownFraction(inside, 0.1), 6.0 / 9.0);
  EXPECT_DOUBLE_EQ(grid.UnknownFraction(at_the_border, 0.1), 7.0 / 9.0);
  // 0.5 m: 11 x 11 cells around (5, 5), the 10 of the row known.
  EXPECT_DOUBLE_EQ(grid.UnknownFraction(inside, 0.5), 111.0 / 121.0);
  // A second beam along y = 0.65 is learnt: the table is rebuilt.
  grid.AddScan(Pose2{Vec2(0.05, 0.65), 0}, 0.0, 1.0, {0.9f}, 5.0);
  EXPECT_DOUBLE_EQ(grid.UnknownFraction(inside, 0.1), 3.0 / 9.0);
}

TEST(OccupancyGridTest, GrowsByWholeCellsKeepingWhatItKnows) {
  OccupancyGrid grid(TwoMetreGrid());
  // A return 0.05 m inside the left edge: its inflation reached past the edge.
  grid.AddScan(Pose2{Vec2(1.05, 1.05), M_PI}, 0.0, 1.0, {1.0f}, 5.0);
  const Vec2 wall(0.05, 1.05), free(0.55, 1.05);
  int x, y;
  ASSERT_TRUE(grid.CellOf(wall, &x, &y));
  ASSERT_TRUE(grid.Occupied(grid.Index(x, y)));

  EXPECT_FALSE(grid.GrowToCover(Vec2(0.5, 0.5), Vec2(1.5, 1.5)));  // already inside
  ASSERT_TRUE(grid.GrowToCover(Vec2(-1.0, -0.25), Vec2(1.0, 2.5)));
  EXPECT_EQ(grid.width(), 30);   // 10 cells more on the left
  EXPECT_EQ(grid.height(), 28);  // 3 below, 5 above
  EXPECT_NEAR(grid.options().origin.x(), -1.0, 1e-9);
  EXPECT_NEAR(grid.options().origin.y(), -0.3, 1e-9);
  ASSERT_TRUE(grid.CellOf(wall, &x, &y));
  EXPECT_TRUE(grid.Occupied(grid.Index(x, y)));
  EXPECT_LT((grid.Centre(grid.Index(x, y)) - wall).norm(), 1e-9);  // the same cell
  ASSERT_TRUE(grid.CellOf(free, &x, &y));
  EXPECT_TRUE(grid.Free(grid.Index(x, y)));
  // The inflation now reaches into the new cells left of the old edge.
  ASSERT_TRUE(grid.CellOf(Vec2(-0.25, 1.05), &x, &y));
  EXPECT_TRUE(grid.Blocked(grid.Index(x, y)));
  EXPECT_FALSE(grid.Known(grid.Index(x, y)));
  // A planner's scratch sized for the old grid still works.
  PlannerScratch scratch;
  std::vector<Vec2> path;
  double length = 0;
  EXPECT_LT(PlanToNearest(
                grid, Vec2(1.05, 1.05), [](int) { return false; }, 3.0, &scratch, &path, &length),
            0);
  EXPECT_FALSE(grid.GrowToCover(Vec2(-1e6, 0), Vec2(0, 0)));  // beyond 4000 cells a side
}

TEST(PlanToNearestTest, LeadsThroughAGapTheRobotFitsAndNotThroughOneItDoesNot) {
  for (const double gap : {1.2, 0.5}) {
    OccupancyGrid grid(SmallGrid());
    // Seen from two places below the wall, so the far side is known through the gap.
    for (const Vec2& from : {Vec2(0, 0), Vec2(-0.5, -0.5), Vec2(0.5, -0.5)}) {
      for (int i = 0; i < 3; ++i) {
        grid.AddScan(Pose2{from, 0}, -M_PI, M_PI / 180, WallWithGapScan(from, gap), 20.0);
      }
    }
    PlannerScratch scratch;
    std::vector<Vec2> path;
    double length = 0;
    // The first free cell 2 m beyond the wall.
    const int target = PlanToNearest(
        grid, Vec2(0, 0),
        [&](int cell) { return grid.Centre(cell).y() > 3.0 && !grid.Blocked(cell); }, 3.0, &scratch,
        &path, &length);
    if (gap > 1.0) {
      ASSERT_GE(target, 0);
      ASSERT_GE(path.size(), 2u);
      EXPECT_LT((path.front() - Vec2(0, 0)).norm(), 0.1);
      EXPECT_GT(path.back().y(), 3.0);
      for (const Vec2& p : path) {
        if (std::abs(p.y() - 1.0) < 0.1) {
          EXPECT_LT(std::abs(p.x()), 0.6) << "through the gap";
        }
      }
      EXPECT_GE(length, 3.0);
    } else {
      // 0.5 m: every cell of the gap is within the 0.35 m inflation of an edge. Inflated
      // cells are entered only to get out of them, so there is no way through.
      EXPECT_EQ(target, -1) << length;
    }
  }
}

TEST(PlanToNearestTest, AStartInsideTheInflationGetsOutButNotThroughAGapItDoesNotFit) {
  OccupancyGrid grid(SmallGrid());
  for (const Vec2& from : {Vec2(0, 0), Vec2(-0.5, -0.5), Vec2(0.5, -0.5)}) {
    for (int i = 0; i < 3; ++i) {
      grid.AddScan(Pose2{from, 0}, -M_PI, M_PI / 180, WallWithGapScan(from, 0.5), 20.0);
    }
  }
  PlannerScratch scratch;
  std::vector<Vec2> path;
  double length = 0;
  // 0.2 m below the wall, beside the gap: inside the inflation.
  const Vec2 start(0.8, 0.8);
  int sx, sy;
  ASSERT_TRUE(grid.CellOf(start, &sx, &sy));
  ASSERT_TRUE(grid.Blocked(grid.Index(sx, sy)));
  const auto below = [&](int cell) { return grid.Centre(cell).y() < 0.0 && !grid.Blocked(cell); };
  EXPECT_GE(PlanToNearest(grid, start, below, 3.0, &scratch, &path, &length), 0);
  const auto beyond = [&](int cell) { return grid.Centre(cell).y() > 3.0; };
  EXPECT_EQ(PlanToNearest(grid, start, beyond, 3.0, &scratch, &path, &length), -1);
}

TEST(PlanToNearestTest, NoTargetOrAStartOutsideTheGridGivesNone) {
  OccupancyGrid grid(SmallGrid());
  grid.AddScan(Pose2{}, 0.0, 0.01, {2.0f}, 20.0);
  PlannerScratch scratch;
  std::vector<Vec2> path{Vec2(1, 1)};
  double length = 0;
  EXPECT_EQ(PlanToNearest(
                grid, Vec2(0, 0), [](int) { return false; }, 3.0, &scratch, &path, &length),
            -1);
  EXPECT_TRUE(path.empty());
  EXPECT_EQ(PlanToNearest(
                grid, Vec2(50, 50), [](int) { return true; }, 3.0, &scratch, &path, &length),
            -1);
}

TEST(PlanToCheapestTest, AnExtraCostMakesAFartherTargetWinAndTheLengthIsThePathsAlone) {
  OccupancyGrid grid(SmallGrid());
  // Open floor all round: 360 beams of 20 m without a return.
  for (int i = 0; i < 3; ++i) {
    grid.AddScan(Pose2{}, -M_PI, M_PI / 180, std::vector<float>(360, 20.0f), 20.0);
  }
  const int behind = CellAt(grid, -1.05, 0.05), ahead = CellAt(grid, 2.05, 0.05);
  PlannerScratch scratch;
  std::vector<Vec2> path;
  double length = 0;
  auto targets = [&](double behind_extra_m) {
    return [&, behind_extra_m](int cell) {
      if (cell == behind) return behind_extra_m;
      if (cell == ahead) return 0.0;
      return std::numeric_limits<double>::infinity();
    };
  };
  // Without an extra the nearer one (1 m behind) wins; 3 m extra on it, the one 2 m ahead.
  EXPECT_EQ(PlanToCheapest(grid, Vec2(0, 0), targets(0.0), 3.0, &scratch, &path, &length), behind);
  EXPECT_NEAR(length, 1.1, 0.11);
  EXPECT_EQ(PlanToCheapest(grid, Vec2(0, 0), targets(3.0), 3.0, &scratch, &path, &length), ahead);
  EXPECT_NEAR(length, 2.0, 0.11);
  EXPECT_GT(path.back().x(), 1.9);
  // 0.5 m extra is not enough to outweigh the extra 0.9 m of path.
  EXPECT_EQ(PlanToCheapest(grid, Vec2(0, 0), targets(0.5), 3.0, &scratch, &path, &length), behind);
}

TEST(OccupancyGridTest, PlansThroughUnknownCellsOnlyWhenAskedAndNeverThroughWalls) {
  OccupancyGrid grid(SmallGrid());
  // Seen from the origin: a wall along y = 1 with a 2 m gap; nothing behind it is known.
  for (int i = 0; i < 3; ++i) {
    grid.AddScan(Pose2{}, -M_PI, M_PI / 180, WallWithGapScan(Vec2(0, 0), 2.0), 20.0);
  }
  // A target behind the wall, off the gap: unknown, so reachable only through unknown cells.
  const int target = CellAt(grid, 4.05, 3.05);
  ASSERT_FALSE(grid.Known(target));
  auto is_target = [&](int cell) { return cell == target; };
  PlannerScratch scratch;
  std::vector<Vec2> path;
  double length = 0;
  EXPECT_EQ(PlanToNearest(grid, Vec2(0, 0), is_target, 3.0, &scratch, &path, &length), -1);
  auto just_target = [&](int cell) {
    return cell == target ? 0.0 : std::numeric_limits<double>::infinity();
  };
  ASSERT_EQ(PlanToCheapest(grid, Vec2(0, 0), just_target, 3.0, &scratch, &path, &length,
                           /*through_unknown=*/true),
            target);
  // Out through the gap, not across the wall: the path crosses y = 1 within it.
  for (size_t i = 1; i < path.size(); ++i) {
    if (path[i - 1].y() < 1.0 && path[i].y() >= 1.0) {
      EXPECT_LT(std::abs(path[i].x()), 1.0);
    }
  }
  EXPECT_GT(length, (Vec2(4.05, 3.05)).norm());
}

TEST(OccupancyGridTest, RemembersOnlyTheObstaclesTheLiveScanDoesNotSee) {
  OccupancyGrid grid(SmallGrid());
  // A wall along y = 1 with a gap for |x| < 0.25, seen from the origin.
  for (int i = 0; i < 3; ++i) {
    grid.AddScan(Pose2{}, -M_PI, M_PI / 180, WallWithGapScan(Vec2(0, 0), 0.5), 20.0);
  }
  // Without a live scan every occupied cell within 1.2 m is remembered ...
  std::vector<Vec2> remembered;
  grid.AppendOccupiedNear(Pose2{}, 1.2, &remembered);
  ASSERT_FALSE(remembered.empty());
  // ... a cell's point nearest to the robot, up to half a cell nearer than the wall.
  for (const Vec2& p : remembered) EXPECT_GE(p.y(), 0.9) << p.transpose();
  // The live scan sees the part right of the gap: only the left part is remembered.
  std::vector<Vec2> points;
  for (double x = 0.25; x <= 1.3; x += 0.05) points.emplace_back(x, 1.0);
  const size_t live = points.size();
  grid.AppendOccupiedNear(Pose2{}, 1.2, &points);
  ASSERT_GT(points.size(), live);
  for (size_t i = live; i < points.size(); ++i)
    EXPECT_LT(points[i].x(), 0) << points[i].transpose();
}

TEST(LookaheadPointTest, TheFirstPointFarEnoughAfterTheNearest) {
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(1, 0), Vec2(2, 0), Vec2(3, 0)};
  EXPECT_EQ(LookaheadPoint(path, Vec2(1.1, 0.1), 0.8), Vec2(2, 0));
  EXPECT_EQ(LookaheadPoint(path, Vec2(2.9, 0), 0.8), Vec2(3, 0));  // the end
  EXPECT_EQ(LookaheadPoint({}, Vec2(5, 5), 0.8), Vec2(5, 5));
}

}  // namespace
}  // namespace saviour::navigation
