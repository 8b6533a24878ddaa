#include "saviour/simulator/radio.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::simulator {
namespace {

RadioParameters Usarsim(double n) {
  RadioParameters radio;
  radio.path_loss_exponent = n;
  return radio;
}

TEST(RadioTest, WssFormulaAgainstHandComputedValues) {
  // S = -49.67 - 10 n log10(d / 2) - min(walls, 5) * 6.325
  EXPECT_NEAR(WssSignalDbm(Usarsim(1), 2, 0), -49.67, 1e-9);
  EXPECT_NEAR(WssSignalDbm(Usarsim(1), 20, 0), -59.67, 1e-9);
  EXPECT_NEAR(WssSignalDbm(Usarsim(2), 20, 3), -49.67 - 20 - 18.975, 1e-9);  // -88.645
  EXPECT_NEAR(WssSignalDbm(Usarsim(1), 200, 1), -49.67 - 20 - 6.325, 1e-9);  // -75.995
  // Walls beyond Wmax = 5 add nothing: 7 walls cost 31.625 dB, as 5 do.
  EXPECT_NEAR(WssSignalDbm(Usarsim(1), 20, 7), -49.67 - 10 - 31.625, 1e-9);  // -91.295
  EXPECT_NEAR(WssSignalDbm(Usarsim(1), 20, 7), WssSignalDbm(Usarsim(1), 20, 5), 1e-12);
  // Closer than d0 is clamped to P0.
  EXPECT_NEAR(WssSignalDbm(Usarsim(1), 0.5, 0), -49.67, 1e-9);
  // n = 3, 50 m, 2 walls: -49.67 - 30 * log10(25) - 12.65 = -104.257...
  EXPECT_NEAR(WssSignalDbm(Usarsim(3), 50, 2), -49.67 - 30 * std::log10(25.0) - 12.65, 1e-9);
}

TEST(RadioTest, DeliveryRatioIsZeroBelowCutoffAndRampsToOne) {
  const RadioParameters radio = Usarsim(1);
  EXPECT_EQ(DeliveryRatio(radio, -93.5), 0.0);
  EXPECT_EQ(DeliveryRatio(radio, -93.0), 0.0);
  EXPECT_NEAR(DeliveryRatio(radio, -90.0), 0.5, 1e-12);
  EXPECT_EQ(DeliveryRatio(radio, -87.0), 1.0);
  EXPECT_EQ(DeliveryRatio(radio, -50.0), 1.0);
}

TEST(RadioTest, CountsWallsOnTheLineOfSightOnly) {
  // Walls at x = 2, 5, 8 from y = -10 to 10; debris at x = 6; a closed door at x = 9;
  // a wall at x = 3 that ends below the line y = 1.
  std::vector<WorldSegment> segments;
  for (double x : {2.0, 5.0, 8.0}) {
    segments.push_back({{{x, -10}, {x, 10}}, SurfaceKind::kWall});
  }
  segments.push_back({{{6, -1}, {6, 1}}, SurfaceKind::kDebris});
  segments.push_back({{{9, -1}, {9, 2}}, SurfaceKind::kDoor});
  segments.push_back({{{3, -10}, {3, 0.5}}, SurfaceKind::kWall});
  segments.push_back({{
                          {4, -1},
                          {4.5, -1},
                      },
                      SurfaceKind::kObstacle});
  const SegmentIndex index(segments);
  const RadioModel model(Usarsim(1), index);
  EXPECT_EQ(model.WallsBetween({0, 1}, {10, 1}), 4);  // 2, 5, 8 and the door
  EXPECT_EQ(model.WallsBetween({0, 0}, {10, 0}), 5);  // also the wall at x = 3
  EXPECT_EQ(model.WallsBetween({2.5, 1}, {4.9, 1}), 0);
  EXPECT_EQ(model.WallsBetween({4.2, -2}, {4.2, 0}), 1);  // the obstacle
  // 10 m, 4 walls, n = 1: -49.67 - 10 log10(5) - 25.3
  EXPECT_NEAR(model.SignalDbm({0, 1}, {10, 1}), -49.67 - 10 * std::log10(5.0) - 25.3, 1e-9);
}

TEST(RadioTest, MeasurementsAreTruthPlusGaussianNoisePerDirectedPair) {
  const SegmentIndex index({{{{5, -10}, {5, 10}}}});
  RadioParameters radio = Usarsim(1.5);
  radio.noise_stddev_db = 2.0;
  const RadioModel model(radio, index);
  const std::vector<Vec2> nodes{{0, 0}, {10, 0}, {0, 3}};
  const double truth01 = model.SignalDbm(nodes[0], nodes[1]);
  EXPECT_NEAR(truth01, -49.67 - 15 * std::log10(5.0) - 6.325, 1e-9);
  std::mt19937_64 rng(42);
  std::vector<float> signal, ratio;
  double sum = 0, sum2 = 0, asymmetry = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    model.Measure(nodes, &rng, &signal, &ratio);
    ASSERT_EQ(signal.size(), 9u);
    EXPECT_EQ(signal[0], 0.0f);
    EXPECT_EQ(ratio[4], 1.0f);
    const double e = signal[0 * 3 + 1] - truth01;
    sum += e;
    sum2 += e * e;
    asymmetry += std::abs(signal[0 * 3 + 1] - signal[1 * 3 + 0]);
    EXPECT_FLOAT_EQ(ratio[1], static_cast<float>(DeliveryRatio(radio, signal[1])));
  }
  const double mean = sum / n, stddev = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(stddev, 2.0, 0.06);
  EXPECT_GT(asymmetry / n, 1.0);  // independent noise each way
}

}  // namespace
}  // namespace saviour::simulator
