#include "saviour/navigation/coverage_grid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::navigation {
namespace {

std::vector<Beam> Fan(double from, double to, int count, double range, bool hit) {
  std::vector<Beam> beams;
  for (int i = 0; i < count; ++i)
    beams.push_back({from + (to - from) * i / (count - 1), range, hit});
  return beams;
}

TEST(CoverageGridTest, LaserMarksTraversableAndTheCameraClearsWhatItSees) {
  CoverageGrid grid(CoverageOptions{});
  const Pose2 pose{Vec2(0, 0), 0};
  grid.AddScan(pose, Fan(-M_PI / 2, M_PI / 2, 181, 8.0, true));
  EXPECT_GT(grid.traversable_cells(), 50u);
  EXPECT_GT(grid.cleared_cells(), 5u);
  EXPECT_LT(grid.cleared_fraction(), 0.5);  // the camera sees 60 degrees out to 3.5 m only
  // What is left attracts sideways and forward, not backwards.
  const Vec2 pull = grid.Attraction(pose.position);
  EXPECT_GT(pull.norm(), 0.05);
  EXPECT_LE(pull.norm(), 1.0 + 1e-9);
}

TEST(CoverageGridTest, AttractionPointsToTheUnclearedSide) {
  CoverageGrid grid(CoverageOptions{});
  // A full circle of laser around the robot looking along +x: the camera clears the near
  // part of the +x cone, so what is left nearby lies mostly behind.
  grid.AddScan(Pose2{Vec2(0, 0), 0}, Fan(-M_PI, M_PI, 361, 6.0, true));
  EXPECT_LT(grid.Attraction(Vec2(0, 0)).x(), -0.05);

  // Everything seen and cleared: nothing attracts any more.
  CoverageOptions wide;
  wide.camera_fov_rad = 2 * M_PI;
  wide.clear_range_m = 100;
  CoverageGrid all(wide);
  all.AddScan(Pose2{Vec2(0, 0), 0}, Fan(-M_PI, M_PI, 361, 5.0, true));
  EXPECT_EQ(all.Attraction(Vec2(0, 0)), Vec2::Zero());
  EXPECT_DOUBLE_EQ(all.cleared_fraction(), 1.0);
}

TEST(CoverageGridTest, BadBeamsAreIgnored) {
  CoverageGrid grid(CoverageOptions{});
  grid.AddScan(Pose2{}, {{0, NAN, true}, {0, -1, true}, {0, INFINITY, false}});
  EXPECT_EQ(grid.traversable_cells(), 0u);
}

}  // namespace
}  // namespace saviour::navigation
