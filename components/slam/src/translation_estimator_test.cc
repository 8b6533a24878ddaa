#include "saviour/slam/translation_estimator.h"

#include <gtest/gtest.h>

#include <random>

#include "saviour/slam/line_extractor.h"
#include "synthetic_world.h"

namespace saviour::slam {
namespace {

std::vector<Segment> Scan(const std::vector<testing::Wall>& walls, const Pose2& truth,
                          const Pose2& placed_at, std::mt19937* rng, double max_range = 40.0) {
  LineExtractorOptions o = CreateLineExtractorOptions();
  o.max_range_m = max_range;
  const ExtractionResult r =
      LineExtractor(o).Extract(testing::Cast(walls, truth, 361, 0.01, rng, 50.0));
  EXPECT_TRUE(r.ok) << r.error;
  std::vector<Segment> out;
  for (const Segment& s : r.segments) out.push_back(TransformSegment(placed_at, s));
  return out;
}

TEST(TranslationEstimatorTest, JointCandidatesRecoverShiftInLRoom) {
  std::mt19937 rng(42);
  const auto walls = testing::LRoom();
  const Pose2 ref_pose(3.0, 2.0, DegToRad(30.0));
  const Pose2 cur_pose(3.5, 2.3, DegToRad(40.0));
  const auto reference = Scan(walls, ref_pose, ref_pose, &rng);
  const Eigen::Vector2d error(0.35, -0.25);
  const Pose2 prior(cur_pose.x + error.x(), cur_pose.y + error.y(), cur_pose.theta);
  const auto current = Scan(walls, cur_pose, prior, &rng);
  const TranslationEstimator est(CreateTranslationEstimatorOptions());
  EXPECT_FALSE(est.FindJoints(reference).empty());
  const TranslationResult r = est.Estimate(current, reference);
  EXPECT_TRUE(r.used_joints);
  EXPECT_GT(r.fitness, r.prior_fitness);
  EXPECT_NEAR(r.translation.x(), -error.x(), 0.02);
  EXPECT_NEAR(r.translation.y(), -error.y(), 0.02);
}

TEST(TranslationEstimatorTest, JointIsTheCornerIntersection) {
  Segment a;
  a.start = {0, 0.3};
  a.end = {0, 3};  // ends 0.3 m short of the corner
  Segment b;
  b.start = {0.2, 0};
  b.end = {4, 0};
  const auto joints = TranslationEstimator(CreateTranslationEstimatorOptions()).FindJoints({a, b});
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_NEAR(joints[0].position.x(), 0.0, 1e-9);
  EXPECT_NEAR(joints[0].position.y(), 0.0, 1e-9);
}

TEST(TranslationEstimatorTest, CorridorHasNoJointAndKeepsPrior) {
  std::mt19937 rng(9);
  const auto walls = testing::Corridor();
  const Pose2 ref_pose(0.0, 0.0, 0.0);
  const Pose2 cur_pose(0.8, 0.1, DegToRad(3.0));
  const auto reference = Scan(walls, ref_pose, ref_pose, &rng, 15.0);
  const Pose2 prior(cur_pose.x + 0.2, cur_pose.y, cur_pose.theta);
  const auto current = Scan(walls, cur_pose, prior, &rng, 15.0);
  const TranslationEstimator est(CreateTranslationEstimatorOptions());
  EXPECT_TRUE(est.FindJoints(reference).empty());
  EXPECT_TRUE(est.FindJoints(current).empty());
  const TranslationResult r = est.Estimate(current, reference);
  EXPECT_FALSE(r.used_joints);
  EXPECT_EQ(r.translation, Eigen::Vector2d::Zero());
}

TEST(TranslationEstimatorTest, FitnessIsOverlapLength) {
  Segment a;
  a.start = {0, 0};
  a.end = {4, 0};
  Segment b;
  b.start = {3, 0.02};
  b.end = {6, 0.02};
  const TranslationEstimator est(CreateTranslationEstimatorOptions());
  EXPECT_NEAR(est.Fitness({b}, {a}, Eigen::Vector2d::Zero()), 1.0, 1e-9);
  EXPECT_NEAR(est.Fitness({b}, {a}, Eigen::Vector2d(-2.0, 0.0)), 3.0, 1e-9);
  EXPECT_NEAR(est.Fitness({b}, {a}, Eigen::Vector2d(0.0, 0.5)), 0.0, 1e-9);
}

}  // namespace
}  // namespace saviour::slam
