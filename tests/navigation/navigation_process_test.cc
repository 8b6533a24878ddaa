// Navigation in the simulator with real processes: the simulator, the robot's SLAM node and
// its navigation node, orders sent with `saviour topic pub` as an operator would; judged by
// the simulator's ground truth (position, collisions). Domains 121-126 and 130-136.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "subprocess.h"

namespace {

using saviour::testing::RunProcess;
using saviour::testing::Subprocess;
using namespace std::chrono_literals;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kWorlds = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds";
const std::string kTextures = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/textures";
const std::string kTestWorlds = std::string(SAVIOUR_SOURCE_DIR) + "/tests/data/navigation";

// `saviour slam node` for `robot` on `domain`, started at "X Y YAW".
std::vector<std::string> SlamCommand(int domain, const std::string& robot,
                                     const std::string& start) {
  std::vector<std::string> command = {kSaviour,
                                      "slam",
                                      "node",
                                      "--robot",
                                      robot,
                                      "--domain",
                                      std::to_string(domain),
                                      "--use-sim-time",
                                      "--initial-pose"};
  std::stringstream in(start);
  for (std::string word; in >> word;) command.push_back(word);
  return command;
}

// The simulator's "contact N: robotK at t=..." log lines (where, how fast, how stale).
std::string ContactReports(const std::string& log) {
  std::stringstream in(log);
  std::string reports;
  for (std::string line; std::getline(in, line);) {
    if (line.find("contact ") != std::string::npos) reports += line + "\n";
  }
  return reports;
}

struct RobotTruth {
  double x = 0, y = 0;
  int collisions = 0;
};

struct Truth {
  double x = 0, y = 0;  // robot 1
  int collisions = 0;   // robot 1
  double sim_time_s = 0;
  double explored_m2 = 0;
  std::vector<RobotTruth> robots;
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
  truth.explored_m2 = sample["explored_area_m2"].get<double>();
  for (const auto& r : sample["robots"]) {
    truth.robots.push_back({r["pose"]["position"]["x"].get<double>(),
                            r["pose"]["position"]["y"].get<double>(), r["collisions"].get<int>()});
  }
  return truth;
}

// One robot with SLAM and navigation, idle until ordered; the office world by default.
class OfficeRobot {
 public:
  explicit OfficeRobot(int base, const std::string& world = kWorlds + "/office.yaml",
                       const std::string& start = "1.2 14.4 0", int duration_s = 400)
      : base_(base),
        sim_({kSaviour, "sim", "run", "--world", world, "--robots", "1", "--domain-base",
              std::to_string(base), "--real-time-factor", "2", "--duration",
              std::to_string(duration_s), "--textures", kTextures}),
        slam_(SlamCommand(base + 1, "robot1", start)),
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
  // Polls ground truth until the robot is within `tolerance` of (x, y) or `timeout` passes;
  // returns the last truth read (kept when the simulator has ended meanwhile).
  std::optional<Truth> WaitUntilNear(double x, double y, double tolerance,
                                     std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<Truth> last;
    while (std::chrono::steady_clock::now() < deadline) {
      if (auto truth = ReadTruth(base_)) last = truth;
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
  // Simulated and wall time budgets are generous: a loaded CI machine slows the robot's loop
  // (the door run takes about 115 s wall on a quiet machine, over 200 s once in CI).
  OfficeRobot robot(121, kWorlds + "/office.yaml", "1.2 14.4 0", 900);
  ASSERT_TRUE(robot.Ready());
  ASSERT_TRUE(
      robot.Order("command_id: 1, kind: 1, goal: {position: {x: 30.0, y: 15.0}, "
                  "orientation: {w: 1.0}}"));
  const auto truth = robot.WaitUntilNear(30.0, 15.0, 0.8, 420s);
  ASSERT_TRUE(truth) << "no ground truth was ever read\n" << robot.Logs();
  EXPECT_LT(std::hypot(truth->x - 30.0, truth->y - 15.0), 0.8)
      << "stopped at (" << truth->x << ", " << truth->y << ") after " << truth->sim_time_s << " s\n"
      << robot.Logs();
  EXPECT_EQ(truth->collisions, 0);
}

TEST(NavigationProcessTest, FollowsAPathThroughADoorIntoTheOpenPlanArea) {
  OfficeRobot robot(124, kWorlds + "/office.yaml", "1.2 14.4 0", 900);
  ASSERT_TRUE(robot.Ready());
  // Down the corridor, through door10 (2 m wide, x 34..36 at y = 16.5), between the desks.
  ASSERT_TRUE(robot.Order(
      "command_id: 1, kind: 2, path: [{position: {x: 12.0, y: 15.0}, orientation: {w: 1.0}}, "
      "{position: {x: 35.0, y: 15.0}, orientation: {w: 1.0}}, {position: {x: 35.0, y: 18.0}, "
      "orientation: {w: 1.0}}, {position: {x: 35.5, y: 21.5}, orientation: {w: 1.0}}]"));
  const auto truth = robot.WaitUntilNear(35.5, 21.5, 0.8, 420s);
  ASSERT_TRUE(truth) << "no ground truth was ever read\n" << robot.Logs();
  EXPECT_LT(std::hypot(truth->x - 35.5, truth->y - 21.5), 0.8)
      << "stopped at (" << truth->x << ", " << truth->y << ") after " << truth->sim_time_s << " s\n"
      << robot.Logs();
  EXPECT_EQ(truth->collisions, 0);
}

// The U-trap (tests/data/navigation/u_trap.yaml): the goal lies behind a U open towards the
// robot, so the straight line leads into the pocket. The repellers dropped every 15 s, the
// stuck escape and the blocked-heading steering must get it out and round, without a contact.
TEST(NavigationProcessTest, EscapesAUTrapToTheGoalWithoutCollision) {
  OfficeRobot robot(130, kTestWorlds + "/u_trap.yaml", "2 5 0", 1200);
  ASSERT_TRUE(robot.Ready());
  ASSERT_TRUE(robot.Order(
      "command_id: 1, kind: 1, goal: {position: {x: 13.0, y: 5.0}, orientation: {w: 1.0}}"));
  const auto truth = robot.WaitUntilNear(13.0, 5.0, 0.8, 400s);
  ASSERT_TRUE(truth) << "no ground truth was ever read\n" << robot.Logs();
  EXPECT_LT(std::hypot(truth->x - 13.0, truth->y - 5.0), 0.8)
      << "stopped at (" << truth->x << ", " << truth->y << ") after " << truth->sim_time_s << " s\n"
      << robot.Logs();
  EXPECT_EQ(truth->collisions, 0);
}

// Two robots exploring the office on their own (simulator + SLAM + navigation per robot, as
// launch_configs/test_mission.yaml runs them): they cannot hear each other yet (no routing),
// so avoiding each other rests on the scan and the safety layer. Zero contacts, counted by
// the simulator, over the whole run, and the team really drove and explored (standing still
// could not collide). How fast they explore is the benchmark's business (saviour
// navigation-bench, docs/PERFORMANCE.md); here they typically sweep 828-866 of the office's
// 982 m^2 in the 240 s, meeting in doors and corridors on the way, so the bar of 500 m^2 only
// catches a team that stalls.
TEST(NavigationProcessTest, TwoRobotsExploreWithoutCollidingWithWallsOrEachOther) {
  const int base = 133;
  const double sim_duration_s = 240;
  Subprocess sim({kSaviour, "sim", "run", "--world", kWorlds + "/office.yaml", "--robots", "2",
                  "--domain-base", std::to_string(base), "--real-time-factor", "2", "--duration",
                  std::to_string(static_cast<int>(sim_duration_s) + 60)});
  const std::string starts[2] = {"1.2 14.4 0", "1.2 15.6 0"};
  std::vector<std::unique_ptr<Subprocess>> nodes;
  for (int k = 0; k < 2; ++k) {
    const std::string robot = "robot" + std::to_string(k + 1);
    const std::string domain = std::to_string(base + 1 + k);
    nodes.push_back(std::make_unique<Subprocess>(SlamCommand(base + 1 + k, robot, starts[k])));
    nodes.push_back(std::make_unique<Subprocess>(std::vector<std::string>{
        kSaviour, "navigation", "node", "--robot", robot, "--team", "robot1,robot2", "--mode",
        "explore", "--domain", domain, "--use-sim-time"}));
  }
  ASSERT_TRUE(sim.WaitForOutput("domains:", 60s));
  for (auto& node : nodes) ASSERT_TRUE(node->WaitForOutput(" node", 60s));
  // Poll the truth until the simulated duration has passed; the contact counters only grow.
  const double start_xy[2][2] = {{1.2, 14.4}, {1.2, 15.6}};
  double farthest[2] = {0, 0};  // from each robot's start, over the polls
  double driven[2] = {0, 0};    // path length, from the polled positions
  std::optional<Truth> previous;
  std::optional<Truth> last;
  const auto deadline = std::chrono::steady_clock::now() + 420s;
  while (std::chrono::steady_clock::now() < deadline) {
    auto truth = ReadTruth(base);
    if (truth && truth->robots.size() == 2) {
      last = truth;
      for (int k = 0; k < 2; ++k) {
        farthest[k] = std::max(farthest[k], std::hypot(truth->robots[k].x - start_xy[k][0],
                                                       truth->robots[k].y - start_xy[k][1]));
        if (previous) {
          driven[k] += std::hypot(truth->robots[k].x - previous->robots[k].x,
                                  truth->robots[k].y - previous->robots[k].y);
        }
      }
      previous = truth;
    }
    if (last && last->sim_time_s >= sim_duration_s) break;
    std::this_thread::sleep_for(5s);
  }
  ASSERT_TRUE(last);
  sim.Signal(SIGINT);  // and collect its log, contact reports included
  sim.Wait(20s);
  EXPECT_GE(last->sim_time_s, sim_duration_s) << "the simulation did not get that far in time";
  for (int k = 0; k < 2; ++k) {
    const RobotTruth& r = last->robots[k];
    EXPECT_EQ(r.collisions, 0) << "robot" << k + 1 << " ended at (" << r.x << ", " << r.y
                               << "); the simulator's contact reports:\n"
                               << ContactReports(sim.err());
  }
  EXPECT_GT(driven[0] + driven[1], 10.0) << "the team hardly moved";
  EXPECT_GT(last->explored_m2, 500.0);
  std::printf(
      "two robots: %.0f s simulated, %.0f m^2 explored, contacts %d + %d, driven %.1f and %.1f m, "
      "farthest from start %.1f and %.1f m\n",
      last->sim_time_s, last->explored_m2, last->robots[0].collisions, last->robots[1].collisions,
      driven[0], driven[1], farthest[0], farthest[1]);
  for (auto& node : nodes) node->Signal(SIGINT);
  for (auto& node : nodes) node->Wait(20s);
}

}  // namespace
