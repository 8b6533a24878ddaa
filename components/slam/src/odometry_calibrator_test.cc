#include "saviour/slam/odometry_calibrator.h"

#include <gtest/gtest.h>

#include <random>

namespace saviour::slam {
namespace {

TEST(OdometryCalibratorTest, LearnsScaleTurnAndCurvature) {
  OdometryCalibratorOptions o;
  o.forgetting = 1.0;
  OdometryCalibrator cal(o);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> dist(0.2, 1.0), turn(-0.5, 0.5);
  const double k = DegToRad(0.3);  // odometry adds 0.3 deg of left turn per metre
  for (int i = 0; i < 200; ++i) {
    const Pose2 truth(dist(rng), 0.0, turn(rng));
    const Pose2 odo(truth.x * 1.015, 0.0, truth.theta * 0.99 + k * truth.x * 1.015);
    cal.AddSample(odo, truth);
  }
  EXPECT_NEAR(cal.distance_scale(), 1.0 / 1.015, 1e-3);
  EXPECT_NEAR(cal.turn_scale(), 1.0 / 0.99, 1e-3);
  EXPECT_NEAR(RadToDeg(cal.curvature_rad_per_m()), -0.3 / 0.99, 0.01);
  const Pose2 c = cal.Correct(Pose2(1.015, 0.0, 0.99 * 0.2 + k * 1.015));
  EXPECT_NEAR(c.x, 1.0, 1e-3);
  EXPECT_NEAR(c.theta, 0.2, 1e-3);
}

// At 20 Hz a robot's steps are a few centimetres and odometry's noise a few millimetres: the
// scale must come out unbiased, whichever steps happen to read long or short.
TEST(OdometryCalibratorTest, ShortNoisyStepsGiveAnUnbiasedScale) {
  OdometryCalibratorOptions o;
  o.forgetting = 1.0;
  OdometryCalibrator cal(o);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.004);
  for (int i = 0; i < 4000; ++i) {
    const Pose2 truth(0.05, 0.0, 0.0);
    const Pose2 odo(truth.x * 0.98 + noise(rng), noise(rng), 0.0);
    const Pose2 matched(truth.x + noise(rng), truth.y + noise(rng), 0.0);
    cal.AddSample(odo, matched);
  }
  EXPECT_NEAR(cal.distance_scale(), 1.0 / 0.98, 2e-3);
}

TEST(OdometryCalibratorTest, NoCorrectionBeforeEnoughTravel) {
  OdometryCalibrator cal{OdometryCalibratorOptions()};
  cal.AddSample(Pose2(1.0, 0, 0), Pose2(0.5, 0, 0));
  EXPECT_EQ(cal.distance_scale(), 1.0);
  EXPECT_EQ(cal.turn_scale(), 1.0);
}

}  // namespace
}  // namespace saviour::slam
