#include "saviour/simulator/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::simulator {
namespace {

TEST(GeometryTest, RayHitsSegmentAtPerpendicularDistance) {
  const Segment wall{{3, -1}, {3, 1}};
  auto t = RaySegmentDistance({0, 0}, {1, 0}, wall);
  ASSERT_TRUE(t.has_value());
  EXPECT_DOUBLE_EQ(*t, 3.0);
}

TEST(GeometryTest, RayMissesSegmentBehindBesideOrParallel) {
  const Segment wall{{3, -1}, {3, 1}};
  EXPECT_FALSE(RaySegmentDistance({0, 0}, {-1, 0}, wall).has_value());
  EXPECT_FALSE(RaySegmentDistance({0, 2}, {1, 0}, wall).has_value());
  EXPECT_FALSE(RaySegmentDistance({0, 0}, {0, 1}, Segment{{1, 0}, {1, 0}}).has_value());
  EXPECT_FALSE(RaySegmentDistance({0, 0}, {1, 0}, Segment{{1, 1}, {5, 1}}).has_value());
}

TEST(GeometryTest, RayAt45DegreesHitsAtSqrt2TimesDistance) {
  auto t = RaySegmentDistance({0, 0}, Vec2(1, 1).normalized(), Segment{{2, -10}, {2, 10}});
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2 * std::sqrt(2.0), 1e-12);
}

TEST(GeometryTest, RayCircle) {
  auto t = RayCircleDistance({0, 0}, {1, 0}, Circle{{5, 0}, 1});
  ASSERT_TRUE(t.has_value());
  EXPECT_DOUBLE_EQ(*t, 4.0);
  EXPECT_FALSE(RayCircleDistance({0, 0}, {1, 0}, Circle{{5, 2}, 1}).has_value());
  EXPECT_FALSE(RayCircleDistance({0, 0}, {-1, 0}, Circle{{5, 0}, 1}).has_value());
  EXPECT_EQ(*RayCircleDistance({5, 0.5}, {1, 0}, Circle{{5, 0}, 1}), 0.0);
}

TEST(GeometryTest, RayWallMeetsTheFlankTheEndAndItsInside) {
  const Segment line{{2, -1}, {2, 1}};
  const WallShape wall{line, 0.1, 0.1, 0.1};  // 0.2 m thick round x = 2, ends at y = -1.1, 1.1
  EXPECT_NEAR(*RayWallDistance({0, 0}, {1, 0}, wall), 1.9, 1e-12);
  // Along the wall's line, where a bare segment is invisible, its end answers.
  EXPECT_FALSE(RaySegmentDistance({2, -3}, {0, 1}, line).has_value());
  EXPECT_NEAR(*RayWallDistance({2, -3}, {0, 1}, wall), 1.9, 1e-12);
  EXPECT_NEAR(*RayWallDistance({2, -3}, {0, 1}, WallShape{line, 0.1, 0, 0.1}), 2.0, 1e-12);
  // The end reaches as far as it is extended, no further.
  EXPECT_NEAR(*RayWallDistance({0, 1.05}, {1, 0}, wall), 1.9, 1e-12);
  EXPECT_FALSE(RayWallDistance({0, 1.15}, {1, 0}, wall).has_value());
  EXPECT_FALSE(RayWallDistance({0, 1.05}, {1, 0}, WallShape{line, 0.1, 0.1, 0}).has_value());
  EXPECT_EQ(*RayWallDistance({2.05, 0}, {1, 0}, wall), 0.0);  // starts in the wall
  EXPECT_FALSE(RayWallDistance({0, 0}, {-1, 0}, wall).has_value());
  EXPECT_EQ(RayWallDistance({0, 0}, {1, 0}, WallShape{line}),
            RaySegmentDistance({0, 0}, {1, 0}, line));
}

TEST(GeometryTest, PointWallDistanceIsToTheRectanglesSurface) {
  const WallShape wall{{{2, -1}, {2, 1}}, 0.1, 0.1, 0.1};
  EXPECT_NEAR(PointWallDistance({1, 0}, wall), 0.9, 1e-12);
  EXPECT_NEAR(PointWallDistance({2, 1.5}, wall), 0.4, 1e-12);
  EXPECT_NEAR(PointWallDistance({2.5, 1.5}, wall), std::hypot(0.4, 0.4), 1e-12);
  EXPECT_EQ(PointWallDistance({2.05, 1.05}, wall), 0.0);
  EXPECT_NEAR(PointWallDistance({2, 1.5}, WallShape{wall.segment, 0.1, 0.1, 0}), 0.5, 1e-12);
  EXPECT_NEAR(PointWallDistance({3, 0.5}, WallShape{wall.segment}), 1.0, 1e-12);
}

TEST(GeometryTest, SegmentsIntersectIncludingTouching) {
  EXPECT_TRUE(SegmentsIntersect({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}));
  EXPECT_TRUE(SegmentsIntersect({{0, 0}, {2, 0}}, {{2, 0}, {2, 5}}));   // shared end point
  EXPECT_TRUE(SegmentsIntersect({{0, 0}, {4, 0}}, {{2, 0}, {6, 0}}));   // collinear overlap
  EXPECT_FALSE(SegmentsIntersect({{0, 0}, {4, 0}}, {{5, 0}, {6, 0}}));  // collinear apart
  EXPECT_FALSE(SegmentsIntersect({{0, 0}, {2, 0}}, {{1, 0.1}, {1, 3}}));
}

TEST(GeometryTest, PointSegmentDistance) {
  EXPECT_DOUBLE_EQ(PointSegmentDistance({1, 2}, {{0, 0}, {4, 0}}), 2.0);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({7, 4}, {{0, 0}, {4, 0}}), 5.0);  // beyond the end
  EXPECT_DOUBLE_EQ(PointSegmentDistance({1, 1}, {{0, 0}, {0, 0}}), std::sqrt(2.0));
}

TEST(GeometryTest, NormalizeAngle) {
  EXPECT_NEAR(NormalizeAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(0.5), 0.5, 1e-12);
  EXPECT_NEAR(NormalizeAngle(M_PI), -M_PI, 1e-12);
}

}  // namespace
}  // namespace saviour::simulator
