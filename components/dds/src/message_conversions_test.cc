#include "saviour/dds/message_conversions.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::dds {
namespace {

TEST(MessageConversionsTest, StampsRoundTripIncludingNegativeTimes) {
  for (int64_t ns : {int64_t{0}, int64_t{1'500'000'000}, int64_t{-1}, int64_t{-2'250'000'000}}) {
    const auto stamp = StampFromNs(ns);
    EXPECT_LT(stamp.nanosec(), 1'000'000'000u);
    EXPECT_EQ(StampToNs(stamp), ns);
  }
  EXPECT_EQ(StampFromNs(-1).sec(), -1);
  EXPECT_EQ(StampFromNs(-1).nanosec(), 999'999'999u);
}

TEST(MessageConversionsTest, YawRoundTripsAndBadQuaternionsAreRefused) {
  for (double yaw : {0.0, 0.5, -2.0, 3.1}) {
    double back = 0;
    ASSERT_TRUE(YawFromQuaternion(QuaternionFromYaw(yaw), &back));
    EXPECT_NEAR(back, yaw, 1e-12);
  }
  geometry_msgs::msg::Quaternion bad;
  double yaw = 0;
  bad.w(NAN);
  EXPECT_FALSE(YawFromQuaternion(bad, &yaw));
  bad.w(0.0);  // all zero: not a rotation
  EXPECT_FALSE(YawFromQuaternion(bad, &yaw));
}

}  // namespace
}  // namespace saviour::dds
