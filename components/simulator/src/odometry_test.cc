#include "saviour/simulator/odometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::simulator {
namespace {

TEST(OdometryTest, NoiseFreeOdometryFollowsTheWheels) {
  std::mt19937_64 rng(1);
  Odometry odometry(OdometryNoise{0, 0, 0, 0, 0}, &rng);
  // 1 m forward, a quarter turn in place, 1 m forward.
  for (int i = 0; i < 100; ++i) {
    odometry.Update({0.01, 0, false}, 0.01, &rng);
  }
  for (int i = 0; i < 100; ++i) {
    odometry.Update({0, M_PI / 200, false}, 0.01, &rng);
  }
  for (int i = 0; i < 100; ++i) {
    odometry.Update({0.01, 0, false}, 0.01, &rng);
  }
  EXPECT_NEAR(odometry.pose().x_m, 1.0, 1e-9);
  EXPECT_NEAR(odometry.pose().y_m, 1.0, 1e-9);
  EXPECT_NEAR(odometry.pose().yaw_rad, M_PI / 2, 1e-9);
  EXPECT_NEAR(odometry.linear_mps(), 1.0, 1e-9);
}

TEST(OdometryTest, RandomErrorGrowsWithTheSquareRootOfDistance) {
  // No systematic error: after 10 m in 1000 steps the spread is 0.01 * sqrt(10) m.
  OdometryNoise noise{0, 0, 0.01, 0, 0};
  double sum = 0, sum2 = 0;
  const int runs = 2000;
  for (int run = 0; run < runs; ++run) {
    std::mt19937_64 rng(run);
    Odometry odometry(noise, &rng);
    for (int i = 0; i < 1000; ++i) {
      odometry.Update({0.01, 0, false}, 0.01, &rng);
    }
    const double e = odometry.pose().x_m - 10.0;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / runs, stddev = std::sqrt(sum2 / runs - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.0316 / std::sqrt(runs));
  EXPECT_NEAR(stddev, 0.01 * std::sqrt(10.0), 0.0316 * 0.08);
}

TEST(OdometryTest, SystematicScaleErrorDiffersPerRobotAndIsStable) {
  OdometryNoise noise{0.01, 0.02, 0, 0, 0};
  double sum2 = 0;
  const int robots = 2000;
  for (int k = 0; k < robots; ++k) {
    std::mt19937_64 rng(k);
    Odometry odometry(noise, &rng);
    sum2 += std::pow(odometry.linear_scale() - 1, 2);
    for (int i = 0; i < 100; ++i) {
      odometry.Update({0.01, 0, false}, 0.01, &rng);
    }
    EXPECT_NEAR(odometry.pose().x_m, odometry.linear_scale(), 1e-9);
  }
  EXPECT_NEAR(std::sqrt(sum2 / robots), 0.01, 0.001);
}

TEST(OdometryTest, DrivingCausesHeadingDrift) {
  OdometryNoise noise{0, 0, 0, 0.005, 0};
  std::mt19937_64 rng(3);
  Odometry odometry(noise, &rng);
  for (int i = 0; i < 2000; ++i) {
    odometry.Update({0.01, 0, false}, 0.01, &rng);
  }
  EXPECT_NE(odometry.pose().yaw_rad, 0.0);
  EXPECT_LT(std::abs(odometry.pose().yaw_rad), 6 * 0.005 * std::sqrt(20.0));
}

}  // namespace
}  // namespace saviour::simulator
