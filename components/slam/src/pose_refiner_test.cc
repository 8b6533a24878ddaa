#include "saviour/slam/pose_refiner.h"

#include <gtest/gtest.h>

#include <random>
#include <utility>

#include "saviour/slam/line_extractor.h"
#include "synthetic_world.h"

namespace saviour::slam {
namespace {

std::vector<ScanPoint> PointsOf(const ExtractionResult& e) {
  std::vector<ScanPoint> out;
  for (size_t i = 0; i < e.points.size(); ++i) {
    out.push_back({e.points[i], e.segments[e.point_segment[i]].direction()});
  }
  return out;
}

std::vector<Segment> WallSegments(const std::vector<testing::Wall>& walls) {
  std::vector<Segment> out;
  for (const auto& w : walls) {
    Segment s;
    s.start = w.a;
    s.end = w.b;
    s.num_points = 100;
    out.push_back(s);
  }
  return out;
}

TEST(PoseRefinerTest, RecoversOffsetInLRoom) {
  std::mt19937 rng(42);
  const auto walls = testing::LRoom();
  const Pose2 truth(4.0, 2.0, DegToRad(20.0));
  const LaserScan scan = testing::Cast(walls, truth, 361, 0.01, &rng);
  const LineExtractor extractor(CreateLineExtractorOptions());
  const ExtractionResult e = extractor.Extract(scan);
  ASSERT_TRUE(e.ok) << e.error;
  const std::vector<Segment> map = WallSegments(walls);
  const SegmentIndex index(map, 0.5, 0.35);
  const PoseRefiner refiner(CreatePoseRefinerOptions());
  const Pose2 guess(truth.x + 0.12, truth.y - 0.08, truth.theta + DegToRad(2.0));
  const RefineResult r = refiner.Refine(PointsOf(e), index, guess);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.degenerate);
  EXPECT_NEAR(r.pose.x, truth.x, 0.01);
  EXPECT_NEAR(r.pose.y, truth.y, 0.01);
  EXPECT_NEAR(RadToDeg(r.pose.theta), RadToDeg(truth.theta), 0.1);
}

// Walls 0.1 m thick, mapped from both sides: each face is a segment facing its side. A guess
// 0.07 m off puts the scan's points nearer the outer faces; only the faces towards the
// sensor may match them, so the pose still comes out right.
TEST(PoseRefinerTest, MatchesOnlyTheFacesTowardsTheSensor) {
  std::mt19937 rng(3);
  const auto walls = testing::Room(-3, -2, 5, 4);  // counter-clockwise: faces the inside
  const Pose2 truth(0.5, 0.3, DegToRad(10.0));
  const LaserScan scan = testing::Cast(walls, truth, 361, 0.01, &rng);
  const ExtractionResult e = LineExtractor(CreateLineExtractorOptions()).Extract(scan);
  ASSERT_TRUE(e.ok) << e.error;
  std::vector<Segment> map = WallSegments(walls);
  for (Segment outer : WallSegments(testing::Room(-3.1, -2.1, 5.1, 4.1))) {
    std::swap(outer.start, outer.end);  // facing the outside
    map.push_back(outer);
  }
  const SegmentIndex index(map, 0.5, 0.35);
  const Pose2 guess(truth.x + 0.07, truth.y + 0.07, truth.theta);
  const RefineResult r = PoseRefiner(CreatePoseRefinerOptions()).Refine(PointsOf(e), index, guess);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.pose.x, truth.x, 0.01);
  EXPECT_NEAR(r.pose.y, truth.y, 0.01);
}

TEST(PoseRefinerTest, CorridorKeepsAxisFromGuess) {
  std::mt19937 rng(7);
  const auto walls = testing::Corridor();
  const Pose2 truth(3.0, 0.2, DegToRad(5.0));
  const LaserScan scan = testing::Cast(walls, truth, 181, 0.01, &rng, 20.0);
  LineExtractorOptions lo = CreateLineExtractorOptions();
  lo.max_range_m = 15.0;
  const ExtractionResult e = LineExtractor(lo).Extract(scan);
  ASSERT_TRUE(e.ok) << e.error;
  const std::vector<Segment> map = WallSegments(walls);
  const SegmentIndex index(map, 0.5, 0.35);
  const Pose2 guess(truth.x + 0.3, truth.y + 0.1, truth.theta - DegToRad(1.5));
  const RefineResult r = PoseRefiner(CreatePoseRefinerOptions()).Refine(PointsOf(e), index, guess);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.degenerate);
  EXPECT_NEAR(r.pose.x, guess.x, 1e-6);  // unobservable: stays at the guess
  EXPECT_NEAR(r.pose.y, truth.y, 0.01);
  EXPECT_NEAR(RadToDeg(r.pose.theta), RadToDeg(truth.theta), 0.15);
}

TEST(PoseRefinerTest, TooFewMatchesIsNotOk) {
  std::vector<Segment> map = WallSegments(testing::Room(0, 0, 1, 1));
  const SegmentIndex index(map, 0.5, 0.35);
  std::vector<ScanPoint> points = {{{50, 50}, {1, 0}}};
  const RefineResult r = PoseRefiner(CreatePoseRefinerOptions()).Refine(points, index, Pose2());
  EXPECT_FALSE(r.ok);
}

}  // namespace
}  // namespace saviour::slam
