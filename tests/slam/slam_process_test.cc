// The SLAM node as a real process on real Fast DDS, against the simulator: `saviour sim run`
// plays the office world, `saviour slam node` maps it, and slam_driver steers the robot along
// a scripted route on ground truth (navigation does not exist yet) and scores the SLAM pose.
// Domains 65-70 (this suite's range is 65-74).
#include <gtest/gtest.h>

#include <csignal>
#include <nlohmann/json.hpp>

#include "saviour/simulator/segment_index.h"
#include "saviour/simulator/world_file.h"
#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kDriver = std::string(SAVIOUR_TEST_BIN_DIR) + "/slam_driver";
const std::string kOffice = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds/office.yaml";

// robot1 starts at (1.2, 14.4) facing +x in the corridor (y 13.5..16.5). The route goes east,
// through door3 (x 11.5..12.5 at y = 13.5) into the room x 8..16, y 0..13.5, round a loop in
// it, back out and further east along the corridor: about 45 m with a revisit.
const char* const kRoute = "5,15 12,15 12,9 10,5 14,5 12,9 12,15 20,15";

// Fraction of the summed length of `segments` ([x0, y0, x1, y1] each) that lies within
// `tolerance_m` of some wall's surface (the world's walls are wall_thickness_m thick), sampled
// every centimetre.
// Segments mostly off the walls are listed in `off`.
double FractionOnWalls(const nlohmann::json& segments, const saviour::simulator::World& world,
                       double tolerance_m, double* total_m, std::string* off) {
  const saviour::simulator::SegmentIndex walls(world.segments, 1.0, world.wall_thickness_m);
  double on = 0.0, total = 0.0;
  for (const auto& s : segments) {
    double segment_on = 0.0;
    const saviour::simulator::Vec2 a(s[0].get<double>(), s[1].get<double>());
    const saviour::simulator::Vec2 b(s[2].get<double>(), s[3].get<double>());
    const double length = (b - a).norm();
    const int samples = std::max(1, static_cast<int>(std::ceil(length / 0.01)));
    for (int i = 0; i < samples; ++i) {
      const saviour::simulator::Vec2 p = a + (b - a) * ((i + 0.5) / samples);
      if (walls.Clearance(p, 2 * tolerance_m) <= tolerance_m) segment_on += length / samples;
    }
    if (segment_on < 0.9 * length) {
      *off += "  " + s.dump() + ": " + std::to_string(length) + " m, " +
              std::to_string(100.0 * segment_on / std::max(length, 1e-9)) + " % on a wall\n";
    }
    on += segment_on;
    total += length;
  }
  *total_m = total;
  return total > 0 ? on / total : 0.0;
}

// The criterion: a simulated robot driven through the office world builds a map whose
// segments lie within 0.1 m of the true walls for at least 90 % of their length. Also: the
// SLAM pose stays within 0.25 m (max) / 0.1 m (rms) and 3 degrees of ground truth.
TEST(SlamProcessTest, OfficeMapLiesOnTheTrueWallsAndThePoseFollowsGroundTruth) {
  auto world = saviour::simulator::LoadWorldFile(kOffice);
  ASSERT_TRUE(world.ok()) << world.status().message();
  // Real-time factor 2: fast enough to keep the test short, slow enough that the driver's
  // closed loop (ground truth -> cmd_vel) keeps up on a loaded machine. No camera: nobody
  // looks at it here.
  Subprocess sim({kSaviour, "sim", "run", "--world", kOffice, "--robots", "1", "--domain-base",
                  "65", "--real-time-factor", "2", "--duration", "600", "-p",
                  "camera_enabled:=false"});
  ASSERT_TRUE(sim.WaitForOutput("running", 30s)) << sim.err();
  Subprocess slam({kSaviour, "slam", "node", "--robot", "robot1", "--domain", "66",
                   "--use-sim-time", "--initial-pose", "1.2", "14.4", "0", "-p",
                   "segment_map_period_s:=1"});
  ASSERT_TRUE(slam.WaitForOutput("slam node for robot1", 30s)) << slam.err();
  auto driver = RunProcess({kDriver, "--station-domain", "65", "--robot-domain", "66", "--route",
                            kRoute, "--timeout", "180"},
                           240s);
  ASSERT_FALSE(driver.out.empty()) << driver.err;
  const auto r = nlohmann::json::parse(driver.out.substr(0, driver.out.find('\n')));
  nlohmann::json summary = r;
  summary.erase("segments");
  std::cout << "driver: " << summary.dump() << "\n";
  ASSERT_EQ(driver.exit_code, 0) << summary.dump() << "\n" << driver.err;
  ASSERT_TRUE(r["route_completed"].get<bool>());

  // Pose against ground truth at the same stamps.
  EXPECT_GT(r["scored_poses"].get<int>(), 300);  // ~10 Hz over the route's ~100 s
  EXPECT_LT(r["pose_error_max_m"].get<double>(), 0.25);
  EXPECT_LT(r["pose_error_rms_m"].get<double>(), 0.10);
  EXPECT_LT(r["heading_error_max_deg"].get<double>(), 3.0);

  // The map: on the walls, and a real map (not a handful of segments).
  double total_m = 0.0;
  std::string off;
  const double on_walls = FractionOnWalls(r["segments"], world.value(), 0.1, &total_m, &off);
  std::cout << "map: " << r["segments"].size() << " segments, " << total_m << " m, "
            << 100.0 * on_walls << " % within 0.1 m of a wall; mostly off a wall:\n"
            << off;
  EXPECT_GE(on_walls, 0.90);
  EXPECT_GT(total_m, 60.0);
  // Increments arrived in order without gaps, and the snapshot covers all of them.
  EXPECT_GT(r["map_segment_messages"].get<int>(), 5);
  EXPECT_EQ(r["sequence_errors"].get<int>(), 0);
  EXPECT_EQ(r["segment_map_last_sequence_number"].get<int>(), r["map_segment_messages"].get<int>());

  // A late joiner (the topic tool, started only now) gets the full map: transient-local state.
  auto echo = RunProcess({kSaviour, "topic", "echo", "/robot1/segment_map", "--domain", "66",
                          "--count", "1", "--json", "--timeout", "30"},
                         60s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  const auto late = nlohmann::json::parse(echo.out.substr(0, echo.out.find('\n')));
  EXPECT_EQ(late["robot_id"], "robot1");
  EXPECT_EQ(late["header"]["frame_id"], "map");
  EXPECT_GE(late["last_sequence_number"].get<int>(),
            r["segment_map_last_sequence_number"].get<int>());
  EXPECT_EQ(late["segments"].size(), r["segments"].size());

  slam.Signal(SIGTERM);
  ASSERT_EQ(slam.Wait(30s), 0) << slam.err();
  EXPECT_NE(slam.out().find("scans_processed "), std::string::npos) << slam.out();
  std::cout << slam.out();
  sim.Signal(SIGTERM);
  EXPECT_EQ(sim.Wait(30s), 0) << sim.err();
}

// The node on Cyclone DDS against the simulator and driver on Fast DDS (the two interoperate,
// docs/VENDORS.md): a short corridor drive, the same map and pose criteria.
TEST(SlamProcessTest, CycloneNodeMapsTheCorridorOfAFastDdsSimulator) {
  auto world = saviour::simulator::LoadWorldFile(kOffice);
  ASSERT_TRUE(world.ok()) << world.status().message();
  Subprocess sim({kSaviour, "sim", "run", "--world", kOffice, "--robots", "1", "--domain-base",
                  "69", "--real-time-factor", "2", "--duration", "600", "-p",
                  "camera_enabled:=false"});
  ASSERT_TRUE(sim.WaitForOutput("running", 30s)) << sim.err();
  Subprocess slam({kSaviour, "slam", "node", "--robot", "robot1", "--domain", "70", "--dds",
                   "cyclonedds", "--use-sim-time", "--initial-pose", "1.2", "14.4", "0", "-p",
                   "segment_map_period_s:=1"});
  ASSERT_TRUE(slam.WaitForOutput("slam node for robot1", 30s)) << slam.err();
  auto driver = RunProcess({kDriver, "--station-domain", "69", "--robot-domain", "70", "--route",
                            "5,15 12,15", "--timeout", "120"},
                           180s);
  ASSERT_FALSE(driver.out.empty()) << driver.err;
  const auto r = nlohmann::json::parse(driver.out.substr(0, driver.out.find('\n')));
  ASSERT_EQ(driver.exit_code, 0) << driver.out << "\n" << driver.err;
  EXPECT_GT(r["scored_poses"].get<int>(), 100);
  EXPECT_LT(r["pose_error_max_m"].get<double>(), 0.15);
  EXPECT_EQ(r["sequence_errors"].get<int>(), 0);
  double total_m = 0.0;
  std::string off;
  EXPECT_GE(FractionOnWalls(r["segments"], world.value(), 0.1, &total_m, &off), 0.90) << off;
  EXPECT_GT(total_m, 20.0);
  // Every output under its ROS name and type (docs/TOPICS.md), seen from a Fast DDS tool.
  auto list = RunProcess({kSaviour, "topic", "list", "-t", "--domain", "70"}, 30s);
  for (const char* topic :
       {"/robot1/pose [geometry_msgs/msg/PoseStamped]", "/robot1/slam/odom [nav_msgs/msg/Odometry]",
        "/robot1/map_segments [saviour_msgs/msg/MapSegment]",
        "/robot1/segment_map [saviour_msgs/msg/SegmentMap]",
        "/robot1/trajectory [nav_msgs/msg/Path]",
        "/robot1/slam/markers [visualization_msgs/msg/MarkerArray]"}) {
    EXPECT_NE(list.out.find(topic), std::string::npos) << topic << " in\n" << list.out;
  }
  slam.Signal(SIGTERM);
  EXPECT_EQ(slam.Wait(30s), 0) << slam.err();
  sim.Signal(SIGTERM);
  EXPECT_EQ(sim.Wait(30s), 0) << sim.err();
}

// Bad scans on the wire are skipped with a counted warning; the node keeps running and exits
// cleanly with the counts.
TEST(SlamProcessTest, GarbageScansAreCountedAndTheNodeKeepsRunning) {
  Subprocess slam({kSaviour, "slam", "node", "--robot", "robot1", "--domain", "67"});
  ASSERT_TRUE(slam.WaitForOutput("slam node for robot1", 30s)) << slam.err();
  std::string nan_ranges = "[", max_ranges = "[";
  for (int i = 0; i < 181; ++i) {
    nan_ranges += std::string(i ? ", " : "") + ".nan";
    max_ranges += std::string(i ? ", " : "") + "20.0";
  }
  const std::string header =
      "{angle_min: -1.5707964, angle_max: 1.5707964, angle_increment: 0.017453292, "
      "range_min: 0.1, range_max: 20.0, ranges: ";
  for (const std::string& ranges : {nan_ranges + "]}", max_ranges + "]}"}) {
    auto pub = RunProcess({kSaviour, "topic", "pub", "/robot1/scan", "sensor_msgs/msg/LaserScan",
                           header + ranges, "--qos", "sensor_data", "--rate", "5", "--count", "10",
                           "--wait-matched", "1", "--domain", "67"},
                          60s);
    ASSERT_EQ(pub.exit_code, 0) << pub.err;
  }
  // Wrong beam count: three ranges for a 181-beam geometry.
  auto pub = RunProcess({kSaviour, "topic", "pub", "/robot1/scan", "sensor_msgs/msg/LaserScan",
                         header + "[1.0, 2.0, 3.0]}", "--qos", "sensor_data", "--rate", "5",
                         "--count", "10", "--wait-matched", "1", "--domain", "67"},
                        60s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  slam.Signal(SIGTERM);
  ASSERT_EQ(slam.Wait(30s), 0) << slam.err();
  // Best effort: a sample may still be lost right after matching, so at least one of each.
  auto count = [&](const std::string& key) {
    const size_t at = slam.out().find(key + " ");
    return at == std::string::npos ? -1 : std::stoi(slam.out().substr(at + key.size() + 1));
  };
  EXPECT_GE(count("scans_rejected_nan"), 1) << slam.out();
  EXPECT_GE(count("scans_rejected_no_returns"), 1) << slam.out();
  EXPECT_GE(count("scans_rejected_wrong_beam_count"), 1) << slam.out();
  EXPECT_EQ(count("scans_processed"), 0) << slam.out();
  EXPECT_NE(slam.err().find("bad scan: nan"), std::string::npos) << slam.err();
  // Rate-limited: far fewer warning lines than bad scans.
  size_t lines = 0;
  for (size_t at = 0; (at = slam.err().find("[WARN]", at)) != std::string::npos; ++at) ++lines;
  EXPECT_LE(lines, 6u) << slam.err();
}

TEST(SlamProcessTest, BadArgumentsAreReportedWithoutStartingDds) {
  auto unknown = RunProcess(
      {kSaviour, "slam", "node", "--robot", "robot1", "--domain", "68", "-p", "submap_radius:=3"},
      30s);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown SLAM parameter 'submap_radius'"), std::string::npos)
      << unknown.err;
  auto pose = RunProcess(
      {kSaviour, "slam", "node", "--robot", "robot1", "--initial-pose", "1", "nan", "0"}, 30s);
  EXPECT_EQ(pose.exit_code, 2) << pose.err;
  auto ns = RunProcess({kSaviour, "slam", "node", "--robot", "robot1", "--namespace", "/x"}, 30s);
  EXPECT_EQ(ns.exit_code, 2);
  EXPECT_NE(ns.err.find("--namespace"), std::string::npos) << ns.err;
  auto no_robot = RunProcess({kSaviour, "slam", "node", "--domain", "68"}, 30s);
  EXPECT_NE(no_robot.exit_code, 0);

  // The offline tool's --set names what is wrong before it reads the log.
  const std::string log = "/nonexistent.clf";
  auto typo = RunProcess(
      {kSaviour, "slam", "run", "--carmen", log, "--out", "/dev/null", "--set", "submap_radius=3"},
      30s);
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("unknown option 'submap_radius'"), std::string::npos) << typo.err;
  auto word = RunProcess(
      {kSaviour, "slam", "run", "--carmen", log, "--out", "/dev/null", "--set", "loop_closure=off"},
      30s);
  EXPECT_NE(word.err.find("'loop_closure' takes true or false"), std::string::npos) << word.err;
  auto flag = RunProcess({kSaviour, "slam", "run", "--carmen", log, "--out", "/dev/null", "--set",
                          "loop_closure=false"},
                         30s);
  EXPECT_EQ(flag.err.find("--set"), std::string::npos) << flag.err;
  EXPECT_NE(flag.err.find("cannot open /nonexistent.clf"), std::string::npos) << flag.err;
}

}  // namespace
