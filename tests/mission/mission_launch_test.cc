// The mission as users start it: `saviour launch launch_configs/test_mission.yaml` — the
// simulator, the station's routing and, per robot, routing, SLAM, victim detection and
// exploring navigation, every component its own process.
// Two robots explore the test room for a simulated minute at twice real time: nothing may
// collide, they must sweep most of the room, what they report must reach the station over the
// emulated radio, and every component must stop cleanly. Domains 127-129, air 163.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "subprocess.h"

namespace {

namespace fs = std::filesystem;
using saviour::testing::Subprocess;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(MissionLaunchTest, TwoRobotsExploreTheTestRoomWithoutCollision) {
  const fs::path run_dir = fs::temp_directory_path() / ("mission_test_" + std::to_string(getpid()));
  fs::remove_all(run_dir);
  Subprocess launch({std::string(SAVIOUR_BIN_DIR) + "/saviour", "launch",
                     std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/test_mission.yaml",
                     "domain_base:=127", "air_domain:=163", "http_port:=18099", "duration:=60",
                     "--run-dir", run_dir.string()});
  ASSERT_EQ(launch.Wait(240s), 0) << launch.out() << launch.err();
  EXPECT_THAT(launch.out(), HasSubstr("required component sim exited with code 0"));
  for (const char* component :
       {"station", "station_routing", "robot1/routing", "robot1/slam", "robot1/navigation",
        "robot2/routing", "robot2/slam", "robot2/navigation"}) {
    EXPECT_THAT(launch.out(), HasSubstr(std::string(component) + " exited with code 0"));
  }
  // The simulator's last word: "explored A m^2; collisions robot1 N robot2 M".
  const std::string sim_log = ReadFile(run_dir / "sim.log");
  std::smatch outcome;
  ASSERT_TRUE(std::regex_search(
      sim_log, outcome,
      std::regex(R"(explored ([0-9.]+) m\^2; collisions robot1 (\d+) robot2 (\d+))")))
      << sim_log;
  std::printf("%s\n", outcome[0].str().c_str());  // for the test log
  EXPECT_EQ(outcome[2], "0") << "robot1 collided";
  EXPECT_EQ(outcome[3], "0") << "robot2 collided";
  // The test room's floor is 10 x 8 m, its left room 6 x 8: more than that means a robot
  // also looked through the door into the right one.
  EXPECT_GT(std::stod(outcome[1]), 50.0) << sim_log;
  // Both robots moved under their own navigation and stayed on their SLAM pose.
  for (const char* robot : {"robot1", "robot2"}) {
    const std::string log = ReadFile(run_dir / (std::string(robot) + ".navigation.log"));
    EXPECT_THAT(log, HasSubstr("bad inputs 0")) << log;
    EXPECT_THAT(log, ::testing::Not(HasSubstr("poses 0,"))) << log;
  }
  // The station heard both robots over the air (poses, status, segments), and nothing arrived
  // that the forwarding plan does not deliver there.
  const std::string station = ReadFile(run_dir / "station_routing.log");
  std::smatch routed;
  ASSERT_TRUE(std::regex_search(station, routed, std::regex(R"(published (\d+), refused (\d+))")))
      << station;
  EXPECT_GT(std::stoi(routed[1]), 100) << station;
  EXPECT_EQ(routed[2], "0") << station;
  // The operator station merged what arrived over the radio.
  const std::string station_log = ReadFile(run_dir / "station.log");
  std::smatch poses;
  ASSERT_TRUE(
      std::regex_search(station_log, poses, std::regex(R"(poses (\d+), map segments (\d+))")))
      << station_log;
  EXPECT_GT(std::stoi(poses[1]), 20) << station_log;
  EXPECT_GT(std::stoi(poses[2]), 5) << station_log;
  // Everything was recorded (mission.yaml's default) into a file that reads back.
  auto info = saviour::testing::RunProcess({std::string(SAVIOUR_BIN_DIR) + "/saviour", "bag",
                                            "info", (run_dir / "mission.mcap").string()},
                                           60s);
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
  for (const char* topic : {"/robot1/scan", "/robot2/map_segments", "/robot1/pose", "/clock"}) {
    EXPECT_THAT(info.out, HasSubstr(topic)) << info.out;
  }
  fs::remove_all(run_dir);
}

}  // namespace
