#include "saviour/slam/segment_map.h"

#include <gtest/gtest.h>

namespace saviour::slam {
namespace {

Segment Seg(double x0, double y0, double x1, double y1, int n = 20) {
  Segment s;
  s.start = {x0, y0};
  s.end = {x1, y1};
  s.num_points = n;
  s.rms_m = 0.01;
  s.weight = s.length() / 0.02;
  return s;
}

TEST(SegmentMapTest, RepeatedObservationsFuseIntoOne) {
  SegmentMap map(CreateSegmentMapOptions());
  for (int i = 0; i < 50; ++i) {
    const double jitter = 0.01 * ((i % 3) - 1);
    map.Insert(Seg(0.0 + 0.02 * i, jitter, 3.0 + 0.02 * i, jitter), i);
  }
  EXPECT_EQ(map.alive_count(), 1);
  const auto q = map.Query({1.5, 0.0}, 1.0);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_NEAR(std::min(q[0].start.x(), q[0].end.x()), 0.0, 1e-6);
  EXPECT_NEAR(std::max(q[0].start.x(), q[0].end.x()), 3.98, 1e-6);
  EXPECT_NEAR(q[0].start.y(), 0.0, 0.01);
}

TEST(SegmentMapTest, CollinearPiecesJoinAndBridge) {
  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 2, 0), 0);
  map.Insert(Seg(3, 0, 5, 0), 0);
  EXPECT_EQ(map.alive_count(), 2);           // 1 m gap: separate walls (a doorway)
  map.Insert(Seg(1.9, 0.01, 3.1, 0.01), 1);  // fills the gap: all three become one
  EXPECT_EQ(map.alive_count(), 1);
}

TEST(SegmentMapTest, ParallelButOffsetOrCrossingStaySeparate) {
  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 4, 0), 0);
  map.Insert(Seg(0, 0.3, 4, 0.3), 0);  // other side of a thin wall
  map.Insert(Seg(2, -1, 2, 1), 0);     // perpendicular
  EXPECT_EQ(map.alive_count(), 3);
}

TEST(SegmentMapTest, QueryReturnsOnlyNearbySegments) {
  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 1, 0), 0);
  map.Insert(Seg(30, 30, 31, 30), 0);
  EXPECT_EQ(map.Query({0, 0}, 5.0).size(), 1u);
  EXPECT_EQ(map.Query({15, 15}, 5.0).size(), 0u);
}

TEST(SegmentMapTest, ReanchorMovesSegmentsWithTheirKeyframe) {
  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 2, 0), 0);
  map.Insert(Seg(0, 1, 2, 1), 1);
  // Keyframe 1 moves down by 1 m: its wall lands on keyframe 0's and fuses.
  map.Reanchor({Pose2(), Pose2(0.0, -1.0, 0.0)});
  EXPECT_EQ(map.alive_count(), 1);
}

// Segments face the side they were seen from: a 5 cm wall seen from both sides is two segments.
TEST(SegmentMapTest, TheTwoFacesOfAThinWallStayApart) {
  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 4, 0), 0);
  map.Insert(Seg(4, 0.05, 0, 0.05), 1);
  EXPECT_EQ(map.alive_count(), 2);
  map.Insert(Seg(1, 0.02, 3, 0.02), 2);  // the first face again
  EXPECT_EQ(map.alive_count(), 2);
}

TEST(SegmentMapTest, CoversOnlyWhatAMapSegmentAlreadySpans) {
  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 4, 0), 0);
  EXPECT_TRUE(map.Covers(Seg(1, 0.01, 3, 0.01), 0.05));  // inside, within the fuse band
  EXPECT_TRUE(map.Covers(Seg(0.5, 0, 3.02, 0), 0.05));   // within margin
  EXPECT_FALSE(map.Covers(Seg(3, 0, 1, 0), 0.05));       // reversed: the wall's other face
  EXPECT_FALSE(map.Covers(Seg(3, 0, 4.5, 0), 0.05));     // extends the wall by 0.5 m
  EXPECT_FALSE(map.Covers(Seg(1, 0.3, 3, 0.3), 0.05));   // parallel, 0.3 m off
  EXPECT_FALSE(map.Covers(Seg(2, -1, 2, 1), 0.05));      // crossing
  EXPECT_FALSE(SegmentMap(CreateSegmentMapOptions()).Covers(Seg(0, 0, 1, 0), 0.05));  // empty
}

}  // namespace
}  // namespace saviour::slam
