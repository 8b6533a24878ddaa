// The mission scenario, as users start it: `saviour launch launch_configs/test_mission.yaml` —
// the simulator, the operator station, the recorder and, per robot, routing, SLAM, victim
// detection and exploring navigation, every component its own process — in the rescue room
// (tests/data/worlds/rescue_room.yaml: the test room with a victim in the robots' room).
// Two robots explore for 90 simulated seconds at twice real time. When the mission ends, the
// launch writes its report (saviour report), and the report must show: a victim found within
// 1 m, most of the room explored, no collision, SLAM error under 0.5 m, every map segment
// delivered; the recording must read back.
//
// The same scenario runs with the robots on Cyclone DDS (the station on Fast DDS), with 20 %
// loss on every radio hop, and on three network-namespace hosts
// (launch_configs/three_host_mission.yaml). Domains: 127-129 air 163 (Fast DDS; also the
// three hosts, subnet 10.77.105, whose namespaces are a network of their own; the cases take
// turns all the same, tests/CMakeLists.txt), 193-195 air 196 (Cyclone), 62-64 air 223 (loss).
// HTTP ports 18096-18099.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "subprocess.h"
#include "virtual_network.h"

namespace {

namespace fs = std::filesystem;
using saviour::testing::Subprocess;
using saviour::testing::VirtualNetwork;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kSource = SAVIOUR_SOURCE_DIR;
const std::string kWorld = kSource + "/tests/data/worlds/rescue_room.yaml";

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Variant {
  std::string name;
  int domain_base;
  int air_domain;
  int http_port;
  std::vector<std::string> arguments;  // more launch arguments
};

void PrintTo(const Variant& variant, std::ostream* out) { *out << variant.name; }

std::vector<std::string> MissionArguments(const Variant& variant) {
  std::vector<std::string> arguments = {"domain_base:=" + std::to_string(variant.domain_base),
                                        "air_domain:=" + std::to_string(variant.air_domain),
                                        "http_port:=" + std::to_string(variant.http_port),
                                        "duration:=90", "world:=" + kWorld};
  arguments.insert(arguments.end(), variant.arguments.begin(), variant.arguments.end());
  return arguments;
}

// What every variant must show, from the station host's run folder.
void ExpectAGoodMission(const fs::path& run_dir, const std::string& launch_output) {
  // The report, written by the launch's on_shutdown component.
  EXPECT_THAT(launch_output, HasSubstr("report exited with code 0"));
  const fs::path report_dir = run_dir / "report";
  for (const char* file : {"index.html", "map.svg", "explored.svg"}) {
    EXPECT_TRUE(fs::exists(report_dir / file)) << file;
  }
  const nlohmann::json report =
      nlohmann::json::parse(ReadFile(report_dir / "report.json"), nullptr, false);
  ASSERT_TRUE(report.is_object()) << "report.json does not parse";
  std::printf("report: %s\n", report.dump().substr(0, 1500).c_str());  // for the test log

  // A victim found and placed within 1 m (the world's scoring radius), its photo kept.
  double best_error = 1e9;
  for (const auto& victim : report["victims"]["reports"]) {
    if (victim["true_positive"].get<bool>()) {
      best_error = std::min(best_error, victim["error_m"].get<double>());
      const auto photo = report["victims"]["photos"].find(victim["victim_id"].get<std::string>());
      ASSERT_NE(photo, report["victims"]["photos"].end());
      EXPECT_GT(fs::file_size(report_dir / photo->get<std::string>()), 1000u);
    }
  }
  EXPECT_GE(report["victims"]["found"].get<int>(), 1);
  EXPECT_LE(best_error, 1.0);
  // The room is 80 m²; the robots' own half alone is 60 %.
  EXPECT_GT(report["explored"]["fraction"].get<double>(), 0.6);
  EXPECT_EQ(report["collisions"].get<int>(), 0);
  ASSERT_EQ(report["robots"].size(), 2u);
  for (const auto& robot : report["robots"]) {
    EXPECT_GT(robot["matched_poses"].get<int>(), 100) << robot["id"];
    EXPECT_LT(robot["ate_rmse_m"].get<double>(), 0.5) << robot["id"];
  }
  // Map segments are delivered reliably: all but those still in flight when the mission ended.
  for (const auto& flow : report["radio"]["flows"]) {
    const std::string topic = flow["topic"];
    if (topic.find("/map_segments") == std::string::npos) continue;
    EXPECT_GT(flow["onboard"].get<int>(), 5) << topic;
    EXPECT_GE(flow["at_station"].get<double>(), 0.95 * flow["onboard"].get<double>()) << topic;
  }
  // The recording reads back.
  auto info = saviour::testing::RunProcess(
      {kSaviour, "bag", "info", (run_dir / "mission.mcap").string()}, 60s);
  EXPECT_EQ(info.exit_code, 0) << info.out << info.err;
  for (const char* topic : {"/robot1/scan", "/robot2/map_segments", "/robot1/pose", "/clock"}) {
    EXPECT_THAT(info.out, HasSubstr(topic)) << info.out;
  }
}

class MissionScenarioTest : public ::testing::TestWithParam<Variant> {};

TEST_P(MissionScenarioTest, TwoRobotsFindAVictimAndMapTheRoomWithoutCollision) {
  const Variant& variant = GetParam();
  const fs::path run_dir =
      fs::temp_directory_path() / ("mission_" + variant.name + "_" + std::to_string(getpid()));
  fs::remove_all(run_dir);
  std::vector<std::string> argv = {kSaviour, "launch",
                                   kSource + "/launch_configs/test_mission.yaml"};
  for (const std::string& argument : MissionArguments(variant)) argv.push_back(argument);
  argv.insert(argv.end(), {"--run-dir", run_dir.string()});
  Subprocess launch(argv);
  ASSERT_EQ(launch.Wait(300s), 0) << launch.out() << launch.err();
  EXPECT_THAT(launch.out(), HasSubstr("required component sim exited with code 0"));
  for (const char* component :
       {"station", "station_routing", "recorder", "robot1/routing", "robot1/slam",
        "robot1/navigation", "robot1/victims", "robot2/routing", "robot2/slam", "robot2/navigation",
        "robot2/victims"}) {
    EXPECT_THAT(launch.out(), HasSubstr(std::string(component) + " exited with code 0"));
  }
  // Both robots drove under their own navigation on their SLAM pose.
  for (const char* robot : {"robot1", "robot2"}) {
    const std::string log = ReadFile(run_dir / (std::string(robot) + ".navigation.log"));
    EXPECT_THAT(log, HasSubstr("bad inputs 0")) << log;
    EXPECT_THAT(log, ::testing::Not(HasSubstr("poses 0,"))) << log;
  }
  // Nothing arrived at the station that the forwarding plan does not deliver there.
  const std::string station = ReadFile(run_dir / "station_routing.log");
  std::smatch routed;
  ASSERT_TRUE(std::regex_search(station, routed, std::regex(R"(published (\d+), refused (\d+))")))
      << station;
  EXPECT_GT(std::stoi(routed[1]), 100) << station;
  EXPECT_EQ(routed[2], "0") << station;
  ExpectAGoodMission(run_dir, launch.out());
  if (!HasFailure()) fs::remove_all(run_dir);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, MissionScenarioTest,
    ::testing::Values(Variant{"FastDds", 127, 163, 18099, {}},
                      Variant{"CycloneRobots", 193, 196, 18098, {"robot_dds:=cyclonedds"}},
                      Variant{"TwentyPercentAirLoss", 62, 223, 18097, {"air_loss:=0.2"}}),
    [](const auto& info) { return info.param.name; });

// The same mission on three hosts: the station's machine runs the simulator, station,
// recorder and report; each robot's machine its own components.
TEST(MissionAcrossHostsTest, TwoRobotsOnTheirOwnHostsFindAVictim) {
  VirtualNetwork network(105, {"station", "robot1", "robot2"});
  if (!network.ok()) GTEST_SKIP() << network.error();
  const fs::path dir = fs::temp_directory_path() / ("mission_hosts_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const Variant variant{"ThreeHosts", 127, 163, 18096, {}};
  std::vector<std::unique_ptr<Subprocess>> launches;
  for (const std::string host : {"station", "robot1", "robot2"}) {
    std::vector<std::string> argv = {kSaviour, "launch",
                                     kSource + "/launch_configs/three_host_mission.yaml"};
    for (const std::string& argument : MissionArguments(variant)) argv.push_back(argument);
    for (const std::string other : {"station", "robot1", "robot2"}) {
      argv.push_back(other + "_ip:=" + network.Address(other));
    }
    argv.insert(argv.end(), {"--host", host, "--run-dir", (dir / host).string()});
    launches.push_back(std::make_unique<Subprocess>(network.In(host, argv)));
  }
  // The station's launch ends with the simulator's duration; the robots' run until stopped.
  ASSERT_EQ(launches[0]->Wait(300s), 0) << launches[0]->out() << launches[0]->err();
  for (size_t i = 1; i < launches.size(); ++i) {
    launches[i]->Signal(SIGINT);
    EXPECT_EQ(launches[i]->Wait(60s), 0) << launches[i]->out();
  }
  for (const char* component : {"robot1/slam", "robot1/navigation", "robot1/victims"}) {
    EXPECT_THAT(launches[1]->out(), HasSubstr(std::string(component) + " exited with code 0"));
  }
  ExpectAGoodMission(dir / "station", launches[0]->out());
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
