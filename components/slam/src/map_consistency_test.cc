#include "saviour/slam/map_consistency.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "saviour/slam/trajectory_metrics.h"
#include "synthetic_world.h"

namespace saviour::slam {
namespace {

// 40 scans along the L-shaped room's long leg, 1 cm range noise.
struct Drive {
  std::vector<LaserScan> scans;
  std::vector<Pose2> truth;
};

Drive DriveThroughLRoom() {
  Drive d;
  std::mt19937 rng(7);
  for (int i = 0; i < 40; ++i) {
    const Pose2 pose(1.0 + 0.2 * i, 2.0 + 0.01 * i, 0.02 * std::sin(0.3 * i));
    d.truth.push_back(pose);
    d.scans.push_back(testing::Cast(testing::LRoom(), pose, 181, 0.01, &rng));
  }
  return d;
}

std::vector<Pose2> Jittered(const std::vector<Pose2>& poses, double sigma_m, double sigma_rad) {
  std::mt19937 rng(3);
  std::normal_distribution<double> m(0.0, sigma_m), r(0.0, sigma_rad);
  std::vector<Pose2> out;
  for (const Pose2& p : poses) out.emplace_back(p.x + m(rng), p.y + m(rng), p.theta + r(rng));
  return out;
}

TEST(MapConsistencyTest, TruePosesGiveWallsAsThinAsTheRangeNoise) {
  const Drive d = DriveThroughLRoom();
  const auto summary = CompareConsistency(d.scans, {d.truth}, MapConsistencyOptions());
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_GT(summary[0].cells, 20);
  // Points of a wall scatter by the 1 cm noise along the beam, less across a slanted wall.
  EXPECT_LT(summary[0].median_m, 0.012);
  EXPECT_GT(summary[0].median_m, 0.004);
}

TEST(MapConsistencyTest, PoseErrorsBetweenNearbyScansThickenTheWalls) {
  const Drive d = DriveThroughLRoom();
  const std::vector<Pose2> jittered = Jittered(d.truth, 0.03, 0.005);
  const auto summary = CompareConsistency(d.scans, {d.truth, jittered}, MapConsistencyOptions());
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].cells, summary[1].cells);  // the same walls
  EXPECT_GT(summary[1].median_m, 2.0 * summary[0].median_m);
}

TEST(MapConsistencyTest, AWholeTrajectoryMovedRigidlyIsAsConsistentOnceAligned) {
  const Drive d = DriveThroughLRoom();
  std::vector<Pose2> moved;
  const Pose2 offset(5.0, -3.0, 0.7);
  for (const Pose2& p : d.truth) moved.push_back(offset * p);
  const std::vector<Pose2> aligned = AlignTrajectory(d.truth, moved);
  for (size_t i = 0; i < aligned.size(); ++i) {
    EXPECT_NEAR(aligned[i].x, d.truth[i].x, 1e-9);
    EXPECT_NEAR(aligned[i].y, d.truth[i].y, 1e-9);
    EXPECT_NEAR(NormalizeAngle(aligned[i].theta - d.truth[i].theta), 0.0, 1e-9);
  }
  const auto summary = CompareConsistency(d.scans, {d.truth, aligned}, MapConsistencyOptions());
  EXPECT_NEAR(summary[0].median_m, summary[1].median_m, 1e-9);
}

TEST(MapConsistencyTest, CellsNeedSeveralScansAndBadRangesAreSkipped) {
  Drive d = DriveThroughLRoom();
  MapConsistencyOptions options;
  options.window_scans = 1;  // every scan alone: no cell has min_scans scans
  EXPECT_TRUE(WallThickness(d.scans, d.truth, options).empty());

  for (LaserScan& scan : d.scans) {
    for (size_t b = 0; b < scan.ranges_m.size(); b += 3) {
      scan.ranges_m[b] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  const auto summary = CompareConsistency(d.scans, {d.truth}, MapConsistencyOptions());
  EXPECT_GT(summary[0].cells, 20);
  EXPECT_LT(summary[0].median_m, 0.012);
}

TEST(MapConsistencyTest, NoTrajectoriesNoSummaries) {
  EXPECT_TRUE(CompareConsistency({}, {}, MapConsistencyOptions()).empty());
}

}  // namespace
}  // namespace saviour::slam
