#include "saviour/slam/segment_slam.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "saviour/slam/carmen_reader.h"
#include "saviour/slam/trajectory_metrics.h"
#include "synthetic_world.h"

#ifndef SAVIOUR_SLAM_TEST_DATA_DIR
#error "SAVIOUR_SLAM_TEST_DATA_DIR must point at tests/data/slam"
#endif

namespace saviour::slam {
namespace {

// Drives a loop through a building of rooms with biased, noisy odometry; the estimate must
// stay near the truth and the map must stay small.
TEST(SegmentSlamTest, TracksSyntheticLoopWithBiasedOdometry) {
  std::vector<testing::Wall> walls = testing::Room(-1, -1, 11, 7);
  // Inner block makes a ring corridor; a few pillars break the symmetry.
  for (const auto& w : testing::Room(2, 2, 8, 4)) walls.push_back(w);
  for (const auto& w : testing::Room(9.5, 0.0, 10.0, 0.5)) walls.push_back(w);
  for (const auto& w : testing::Room(0.0, 5.5, 0.6, 6.0)) walls.push_back(w);
  walls.push_back({{4, 6.2}, {5.5, 7.0}});
  std::vector<Pose2> truth;
  const double side[4] = {10.0, 6.0, 10.0, 6.0};
  Pose2 p(0.0, 0.0, 0.0);
  for (int lap = 0; lap < 2; ++lap) {
    for (int s = 0; s < 4; ++s) {
      const int steps = static_cast<int>(side[s] / 0.5);
      for (int i = 0; i < steps; ++i) {
        truth.push_back(p);
        p = p * Pose2(0.5, 0.0, i == steps - 1 ? kPi / 2 : 0.0);
      }
    }
  }
  std::mt19937 rng(42);
  std::normal_distribution<double> slip(0.0, 1.0);
  SegmentSlam slam(CreateSegmentSlamOptions());
  Pose2 odom = truth[0];
  std::vector<Pose2> estimate;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) {
      const Pose2 rel = truth[i - 1].inverse() * truth[i];
      const double d = rel.translation().norm();
      const Pose2 noisy(rel.x * 1.015 + 0.01 * slip(rng), rel.y + 0.005 * slip(rng),
                        rel.theta * 0.99 + DegToRad(0.3) * d + 0.01 * slip(rng));
      odom = odom * noisy;
    }
    const LaserScan scan = testing::Cast(walls, truth[i], 361, 0.01, &rng);
    const ScanResult r = slam.AddScan(scan, odom, i * 0.2);
    EXPECT_TRUE(r.matched || i == 0) << i << ": " << r.error;
    estimate.push_back(r.pose);
  }
  ASSERT_EQ(slam.Trajectory().size(), truth.size());
  std::vector<Pose2> final_estimate;
  for (const TrajectoryPoint& t : slam.Trajectory()) final_estimate.push_back(t.pose);
  EXPECT_LT(AbsoluteTrajectoryError(truth, final_estimate), 0.05);
  const RelativeError rpe = RelativePoseError(truth, final_estimate, 10);
  EXPECT_LT(rpe.translation_mean_m, 0.03);
  EXPECT_LT(rpe.rotation_mean_deg, 0.3);
  // The map grows with the building, not with the scan count (walls + pillars + block ~ 20).
  EXPECT_LT(slam.map().alive_count(), 60);
  EXPECT_EQ(slam.timings().size(), truth.size());
}

// The office bench's false closure: 0.9 m, 100 m of path back, 57 % of the scan agreeing.
TEST(SegmentSlamTest, AFarLoopCorrectionNeedsMoreOfTheScanToAgree) {
  const SegmentSlamOptions o;
  EXPECT_FALSE(PlausibleLoopCorrection(o, 0.9, 0.1, 100.0, 0.57));
  EXPECT_TRUE(PlausibleLoopCorrection(o, 0.9, 0.1, 100.0, 0.78));
  EXPECT_TRUE(PlausibleLoopCorrection(o, 0.1, 0.1, 100.0, 0.58));  // near: about the base gate
  EXPECT_FALSE(PlausibleLoopCorrection(o, 0.1, 0.1, 100.0, 0.54));
  // The fraction needed stops growing at the cap (aces: 2.16 m at 82 %)...
  EXPECT_TRUE(PlausibleLoopCorrection(o, 2.16, 0.5, 150.0, 0.76));
  // ... and the drift bound still holds: 2.16 m is too far 50 m back.
  EXPECT_FALSE(PlausibleLoopCorrection(o, 2.16, 0.5, 50.0, 0.95));
  EXPECT_FALSE(PlausibleLoopCorrection(o, 0.2, 9.0, 150.0, 0.95));  // turned past the cap
}

TEST(SegmentSlamTest, DegenerateScanFallsBackToOdometry) {
  SegmentSlam slam(CreateSegmentSlamOptions());
  std::mt19937 rng(1);
  const auto walls = testing::Room(-3, -3, 3, 3);
  ASSERT_TRUE(slam.AddScan(testing::Cast(walls, Pose2(), 181, 0.01, &rng), Pose2(), 0.0).matched);
  LaserScan blind;
  blind.ranges_m.assign(181, 50.0f);
  const ScanResult r = slam.AddScan(blind, Pose2(0.2, 0.0, 0.0), 0.2);
  EXPECT_FALSE(r.matched);
  EXPECT_NE(r.error.find("too few valid beams"), std::string::npos);
  EXPECT_NEAR(r.pose.x, 0.2, 1e-9);
  EXPECT_TRUE(r.new_segments.empty());
}

TEST(SegmentSlamTest, CorridorKeepsOdometryAlongTheAxis) {
  SegmentSlam slam(CreateSegmentSlamOptions());
  std::mt19937 rng(3);
  const auto walls = testing::Corridor();
  Pose2 odom;
  for (int i = 0; i < 20; ++i) {
    const Pose2 truth(0.5 * i, 0.0, 0.0);
    // Odometry reads 2 % long and drifts sideways; only the sideways part is observable.
    odom = Pose2(0.51 * i, 0.01 * i, 0.0);
    LaserScan scan = testing::Cast(walls, truth, 181, 0.01, &rng, 20.0);
    for (float& r : scan.ranges_m) r = r >= 20.0f ? 50.0f : r;
    const ScanResult r = slam.AddScan(scan, odom, i * 0.2);
    if (i == 0) continue;
    EXPECT_TRUE(r.matched) << r.error;
    EXPECT_TRUE(r.degenerate);
    EXPECT_NEAR(r.pose.y, 0.0, 0.02) << i;
    EXPECT_NEAR(r.pose.x, odom.x, 0.05) << i;  // along the axis: odometry, no bogus jump
  }
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Regression: the first 150 scans of the ACES log (thinned, noisy odometry) must score well
// within what odometry alone gives (rpe10 about 0.27 m / 3.5 deg on the full log).
TEST(SegmentSlamTest, AcesSliceRegression) {
  const std::string dir = SAVIOUR_SLAM_TEST_DATA_DIR;
  std::ifstream in(dir + "/aces_first150.clf");
  ASSERT_TRUE(in) << dir;
  std::vector<CarmenScan> scans;
  int problems = 0;
  ReadCarmen(
      in, CarmenReadOptions(), [&](const CarmenScan& s) { scans.push_back(s); },
      [&](int, const std::string&) { ++problems; });
  ASSERT_EQ(scans.size(), 150u);
  EXPECT_EQ(problems, 0);
  const std::vector<TimedPose> gt = ParseTum(ReadFile(dir + "/aces_first150.gt.tum"));
  ASSERT_EQ(gt.size(), 150u);

  SegmentSlam slam(CreateSegmentSlamOptions());
  for (const CarmenScan& s : scans) slam.AddScan(s.scan, s.odometry_pose, s.time_s);
  std::vector<Pose2> ref, est;
  for (size_t i = 0; i < gt.size(); ++i) {
    ref.push_back(gt[i].pose);
    est.push_back(slam.Trajectory()[i].pose);
    ASSERT_NEAR(slam.Trajectory()[i].time_s, gt[i].time_s, 1e-6);
  }
  const RelativeError rpe10 = RelativePoseError(ref, est, 10);
  const double ate = AbsoluteTrajectoryError(ref, est);
  EXPECT_LT(rpe10.translation_mean_m, 0.12);
  EXPECT_LT(rpe10.rotation_mean_deg, 1.0);
  EXPECT_LT(ate, 0.5);
  RecordProperty("rpe10_t", std::to_string(rpe10.translation_mean_m));
  RecordProperty("ate", std::to_string(ate));
  std::printf("aces slice: rpe10 %.4f m %.3f deg, ate %.4f m\n", rpe10.translation_mean_m,
              rpe10.rotation_mean_deg, ate);
}

}  // namespace
}  // namespace saviour::slam
