// The relay scenario across three machines: network namespaces on a virtual switch with 10 %
// of incoming UDP dropped on every host by nftables and its sending capped at 4 Mbit/s by a
// tbf queue, DDS over UDP only. The station host runs
// the simulator and the station's routing, each robot host its routing
// (tests/data/launch/relay_three_hosts.yaml, started once per host with `saviour launch
// --host`). robot2 reports through robot1; robot1 drives out of range and back; the station
// must end up with every segment and victim report robot2 produced. Domains 164-166, air 224,
// subnet 10.77.104.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "subprocess.h"
#include "virtual_network.h"

namespace {

using saviour::testing::RunProcess;
using saviour::testing::Subprocess;
using saviour::testing::VirtualNetwork;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kBin = SAVIOUR_BIN_DIR;
const std::string kProbe = std::string(SAVIOUR_TEST_BIN_DIR) + "/routing_probe";
const std::string kFile =
    std::string(SAVIOUR_SOURCE_DIR) + "/tests/data/launch/relay_three_hosts.yaml";
constexpr int kBase = 164;

class RelayAcrossHosts : public ::testing::Test {
 protected:
  RelayAcrossHosts()
      : network_(104, {"station", "robot1", "robot2"}),
        dir_(fs::temp_directory_path() / ("routing_hosts_" + std::to_string(getpid()))) {}
  ~RelayAcrossHosts() override { fs::remove_all(dir_); }

  // The environment a process on `host` needs to use the launcher's DDS configuration.
  std::vector<std::string> Env(const std::string& host) const {
    return {"FASTRTPS_DEFAULT_PROFILES_FILE=" + (dir_ / host / "fastdds_profiles.xml").string()};
  }

  double Robot1X() {
    auto echo =
        RunProcess(network_.In("station",
                               {kBin + "/saviour", "topic", "echo", "/sim/ground_truth", "--domain",
                                std::to_string(kBase), "--type", "saviour_msgs/msg/GroundTruth",
                                "--count", "1", "--json", "--timeout", "30"},
                               Env("station")),
                   60s);
    const auto sample =
        nlohmann::json::parse(echo.out.substr(0, echo.out.find('\n')), nullptr, false);
    if (!sample.is_object() || !sample.contains("robots")) return NAN;
    for (const auto& r : sample["robots"]) {
      if (r["robot_id"] == "robot1") return r["pose"]["position"]["x"].get<double>();
    }
    return NAN;
  }

  // Drives robot1 in bursts of 2 s until its true x passes `target` (forward if it is ahead).
  bool DriveRobot1Past(double target) {
    for (int burst = 0; burst < 30; ++burst) {
      const double x = Robot1X();
      if (std::isnan(x)) continue;
      const bool forward = target > 12;
      if (forward ? x > target : x < target) return true;
      RunProcess(
          network_.In(
              "robot1",
              {kBin + "/saviour", "topic", "pub", "/robot1/cmd_vel", "geometry_msgs/msg/Twist",
               forward ? "{linear: {x: 0.7}}" : "{linear: {x: -0.7}}", "--qos", "teleop", "--rate",
               "10", "--count", "20", "--domain", std::to_string(kBase + 1)},
              Env("robot1")),
          60s);
    }
    return false;
  }

  int Produce(int first, int count) {
    auto produce = RunProcess(network_.In("robot2",
                                          {kProbe, "produce", "--domain", std::to_string(kBase + 2),
                                           "--robot", "robot2", "--first", std::to_string(first),
                                           "--segments", std::to_string(count), "--linger", "5"},
                                          Env("robot2")),
                              180s);
    EXPECT_EQ(produce.exit_code, 0) << produce.out << produce.err;
    return produce.exit_code;
  }

  saviour::testing::ProcessResult Expect(int segments, int victims) {
    return RunProcess(network_.In("station",
                                  {kProbe, "expect", "--domain", std::to_string(kBase), "--robot",
                                   "robot2", "--segments", std::to_string(segments), "--victims",
                                   std::to_string(victims), "--timeout", "120"},
                                  Env("station")),
                      180s);
  }

  VirtualNetwork network_;
  fs::path dir_;
};

TEST_F(RelayAcrossHosts, FarRobotReportsThroughTheRelayOverLossyLinks) {
  if (!network_.ok()) GTEST_SKIP() << network_.error();
  for (const char* host : {"station", "robot1", "robot2"}) {
    ASSERT_TRUE(network_.SetIncomingLoss(host, 10));
    ASSERT_TRUE(network_.SetOutgoingBandwidth(host, 4000)) << network_.error();
  }
  std::vector<std::unique_ptr<Subprocess>> launches;
  for (const std::string host : {"station", "robot1", "robot2"}) {
    launches.push_back(std::make_unique<Subprocess>(network_.In(
        host,
        {kBin + "/saviour", "launch", kFile, "--run-dir", (dir_ / host).string(), "--host", host,
         "station_ip:=" + network_.Address("station"), "robot1_ip:=" + network_.Address("robot1"),
         "robot2_ip:=" + network_.Address("robot2")})));
  }
  ASSERT_TRUE(launches[0]->WaitForOutput("domains: station 164", 90s)) << launches[0]->out();
  for (auto& launch : launches) {
    ASSERT_TRUE(launch->WaitForOutput("routing node", 90s)) << launch->out();
  }

  ASSERT_EQ(Produce(1, 50), 0);
  auto first = Expect(50, 2);
  ASSERT_EQ(first.exit_code, 0) << first.out << first.err << launches[0]->out();

  ASSERT_TRUE(DriveRobot1Past(17.5)) << "robot1 did not leave; x = " << Robot1X();
  std::this_thread::sleep_for(5s);
  ASSERT_EQ(Produce(51, 50), 0);
  ASSERT_TRUE(DriveRobot1Past(10.0)) << "robot1 did not come back; x = " << Robot1X();
  auto all = Expect(100, 4);
  EXPECT_EQ(all.exit_code, 0) << all.out << all.err;
  EXPECT_NE(all.out.find("(1..100)"), std::string::npos) << all.out;
  // The loss was real.
  for (const char* host : {"station", "robot1", "robot2"}) {
    EXPECT_GT(network_.Dropped(host), 0) << host;
  }
  for (auto& launch : launches) {
    launch->Signal(SIGINT);
    EXPECT_EQ(launch->Wait(60s), 0) << launch->out();
  }
  std::printf("%s", launches[1]->out().c_str());
}

}  // namespace
