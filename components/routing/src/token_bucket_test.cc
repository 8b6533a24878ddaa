#include "saviour/routing/token_bucket.h"

#include <gtest/gtest.h>

namespace saviour::routing {
namespace {

constexpr int64_t kSecond = 1'000'000'000;

TEST(TokenBucketTest, StartsFullAndRefillsAtTheRate) {
  TokenBucket bucket(1000, 500);  // 1000 B/s, 500 B burst
  EXPECT_TRUE(bucket.TryTake(0, 300));
  EXPECT_TRUE(bucket.TryTake(0, 200));
  EXPECT_FALSE(bucket.TryTake(0, 1));
  EXPECT_FALSE(bucket.TryTake(kSecond / 10, 101));  // 100 B refilled after 0.1 s
  EXPECT_TRUE(bucket.TryTake(kSecond / 10, 100));
  // Never more than the burst, however long it rests.
  EXPECT_NEAR(bucket.available(100 * kSecond), 500, 1e-6);
}

TEST(TokenBucketTest, FrameLargerThanTheBurstPassesWhenFull) {
  TokenBucket bucket(1000, 500);
  EXPECT_TRUE(bucket.TryTake(0, 2000));
  EXPECT_LT(bucket.available(0), 0);  // the debt delays what follows
  EXPECT_FALSE(bucket.TryTake(kSecond, 1));
  EXPECT_TRUE(bucket.TryTake(2 * kSecond, 1));
}

TEST(TokenBucketTest, ControlTrafficTakesUnconditionally) {
  TokenBucket bucket(1000, 100);
  bucket.Take(0, 300);
  EXPECT_NEAR(bucket.available(0), -200, 1e-6);
  EXPECT_FALSE(bucket.TryTake(kSecond / 10, 1));
}

TEST(TokenBucketTest, ZeroRateIsUnlimited) {
  TokenBucket bucket(0, 0);
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(bucket.TryTake(0, 1'000'000));
}

}  // namespace
}  // namespace saviour::routing
