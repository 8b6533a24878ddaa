#include "saviour/comstation/map_merger.h"

#include <gtest/gtest.h>

namespace saviour::comstation {
namespace {

Segment S(double x0, double y0, double x1, double y1) {
  return Segment{Vec2(x0, y0), Vec2(x1, y1), 1.0};
}

TEST(MapMergerTest, TwoRobotsSeeingTheSameWallGiveOneFusedLine) {
  MapMerger merger;
  ASSERT_EQ(merger.AddSegments("robot1", 1, {}, {S(0, 0, 4, 0)}), SegmentUpdate::kAppended);
  // robot2 sees the same wall 3 cm off and overlapping, plus a wall of its own.
  ASSERT_EQ(merger.AddSegments("robot2", 1, {}, {S(3, 0.03, 7, 0.03), S(7, 0, 7, 3)}),
            SegmentUpdate::kAppended);
  const auto& merged = merger.Merged();
  ASSERT_EQ(merged.size(), 2u);
  const MergedSegment* wall = nullptr;
  for (const auto& m : merged) {
    if (std::abs(m.segment.start.y() - m.segment.end.y()) < 0.1) wall = &m;
  }
  ASSERT_NE(wall, nullptr);
  EXPECT_EQ(wall->robot_mask, 0b11u);
  const double x_lo = std::min(wall->segment.start.x(), wall->segment.end.x());
  const double x_hi = std::max(wall->segment.start.x(), wall->segment.end.x());
  EXPECT_NEAR(x_lo, 0.0, 0.02);
  EXPECT_NEAR(x_hi, 7.0, 0.02);
  EXPECT_NEAR(wall->segment.start.y(), 0.015, 0.02);
}

TEST(MapMergerTest, ParallelWallsApartAndPerpendicularWallsStaySeparate) {
  const auto merged = FuseSegments(
      {{0, S(0, 0, 4, 0)}, {1, S(0, 0.5, 4, 0.5)}, {1, S(2, -1, 2, 1)}, {0, S(6, 0, 9, 0)}},
      FusionOptions{});
  EXPECT_EQ(merged.size(), 4u);  // 0.5 m apart, crossing, and 2 m gap along the line
}

TEST(MapMergerTest, ReversedDirectionStillFuses) {
  const auto merged =
      FuseSegments({{0, S(0, 0, 4, 0)}, {1, S(3.5, 0.02, 1, 0.02)}}, FusionOptions{});
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].robot_mask, 0b11u);
  EXPECT_EQ(merged[0].first_robot, 0);  // more of it came from robot 0
}

TEST(MapMergerTest, DuplicateSequenceNumbersAreIgnored) {
  MapMerger merger;
  EXPECT_EQ(merger.AddSegments("robot1", 1, {}, {S(0, 0, 1, 0)}), SegmentUpdate::kAppended);
  EXPECT_EQ(merger.AddSegments("robot1", 1, {}, {S(5, 5, 6, 5)}), SegmentUpdate::kDuplicate);
  EXPECT_EQ(merger.RobotSegments("robot1").size(), 1u);
  EXPECT_EQ(merger.Stats("robot1").duplicates, 1u);
}

TEST(MapMergerTest, GapIsFilledByTheNextSegmentMap) {
  MapMerger merger;
  merger.AddSegments("robot1", 1, {}, {S(0, 0, 1, 0)});
  EXPECT_EQ(merger.AddSegments("robot1", 3, {}, {S(2, 0, 3, 0)}), SegmentUpdate::kGap);
  EXPECT_EQ(merger.Stats("robot1").missing, 1u);
  EXPECT_EQ(merger.AddSegments("robot1", 4, {}, {S(4, 0, 5, 0)}), SegmentUpdate::kAppended);
  // The SegmentMap covers 1..3 (including the lost number 2); number 4 stays on top of it.
  ASSERT_TRUE(merger.SetSegmentMap("robot1", 3, {S(0, 0, 1, 0), S(1, 1, 2, 1), S(2, 0, 3, 0)}));
  const RobotMapStats stats = merger.Stats("robot1");
  EXPECT_EQ(stats.missing, 0u);
  EXPECT_EQ(stats.base_sequence, 3u);
  EXPECT_EQ(stats.last_sequence, 4u);
  EXPECT_EQ(merger.RobotSegments("robot1").size(), 4u);
  // A late copy of number 2 is now a duplicate.
  EXPECT_EQ(merger.AddSegments("robot1", 2, {}, {S(9, 9, 10, 9)}), SegmentUpdate::kDuplicate);
}

TEST(MapMergerTest, LateArrivalFillsAGap) {
  MapMerger merger;
  merger.AddSegments("robot1", 1, {}, {S(0, 0, 1, 0)});
  merger.AddSegments("robot1", 3, {}, {S(2, 0, 3, 0)});
  EXPECT_EQ(merger.AddSegments("robot1", 2, {}, {S(1, 0, 2, 0)}), SegmentUpdate::kFilledGap);
  EXPECT_EQ(merger.Stats("robot1").missing, 0u);
}

TEST(MapMergerTest, SegmentMapAfterLoopClosureReplacesEarlierSegments) {
  MapMerger merger;
  merger.AddSegments("robot1", 1, {}, {S(0, 0, 4, 0)});
  merger.AddSegments("robot1", 2, {}, {S(4, 0, 4, 4)});
  // The closure moved the map 0.3 m up: the same coverage, new coordinates.
  ASSERT_TRUE(merger.SetSegmentMap("robot1", 2, {S(0, 0.3, 4, 0.3), S(4, 0.3, 4, 4.3)}));
  const auto segments = merger.RobotSegments("robot1");
  ASSERT_EQ(segments.size(), 2u);
  for (const Segment& s : segments) EXPECT_GE(std::min(s.start.y(), s.end.y()), 0.29);
  // An older SegmentMap arriving late changes nothing.
  EXPECT_FALSE(merger.SetSegmentMap("robot1", 1, {S(0, 0, 4, 0)}));
  EXPECT_EQ(merger.RobotSegments("robot1").size(), 2u);
}

TEST(MapMergerTest, NonFiniteInputIsRejected) {
  MapMerger merger;
  EXPECT_EQ(merger.AddSegments("robot1", 1, {}, {S(0, 0, NAN, 0)}), SegmentUpdate::kRejected);
  EXPECT_EQ(merger.AddSegments("robot1", 0, {}, {S(0, 0, 1, 0)}), SegmentUpdate::kRejected);
  EXPECT_FALSE(merger.SetSegmentMap("robot1", 5, {S(0, 0, 1, INFINITY)}));
  EXPECT_TRUE(merger.RobotSegments("robot1").empty());
  EXPECT_TRUE(merger.Merged().empty());
}

TEST(MapMergerTest, TransformMovesARobotsSegmentsIntoTheMap) {
  MapMerger merger;
  merger.AddSegments("robot1", 1, {}, {S(0, 0, 1, 0)});
  merger.SetTransform("robot1", Rigid2{Vec2(10, 5), M_PI / 2});
  const auto segments = merger.RobotSegments("robot1");
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_NEAR(segments[0].end.x(), 10.0, 1e-9);
  EXPECT_NEAR(segments[0].end.y(), 6.0, 1e-9);
}

TEST(MapMergerTest, SegmentsWhereARobotDroveAreDropped) {
  // robot2 drove along y = 2; robot1's laser saw it pass as a short line 0.28 m to its side.
  std::vector<Vec2> trajectory;
  for (double x = 0; x <= 5; x += 0.1) trajectory.emplace_back(x, 2.0);
  std::vector<std::pair<int, Segment>> segments = {
      {0, S(1.0, 2.28, 1.5, 2.28)},  // the teammate: goes
      {0, S(0.0, 2.6, 5.0, 2.6)},    // a wall 0.6 m from its path: stays
      {0, S(4.8, 1.7, 6.5, 1.7)},    // a wall mostly beyond the path's end: stays
      {1, S(2.0, 1.8, 2.4, 1.8)},    // another ghost: goes
  };
  EXPECT_EQ(DropSegmentsOnTrajectories(&segments, trajectory, 0.33), 2u);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].second.start.y(), 2.6);
  EXPECT_EQ(segments[1].second.start.y(), 1.7);
  EXPECT_EQ(DropSegmentsOnTrajectories(&segments, {}, 0.33), 0u);
}

}  // namespace
}  // namespace saviour::comstation
