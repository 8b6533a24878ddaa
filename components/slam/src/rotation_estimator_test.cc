#include "saviour/slam/rotation_estimator.h"

#include <gtest/gtest.h>

#include <random>

#include "saviour/slam/line_extractor.h"
#include "synthetic_world.h"

namespace saviour::slam {
namespace {

std::vector<Segment> Extract(const std::vector<testing::Wall>& walls, const Pose2& pose,
                             std::mt19937* rng) {
  const ExtractionResult r = LineExtractor(CreateLineExtractorOptions())
                                 .Extract(testing::Cast(walls, pose, 361, 0.01, rng));
  EXPECT_TRUE(r.ok) << r.error;
  return r.segments;
}

std::vector<Segment> Place(const Pose2& pose, const std::vector<Segment>& segs) {
  std::vector<Segment> out;
  for (const Segment& s : segs) out.push_back(TransformSegment(pose, s));
  return out;
}

// The reference scan is placed at its true pose; the current one at a prior whose heading is
// off by `error_deg`. The estimator must return -error (the correction).
void ExpectRecovers(double error_deg, const std::vector<testing::Wall>& walls, uint32_t seed) {
  std::mt19937 rng(seed);
  const Pose2 ref_pose(3.0, 2.0, DegToRad(10.0));
  const Pose2 cur_pose = ref_pose * Pose2(0.4, 0.1, DegToRad(25.0));  // a 25 degree turn
  const auto reference = Place(ref_pose, Extract(walls, ref_pose, &rng));
  const Pose2 prior(cur_pose.x, cur_pose.y, cur_pose.theta + DegToRad(error_deg));
  const auto current = Place(prior, Extract(walls, cur_pose, &rng));
  const RotationResult r =
      RotationEstimator(CreateRotationEstimatorOptions()).Estimate(current, reference);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(RadToDeg(r.rotation_rad), -error_deg, 0.5) << "error " << error_deg;
}

TEST(RotationEstimatorTest, RecoversHeadingErrorsInLRoom) {
  for (double e : {0.0, 3.0, -7.5, 12.0, -15.0}) ExpectRecovers(e, testing::LRoom(), 42);
}

TEST(RotationEstimatorTest, RecoversHeadingErrorsInRoom) {
  for (double e : {1.0, -4.0, 9.0}) ExpectRecovers(e, testing::Room(0, 0, 8, 5), 7);
}

TEST(RotationEstimatorTest, PairAngleIsNormalisedToPlusMinus90) {
  // Segments pointing opposite ways are the same line: difference 180 deg counts as 0.
  Segment a;
  a.start = {0, 0};
  a.end = {2, 0};
  Segment b;
  b.start = {2, 0.05};
  b.end = {0, 0.05 + 2 * std::tan(DegToRad(-2.0))};
  const RotationResult r = RotationEstimator(CreateRotationEstimatorOptions()).Estimate({b}, {a});
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(RadToDeg(r.rotation_rad), -2.0, 0.3);
  EXPECT_NEAR(RadToDeg(NormalizeLineAngle(DegToRad(95.0))), -85.0, 1e-9);
  EXPECT_NEAR(RadToDeg(NormalizeLineAngle(DegToRad(-90.0))), -90.0, 1e-9);
}

TEST(RotationEstimatorTest, NothingInWindowIsNotOk) {
  Segment a;
  a.start = {0, 0};
  a.end = {2, 0};
  Segment b;
  b.start = {0, 0};
  b.end = {0, 2};  // 90 degrees off: outside a 20 degree window
  EXPECT_FALSE(RotationEstimator(CreateRotationEstimatorOptions()).Estimate({b}, {a}).ok);
}

}  // namespace
}  // namespace saviour::slam
