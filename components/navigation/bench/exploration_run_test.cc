#include "exploration_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "saviour/simulator/world_file.h"

namespace saviour::navigation {
namespace {

simulator::World TestRoom() {
  auto world = simulator::LoadWorldFile(std::string(SAVIOUR_SOURCE_DIR) +
                                        "/launch_configs/worlds/test_room.yaml");
  EXPECT_TRUE(world.ok()) << world.status().message();
  return world.value();
}

ExplorationOptions Short(Explorer explorer, PoseSource pose, int robots, double seconds) {
  ExplorationOptions options;
  options.explorer = explorer;
  options.pose = pose;
  options.robots = robots;
  options.duration_s = seconds;
  options.sample_times_s = {seconds / 2, seconds};
  return options;
}

TEST(ExplorationRunTest, RejectsBadOptions) {
  EXPECT_FALSE(RunExploration(TestRoom(), Short(Explorer::kField, PoseSource::kTruth, 0, 10)).ok());
  EXPECT_FALSE(RunExploration(TestRoom(), Short(Explorer::kField, PoseSource::kTruth, 1, -1)).ok());
  for (double latency : {-0.1, 1.0, std::nan("")}) {
    auto options = Short(Explorer::kField, PoseSource::kTruth, 1, 10);
    options.command_latency_s = latency;
    EXPECT_FALSE(RunExploration(TestRoom(), options).ok()) << latency;
  }
}

TEST(ExplorationRunTest, CommandsReachTheBasesAfterTheLatency) {
  auto options = Short(Explorer::kField, PoseSource::kTruth, 2, 30);
  auto at_once = RunExploration(TestRoom(), options);
  options.command_latency_s = 0.3;
  auto late = RunExploration(TestRoom(), options);
  ASSERT_TRUE(at_once.ok() && late.ok());
  // Runs are deterministic, so another course is the latency at work; the safety layer
  // allows for it (Navigator's scan age), so it still hits nothing.
  EXPECT_NE(late.value().samples[0].explored_m2, at_once.value().samples[0].explored_m2);
  EXPECT_EQ(late.value().collisions, 0);
}

TEST(ExplorationRunTest, IsDeterministic) {
  const auto options = Short(Explorer::kFrontier, PoseSource::kSlam, 2, 30);
  auto a = RunExploration(TestRoom(), options);
  auto b = RunExploration(TestRoom(), options);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.value().samples.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.value().samples[i].explored_m2, b.value().samples[i].explored_m2);
  }
  EXPECT_EQ(a.value().max_pose_error_m, b.value().max_pose_error_m);
}

TEST(ExplorationRunTest, EveryRobotsSlamTakesTheGivenOptions) {
  auto options = Short(Explorer::kFrontier, PoseSource::kSlam, 2, 30);
  auto defaults = RunExploration(TestRoom(), options);
  options.slam.line.min_points = 1000;  // only the clutter pass's short segments are left
  auto other = RunExploration(TestRoom(), options);
  ASSERT_TRUE(defaults.ok() && other.ok());
  // Runs are deterministic (above), so a different estimate is the option at work.
  EXPECT_NE(other.value().max_pose_error_m, defaults.value().max_pose_error_m);
}

// The U-trap (tests/data/navigation/u_trap.yaml): the goal lies behind a U open towards the
// robot, the straight line leads into the pocket. The repellers and the stuck escape must get
// it out and round; nothing may be hit on the way.
TEST(ExplorationRunTest, FieldEscapesAUTrapToTheGoal) {
  auto world = simulator::LoadWorldFile(std::string(SAVIOUR_SOURCE_DIR) +
                                        "/tests/data/navigation/u_trap.yaml");
  ASSERT_TRUE(world.ok()) << world.status().message();
  for (PoseSource pose : {PoseSource::kTruth, PoseSource::kSlam}) {
    ExplorationOptions options = Short(Explorer::kField, pose, 1, 300);
    options.goal = Vec2(13, 5);
    auto result = RunExploration(world.value(), options);
    ASSERT_TRUE(result.ok()) << result.status().message();
    EXPECT_GT(result.value().goal_reached_s, 0) << (pose == PoseSource::kSlam ? "slam" : "truth");
    EXPECT_EQ(result.value().collisions, 0);
    std::printf("u-trap (%s pose): goal reached after %.1f s simulated\n",
                pose == PoseSource::kSlam ? "SLAM" : "true", result.value().goal_reached_s);
  }
}

// The office's twin corridors, a scenario of issue 13: four robots exploring it for ten
// minutes (seed 3, command latency as in real processes) take robot2 where the scan agrees
// for 57 % with a place 0.9 m off, 100 m of path back. Accepting that closure moved it 3 m
// (docs/PERFORMANCE.md, "A far closure needs more of the scan to agree"); with the bar
// rising with the correction every robot stays within half a metre of the truth.
TEST(ExplorationRunTest, FourRobotsInTheOfficeCloseNoLoopAtATwinPlace) {
  auto world = simulator::LoadWorldFile(std::string(SAVIOUR_SOURCE_DIR) +
                                        "/launch_configs/worlds/office.yaml");
  ASSERT_TRUE(world.ok()) << world.status().message();
  ExplorationOptions options = Short(Explorer::kField, PoseSource::kSlam, 4, 600);
  options.seed = 3;
  options.command_latency_s = 0.1;
  auto result = RunExploration(world.value(), options);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_LT(result.value().max_pose_error_m, 0.5);
  EXPECT_EQ(result.value().collisions, 0);
  std::printf("office, 4 robots, 10 min: largest SLAM error %.2f m\n",
              result.value().max_pose_error_m);
}

class ExplorersTest : public ::testing::TestWithParam<std::tuple<Explorer, PoseSource>> {};

// Two robots in the test room for two simulated minutes: most of it seen, nothing hit.
TEST_P(ExplorersTest, TwoRobotsExploreTheTestRoomWithoutCollision) {
  const auto [explorer, pose] = GetParam();
  auto result = RunExploration(TestRoom(), Short(explorer, pose, 2, 120));
  ASSERT_TRUE(result.ok()) << result.status().message();
  const ExplorationResult& r = result.value();
  EXPECT_GT(r.samples.back().explored_m2, 0.75 * r.free_area_m2);
  EXPECT_EQ(r.collisions, 0) << (r.collision_events.empty() ? "" : r.collision_events[0]);
  if (pose == PoseSource::kSlam) {
    EXPECT_LT(r.max_pose_error_m, 0.5);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Both, ExplorersTest,
    ::testing::Combine(::testing::Values(Explorer::kField, Explorer::kFrontier),
                       ::testing::Values(PoseSource::kSlam, PoseSource::kTruth)),
    [](const auto& param_info) {
      return std::string(std::get<0>(param_info.param) == Explorer::kField ? "Field" : "Frontier") +
             (std::get<1>(param_info.param) == PoseSource::kSlam ? "Slam" : "Truth");
    });

}  // namespace
}  // namespace saviour::navigation
