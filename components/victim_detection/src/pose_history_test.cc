#include "saviour/victim_detection/pose_history.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::victims {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(PoseHistoryTest, APoseBetweenTwoIsInterpolated) {
  PoseHistory history;
  history.Add(100 * kMs, {1, 2, 0.1});
  history.Add(200 * kMs, {2, 4, 0.5});
  const auto pose = history.At(175 * kMs, 50 * kMs);
  ASSERT_TRUE(pose);
  EXPECT_DOUBLE_EQ(pose->x, 1.75);
  EXPECT_DOUBLE_EQ(pose->y, 3.5);
  EXPECT_NEAR(pose->yaw, 0.4, 1e-12);
  const auto exact = history.At(200 * kMs, 0);
  ASSERT_TRUE(exact);
  EXPECT_EQ(exact->x, 2);
}

TEST(PoseHistoryTest, YawIsInterpolatedTheShortWayRound) {
  PoseHistory history;
  history.Add(0, {0, 0, M_PI - 0.1});
  history.Add(100 * kMs, {0, 0, -M_PI + 0.1});  // 0.2 rad on, across +-pi
  const auto pose = history.At(75 * kMs, 100 * kMs);
  ASSERT_TRUE(pose);
  EXPECT_NEAR(std::remainder(pose->yaw - (M_PI + 0.05), 2 * M_PI), 0, 1e-12);
}

TEST(PoseHistoryTest, OutsideTheHistoryTheNearestPoseCountsIfCloseEnough) {
  PoseHistory history;
  EXPECT_FALSE(history.At(0, 1000 * kMs));
  EXPECT_FALSE(history.newest_stamp());
  history.Add(100 * kMs, {1, 0, 0});
  history.Add(200 * kMs, {2, 0, 0});
  EXPECT_EQ(history.At(260 * kMs, 100 * kMs)->x, 2);  // newer than every pose
  EXPECT_EQ(history.At(40 * kMs, 100 * kMs)->x, 1);   // older than every pose
  EXPECT_FALSE(history.At(260 * kMs, 50 * kMs));
  EXPECT_FALSE(history.At(40 * kMs, 50 * kMs));
  EXPECT_EQ(*history.newest_stamp(), 200 * kMs);
}

TEST(PoseHistoryTest, AWideGapIsBridgedOnlyNearOneOfItsEnds) {
  PoseHistory history;
  history.Add(0, {0, 0, 0});
  history.Add(4000 * kMs, {4, 0, 0});
  EXPECT_FALSE(history.At(2000 * kMs, 250 * kMs));
  const auto near_end = history.At(3800 * kMs, 250 * kMs);
  ASSERT_TRUE(near_end);
  EXPECT_DOUBLE_EQ(near_end->x, 3.8);
}

TEST(PoseHistoryTest, TimeGoingBackwardsStartsAnewAndTheCapacityHolds) {
  PoseHistory history(3);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(history.Add(i * 100 * kMs, {double(i), 0, 0}));
  EXPECT_FALSE(history.At(0, 150 * kMs));  // the two oldest are gone
  EXPECT_EQ(history.At(200 * kMs, 0)->x, 2);
  EXPECT_FALSE(history.Add(50 * kMs, {9, 0, 0}));
  EXPECT_EQ(*history.newest_stamp(), 50 * kMs);
  EXPECT_FALSE(history.At(400 * kMs, 100 * kMs));
  EXPECT_EQ(history.At(400 * kMs, 400 * kMs)->x, 9);
}

}  // namespace
}  // namespace saviour::victims
