// Navigation in the simulator with real processes: the simulator, the robot's SLAM node and
// its navigation node, orders sent with `saviour topic pub` as an operator would; judged by
// the simulator's ground truth (position, collisions). Domains 121-126.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "subprocess.h"

namespace {

using saviour::testing::RunProcess;
using saviour::testing::Subprocess;
using namespace std::chrono_literals;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kWorlds = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds";

struct Truth {
  double x = 0, y = 0;
  int collisions = 0;
  double sim_time_s = 0;
};

std::optional<Truth> ReadTruth(int station_domain) {
  auto echo =
      RunProcess({kSaviour, "topic", "echo", "/sim/ground_truth", "--domain",
                  std::to_string(station_domain), "--count", "1", "--json", "--timeout", "20"},
                 40s);
  if (echo.exit_code != 0) return std::nullopt;
  const auto sample =
      nlohmann::json::parse(echo.out.substr(0, echo.out.find('\n')), nullptr, false);
  if (!sample.is_object() || sample["robots"].empty()) return std::nullopt;
  const auto& robot = sample["robots"][0];
  Truth truth;
  truth.x = robot["pose"]["position"]["x"].get<double>();
  truth.y = robot["pose"]["position"]["y"].get<double>();
  truth.collisions = robot["collisions"].get<int>();
  truth.sim_time_s = sample["header"]["stamp"]["sec"].get<double>();
  return truth;
}

// One robot in the office world with SLAM and navigation, idle until ordered.
class OfficeRobot {
 public:
  explicit OfficeRobot(int base)
      : base_(base),
        sim_({kSaviour, "sim", "run", "--world", kWorlds + "/office.yaml", "--robots", "1",
              "--domain-base", std::to_string(base), "--real-time-factor", "2", "--duration",
              "400"}),
        slam_({kSaviour, "slam", "node", "--robot", "robot1", "--domain", std::to_string(base + 1),
               "--use-sim-time", "--initial-pose", "1.2", "14.4", "0"}),
        navigation_({kSaviour, "navigation", "node", "--robot", "robot1", "--mode", "idle",
                     "--domain", std::to_string(base + 1), "--use-sim-time"}) {}

  bool Ready() {
    return sim_.WaitForOutput("domains:", 60s) && slam_.WaitForOutput("slam node", 60s) &&
           navigation_.WaitForOutput("navigation node", 60s);
  }
  // Sends one OperatorCommand (YAML fields) to the robot.
  bool Order(const std::string& fields) {
    auto pub =
        RunProcess({kSaviour, "topic", "pub", "/robot1/command", "saviour_msgs/msg/OperatorCommand",
                    "{robot_id: robot1, issuer: test, " + fields + "}", "--qos", "command",
                    "--count", "1", "--wait-matched", "1", "--domain", std::to_string(base_ + 1)},
                   60s);
    return pub.exit_code == 0;
  }
  // Polls ground truth until the robot is within `tolerance` of (x, y) or `timeout` passes.
  std::optional<Truth> WaitUntilNear(double x, double y, double tolerance,
                                     std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<Truth> last;
    while (std::chrono::steady_clock::now() < deadline) {
      last = ReadTruth(base_);
      if (last && std::hypot(last->x - x, last->y - y) < tolerance) return last;
      std::this_thread::sleep_for(2s);
    }
    return last;
  }
  std::string Logs() {
    navigation_.Signal(SIGINT);
    navigation_.Wait(10s);
    return "navigation:\n" + navigation_.out() + navigation_.err() + "\nslam:\n" +
           slam_.err().substr(0, 2000);
  }

 private:
  int base_;
  Subprocess sim_, slam_, navigation_;
};

TEST(NavigationProcessTest, ReachesAGoalAcrossTheOfficeWithoutCollision) {
  OfficeRobot robot(121);
  ASSERT_TRUE(robot.Ready());
  ASSERT_TRUE(
      robot.Order("command_id: 1, kind: 1, goal: {position: {x: 30.0, y: 15.0}, "
                  "orientation: {w: 1.0}}"));
  const auto truth = robot.WaitUntilNear(30.0, 15.0, 0.8, 240s);
  ASSERT_TRUE(truth);
  EXPECT_LT(std::hypot(truth->x - 30.0, truth->y - 15.0), 0.8)
      << "stopped at (" << truth->x << ", " << truth->y << ") after " << truth->sim_time_s << " s\n"
      << robot.Logs();
  EXPECT_EQ(truth->collisions, 0);
}

TEST(NavigationProcessTest, FollowsAPathThroughADoorIntoTheOpenPlanArea) {
  OfficeRobot robot(124);
  ASSERT_TRUE(robot.Ready());
  // Down the corridor, through door10 (2 m wide, x 34..36 at y = 16.5), between the desks.
  ASSERT_TRUE(robot.Order(
      "command_id: 1, kind: 2, path: [{position: {x: 12.0, y: 15.0}, orientation: {w: 1.0}}, "
      "{position: {x: 35.0, y: 15.0}, orientation: {w: 1.0}}, {position: {x: 35.0, y: 18.0}, "
      "orientation: {w: 1.0}}, {position: {x: 35.5, y: 21.5}, orientation: {w: 1.0}}]"));
  const auto truth = robot.WaitUntilNear(35.5, 21.5, 0.8, 240s);
  ASSERT_TRUE(truth);
  EXPECT_LT(std::hypot(truth->x - 35.5, truth->y - 21.5), 0.8)
      << "stopped at (" << truth->x << ", " << truth->y << ") after " << truth->sim_time_s << " s\n"
      << robot.Logs();
  EXPECT_EQ(truth->collisions, 0);
}

}  // namespace
