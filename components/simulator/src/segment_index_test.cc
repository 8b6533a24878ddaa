#include "saviour/simulator/segment_index.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace saviour::simulator {
namespace {

std::vector<WorldSegment> Room(double w, double h) {
  return {{{{0, 0}, {w, 0}}}, {{{w, 0}, {w, h}}}, {{{w, h}, {0, h}}}, {{{0, h}, {0, 0}}}};
}

TEST(SegmentIndexTest, RaysInsideASquareRoom) {
  const SegmentIndex index(Room(10, 10));
  EXPECT_NEAR(index.CastRay({5, 5}, {1, 0}, 20), 5.0, 1e-12);
  EXPECT_NEAR(index.CastRay({5, 5}, {0, -1}, 20), 5.0, 1e-12);
  EXPECT_NEAR(index.CastRay({5, 5}, Vec2(1, 1).normalized(), 20), 5 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(index.CastRay({1, 1}, {1, 0}, 3), 3.0, 1e-12);  // nothing within range
}

TEST(SegmentIndexTest, RayAlongACellBorderFindsTheWall) {
  // y = 3 is a cell border of the 1 m grid.
  const SegmentIndex index({{{{6, 2}, {6, 4}}}});
  EXPECT_NEAR(index.CastRay({0.5, 3}, {1, 0}, 20), 5.5, 1e-12);
}

TEST(SegmentIndexTest, RaysFromOutsideTheGridStillHit) {
  const SegmentIndex index({{{{0, 0}, {0, 10}}}});
  EXPECT_NEAR(index.CastRay({-15, 5}, {1, 0}, 20), 15.0, 1e-12);
}

// A random world of 400 short segments, cast at from 5000 random rays, against a loop over
// every segment; with `thickness_m` the walls are rectangles (random segments never touch, so
// every end is free).
void ExpectAgreesWithBruteForce(double thickness_m) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> coord(0, 50), unit(-1, 1), angle(-M_PI, M_PI);
  std::vector<WorldSegment> segments;
  for (int i = 0; i < 400; ++i) {
    const Vec2 a(coord(rng), coord(rng));
    segments.push_back({{a, a + Vec2(unit(rng), unit(rng)) * 4}});
  }
  const SegmentIndex index(segments, 1.3, thickness_m);
  for (int i = 0; i < 5000; ++i) {
    const Vec2 origin(coord(rng), coord(rng));
    const double a = angle(rng);
    const Vec2 direction(std::cos(a), std::sin(a));
    double expected = 20, clearance = 3;
    for (const auto& s : segments) {
      const WallShape wall{s.segment, thickness_m / 2};
      auto t = RayWallDistance(origin, direction, wall);
      if (t && *t < expected) {
        expected = *t;
      }
      clearance = std::min(clearance, PointWallDistance(origin, wall));
    }
    ASSERT_NEAR(index.CastRay(origin, direction, 20), expected, 1e-9) << "ray " << i;
    ASSERT_NEAR(index.Clearance(origin, 3), clearance, 1e-9) << "point " << i;
  }
}

TEST(SegmentIndexTest, AgreesWithBruteForceOnRandomWorlds) { ExpectAgreesWithBruteForce(0); }

TEST(SegmentIndexTest, AgreesWithBruteForceWithThickWalls) { ExpectAgreesWithBruteForce(0.3); }

TEST(SegmentIndexTest, AThickWallSeenEndOnReturnsTheRay) {
  // A door jamb: the wall ends at x = 4 and the robot stands on its line.
  const SegmentIndex thin({{{{4, 0}, {10, 0}}}}), thick({{{{4, 0}, {10, 0}}}}, 1.0, 0.1);
  EXPECT_NEAR(thin.CastRay({1, 0}, {1, 0}, 20), 20.0, 1e-12);
  EXPECT_NEAR(thick.CastRay({1, 0}, {1, 0}, 20), 3.0, 1e-12);    // a free end: no further
  EXPECT_NEAR(thick.CastRay({5, 3}, {0, -1}, 20), 2.95, 1e-12);  // the flank, 5 cm off the line
}

TEST(SegmentIndexTest, JoinedWallsCloseTheirCornerAndFreeEndsKeepTheOpening) {
  // A corner at (4, 0), and a second wall from (5, 0) leaving a 1 m opening next to it.
  const SegmentIndex index({{{{0, 0}, {4, 0}}}, {{{4, 0}, {4, 3}}}, {{{5, 0}, {9, 0}}}}, 1.0, 0.1);
  // Just outside the corner, in the square neither wall's line reaches: filled.
  EXPECT_NEAR(index.CastRay({4.5, -0.03}, {-1, 0}, 20), 0.45, 1e-12);
  EXPECT_EQ(index.Clearance({4.03, -0.03}, 1), 0.0);
  // The opening between the corner's wall face (x = 4.05) and the free end at x = 5.
  EXPECT_NEAR(index.CastRay({4.5, 0}, {1, 0}, 20), 0.5, 1e-12);
  EXPECT_NEAR(index.CastRay({4.5, 0}, {-1, 0}, 20), 0.45, 1e-12);
}

TEST(SegmentIndexTest, CountsEachCrossedSegmentOnce) {
  // Three parallel walls, each spanning several cells; a long diagonal crosses all of them.
  std::vector<WorldSegment> walls;
  for (double x : {2.0, 5.0, 8.0}) {
    walls.push_back({{{x, -10}, {x, 10}}});
  }
  walls.push_back({{{0, 5}, {10, 5}}, SurfaceKind::kDebris});
  const SegmentIndex index(walls);
  auto all = [](SurfaceKind) { return true; };
  auto no_debris = [](SurfaceKind k) { return k != SurfaceKind::kDebris; };
  EXPECT_EQ(index.CountCrossings({0, 0}, {10, 0}, all), 3);
  EXPECT_EQ(index.CountCrossings({0, 0}, {10, 8}, all), 4);
  EXPECT_EQ(index.CountCrossings({0, 0}, {10, 8}, no_debris), 3);
  EXPECT_EQ(index.CountCrossings({0, 0}, {4, 0}, all), 1);
  EXPECT_EQ(index.CountCrossings({2.5, 0}, {4.5, 0}, all), 0);
  EXPECT_EQ(index.CountCrossings({0, 11}, {10, 11}, all), 0);  // passes above the walls' ends
}

TEST(SegmentIndexTest, Clearance) {
  const SegmentIndex index(Room(10, 10));
  EXPECT_NEAR(index.Clearance({1, 5}, 2), 1.0, 1e-12);
  EXPECT_NEAR(index.Clearance({5, 5}, 2), 2.0, 1e-12);  // capped at the search radius
  EXPECT_NEAR(index.Clearance({0.3, 0.4}, 2), 0.3, 1e-12);
}

TEST(SegmentIndexTest, ClearanceIsToTheWallsSurface) {
  const SegmentIndex index(Room(10, 10), 1.0, 0.2);
  EXPECT_NEAR(index.Clearance({1, 5}, 2), 0.9, 1e-12);
  EXPECT_NEAR(index.Clearance({0.05, 5}, 2), 0.0, 1e-12);  // inside the wall
  EXPECT_NEAR(index.thickness_m(), 0.2, 1e-12);
}

}  // namespace
}  // namespace saviour::simulator
