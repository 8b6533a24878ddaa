#include "saviour/simulator/laser.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::simulator {
namespace {

std::vector<WorldSegment> Room(double w, double h) {
  return {{{{0, 0}, {w, 0}}}, {{{w, 0}, {w, h}}}, {{{w, h}, {0, h}}}, {{{0, h}, {0, 0}}}};
}

TEST(LaserTest, NoiseFreeScanMatchesAnalyticRanges) {
  const SegmentIndex index(Room(10, 10));
  LaserOptions options;
  options.range_noise_stddev_m = 0;
  const Laser laser(options);
  std::mt19937_64 rng(1);
  std::vector<float> ranges;
  laser.Scan(index, {5, 5, 0}, {}, &rng, &ranges);
  ASSERT_EQ(ranges.size(), 181u);
  EXPECT_NEAR(laser.angle_min_rad(), -M_PI / 2, 1e-12);
  EXPECT_NEAR(laser.angle_increment_rad(), M_PI / 180, 1e-12);
  for (int i = 0; i < 181; ++i) {
    const double a = -M_PI / 2 + i * M_PI / 180;
    // Facing +x from the centre: the x = 10 wall or a side wall, whichever is nearer.
    const double expected = std::min(5 / std::abs(std::cos(a)), 5 / std::abs(std::sin(a)));
    EXPECT_NEAR(ranges[i], expected, 1e-5) << "beam " << i;
  }
}

TEST(LaserTest, RotatedRobotSeesTheRotatedRoom) {
  const SegmentIndex index(Room(8, 4));
  LaserOptions options;
  options.range_noise_stddev_m = 0;
  std::mt19937_64 rng(1);
  std::vector<float> ranges;
  Laser(options).Scan(index, {2, 1, M_PI / 2}, {}, &rng, &ranges);
  EXPECT_NEAR(ranges[90], 3.0, 1e-5);   // straight ahead: y = 4
  EXPECT_NEAR(ranges[0], 6.0, 1e-5);    // right: x = 8
  EXPECT_NEAR(ranges[180], 2.0, 1e-5);  // left: x = 0
}

TEST(LaserTest, NoReturnReportsRangeMax) {
  const SegmentIndex index({{{{30, -1}, {30, 1}}}});
  const Laser laser(LaserOptions{});
  std::mt19937_64 rng(1);
  std::vector<float> ranges;
  laser.Scan(index, {0, 0, 0}, {}, &rng, &ranges);
  for (float r : ranges) {
    EXPECT_EQ(r, 20.0f);
  }
}

TEST(LaserTest, OtherRobotsBlockBeams) {
  const SegmentIndex index(Room(10, 10));
  LaserOptions options;
  options.range_noise_stddev_m = 0;
  std::mt19937_64 rng(1);
  std::vector<float> ranges;
  Laser(options).Scan(index, {2, 5, 0}, {Circle{{5, 5}, 0.3}}, &rng, &ranges);
  EXPECT_NEAR(ranges[90], 2.7, 1e-5);
}

TEST(LaserTest, RangeNoiseIsGaussianWithTheConfiguredSpread) {
  const SegmentIndex index({{{{5, -3}, {5, 3}}}});
  LaserOptions options;
  options.beams = 3;
  options.fov_rad = 0.02;
  options.range_noise_stddev_m = 0.03;
  const Laser laser(options);
  std::mt19937_64 rng(42);
  std::vector<float> ranges;
  double sum = 0, sum2 = 0;
  int within_1_sigma = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    laser.Scan(index, {0, 0, 0}, {}, &rng, &ranges);
    const double e = ranges[1] - 5.0;
    sum += e;
    sum2 += e * e;
    if (std::abs(e) < 0.03) {
      ++within_1_sigma;
    }
  }
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.03 / std::sqrt(n));
  EXPECT_NEAR(stddev, 0.03, 0.03 * 0.03);  // ~6 standard errors of the estimate
  EXPECT_NEAR(within_1_sigma / double(n), 0.6827, 0.015);
}

TEST(LaserTest, OptionsAreValidated) {
  LaserOptions options;
  EXPECT_TRUE(Validate(options).ok());
  options.beams = 1081;
  EXPECT_TRUE(Validate(options).ok());
  options.beams = 1082;
  EXPECT_FALSE(Validate(options).ok());
  options = {};
  options.range_max_m = 0.05;
  EXPECT_FALSE(Validate(options).ok());
}

}  // namespace
}  // namespace saviour::simulator
