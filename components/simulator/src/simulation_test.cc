#include "saviour/simulator/simulation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "saviour/simulator/world_file.h"

namespace saviour::simulator {
namespace {

World Room() {
  World world;
  world.name = "room";
  const double w = 10, h = 8;
  world.segments = {{{{0, 0}, {w, 0}}},
                    {{{w, 0}, {w, h}}},
                    {{{w, h}, {0, h}}},
                    {{{0, h}, {0, 0}}},
                    {{{5, 2}, {5, 6}}}};
  world.station_position = {1, 1};
  world.robot_starts = {{"robot1", {2, 4, 0}}, {"robot2", {8, 4, M_PI}}};
  world.radio.path_loss_exponent = 1.5;
  return world;
}

// Records everything a run produces.
struct Recorder : SimulationListener {
  int clocks = 0, scans = 0, odometry = 0, batteries = 0, radios = 0, truths = 0;
  std::vector<std::pair<int, int64_t>> contacts;  // robot, stamp
  std::vector<std::vector<float>> scan_data;
  std::vector<double> odometry_x;
  std::vector<std::vector<float>> signals;
  void OnClock(int64_t) override { ++clocks; }
  void OnScan(int, int64_t, const std::vector<float>& ranges) override {
    ++scans;
    scan_data.push_back(ranges);
  }
  void OnOdometry(int, int64_t, const Odometry& o) override {
    ++odometry;
    odometry_x.push_back(o.pose().x_m);
  }
  void OnBattery(int, int64_t, const Battery&) override { ++batteries; }
  void OnRadio(int64_t, const std::vector<float>& s, const std::vector<float>&) override {
    ++radios;
    signals.push_back(s);
  }
  void OnGroundTruth(int64_t) override { ++truths; }
  void OnContact(int robot, int64_t stamp_ns) override { contacts.emplace_back(robot, stamp_ns); }
};

void Drive(Simulation& sim, Recorder* recorder, int steps) {
  for (int i = 0; i < steps; ++i) {
    // A fixed command pattern, as a navigation node would give at 10 Hz.
    if (i % 10 == 0) {
      sim.SetCommand(0, {0.5, 0.3 * std::sin(i * 0.01)});
      sim.SetCommand(1, {0.4, -0.2});
    }
    sim.Step(recorder);
  }
}

TEST(SimulationTest, EverythingComesAtItsRate) {
  SimulationOptions options;
  options.robots = 2;
  auto sim = Simulation::Create(Room(), options);
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  Recorder recorder;
  for (int i = 0; i < 100; ++i) {
    sim.value()->Step(&recorder);  // 1 s
  }
  EXPECT_EQ(sim.value()->time_ns(), 1'000'000'000);
  EXPECT_EQ(recorder.clocks, 100);
  EXPECT_EQ(recorder.scans, 2 * 10);
  EXPECT_EQ(recorder.odometry, 2 * 20);
  EXPECT_EQ(recorder.batteries, 2 * 1);
  EXPECT_EQ(recorder.radios, 1);
  EXPECT_EQ(recorder.truths, 10);
  EXPECT_EQ(sim.value()->radio_node_ids(),
            (std::vector<std::string>{"robot1", "robot2", "station"}));
  ASSERT_EQ(recorder.signals[0].size(), 9u);
}

TEST(SimulationTest, SameSeedSameSamplesOtherSeedOtherSamples) {
  SimulationOptions options;
  options.robots = 2;
  options.seed = 42;
  auto a = Simulation::Create(Room(), options).value();
  auto b = Simulation::Create(Room(), options).value();
  options.seed = 43;
  auto c = Simulation::Create(Room(), options).value();
  Recorder ra, rb, rc;
  Drive(*a, &ra, 500);
  Drive(*b, &rb, 500);
  Drive(*c, &rc, 500);
  EXPECT_EQ(ra.scan_data, rb.scan_data);
  EXPECT_EQ(ra.odometry_x, rb.odometry_x);
  EXPECT_EQ(ra.signals, rb.signals);
  EXPECT_EQ(a->truth(0).pose.x_m, b->truth(0).pose.x_m);
  EXPECT_NE(ra.scan_data, rc.scan_data);
  EXPECT_NE(ra.signals, rc.signals);
}

TEST(SimulationTest, WatchdogStopsARobotWithoutCommands) {
  auto sim = Simulation::Create(Room(), {}).value();
  sim->SetCommand(0, {0.5, 0});
  for (int i = 0; i < 40; ++i) {
    sim->Step(nullptr);  // 0.4 s: still driving
  }
  EXPECT_GT(sim->truth(0).linear_mps, 0.3);
  for (int i = 0; i < 20; ++i) {
    sim->Step(nullptr);  // past 0.5 s: decelerating
  }
  for (int i = 0; i < 60; ++i) {
    sim->Step(nullptr);
  }
  EXPECT_EQ(sim->truth(0).linear_mps, 0.0);
  const double x = sim->truth(0).pose.x_m;
  for (int i = 0; i < 100; ++i) {
    sim->Step(nullptr);
  }
  EXPECT_EQ(sim->truth(0).pose.x_m, x);
}

TEST(SimulationTest, DrivingIntoTheWallIsACollision) {
  SimulationOptions options;
  options.odometry = {0, 0, 0, 0, 0};  // odometry = what the wheels did
  auto sim = Simulation::Create(Room(), options).value();
  Recorder recorder;
  for (int i = 0; i < 1000; ++i) {
    sim->SetCommand(0, {0.7, 0});  // robot1 at (2, 4) heading to the wall at x = 5
    sim->Step(&recorder);
  }
  EXPECT_EQ(sim->truth(0).collisions, 1u);
  // Reported once, when it began: 2.65 m at 0.7 m/s after accelerating, a little over 3.8 s.
  ASSERT_EQ(recorder.contacts.size(), 1u);
  EXPECT_EQ(recorder.contacts[0].first, 0);
  EXPECT_GT(recorder.contacts[0].second, 3'780'000'000);
  EXPECT_LT(recorder.contacts[0].second, 4'500'000'000);
  EXPECT_EQ(sim->command(0).linear_mps, 0.7);
  // Stopped at its radius from the wall's face, half the wall's thickness short of its line.
  EXPECT_NEAR(sim->truth(0).pose.x_m, 5 - 0.05 - 0.3, 0.01);
  // Odometry kept counting while the wheels slipped against the wall.
  EXPECT_GT(sim->odometry(0).pose().x_m, sim->truth(0).pose.x_m - 2 + 0.02);
}

TEST(SimulationTest, ExtraRobotsArePlacedInFreeSpaceNearTheStation) {
  SimulationOptions options;
  options.robots = 6;
  auto sim = Simulation::Create(Room(), options);
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  ASSERT_EQ(sim.value()->robot_count(), 6);
  EXPECT_EQ(sim.value()->robot_id(2), "robot3");
  for (int k = 0; k < 6; ++k) {
    const Vec2 p = sim.value()->truth(k).pose.position();
    EXPECT_GT(sim.value()->index().Clearance(p, 1), 0.4);
    for (int j = 0; j < k; ++j) {
      EXPECT_GT((sim.value()->truth(j).pose.position() - p).norm(), 0.6);
    }
  }
}

TEST(SimulationTest, ExploredAreaGrowsAndIsBoundedByTheRoom) {
  auto sim = Simulation::Create(Room(), {}).value();
  for (int i = 0; i < 10; ++i) {
    sim->Step(nullptr);  // the first scan is at step 10
  }
  const double first = sim->explored_area_m2();
  EXPECT_GT(first, 5.0);
  for (int i = 0; i < 1000; ++i) {
    sim->SetCommand(0, {0.0, 1.0});
    sim->Step(nullptr);
  }
  EXPECT_GT(sim->explored_area_m2(), first);
  EXPECT_LT(sim->explored_area_m2(), 10 * 8 + 10);
}

TEST(SimulationTest, SearchedAreaIsTheCameraViewWithinReachAndGrowsAsTheRobotTurns) {
  SimulationOptions options;
  options.robots = 1;
  auto sim = Simulation::Create(Room(), options).value();
  for (int i = 0; i < 10; ++i) {
    sim->Step(nullptr);  // one scan, facing +x towards the wall at x = 5, 3 m away
  }
  // A 60 degree sector cut by that wall: between the 3 m and 3.5 m sectors, 4.7 and 6.4 m^2,
  // give or take the 0.5 m cells on its rim.
  EXPECT_GT(sim->searched_area_m2(), 3.0);
  EXPECT_LT(sim->searched_area_m2(), 9.0);
  EXPECT_LT(sim->searched_area_m2(), sim->explored_area_m2() / 2);
  for (int i = 0; i < 1000; ++i) {
    sim->SetCommand(0, {0.0, 1.0});
    sim->Step(nullptr);
  }
  // A full turn: the disc of 3.5 m, about 38 m^2, less what walls hide.
  EXPECT_GT(sim->searched_area_m2(), 25.0);
  EXPECT_LE(sim->searched_area_m2(), sim->explored_area_m2());
  options.search_range_m = std::nan("");
  EXPECT_FALSE(Simulation::Create(Room(), options).ok());
}

TEST(SimulationTest, VictimReportsWithinTheScoringRadiusFindTheNearestVictim) {
  World world = Room();
  world.victims = {{"a", {7, 2}, 0, Posture::kLying, 0}, {"b", {7, 3}, 0, Posture::kSitting, 0}};
  auto sim = Simulation::Create(world, {}).value();
  EXPECT_EQ(sim->ReportVictim({2, 2}), -1);  // nobody within 1 m
  EXPECT_FALSE(sim->victim_found(0));
  EXPECT_EQ(sim->ReportVictim({7.2, 2.7}), 1);  // both within 1 m; b is nearer
  EXPECT_FALSE(sim->victim_found(0));
  EXPECT_TRUE(sim->victim_found(1));
}

TEST(SimulationTest, BadOptionsAreRejected) {
  SimulationOptions options;
  options.laser.beams = 5000;
  EXPECT_FALSE(Simulation::Create(Room(), options).ok());
  options = {};
  options.scan_rate_hz = 0;
  EXPECT_FALSE(Simulation::Create(Room(), options).ok());
}

TEST(SimulationTest, ShippedOfficeRunsWithSixteenRobots) {
  auto world = LoadWorldFile(SAVIOUR_SOURCE_DIR "/launch_configs/worlds/office.yaml");
  ASSERT_TRUE(world.ok()) << world.status().message();
  SimulationOptions options;
  options.robots = 16;
  auto sim = Simulation::Create(std::move(world).value(), options);
  ASSERT_TRUE(sim.ok()) << sim.status().message();
  Recorder recorder;
  Drive(*sim.value(), &recorder, 200);
  EXPECT_EQ(recorder.scans, 16 * 20);
}

}  // namespace
}  // namespace saviour::simulator
