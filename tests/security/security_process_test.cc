// DDS Security with real processes (docs/SECURITY.md): a keystore made by `saviour keystore`,
// dds_peer and the simulator as team members or intruders. Domains 33-40, 42-44 and 227.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "json_lines.h"
#include "subprocess.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using saviour::testing::LastJsonLine;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kPeer = std::string(SAVIOUR_TEST_BIN_DIR) + "/dds_peer";
const std::string kWorlds = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds";

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Keystores shared by the suite: the team's, a copy with one tampered enclave, and a rogue one
// (another CA issuing the same names).
class SecurityProcessTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = (fs::temp_directory_path() / ("saviour_security_test_" + std::to_string(getpid())))
                .string();
    fs::remove_all(root_);
    fs::create_directories(root_);
    Run({kSaviour, "keystore", "create", Team()});
    Run({kSaviour, "keystore", "add", Team(), "/robot1/navigation", "/robot2/navigation",
         "/robot1/victims", "/observer", "/sim", "/station/operator", "/station/routing",
         "/robot2/slam"});
    // An identity whose certificate (and permissions) expired yesterday.
    const std::time_t now = std::time(nullptr);
    Run({kSaviour, "keystore", "add", Team(), "/robot1/slam", "--not-before", Utc(now - 10 * 86400),
         "--not-after", Utc(now - 86400)});
    // The same keystore with /robot1/navigation's permissions widened after signing.
    fs::copy(Team(), Tampered(), fs::copy_options::recursive);
    const std::string permissions = Tampered() + "/enclaves/robot1/navigation/permissions.p7s";
    std::string text = Read(permissions);
    const size_t at = text.find("rt/robot1/cmd_vel");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 17, "rt/*/cmd_vel_____");
    std::ofstream(permissions, std::ios::trunc) << text;
    Run({kSaviour, "keystore", "create", Rogue()});
    Run({kSaviour, "keystore", "add", Rogue(), "/robot1/navigation", "/station/routing"});
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static void Run(const std::vector<std::string>& argv) {
    auto result = RunProcess(argv, 60s);
    ASSERT_EQ(result.exit_code, 0) << argv[2] << ": " << result.out << result.err;
  }
  static std::string Utc(std::time_t t) {
    char text[32];
    std::tm tm{};
    gmtime_r(&t, &tm);
    std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
  }
  static std::string Team() { return root_ + "/team"; }
  static std::string Tampered() { return root_ + "/tampered"; }
  static std::string Rogue() { return root_ + "/rogue"; }

  // dds_peer arguments for a secured (keystore non-empty) or plain participant.
  static std::vector<std::string> Peer(std::vector<std::string> args, const std::string& vendor,
                                       int domain, const std::string& keystore = "",
                                       const std::string& enclave = "") {
    std::vector<std::string> argv{kPeer};
    argv.insert(argv.end(), args.begin(), args.end());
    for (const std::string& a :
         {std::string("--dds"), vendor, std::string("--domain"), std::to_string(domain)}) {
      argv.push_back(a);
    }
    if (!keystore.empty()) {
      for (const std::string& a :
           {std::string("--keystore"), keystore, std::string("--enclave"), enclave}) {
        argv.push_back(a);
      }
    }
    return argv;
  }
  static std::vector<std::string> Sub(const std::string& topic, int expect, double timeout_s) {
    return {"sub",
            "--topic",
            topic,
            "--qos",
            "events",
            "--expect",
            std::to_string(expect),
            "--timeout",
            std::to_string(timeout_s)};
  }
  static std::vector<std::string> Pub(const std::string& topic, int count, double linger_s) {
    return {"pub",
            "--topic",
            topic,
            "--qos",
            "events",
            "--count",
            std::to_string(count),
            "--linger",
            std::to_string(linger_s),
            "--wait-subscribers",
            "1"};
  }

  // Runs a subscriber and a publisher; returns the subscriber's summary (stderr in *err).
  static nlohmann::json Exchange(std::vector<std::string> sub_argv,
                                 std::vector<std::string> pub_argv, std::string* err = nullptr) {
    Subprocess sub(std::move(sub_argv));
    EXPECT_TRUE(sub.WaitForOutput("subscribed", 30s)) << sub.err();
    Subprocess pub(std::move(pub_argv));
    const int code = sub.Wait(90s);
    pub.Wait(60s);
    if (err != nullptr) *err = "subscriber: " + sub.err() + "\npublisher: " + pub.err();
    EXPECT_EQ(code, 0) << sub.err();
    return LastJsonLine(sub.out());
  }

  static std::string root_;
};
std::string SecurityProcessTest::root_;

TEST_F(SecurityProcessTest, SecuredPubSubDeliversOnFastDds) {
  std::string err;
  auto summary = Exchange(
      Peer(Sub("/robot1/status", 5, 40), "fastdds", 33, Team(), "/robot2/navigation"),
      Peer(Pub("/robot1/status", 5, 10), "fastdds", 33, Team(), "/robot1/navigation"), &err);
  EXPECT_EQ(summary["received"], 5) << err;
}

TEST_F(SecurityProcessTest, SecuredPubSubDeliversOnCycloneDds) {
  std::string err;
  auto summary = Exchange(
      Peer(Sub("/robot1/status", 5, 40), "cyclonedds", 34, Team(), "/robot2/navigation"),
      Peer(Pub("/robot1/status", 5, 10), "cyclonedds", 34, Team(), "/robot1/navigation"), &err);
  EXPECT_EQ(summary["received"], 5) << err;
}

// A participant without a certificate neither reaches the team nor hears it. Each run sends
// a control sample to a second, plain subscriber, so "nothing arrived" is not a dead network.
TEST_F(SecurityProcessTest, AParticipantWithoutACertificateIsIgnoredBothWays) {
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    SCOPED_TRACE(vendor);
    // Plain publisher -> secured subscriber (robot1's cmd_vel, as the simulator would read it).
    Subprocess secured_sub(Peer(Sub("/robot1/cmd_vel", 1, 20), vendor, 35, Team(), "/sim"));
    Subprocess plain_sub(Peer(Sub("/robot1/cmd_vel", 1, 30), vendor, 35));
    ASSERT_TRUE(secured_sub.WaitForOutput("subscribed", 30s)) << secured_sub.err();
    ASSERT_TRUE(plain_sub.WaitForOutput("subscribed", 30s)) << plain_sub.err();
    Subprocess intruder(Peer(Pub("/robot1/cmd_vel", 20, 8), vendor, 35));
    ASSERT_EQ(plain_sub.Wait(60s), 0) << plain_sub.out() << plain_sub.err();
    ASSERT_EQ(secured_sub.Wait(60s), 0) << secured_sub.out() << secured_sub.err();
    intruder.Wait(30s);
    EXPECT_GE(LastJsonLine(plain_sub.out())["received"], 1) << "control: the network works";
    EXPECT_EQ(LastJsonLine(secured_sub.out())["received"], 0) << secured_sub.err();

    // Secured publisher of victim reports -> plain subscriber.
    Subprocess snoop(Peer(Sub("/robot1/victims", 1, 15), vendor, 35));
    ASSERT_TRUE(snoop.WaitForOutput("subscribed", 30s)) << snoop.err();
    Subprocess reporter(Peer(Pub("/robot1/victims", 5, 8), vendor, 35, Team(), "/robot1/victims"));
    ASSERT_EQ(snoop.Wait(60s), 0);
    reporter.Wait(30s);
    EXPECT_EQ(LastJsonLine(snoop.out())["received"], 0);
  }
}

// Access control: the permissions decide which enclave may create which endpoint; the vendor
// refuses locally, and our error names the enclave and the topic.
TEST_F(SecurityProcessTest, OnlyPermittedEnclavesMayPublishCmdVelOrReadVictimReports) {
  struct Case {
    std::vector<std::string> args;
    std::string enclave, verb;
  };
  const std::vector<Case> refused = {
      {Pub("/robot1/cmd_vel", 1, 0), "/observer", "publish /robot1/cmd_vel"},
      {Pub("/robot1/cmd_vel", 1, 0), "/robot2/navigation", "publish /robot1/cmd_vel"},
      {Pub("/robot1/cmd_vel", 1, 0), "/robot1/victims", "publish /robot1/cmd_vel"},
      {Sub("/robot1/victims", 1, 1), "/observer", "subscribe to /robot1/victims"},
  };
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    for (const Case& c : refused) {
      SCOPED_TRACE(vendor + " " + c.enclave + " " + c.verb);
      auto result = RunProcess(Peer(c.args, vendor, 36, Team(), c.enclave), 60s);
      EXPECT_EQ(result.exit_code, 2) << result.out << result.err;
      EXPECT_NE(result.err.find("the permissions of enclave " + c.enclave), std::string::npos)
          << result.err;
      EXPECT_NE(result.err.find(c.verb), std::string::npos) << result.err;
    }
  }
  // The same topics for the enclaves the policy lets use them.
  std::string err;
  auto summary =
      Exchange(Peer(Sub("/robot1/victims", 3, 40), "fastdds", 36, Team(), "/station/operator"),
               Peer(Pub("/robot1/victims", 3, 10), "fastdds", 36, Team(), "/robot1/victims"), &err);
  EXPECT_EQ(summary["received"], 3) << err;
  summary = Exchange(Peer(Sub("/robot1/cmd_vel", 3, 40), "fastdds", 36, Team(), "/sim"),
                     Peer(Pub("/robot1/cmd_vel", 3, 10), "fastdds", 36, Team(), "/station/routing"),
                     &err);
  EXPECT_EQ(summary["received"], 3) << err;
}

TEST_F(SecurityProcessTest, ExpiredAndTamperedIdentitiesAreRefusedWithAClearMessage) {
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    SCOPED_TRACE(vendor);
    auto expired =
        RunProcess(Peer(Sub("/robot1/scan", 1, 1), vendor, 40, Team(), "/robot1/slam"), 60s);
    EXPECT_EQ(expired.exit_code, 2) << expired.out;
    EXPECT_NE(expired.err.find("DDS Security refused enclave /robot1/slam"), std::string::npos)
        << expired.err;
    EXPECT_NE(expired.err.find("the certificate expired on"), std::string::npos) << expired.err;

    auto tampered = RunProcess(
        Peer(Pub("/robot1/cmd_vel", 1, 0), vendor, 40, Tampered(), "/robot1/navigation"), 60s);
    EXPECT_EQ(tampered.exit_code, 2) << tampered.out;
    EXPECT_NE(tampered.err.find("DDS Security refused enclave /robot1/navigation"),
              std::string::npos)
        << tampered.err;
    EXPECT_NE(tampered.err.find("permissions"), std::string::npos) << tampered.err;
    EXPECT_NE(tampered.err.find("signature does not verify"), std::string::npos) << tampered.err;

    auto missing =
        RunProcess(Peer(Sub("/robot1/scan", 1, 1), vendor, 40, Team(), "/robot3/slam"), 60s);
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.err.find("saviour keystore add"), std::string::npos) << missing.err;
  }
}

// Another CA's certificate for a team name: valid to its owner, rejected by the team.
TEST_F(SecurityProcessTest, AnIdentityFromAnotherCaIsRejectedByTheTeam) {
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    SCOPED_TRACE(vendor);
    std::string err;
    auto summary = Exchange(
        Peer(Sub("/robot1/cmd_vel", 1, 10), vendor, 39, Team(), "/sim"),
        Peer(Pub("/robot1/cmd_vel", 20, 10), vendor, 39, Rogue(), "/station/routing"), &err);
    EXPECT_EQ(summary["received"], 0) << err;
    EXPECT_EQ(summary["matched"], 0) << err;
  }
}

// The simulator as a secured team member, robot1 with no navigation running: intruders try
// to drive it, then the station's routing does.
TEST_F(SecurityProcessTest, IntrudersCannotDriveASecuredRobotButTheStationCan) {
  const std::string env = "SAVIOUR_KEYSTORE=" + Team();
  Subprocess sim({"/usr/bin/env", env, "SAVIOUR_ENCLAVE=/sim", kSaviour, "sim", "run", "--world",
                  kWorlds + "/test_room.yaml", "--domain-base", "37", "--duration", "300"});
  ASSERT_TRUE(sim.WaitForOutput("running", 30s)) << sim.err();
  auto robot_x = [&]() -> double {
    auto echo = RunProcess(
        {"/usr/bin/env", env, "SAVIOUR_ENCLAVE=/station/operator", kSaviour, "topic", "echo",
         "/robot1/odom", "--domain", "38", "--count", "1", "--json", "--timeout", "30"},
        60s);
    EXPECT_EQ(echo.exit_code, 0) << echo.err;
    if (echo.exit_code != 0) return -1;
    return nlohmann::json::parse(
               echo.out.substr(0, echo.out.find('\n')))["pose"]["pose"]["position"]["x"]
        .get<double>();
  };
  const double start_x = robot_x();
  const std::vector<std::string> drive = {kSaviour,
                                          "topic",
                                          "pub",
                                          "/robot1/cmd_vel",
                                          "geometry_msgs/msg/Twist",
                                          "{linear: {x: 0.5}}",
                                          "--qos",
                                          "teleop",
                                          "--rate",
                                          "10",
                                          "--count",
                                          "30",
                                          "--domain",
                                          "38"};
  auto as = [&](const std::string& enclave) {
    std::vector<std::string> argv = {"/usr/bin/env", env, "SAVIOUR_ENCLAVE=" + enclave};
    argv.insert(argv.end(), drive.begin(), drive.end());
    return argv;
  };
  // No certificate: its samples go nowhere.
  auto plain = RunProcess(drive, 60s);
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  // A guest and another robot's navigation: their permissions refuse the writer.
  for (const char* enclave : {"/observer", "/robot2/navigation"}) {
    auto refused = RunProcess(as(enclave), 60s);
    EXPECT_NE(refused.exit_code, 0) << enclave;
    EXPECT_NE(refused.err.find("the permissions of enclave " + std::string(enclave)),
              std::string::npos)
        << refused.err;
  }
  std::this_thread::sleep_for(1s);
  const double after_intruders = robot_x();
  EXPECT_NEAR(after_intruders, start_x, 0.01) << "an intruder moved the robot";
  // The station's routing may drive it.
  auto station = RunProcess(as("/station/routing"), 60s);
  EXPECT_EQ(station.exit_code, 0) << station.err;
  std::this_thread::sleep_for(1s);
  EXPECT_GT(robot_x(), start_x + 0.3) << "the permitted driver did not move the robot";
  sim.Signal(SIGINT);
  sim.Wait(30s);
}

// Fast DDS 2.9 <-> Cyclone DDS 0.10.2 with security: the link works only when Cyclone begins
// the authentication handshake. When Fast DDS begins it, Cyclone rejects the request ("Begin
// handshake reply failed: Failed to convert octet sequence to ASN1 integer") and the two never
// match. Which side begins follows from the participants' GUIDs, which DDS Security derives
// from the certificates' subject names, so the outcome is fixed per pair of enclave names (in
// any keystore): docs/SECURITY.md has the measured matrix. This pins one pair each way.
TEST_F(SecurityProcessTest, MixedVendorLinksWorkOnlyWhenCycloneBeginsTheHandshake) {
  std::string err;
  // Measured working: Cyclone (as /robot2/navigation) begins the handshake.
  auto works = Exchange(
      Peer(Sub("/robot1/status", 3, 40), "cyclonedds", 44, Team(), "/robot2/navigation"),
      Peer(Pub("/robot1/status", 3, 10), "fastdds", 44, Team(), "/robot1/navigation"), &err);
  EXPECT_EQ(works["received"], 3) << err;
  // Known failure (pinned): Fast DDS (as /robot2/navigation) begins it and Cyclone refuses.
  // On a loaded machine the handshake may begin many seconds late (a CI run once saw none in
  // 15 s): wait for Cyclone's refusal rather than for a fixed time.
  Subprocess sub(Peer(Sub("/robot1/status", 3, 90), "fastdds", 44, Team(), "/robot2/navigation"));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 30s)) << sub.err();
  Subprocess pub(
      Peer(Pub("/robot1/status", 3, 90), "cyclonedds", 44, Team(), "/robot1/navigation"));
  const bool refused =
      pub.WaitForErrorOutput("Failed to convert octet sequence to ASN1 integer", 80s);
  sub.Signal(SIGINT);
  pub.Signal(SIGINT);
  sub.Wait(30s);
  pub.Wait(30s);
  EXPECT_TRUE(refused) << "subscriber: " << sub.err() << "\npublisher: " << pub.err();
  EXPECT_EQ(LastJsonLine(sub.out())["received"], 0)
      << "Cyclone accepted Fast DDS's handshake: the vendors were fixed, so update "
         "docs/SECURITY.md and this test";
}

// A secured navigation that hears the simulator but never a SLAM pose, and a secured SLAM
// that hears no scan, exit with 75 so that the launcher's respawn gives them a fresh
// participant: the way out of a handshake that stalled (docs/SECURITY.md, 'Stalled
// handshakes'). Here the other side does not run at all, which looks the same to them.
// Navigation waits 20 s, long enough to hear the simulator on a loaded machine.
TEST_F(SecurityProcessTest, SecuredNodesWhoseFirstInputNeverComesExitForAFreshStart) {
  const std::string env = "SAVIOUR_KEYSTORE=" + Team();
  Subprocess sim({"/usr/bin/env", env, "SAVIOUR_ENCLAVE=/sim", kSaviour, "sim", "run", "--world",
                  kWorlds + "/test_room.yaml", "--domain-base", "61", "--real-time-factor", "4",
                  "--duration", "600"});
  ASSERT_TRUE(sim.WaitForOutput("running", 30s)) << sim.err();
  auto navigation = RunProcess(
      {"/usr/bin/env", env, "SAVIOUR_ENCLAVE=/robot1/navigation", kSaviour, "navigation", "node",
       "--robot", "robot1", "--use-sim-time", "--stall-timeout", "20", "--domain", "62"},
      120s);
  sim.Signal(SIGINT);
  sim.Wait(30s);
  EXPECT_EQ(navigation.exit_code, 75) << navigation.out << navigation.err;
  EXPECT_NE(navigation.err.find("/robot1/navigation: no SLAM pose within 20 s on a secured link"),
            std::string::npos)
      << navigation.err;
  EXPECT_EQ(navigation.out.find("scans 0,"), std::string::npos) << navigation.out;
  // No simulator now: SLAM hears no scan.
  auto slam = RunProcess({"/usr/bin/env", env, "SAVIOUR_ENCLAVE=/robot2/slam", kSaviour, "slam",
                          "node", "--robot", "robot2", "--stall-timeout", "2", "--domain", "62"},
                         120s);
  EXPECT_EQ(slam.exit_code, 75) << slam.out << slam.err;
  EXPECT_NE(slam.err.find("no scan within 2 s on a secured link"), std::string::npos) << slam.err;
}

// The whole mission with one switch: `secure:=true` makes the keystore, issues every
// component's enclave and runs the simulator, SLAM, victim detection and navigation secured.
// A plain participant in robot1's domain meanwhile sees none of its topics. Run on each vendor
// alone: an all-Cyclone secured mission is the workaround for the mixed-vendor limit above.
// The mission runs until navigation is seen driving on a SLAM pose, then is stopped: every
// component authenticates with every other it talks to, which takes seconds on a loaded
// machine, so a fixed mission length would race the handshakes.
TEST_F(SecurityProcessTest, ASecuredMissionRunsAndHidesItsTopicsFromPlainParticipants) {
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    SCOPED_TRACE(vendor);
    const std::string run_dir = root_ + "/mission_run_" + vendor;
    const std::string keystore = root_ + "/mission_keystore_" + vendor;
    Subprocess launch({kSaviour, "launch",
                       std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/mission.yaml",
                       "robots:=1", "world:=" + kWorlds + "/test_room.yaml", "start_robot1:=2 4 0",
                       "domain_base:=42", "air_domain:=227", "duration:=0", "real_time_factor:=2",
                       "secure:=true", "keystore:=" + keystore, "robot_dds:=" + vendor,
                       "station_dds:=" + vendor, "--run-dir", run_dir});
    ASSERT_TRUE(launch.WaitForOutput("started robot1/navigation", 120s))
        << launch.out() << launch.err();
    EXPECT_NE(launch.out().find("[launch] created keystore " + keystore), std::string::npos);
    // A team member joins: an operator identity issued from the mission's keystore.
    Run({kSaviour, "keystore", "add", keystore, "/station/operator"});
    const std::vector<std::string> member = {"/usr/bin/env", "SAVIOUR_KEYSTORE=" + keystore,
                                             "SAVIOUR_ENCLAVE=/station/operator", kSaviour};
    auto as_member = [&](std::vector<std::string> args) {
      args.insert(args.begin(), member.begin(), member.end());
      return args;
    };
    auto echo = [&](const char* topic, int count) {
      return RunProcess(as_member({"topic", "echo", topic, "--domain", "43", "--dds", vendor,
                                   "--count", std::to_string(count), "--json", "--timeout", "20"}),
                        60s);
    };
    // Navigation has a pose once its status stops saying "no SLAM pose yet" (health 0), and
    // drives once cmd_vel flows. SLAM and navigation authenticate each other first: on a
    // loaded machine that took longer than eight quick polls lasted, so poll by time.
    bool driving = false;
    std::string seen;
    const auto give_up = std::chrono::steady_clock::now() + 150s;
    while (!driving && std::chrono::steady_clock::now() < give_up) {
      auto status = echo("/robot1/status", 1);
      seen = status.out + status.err;
      if (status.exit_code != 0 || status.out.empty()) continue;
      if (nlohmann::json::parse(status.out.substr(0, status.out.find('\n')))["health"] != 0) {
        std::this_thread::sleep_for(2s);
        continue;
      }
      auto commands = echo("/robot1/cmd_vel", 5);
      seen = commands.out + commands.err;
      driving = commands.exit_code == 0;
    }
    EXPECT_TRUE(driving) << "navigation never drove on a SLAM pose; last seen: " << seen
                         << "\nlaunch: " << launch.err();
    auto plain = RunProcess(
        {kSaviour, "topic", "list", "--domain", "43", "--dds", vendor, "--wait", "6"}, 60s);
    auto listed = RunProcess(
        as_member({"topic", "list", "--domain", "43", "--dds", vendor, "--wait", "5"}), 60s);
    launch.Signal(SIGINT);
    // components.json says which component failed; without it the launcher itself did.
    ASSERT_EQ(launch.Wait(120s), 0) << launch.out() << launch.err()
                                    << "\ncomponents.json: " << Read(run_dir + "/components.json");
    EXPECT_EQ(plain.out.find("/robot1/scan"), std::string::npos) << plain.out;
    EXPECT_NE(listed.out.find("/robot1/scan"), std::string::npos) << listed.out << listed.err;
    EXPECT_NE(launch.out().find("sim exited with code 0"), std::string::npos) << launch.out();
    EXPECT_EQ(launch.out().find("DDS Security refused"), std::string::npos) << launch.out();
    // The last run's summary: a run that gave up on a stalled handshake has one of its own.
    const std::string navigation = Read(run_dir + "/robot1.navigation.log");
    const size_t summary_at = navigation.rfind("scans ");
    ASSERT_NE(summary_at, std::string::npos) << navigation;
    const std::string summary = navigation.substr(summary_at);
    EXPECT_EQ(summary.find("poses 0,"), std::string::npos)
        << navigation << "\nslam: " << Read(run_dir + "/robot1.slam.log");
    EXPECT_EQ(summary.find("scans 0,"), std::string::npos) << navigation;
    EXPECT_EQ(summary.find("cmd_vel 0,"), std::string::npos) << navigation;
    const std::string sim = Read(run_dir + "/sim.log");
    const size_t explored = sim.find("explored ");
    ASSERT_NE(explored, std::string::npos) << sim;
    EXPECT_GT(std::stod(sim.substr(explored + 9)), 10.0) << sim.substr(explored);
  }
}

}  // namespace
