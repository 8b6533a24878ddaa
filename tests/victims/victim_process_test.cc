// Victim detection in a simulated mission, as real processes on real Fast DDS: the simulator
// (one robot, a corridor with one sitting victim), the detector node, a test fixture that
// publishes the robot's true pose as /robot1/pose (standing in for SLAM), and a scripted
// cmd_vel driver that takes the robot past the victim. The robot must report that victim as
// exactly one fused victim, positioned within 0.5 m. Domains 85 (station) and 86 (robot1).
#include <gtest/gtest.h>

#include <csignal>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kFixture = std::string(SAVIOUR_TEST_BIN_DIR) + "/ground_truth_pose_fixture";
const std::string kSource = SAVIOUR_SOURCE_DIR;

std::vector<nlohmann::json> JsonLines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::stringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '{') lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

TEST(VictimProcessTest, ARobotPassingAVictimReportsItOnceWithinHalfAMetre) {
  Subprocess sim({kSaviour, "sim", "run", "--world",
                  kSource + "/tests/data/victims/corridor_victim.yaml", "--textures",
                  kSource + "/launch_configs/textures", "--domain-base", "85", "--duration",
                  "200"});
  ASSERT_TRUE(sim.WaitForOutput("running", 30s)) << sim.err();
  Subprocess fixture(
      {kFixture, "--robot", "robot1", "--station-domain", "85", "--robot-domain", "86"});
  Subprocess detector(
      {kSaviour, "victims", "node", "--robot", "robot1", "--domain", "86", "--use-sim-time"});
  ASSERT_TRUE(detector.WaitForOutput("victim detection for robot1", 30s)) << detector.err();
  ASSERT_TRUE(fixture.WaitForOutput("publishing /robot1/pose", 30s)) << fixture.err();
  Subprocess echo({kSaviour, "topic", "echo", "/robot1/victims", "--domain", "86", "--json",
                   "--type", "saviour_msgs/msg/VictimReport", "--qos", "events"});
  // Let discovery settle before the robot moves (the victim is 6 m ahead at the start).
  std::this_thread::sleep_for(2s);
  // The scripted driver: 0.4 m/s for 16 s takes robot1 from x = 1 past the victim at x = 7.
  auto drive = RunProcess(
      {kSaviour, "topic", "pub", "/robot1/cmd_vel", "geometry_msgs/msg/Twist", "{linear: {x: 0.4}}",
       "--qos", "teleop", "--rate", "10", "--count", "160", "--domain", "86"},
      90s);
  ASSERT_EQ(drive.exit_code, 0) << drive.err;
  // Reports are reliable; give the last one time to arrive, then stop listening.
  std::this_thread::sleep_for(3s);
  echo.Signal(SIGINT);
  echo.Wait(10s);
  const auto reports = JsonLines(echo.out());
  if (reports.empty()) {  // its summary (images, without a pose) comes when it stops
    detector.Signal(SIGINT);
    detector.Wait(10s);
  }
  ASSERT_FALSE(reports.empty()) << "no report; detector said:\n"
                                << detector.out() << detector.err();
  std::set<std::string> ids;
  for (const auto& r : reports) {
    ids.insert(r["victim_id"].get<std::string>());
    EXPECT_EQ(r["robot_id"], "robot1");
    EXPECT_EQ(r["header"]["frame_id"], "map");
    const double x = r["position"]["x"].get<double>(), y = r["position"]["y"].get<double>();
    std::cout << "report " << r["victim_id"] << " at (" << x << ", " << y << "): " << r["detector"]
              << "\n";
    EXPECT_LT(std::hypot(x - 7.0, y - 0.8), 0.5) << "(" << x << ", " << y << ") " << r["detector"];
  }
  EXPECT_EQ(ids, std::set<std::string>{"robot1/1"}) << detector.err();
  if (::testing::Test::HasFailure()) std::cerr << detector.err();
  EXPECT_LE(reports.size(), 3u) << "a fused victim is reported when probable and definite";
  EXPECT_GT(reports.back()["confidence"].get<double>(), 0.9);
  EXPECT_GT(reports.back()["snapshot"]["data"].size(), 1000u);
}

}  // namespace
