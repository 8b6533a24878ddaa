#include "saviour/report/mission_score.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "saviour/simulator/world_file.h"

namespace saviour::report {
namespace {

// A test's world, from its YAML text; one that does not parse fails the test.
simulator::World WorldFrom(const std::string& yaml) {
  auto world = simulator::ParseWorld(yaml, "test.yaml");
  EXPECT_TRUE(world.ok()) << world.status().message();
  return world.ok() ? world.value() : simulator::World{};
}

// A 4 x 4 m room with one victim at (3, 3).
simulator::World Room() {
  return WorldFrom(
      "name: room\nvictim_scoring_radius_m: 1.0\nrobots:\n  - {id: robot1, pose: [1, 1, 0]}\n"
      "walls:\n  - {polyline: [[0, 0], [4, 0], [4, 4], [0, 4]], closed: true}\n"
      "victims:\n  - {id: v1, position: [3, 3]}\n");
}

constexpr int64_t kSecond = 1000000000;

// Driving along x at 0.5 m/s, truth at 10 Hz for 10 s.
RobotRecord StraightDrive() {
  RobotRecord robot;
  for (int i = 0; i <= 100; ++i) {
    robot.truth.push_back({i * kSecond / 10, Vec2(0.05 * i, 1.0), 0.0});
  }
  return robot;
}

TEST(MissionScoreTest, AteIsTheRmsDistanceToTheInterpolatedTruth) {
  MissionRecord record;
  RobotRecord robot = StraightDrive();
  // Between truth samples (interpolated: no error), then 0.3 m to the side.
  robot.estimate.push_back({kSecond / 20, Vec2(0.025, 1.0), 0.0});
  robot.estimate.push_back({2 * kSecond, Vec2(1.0, 1.0), 0.0});
  robot.estimate.push_back({4 * kSecond, Vec2(2.0, 1.3), 0.0});
  robot.estimate.push_back({6 * kSecond, Vec2(3.0, 1.3), 0.0});
  record.robots["robot1"] = robot;
  const MissionScore score = ScoreMission(record, Room());
  ASSERT_EQ(score.robots.size(), 1u);
  const RobotScore& r = score.robots[0];
  EXPECT_EQ(r.matched_poses, 4u);
  EXPECT_NEAR(r.ate_rmse_m, std::sqrt(2 * 0.09 / 4), 1e-9);
  EXPECT_NEAR(r.max_error_m, 0.3, 1e-9);
  EXPECT_NEAR(r.final_error_m, 0.3, 1e-9);
  EXPECT_NEAR(r.distance_m, 5.0, 1e-9);
}

TEST(MissionScoreTest, PosesOutsideTheTruthOrAcrossAGapOrNotFiniteAreNotJudged) {
  MissionRecord record;
  RobotRecord robot = StraightDrive();
  robot.truth.erase(robot.truth.begin() + 40, robot.truth.begin() + 60);  // 4 s to 6 s missing
  robot.estimate.push_back({-kSecond, Vec2(9, 9), 0.0});                  // before the truth
  robot.estimate.push_back({5 * kSecond, Vec2(9, 9), 0.0});               // in the gap
  robot.estimate.push_back({20 * kSecond, Vec2(9, 9), 0.0});              // after it
  robot.estimate.push_back({kSecond, Vec2(NAN, 1.0), 0.0});               // a broken estimate
  robot.estimate.push_back({kSecond, Vec2(0.5, 1.0), 0.0});               // the only one judged
  record.robots["robot1"] = robot;
  const MissionScore score = ScoreMission(record, Room());
  EXPECT_EQ(score.robots[0].matched_poses, 1u);
  EXPECT_NEAR(score.robots[0].ate_rmse_m, 0.0, 1e-12);
}

TEST(MissionScoreTest, TheFirstReportNearAVictimFindsItLaterOnesAreDuplicates) {
  MissionRecord record;
  record.robots["robot1"] = StraightDrive();
  record.true_victims = {{"v1", Vec2(3, 3)}};
  ReportedVictim late{"robot1/2", "robot1", 5 * kSecond, Vec2(3.2, 3.1)};
  ReportedVictim first{"robot2/1", "robot2", 2 * kSecond, Vec2(2.5, 3.0)};
  ReportedVictim wrong{"robot1/1", "robot1", 1 * kSecond, Vec2(0.5, 0.5)};
  record.victims = {late, first, wrong};
  const MissionScore score = ScoreMission(record, Room());
  EXPECT_EQ(score.victims_total, 1);
  EXPECT_EQ(score.victims_found, 1);
  EXPECT_EQ(score.true_positives, 1);
  EXPECT_EQ(score.false_positives, 1);
  ASSERT_EQ(score.victims.size(), 3u);  // in time order
  EXPECT_EQ(score.victims[0].victim_id, "robot1/1");
  EXPECT_FALSE(score.victims[0].true_positive);
  EXPECT_NEAR(score.victims[0].error_m, std::hypot(2.5, 2.5), 1e-9);
  EXPECT_TRUE(score.victims[1].true_positive);
  EXPECT_NEAR(score.victims[1].error_m, 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(score.victims[1].time_s, 2.0);
  EXPECT_TRUE(score.victims[2].duplicate);
  EXPECT_FALSE(score.victims[2].true_positive);
}

TEST(MissionScoreTest, WithoutRecordedTruthTheWorldsVictimsCount) {
  MissionRecord record;
  record.victims = {{"robot1/1", "robot1", kSecond, Vec2(3.1, 2.9)}};
  const MissionScore score = ScoreMission(record, Room());
  EXPECT_EQ(score.victims_total, 1);
  EXPECT_EQ(score.victims_found, 1);
  EXPECT_EQ(score.victims[0].nearest_true_id, "v1");
}

// A 10 x 4 m corridor split by a wall at x = 5 (a door gap at its top), a victim on each side.
simulator::World WalledCorridor() {
  return WorldFrom(
      "name: corridor\nrobots:\n  - {id: robot1, pose: [1, 1, 0]}\n"
      "walls:\n  - {polyline: [[0, 0], [10, 0], [10, 4], [0, 4]], closed: true}\n"
      "  - {polyline: [[5, 0], [5, 3]]}\n"
      "victims:\n  - {id: near, position: [3.5, 1], posture: sitting, yaw_rad: 3.14}\n"
      "  - {id: behind_the_wall, position: [6.5, 1], posture: lying}\n");
}

// Seconds the world's first victim is in view of a robot that stands 1 s at (1, 1), turned
// `degrees` from +x.
double InViewTurned(const simulator::World& world, double degrees) {
  MissionRecord record;
  for (int i = 0; i < 10; ++i) {
    record.robots["robot1"].truth.push_back(
        {i * kSecond / 10, Vec2(1.0, 1.0), degrees * M_PI / 180});
  }
  return ScoreMission(record, world).sightings[0].in_view_s;
}

TEST(MissionScoreTest, AVictimIsInViewWithinReachBeforeTheLensAndNotBehindAWall) {
  MissionRecord record;
  RobotRecord robot;
  // 10 s at x = 0.5 facing +x ("near" 3 m ahead, "behind_the_wall" 6 m, past the wall), then
  // 10 s at x = 1.5 facing -x (both behind the lens).
  for (int i = 0; i < 200; ++i) {
    const bool back = i >= 100;
    robot.truth.push_back({i * kSecond / 10, Vec2(back ? 1.5 : 0.5, 1.0), back ? M_PI : 0.0});
  }
  record.robots["robot1"] = robot;
  record.victims = {{"robot1/1", "robot1", 3 * kSecond, Vec2(3.4, 1.1)}};
  ScoreOptions options;
  options.detector_reach_m = 6.1;
  const MissionScore score = ScoreMission(record, WalledCorridor(), options);
  ASSERT_EQ(score.sightings.size(), 2u);
  const VictimSighting& near = score.sightings[0];
  EXPECT_EQ(near.true_id, "near");
  EXPECT_EQ(near.posture, "sitting");
  EXPECT_TRUE(near.found);
  EXPECT_NEAR(near.in_view_s, 10.0, 0.15);      // the samples facing +x
  EXPECT_NEAR(near.facing_view_s, 10.0, 0.15);  // it faces -x, towards the lens
  EXPECT_DOUBLE_EQ(near.first_in_view_s, 0.0);
  EXPECT_EQ(near.first_seen_by, "robot1");
  EXPECT_NEAR(near.nearest_view_m, 3.0, 1e-9);
  const VictimSighting& hidden = score.sightings[1];
  EXPECT_FALSE(hidden.found);
  EXPECT_EQ(hidden.in_view_s, 0.0);
  EXPECT_EQ(hidden.first_in_view_s, -1.0);

  // Out of reach: nothing is in view.
  options.detector_reach_m = 2.9;
  EXPECT_EQ(ScoreMission(record, WalledCorridor(), options).sightings[0].in_view_s, 0.0);
}

TEST(MissionScoreTest, AVictimCutByTheImagesSideIsNotInView) {
  // From (1, 1), "near" (sitting, 0.6 m wide) is 2.5 m ahead. Turned 25 degrees away, its
  // centre is inside the 30-degree half field of view but its side is cut; turned 20, whole.
  EXPECT_EQ(InViewTurned(WalledCorridor(), 25), 0.0);
  EXPECT_NEAR(InViewTurned(WalledCorridor(), 20), 0.9, 1e-9);
}

TEST(MissionScoreTest, ALyingVictimNeedsItsWholeLengthInView) {
  // A lying figure is drawn 1.7 m wide: 2.5 m ahead, it fits only within 11 degrees or so.
  const simulator::World world = WorldFrom(
      "name: open\nrobots:\n  - {id: robot1, pose: [1, 1, 0]}\n"
      "walls:\n  - {polyline: [[0, -3], [10, -3], [10, 5], [0, 5]], closed: true}\n"
      "victims:\n  - {id: lying, position: [3.5, 1], posture: lying}\n");
  EXPECT_NEAR(InViewTurned(world, 8), 0.9, 1e-9);
  EXPECT_EQ(InViewTurned(world, 20), 0.0);  // a sitting victim there would be in view (above)
}

TEST(MissionScoreTest, ExploredFractionIsOfTheExplorableArea) {
  MissionRecord record;
  record.robots["robot1"] = StraightDrive();
  record.explored = {{0, 4.0}, {10, 8.0}};
  const MissionScore score = ScoreMission(record, Room());
  EXPECT_NEAR(score.explorable_m2, 16.0, 0.01);
  EXPECT_NEAR(score.explored_fraction, 0.5, 0.01);
  ASSERT_EQ(score.explored_fraction_over_time.size(), 2u);
  EXPECT_NEAR(score.explored_fraction_over_time[0].second, 0.25, 0.01);
}

TEST(MissionScoreTest, JsonHasNoInfinity) {
  auto world = simulator::ParseWorld(
      "name: empty\nrobots:\n  - {id: robot1, pose: [1, 1, 0]}\n"
      "walls:\n  - {polyline: [[0, 0], [4, 0], [4, 4], [0, 4]], closed: true}\n",
      "empty.yaml");
  ASSERT_TRUE(world.ok()) << world.status().message();
  MissionRecord record;
  record.victims = {{"robot1/1", "robot1", kSecond, Vec2(3, 3)}};
  const MissionScore score = ScoreMission(record, world.value());
  EXPECT_EQ(score.false_positives, 1);
  const nlohmann::json json = ToJson(score);
  EXPECT_TRUE(json["victims"]["reports"][0]["error_m"].is_null());
  EXPECT_NO_THROW(nlohmann::json::parse(json.dump()));
}

}  // namespace
}  // namespace saviour::report
