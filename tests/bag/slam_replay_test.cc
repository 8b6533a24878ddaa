// Replay determinism: robot1's onboard domain of a recorded mission (tests/data/bag/
// test_room_robot1.mcap: /clock, /robot1/scan, /robot1/odom and the live SLAM node's
// /robot1/pose, cut from a test_mission.yaml recording with `saviour bag filter`) is played
// into a fresh SLAM node, and the trajectory it computes must be the live one: the same pose
// stamps, within 5 cm of the live poses. Domain 225.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <thread>
#include <vector>

#include "saviour/bag/mcap.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/message_conversions.h"
#include "saviour/dds/typed_support.h"
#include "subprocess.h"

namespace {

namespace fs = std::filesystem;
using saviour::testing::Subprocess;
using namespace std::chrono_literals;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kFixture =
    std::string(SAVIOUR_SOURCE_DIR) + "/tests/data/bag/test_room_robot1.mcap";
constexpr int kDomain = 225;

// Stamp (ns) -> planar position of every /robot1/pose in `file`.
std::map<int64_t, std::pair<double, double>> Poses(const std::string& file) {
  std::map<int64_t, std::pair<double, double>> poses;
  auto reader = saviour::bag::McapReader::Open(file);
  EXPECT_TRUE(reader.ok()) << reader.status().message();
  if (!reader.ok()) return poses;
  reader.value()->Scan(
      [&](const saviour::bag::MessageView& view, const saviour::bag::ScanResult& scan) {
        if (scan.channels.at(view.channel_id).topic != "/robot1/pose") return true;
        geometry_msgs::msg::PoseStamped pose;
        if (saviour::dds::TypeSupportOf<geometry_msgs::msg::PoseStamped>().deserialize(
                view.data, view.size, &pose)) {
          poses[saviour::dds::StampToNs(pose.header().stamp())] = {pose.pose().position().x(),
                                                                   pose.pose().position().y()};
        }
        return true;
      },
      [](const saviour::bag::Problem& problem) { ADD_FAILURE() << problem.message; });
  return poses;
}

TEST(SlamReplayTest, ReplayedScansGiveTheLiveTrajectory) {
  const auto live = Poses(kFixture);
  ASSERT_GT(live.size(), 200u) << "the fixture holds the live trajectory";
  const fs::path dir = fs::temp_directory_path() / ("slam_replay_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string domain = std::to_string(kDomain);
  // The mission deployed robot1 at (2, 4, 0): the live node's --initial-pose.
  Subprocess slam({kSaviour, "slam", "node", "--robot", "robot1", "--domain", domain,
                   "--use-sim-time", "--initial-pose", "2", "4", "0"});
  Subprocess recorder({kSaviour, "bag", "record", "-o", (dir / "replay.mcap").string(), "--domain",
                       domain, "/robot1/pose"});
  ASSERT_TRUE(slam.WaitForOutput("slam node for robot1", 30s)) << slam.err();
  ASSERT_TRUE(recorder.WaitForOutput("recording /robot1/pose", 30s)) << recorder.err();
  std::this_thread::sleep_for(2s);  // discovery between the three before the first sample
  auto play = saviour::testing::RunProcess(
      {kSaviour, "bag", "play", kFixture, "--domain", domain, "--topics", "/clock", "/robot1/scan",
       "/robot1/odom", "--no-keyboard", "--keep-alive", "1"},
      180s);
  ASSERT_EQ(play.exit_code, 0) << play.out << play.err;
  std::this_thread::sleep_for(2s);  // the last scans' poses
  recorder.Signal(SIGINT);
  ASSERT_EQ(recorder.Wait(30s), 0) << recorder.err();
  slam.Signal(SIGINT);
  EXPECT_EQ(slam.Wait(30s), 0) << slam.err();

  const auto replayed = Poses((dir / "replay.mcap").string());
  std::vector<double> errors;
  for (const auto& [stamp, position] : live) {
    const auto it = replayed.find(stamp);
    if (it == replayed.end()) continue;
    errors.push_back(
        std::hypot(it->second.first - position.first, it->second.second - position.second));
  }
  // Nearly every live pose has its replayed twin (the first scans may pass before discovery).
  EXPECT_GE(errors.size(), live.size() * 95 / 100) << errors.size() << " of " << live.size();
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2], max = errors.back();
  std::printf("replayed %zu of %zu live poses; position difference median %.4f m, max %.4f m\n",
              errors.size(), live.size(), median, max);
  EXPECT_LT(median, 0.01);
  EXPECT_LT(max, 0.05);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
