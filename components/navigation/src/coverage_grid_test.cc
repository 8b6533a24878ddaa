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
  // part of the 60 degree +x cone, so the pull leads outside that cone.
  grid.AddScan(Pose2{Vec2(0, 0), 0}, Fan(-M_PI, M_PI, 361, 6.0, true));
  const Vec2 pull = grid.Attraction(Vec2(0, 0));
  EXPECT_NEAR(pull.norm(), 1.0, 1e-9);
  EXPECT_GT(std::abs(std::atan2(pull.y(), pull.x())), M_PI / 6) << pull.transpose();

  // Everything seen and cleared: nothing attracts any more.
  CoverageOptions wide;
  wide.camera_fov_rad = 2 * M_PI;
  wide.clear_range_m = 100;
  CoverageGrid all(wide);
  all.AddScan(Pose2{Vec2(0, 0), 0}, Fan(-M_PI, M_PI, 361, 5.0, true));
  EXPECT_EQ(all.Attraction(Vec2(0, 0)), Vec2::Zero());
  EXPECT_DOUBLE_EQ(all.cleared_fraction(), 1.0);
}

TEST(CoverageGridTest, AttractionLeadsThroughTheDoorNotThroughTheWall) {
  // A 3 x 3 m room with a door in its right wall at y 2.0..2.9, a large unseen room beyond.
  // The robot at (1, 0.7): the nearest unseen floor in a straight line is right through the
  // wall; along the floor it is up through the door.
  const Vec2 robot(1, 0.7);
  std::vector<Beam> beams;
  for (int i = 0; i < 360; ++i) {
    const double angle = -M_PI + 2 * M_PI * i / 360;
    const Vec2 d(std::cos(angle), std::sin(angle));
    double range = 12.0;
    auto wall = [&](double t, bool in_wall) {
      if (t > 0 && in_wall) range = std::min(range, t);
    };
    if (std::abs(d.x()) > 1e-9) {
      const double left = (0 - robot.x()) / d.x(), right = (3 - robot.x()) / d.x();
      wall(left, std::abs(robot.y() + left * d.y() - 1.5) <= 1.5);
      const double y = robot.y() + right * d.y();
      wall(right, y >= 0 && y <= 3 && !(y > 2.0 && y < 2.9));
    }
    if (std::abs(d.y()) > 1e-9) {
      const double bottom = (0 - robot.y()) / d.y(), top = (3 - robot.y()) / d.y();
      wall(bottom, robot.x() + bottom * d.x() <= 3);
      wall(top, robot.x() + top * d.x() <= 3);
    }
    beams.push_back({angle, range, range < 12.0});
  }
  // The camera has swept the whole small room (everything within 2.6 m): only the far room
  // is left.
  CoverageOptions options;
  options.camera_fov_rad = 2 * M_PI;
  options.clear_range_m = 2.6;
  CoverageGrid grid(options);
  grid.AddScan(Pose2{robot, 0}, beams);
  const Vec2 pull = grid.Attraction(robot);
  ASSERT_NEAR(pull.norm(), 1.0, 1e-9);
  EXPECT_GT(pull.y(), 0.5) << "points at the wall, not the door: " << pull.transpose();
  EXPECT_GT(pull.x(), 0.0) << pull.transpose();
}

TEST(CoverageGridTest, BadBeamsAreIgnored) {
  CoverageGrid grid(CoverageOptions{});
  grid.AddScan(Pose2{}, {{0, NAN, true}, {0, -1, true}, {0, INFINITY, false}});
  EXPECT_EQ(grid.traversable_cells(), 0u);
}

}  // namespace
}  // namespace saviour::navigation
