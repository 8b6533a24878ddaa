// saviour-sim as a real process on real Fast DDS, observed with the `saviour topic` tools.
// Each test uses its own domains (100-117 of the simulator's 100-119) so CTest can run them in
// parallel: a run with N robots takes --domain-base .. --domain-base + N.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kWorlds = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds";

std::vector<std::string> Args(std::initializer_list<std::string> list) { return list; }

nlohmann::json FirstJsonLine(const std::string& out) {
  return nlohmann::json::parse(out.substr(0, out.find('\n')));
}

// The issue's acceptance line: `saviour topic echo /robot1/scan --domain <robot1's domain>`
// shows live scans from a simulator started from the command line.
TEST(SimulatorProcessTest, TopicEchoShowsALiveScan) {
  Subprocess sim(Args({kSaviour, "sim", "run", "--world", kWorlds + "/office.yaml", "--robots", "2",
                       "--domain-base", "100", "--duration", "60"}));
  ASSERT_TRUE(sim.WaitForOutput("running", 20s)) << sim.err();
  EXPECT_NE(sim.out().find("domains: station 100, robot1 101, robot2 102"), std::string::npos)
      << sim.out();
  auto echo = RunProcess(Args({kSaviour, "topic", "echo", "/robot1/scan", "--domain", "101",
                               "--count", "1", "--json", "--timeout", "20"}),
                         30s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const auto scan = FirstJsonLine(echo.out);
  EXPECT_EQ(scan["header"]["frame_id"], "robot1/laser");
  EXPECT_EQ(scan["range_max"], 20.0);
  ASSERT_EQ(scan["ranges"].size(), 181u);
  // robot1 starts at (1.2, 14.4) facing +x in the office corridor: its rightmost beam looks
  // at the corridor wall y = 13.5, 0.9 m away.
  EXPECT_NEAR(scan["ranges"][0].get<double>(), 0.9, 0.05);
  for (const auto& r : scan["ranges"]) {
    EXPECT_GE(r.get<double>(), 0.1);
    EXPECT_LE(r.get<double>(), 20.0);
  }
}

TEST(SimulatorProcessTest, CmdVelDrivesTheRobotAndGroundTruthShowsIt) {
  Subprocess sim(Args({kSaviour, "sim", "run", "--world", kWorlds + "/test_room.yaml",
                       "--domain-base", "103", "--duration", "60"}));
  ASSERT_TRUE(sim.WaitForOutput("running", 20s)) << sim.err();
  // 3 s of 0.5 m/s at 10 Hz in robot1's domain (104).
  auto pub = RunProcess(Args({kSaviour, "topic", "pub", "/robot1/cmd_vel",
                              "geometry_msgs/msg/Twist", "{linear: {x: 0.5}}", "--qos", "teleop",
                              "--rate", "10", "--count", "30", "--domain", "104"}),
                        30s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  // Let the watchdog stop the robot, then read the truth in the station domain.
  std::this_thread::sleep_for(1s);
  auto echo = RunProcess(Args({kSaviour, "topic", "echo", "/sim/ground_truth", "--domain", "103",
                               "--count", "1", "--json", "--timeout", "20"}),
                         30s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const auto truth = FirstJsonLine(echo.out);
  ASSERT_EQ(truth["robots"].size(), 1u);
  const double x = truth["robots"][0]["pose"]["position"]["x"].get<double>();
  // Started at x = 2; some of the 30 commands may be lost before discovery completes.
  EXPECT_GT(x, 2.5);
  EXPECT_LT(x, 2 + 0.7 * 4);
  EXPECT_EQ(truth["robots"][0]["twist"]["linear"]["x"], 0.0);  // stopped by the watchdog
  EXPECT_EQ(truth["victims"].size(), 1u);
}

TEST(SimulatorProcessTest, EveryRobotTopicIsOnItsOwnDomain) {
  Subprocess sim(
      Args({kSaviour, "sim", "run", "--world", kWorlds + "/test_room.yaml", "--robots", "2",
            "--domain-base", "105", "--duration", "60", "--real-time-factor", "2"}));
  ASSERT_TRUE(sim.WaitForOutput("running", 20s)) << sim.err();
  // Discovery of a just-started simulator can take longer than one listing window on a loaded
  // machine: list again until robot2's topics show up (or give up after ten windows).
  auto robot2 = RunProcess(Args({kSaviour, "topic", "list", "-t", "--domain", "107"}), 20s);
  for (int attempt = 0;
       attempt < 10 && robot2.out.find("/robot2/camera/image/compressed") == std::string::npos;
       ++attempt) {
    robot2 = RunProcess(Args({kSaviour, "topic", "list", "-t", "--domain", "107"}), 20s);
  }
  for (const char* topic :
       {"/clock [rosgraph_msgs/msg/Clock]", "/robot2/scan [sensor_msgs/msg/LaserScan]",
        "/robot2/odom [nav_msgs/msg/Odometry]", "/robot2/battery [sensor_msgs/msg/BatteryState]",
        "/sim/signal_matrix [saviour_msgs/msg/SignalMatrix]",
        "/robot2/camera/image [sensor_msgs/msg/Image]",
        "/robot2/camera/image/compressed [sensor_msgs/msg/CompressedImage]"}) {
    EXPECT_NE(robot2.out.find(topic), std::string::npos) << topic << " in\n" << robot2.out;
  }
  EXPECT_EQ(robot2.out.find("/robot1/scan"), std::string::npos) << robot2.out;
  EXPECT_EQ(robot2.out.find("/sim/ground_truth"), std::string::npos) << robot2.out;
  auto matrix = RunProcess(Args({kSaviour, "topic", "echo", "/sim/signal_matrix", "--domain", "106",
                                 "--count", "1", "--json", "--timeout", "20"}),
                           30s);
  ASSERT_EQ(matrix.exit_code, 0) << matrix.err;
  const auto m = FirstJsonLine(matrix.out);
  EXPECT_EQ(m["node_ids"], nlohmann::json::parse(R"(["robot1", "robot2", "station"])"));
  ASSERT_EQ(m["signal_dbm"].size(), 9u);
  EXPECT_EQ(m["signal_dbm"][0], 0.0);
  // robot1 (2, 4) to robot2 (2, 6): 2 m, no wall, so about P0 = -49.67 dBm plus noise.
  EXPECT_NEAR(m["signal_dbm"][1].get<double>(), -49.67, 10.0);
}

TEST(SimulatorProcessTest, CameraPublishesAJpegOfTheRobotsView) {
  Subprocess sim(Args({kSaviour, "sim", "run", "--world", kWorlds + "/office.yaml", "--domain-base",
                       "109", "--duration", "60"}));
  ASSERT_TRUE(sim.WaitForOutput("running", 20s)) << sim.err();
  auto echo = RunProcess(Args({kSaviour, "topic", "echo", "/robot1/camera/image/compressed",
                               "--domain", "110", "--count", "1", "--json", "--timeout", "20"}),
                         30s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const auto image = FirstJsonLine(echo.out);
  EXPECT_EQ(image["format"], "jpeg");
  EXPECT_EQ(image["header"]["frame_id"], "robot1/camera");
  ASSERT_GT(image["data"].size(), 1000u);
  EXPECT_EQ(image["data"][0], 0xFF);  // JPEG start-of-image marker
  EXPECT_EQ(image["data"][1], 0xD8);
}

TEST(SimulatorProcessTest, AVictimReportAtTheStationMarksTheVictimFound) {
  Subprocess sim(Args({kSaviour, "sim", "run", "--world", kWorlds + "/test_room.yaml",
                       "--domain-base", "116", "--duration", "60", "-p", "camera_enabled:=false"}));
  ASSERT_TRUE(sim.WaitForOutput("running", 20s)) << sim.err();
  // test_room's victim1 lies at (8.5, 5); the report is 0.3 m off, within the 1 m radius.
  auto pub =
      RunProcess(Args({kSaviour, "topic", "pub", "/robot1/victims", "saviour_msgs/msg/VictimReport",
                       "{victim_id: robot1/1, robot_id: robot1, position: {x: 8.3, y: 5.2}}",
                       "--qos", "events", "--rate", "2", "--count", "3", "--domain", "116"}),
                 30s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  std::this_thread::sleep_for(300ms);
  auto echo = RunProcess(Args({kSaviour, "topic", "echo", "/sim/ground_truth", "--domain", "116",
                               "--count", "1", "--json", "--timeout", "20"}),
                         30s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const auto truth = FirstJsonLine(echo.out);
  ASSERT_EQ(truth["victims"].size(), 1u);
  EXPECT_EQ(truth["victims"][0]["victim_id"], "victim1");
  EXPECT_EQ(truth["victims"][0]["found"], true);
}

TEST(SimulatorProcessTest, RenderWritesOneCameraViewToAFile) {
  const std::string out = ::testing::TempDir() + "/office_robot1.png";
  auto render = RunProcess(Args({kSaviour, "sim", "render", "--world", kWorlds + "/office.yaml",
                                 "--robot", "robot1", "--out", out}),
                           20s);
  ASSERT_EQ(render.exit_code, 0) << render.err;
  EXPECT_NE(render.out.find("(320x240)"), std::string::npos) << render.out;
  std::ifstream file(out, std::ios::binary);
  std::string header(8, '\0');
  file.read(header.data(), 8);
  EXPECT_EQ(header, "\x89PNG\r\n\x1a\n");
}

TEST(SimulatorProcessTest, MalformedWorldFileIsReportedWithFileAndLine) {
  const std::string path = ::testing::TempDir() + "/bad_world.yaml";
  std::ofstream(path) << "name: bad\nwalls:\n  - {from: [0, 0], to: [4]}\n";
  auto check = RunProcess(Args({kSaviour, "sim", "check", path}), 20s);
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_NE(check.err.find(path + ":3: walls[0].to: expected [x, y]"), std::string::npos)
      << check.err;
  auto run =
      RunProcess(Args({kSaviour, "sim", "run", "--world", path, "--domain-base", "108"}), 20s);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(":3: walls[0].to"), std::string::npos) << run.err;
}

TEST(SimulatorProcessTest, AsFastAsPossibleRunsFasterThanRealTimeAndExits) {
  auto run =
      RunProcess(Args({kSaviour, "sim", "run", "--world", kWorlds + "/office.yaml", "--robots", "4",
                       "--domain-base", "111", "--duration", "20", "--real-time-factor", "0"}),
                 60s);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("simulated 20.00 s"), std::string::npos) << run.out;
  const size_t at = run.out.find("(real-time factor ");
  ASSERT_NE(at, std::string::npos) << run.out;
  EXPECT_GT(std::stod(run.out.substr(at + 18)), 2.0) << run.out;
}

}  // namespace
