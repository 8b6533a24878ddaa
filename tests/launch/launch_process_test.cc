// `saviour launch` with real components on real DDS: respawn after a kill, a required
// component ending the launch, Ctrl-C leaving nothing behind (processes, shared memory), and
// one launch file started on three network-namespace hosts. Domains 55-61.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "subprocess.h"
#include "virtual_network.h"

namespace {

namespace fs = std::filesystem;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;
using saviour::testing::VirtualNetwork;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

const std::string kBin = SAVIOUR_BIN_DIR;
const std::string kSource = SAVIOUR_SOURCE_DIR;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / (name + "_" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return (path_ / name).string();
  }

 private:
  fs::path path_;
};

// Every pid the launcher reported starting ("started NAME (pid N)").
std::vector<pid_t> StartedPids(const std::string& output) {
  std::vector<pid_t> pids;
  const std::regex started(R"(started \S+ \(pid (\d+)\))");
  for (std::sregex_iterator it(output.begin(), output.end(), started), end; it != end; ++it) {
    pids.push_back(std::stoi((*it)[1]));
  }
  return pids;
}

pid_t LastPidOf(const std::string& output, const std::string& name) {
  const std::regex started("started " + name + R"( \(pid (\d+)\))");
  pid_t pid = -1;
  for (std::sregex_iterator it(output.begin(), output.end(), started), end; it != end; ++it) {
    pid = std::stoi((*it)[1]);
  }
  return pid;
}

// Processes (not zombies) that are one of `pids` or in one of their process groups.
std::vector<pid_t> Survivors(const std::vector<pid_t>& pids) {
  const std::set<pid_t> wanted(pids.begin(), pids.end());
  std::vector<pid_t> alive;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = ReadFile(entry.path() / "stat");
    const size_t end = stat.rfind(')');
    if (end == std::string::npos) continue;
    std::istringstream fields(stat.substr(end + 2));
    char state;
    pid_t parent, group;
    fields >> state >> parent >> group;
    const pid_t pid = std::stoi(name);
    if (state != 'Z' && (wanted.count(pid) || wanted.count(group))) alive.push_back(pid);
  }
  return alive;
}

// Participants' own segments, not their lock files (_el) nor the port segments
// (fastrtps_portN) that participants share and Fast DDS may leave behind by design.
std::set<std::string> FastDdsSegments() {
  std::set<std::string> files;
  for (const auto& entry : fs::directory_iterator("/dev/shm")) {
    const std::string name = entry.path().filename();
    if (name.rfind("fastrtps_", 0) == 0 && name.rfind("fastrtps_port", 0) != 0 &&
        name.find("_el") == std::string::npos && name.find("_sl") == std::string::npos) {
      files.insert(name);
    }
  }
  return files;
}

// Segments some live process still maps (another test's participants, for instance).
bool MappedByAnyone(const std::string& segment) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    if (ReadFile(entry.path() / "maps").find("/dev/shm/" + segment) != std::string::npos) {
      return true;
    }
  }
  return false;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Waits until `process`'s output holds `what` at least `times` times.
bool WaitForCount(Subprocess& process, const std::string& what, size_t times,
                  std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (Count(process.out(), what) < times) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    process.WaitForOutput("\x01never\x01", 200ms);  // reads what arrived meanwhile
  }
  return true;
}

std::vector<std::string> Launch(const std::string& file, const fs::path& run_dir,
                                std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {kBin + "/saviour", "launch", file, "--run-dir",
                                   run_dir.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

TEST(LaunchProcessTest, RespawnsAKilledComponentAndCtrlCLeavesNothingBehind) {
  TempDir dir("launch_respawn");
  const std::set<std::string> segments_before = FastDdsSegments();
  const std::string file = dir.Write("respawn.yaml", R"(
arguments: {base: 55}
shutdown_timeout: 5
components:
  - name: sim
    executable: saviour-sim
    args: [run, --world, )" + kSource + R"(/launch_configs/worlds/test_room.yaml,
           --robots, "1", --domain-base, $(arg base)]
    respawn: true
    respawn_delay: 0.5
  - name: scan_rate
    executable: saviour
    args: [topic, hz, /robot1/scan]
    domain: $(eval $(arg base) + 1)
    wait_for: [{topic: /clock, domain: $(arg base), timeout: 60}]
)");
  Subprocess launch(Launch(file, dir.path() / "run"));
  // wait_for saw the simulator's /clock writer over DDS before starting the second one.
  ASSERT_TRUE(launch.WaitForOutput("started scan_rate", 90s)) << launch.out() << launch.err();
  ASSERT_TRUE(launch.WaitForOutput("[scan_rate] ", 60s)) << launch.out();
  const pid_t first_sim = LastPidOf(launch.out(), "sim");
  ASSERT_GT(first_sim, 0);
  ASSERT_EQ(kill(first_sim, SIGKILL), 0);
  ASSERT_TRUE(launch.WaitForOutput("sim killed by signal Killed; respawn 1/5", 30s))
      << launch.out();
  ASSERT_TRUE(WaitForCount(launch, "started sim", 2, 30s)) << launch.out();
  const pid_t second_sim = LastPidOf(launch.out(), "sim");
  EXPECT_NE(second_sim, first_sim);
  // The respawned simulator is on DDS again: the rate tool keeps reporting.
  const size_t reports = Count(launch.out(), "[scan_rate] ");
  EXPECT_TRUE(WaitForCount(launch, "[scan_rate] ", reports + 2, 60s)) << launch.out();

  launch.Signal(SIGINT);
  EXPECT_EQ(launch.Wait(60s), 0) << launch.out();
  EXPECT_THAT(launch.out(), HasSubstr("received SIGINT; stopping"));
  EXPECT_EQ(StartedPids(launch.out()).size(), 3u);
  EXPECT_THAT(Survivors(StartedPids(launch.out())), ::testing::IsEmpty());

  // One log per component plus the launcher's, under the run folder.
  EXPECT_THAT(ReadFile(dir.path() / "run/sim.log"), HasSubstr("domains: station 55, robot1 56"));
  EXPECT_THAT(ReadFile(dir.path() / "run/scan_rate.log"), ::testing::Not(::testing::IsEmpty()));
  EXPECT_THAT(ReadFile(dir.path() / "run/launch.log"), HasSubstr("respawn 1/5"));

  // The SIGKILLed simulator could not remove its shared memory; the launcher did.
  std::vector<std::string> stale;
  for (const std::string& segment : FastDdsSegments()) {
    if (!segments_before.count(segment) && !MappedByAnyone(segment)) stale.push_back(segment);
  }
  EXPECT_THAT(stale, ::testing::IsEmpty());
}

TEST(LaunchProcessTest, RequiredComponentExitEndsTheLaunch) {
  TempDir dir("launch_required");
  const std::string file = dir.Write("required.yaml", R"(
components:
  - name: listener
    executable: saviour
    args: [topic, echo, /robot1/odom, --domain, "58"]
  - name: sim
    executable: saviour-sim
    args: [run, --world, )" + kSource + R"(/launch_configs/worlds/test_room.yaml,
           --robots, "1", --domain-base, "57", --duration, "3", --real-time-factor, "2"]
    required: true
)");
  Subprocess launch(Launch(file, dir.path() / "run"));
  EXPECT_EQ(launch.Wait(120s), 0) << launch.out() << launch.err();
  EXPECT_THAT(launch.out(), HasSubstr("required component sim exited with code 0; stopping"));
  EXPECT_THAT(launch.out(), HasSubstr("[listener] "));  // it heard odometry meanwhile
  EXPECT_THAT(Survivors(StartedPids(launch.out())), ::testing::IsEmpty());
}

TEST(LaunchProcessTest, BadFilesAreRejectedBeforeAnythingStarts) {
  TempDir dir("launch_bad");
  const std::string file =
      dir.Write("bad.yaml", "components:\n  - name: a\n    executable: nope-xyz\n");
  auto result = RunProcess(Launch(file, dir.path() / "run"), 30s);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_THAT(result.err, HasSubstr("bad.yaml:3:17: unknown executable 'nope-xyz'"));
  EXPECT_FALSE(fs::exists(dir.path() / "run"));
  auto missing =
      RunProcess({kBin + "/saviour", "launch", kSource + "/launch_configs/three_hosts.yaml",
                  "--check", "--host", "robot9"},
                 30s);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("--host robot9: not under 'hosts:'"));
}

// The same launch file on three hosts: the robots' machines drive their robots through the
// simulator on the station's machine. `discovery` selects how participants find each other.
class ThreeHostLaunchTest : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(ThreeHostLaunchTest, RobotsOnTheirOwnHostsDriveTheSimulatorOnTheStation) {
  const auto [discovery, subnet] = GetParam();
  VirtualNetwork network(subnet, {"station", "robot1", "robot2"});
  if (!network.ok()) GTEST_SKIP() << network.error();
  if (discovery != "multicast") {
    // Prove the point: no multicast gets through at all.
    for (const char* host : {"station", "robot1", "robot2"}) {
      ASSERT_TRUE(network.BlockMulticast(host));
    }
  }
  TempDir dir("launch_hosts_" + discovery);
  const int base = 59;  // station 59, robot1 60, robot2 61
  std::vector<std::string> arguments = {"discovery:=" + discovery,
                                        "domain_base:=" + std::to_string(base),
                                        "station_ip:=" + network.Address("station"),
                                        "robot1_ip:=" + network.Address("robot1"),
                                        "robot2_ip:=" + network.Address("robot2"),
                                        "speed:=0.4"};
  const std::string file = kSource + "/launch_configs/three_hosts.yaml";
  std::vector<std::unique_ptr<Subprocess>> launches;
  for (const std::string host : {"station", "robot1", "robot2"}) {
    std::vector<std::string> extra = arguments;
    extra.push_back("--host");
    extra.push_back(host);
    launches.push_back(
        std::make_unique<Subprocess>(network.In(host, Launch(file, dir.path() / host, extra))));
  }
  ASSERT_TRUE(launches[0]->WaitForOutput("[sim] domains: station 59", 60s)) << launches[0]->out();

  // Read the ground truth on the station host, configured as the launcher configured it.
  std::vector<std::string> env = {"FASTRTPS_DEFAULT_PROFILES_FILE=" +
                                  (dir.path() / "station/fastdds_profiles.xml").string()};
  auto truth = [&]() -> nlohmann::json {
    auto echo =
        RunProcess(network.In("station",
                              {kBin + "/saviour", "topic", "echo", "/sim/ground_truth", "--domain",
                               std::to_string(base), "--type", "saviour_msgs/msg/GroundTruth",
                               "--count", "1", "--json", "--timeout", "30"},
                              env),
                   60s);
    if (echo.exit_code != 0) return nullptr;
    return nlohmann::json::parse(echo.out.substr(0, echo.out.find('\n')), nullptr, false);
  };
  // Each robot must move well away from its start pose (office: x = 1.2).
  bool moved = false;
  std::string last;
  for (int attempt = 0; attempt < 20 && !moved; ++attempt) {
    std::this_thread::sleep_for(2s);
    const nlohmann::json sample = truth();
    if (!sample.is_object() || !sample.contains("robots")) continue;
    last = sample.dump().substr(0, 800);
    int far = 0;
    for (const auto& robot : sample["robots"]) {
      const double x = robot["pose"]["position"]["x"].get<double>();
      if (x - 1.2 > 0.5) ++far;
    }
    moved = far == 2;
  }
  EXPECT_TRUE(moved) << "last ground truth: " << last << "\nstation:\n"
                     << launches[0]->out() << "\nrobot1:\n"
                     << launches[1]->out();
  // And the other way: robot1's host hears its scans from the station's simulator.
  std::vector<std::string> robot_env = {"FASTRTPS_DEFAULT_PROFILES_FILE=" +
                                        (dir.path() / "robot1/fastdds_profiles.xml").string()};
  auto scan =
      RunProcess(network.In("robot1",
                            {kBin + "/saviour", "topic", "echo", "/robot1/scan", "--domain",
                             std::to_string(base + 1), "--type", "sensor_msgs/msg/LaserScan",
                             "--count", "1", "--json", "--timeout", "30"},
                            robot_env),
                 60s);
  EXPECT_EQ(scan.exit_code, 0) << scan.err;
  EXPECT_THAT(scan.out, HasSubstr("\"ranges\""));

  for (auto& launch : launches) launch->Signal(SIGINT);
  for (auto& launch : launches) EXPECT_EQ(launch->Wait(60s), 0) << launch->out();
  if (discovery == "server") {
    EXPECT_THAT(launches[0]->out(), HasSubstr("started discovery_server"));
  }
}

INSTANTIATE_TEST_SUITE_P(DiscoveryServer, ThreeHostLaunchTest,
                         ::testing::Values(std::tuple{"server", 103}),
                         [](const auto& test) { return std::get<0>(test.param); });

}  // namespace
