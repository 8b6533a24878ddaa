#include "saviour/slam/odometry_buffer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::slam {
namespace {

TEST(OdometryBufferTest, InterpolatesBetweenTheSamplesAroundAScan) {
  OdometryBuffer buffer;
  ASSERT_TRUE(buffer.Add(1.0, Pose2(0, 0, 0)));
  ASSERT_TRUE(buffer.Add(1.1, Pose2(0.1, 0.02, 0.2)));
  Pose2 p;
  ASSERT_EQ(buffer.PoseAt(1.025, &p), OdometryBuffer::Lookup::kOk);
  EXPECT_NEAR(p.x, 0.025, 1e-9);
  EXPECT_NEAR(p.y, 0.005, 1e-9);
  EXPECT_NEAR(p.theta, 0.05, 1e-9);
  ASSERT_EQ(buffer.PoseAt(1.1, &p), OdometryBuffer::Lookup::kOk);  // exactly on a sample
  EXPECT_NEAR(p.x, 0.1, 1e-12);
}

TEST(OdometryBufferTest, HeadingInterpolatesTheShortWayAcrossPi) {
  OdometryBuffer buffer;
  ASSERT_TRUE(buffer.Add(0.0, Pose2(0, 0, kPi - 0.1)));
  ASSERT_TRUE(buffer.Add(1.0, Pose2(0, 0, -kPi + 0.1)));
  Pose2 p;
  ASSERT_EQ(buffer.PoseAt(0.5, &p), OdometryBuffer::Lookup::kOk);
  EXPECT_NEAR(std::abs(p.theta), kPi, 1e-9);  // through pi, not through 0
}

TEST(OdometryBufferTest, ScanNewerThanOdometryWaitsAndOlderThanHistoryIsTooOld) {
  OdometryBufferOptions options;
  options.history_s = 1.0;
  OdometryBuffer buffer(options);
  Pose2 p;
  EXPECT_EQ(buffer.PoseAt(0.0, &p), OdometryBuffer::Lookup::kTooNew);  // empty
  for (int i = 0; i <= 30; ++i) ASSERT_TRUE(buffer.Add(0.1 * i, Pose2(0.1 * i, 0, 0)));
  EXPECT_EQ(buffer.PoseAt(3.2, &p), OdometryBuffer::Lookup::kTooNew);
  EXPECT_EQ(buffer.PoseAt(0.5, &p), OdometryBuffer::Lookup::kTooOld);  // dropped by history
  EXPECT_EQ(buffer.PoseAt(3.003, &p), OdometryBuffer::Lookup::kOk);    // within tolerance
  EXPECT_NEAR(p.x, 3.0, 1e-9);
}

TEST(OdometryBufferTest, RejectsOutOfOrderAndNonFiniteSamples) {
  OdometryBuffer buffer;
  ASSERT_TRUE(buffer.Add(1.0, Pose2(0, 0, 0)));
  EXPECT_FALSE(buffer.Add(1.0, Pose2(1, 0, 0)));  // same time
  EXPECT_FALSE(buffer.Add(0.5, Pose2(1, 0, 0)));  // going back
  EXPECT_FALSE(buffer.Add(2.0, Pose2(NAN, 0, 0)));
  EXPECT_FALSE(buffer.Add(NAN, Pose2(0, 0, 0)));
  EXPECT_EQ(buffer.size(), 1u);
}

}  // namespace
}  // namespace saviour::slam
