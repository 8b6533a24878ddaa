// Real DDS between separate processes: every test counts samples, never just "matched".
// The same suite is the vendor conformance suite: CTest runs it once per combination of
// publishing and subscribing vendor (--pub-dds, --sub-dds), each combination in its own
// range of domains (--domain-offset) so all run in parallel.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "json_lines.h"
#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::LastJsonLine;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kPeer = std::string(SAVIOUR_TEST_BIN_DIR) + "/dds_peer";
const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";

// Set from the command line (see main): --pub-dds=V --sub-dds=V --domain-offset=N.
std::string kPubDds = "fastdds";
std::string kSubDds = "fastdds";
int kDomainOffset = 0;

// The test's domain, moved into this vendor combination's range.
std::string Domain(int base) { return std::to_string(base + kDomainOffset); }

std::vector<std::string> Args(std::initializer_list<std::string> list) { return list; }

// A publishing or subscribing program's arguments, with its vendor and domain.
std::vector<std::string> Pub(std::initializer_list<std::string> list, int domain) {
  std::vector<std::string> args(list);
  args.insert(args.end(), {"--dds", kPubDds, "--domain", Domain(domain)});
  return args;
}
std::vector<std::string> Sub(std::initializer_list<std::string> list, int domain) {
  std::vector<std::string> args(list);
  args.insert(args.end(), {"--dds", kSubDds, "--domain", Domain(domain)});
  return args;
}

TEST(DdsMultiprocessTest, KeyedInstancesPerRobotArriveInOrder) {
  Subprocess sub(Sub({kPeer, "sub", "--qos", "events", "--expect", "30", "--timeout", "20"}, 21));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 10s)) << sub.err();
  auto pub = RunProcess(
      Pub({kPeer, "pub", "--qos", "events", "--robots", "robot1,robot2,robot3", "--count", "10"},
          21),
      30s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_EQ(sub.Wait(30s), 0) << sub.err();
  auto summary = LastJsonLine(sub.out());
  EXPECT_EQ(summary["received"], 30);
  EXPECT_TRUE(summary["in_order"]);
  for (const char* robot : {"robot1", "robot2", "robot3"}) {
    EXPECT_EQ(summary["robots"][robot]["count"], 10) << robot;
  }
}

// A writer publishes `count` samples on `qos` for each of `robots` (comma-separated) and stays
// up; once everything is published a subscriber joins, listens until it has `expect` samples
// and 1 s more, and its summary is returned (an empty object, with a failure, if it cannot run).
nlohmann::json LateJoinerSummary(const std::string& qos, const std::string& robots, int count,
                                 int expect, int domain) {
  Subprocess pub(Pub({kPeer, "pub", "--qos", qos, "--robots", robots, "--count",
                      std::to_string(count), "--linger", "30"},
                     domain));
  const int robot_count = static_cast<int>(std::count(robots.begin(), robots.end(), ',')) + 1;
  if (!pub.WaitForOutput("published " + std::to_string(count * robot_count), 15s)) {
    ADD_FAILURE() << "the writer did not publish: " << pub.err();
    return nlohmann::json::object();
  }
  auto sub = RunProcess(Sub({kPeer, "sub", "--qos", qos, "--expect", std::to_string(expect),
                             "--settle", "1", "--timeout", "15"},
                            domain),
                        30s);
  if (sub.exit_code != 0) {
    ADD_FAILURE() << "the late joiner failed: " << sub.err;
    return nlohmann::json::object();
  }
  return LastJsonLine(sub.out);
}

TEST(DdsMultiprocessTest, TransientLocalLateJoinerGetsLastStateOfEachRobot) {
  auto summary = LateJoinerSummary("state", "robot1,robot2", 5, 2, 22);
  EXPECT_EQ(summary["received"], 2);  // depth 1 per instance
  EXPECT_NEAR(summary["robots"]["robot1"]["last_battery"].get<double>(), 0.96, 1e-6);
  EXPECT_NEAR(summary["robots"]["robot2"]["last_battery"].get<double>(), 0.96, 1e-6);
}

// A keep-all transient-local writer keeps every sample for late joiners, not only the last of
// each instance: Cyclone's durability service history defaults to keep-last 1 unless it is set
// from the writer's history (found by the lossy-link test, whose writer sometimes began before
// discovery had matched its reader).
TEST(DdsMultiprocessTest, TransientLocalLateJoinerOfAKeepAllWriterGetsEverySample) {
  auto summary = LateJoinerSummary("events", "robot1", 5, 5, 15);
  EXPECT_EQ(summary["received"], 5) << summary.dump();
  EXPECT_TRUE(summary["in_order"]);
}

TEST(DdsMultiprocessTest, ReliableDeliversEverySampleInOrder) {
  Subprocess sub(Sub({kPeer, "sub", "--qos", "events", "--expect", "2000", "--timeout", "30"}, 23));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 10s));
  auto pub = RunProcess(Pub({kPeer, "pub", "--qos", "events", "--count", "2000"}, 23), 60s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_EQ(sub.Wait(40s), 0) << sub.err();
  auto summary = LastJsonLine(sub.out());
  EXPECT_EQ(summary["received"], 2000);
  EXPECT_TRUE(summary["in_order"]);
}

TEST(DdsMultiprocessTest, BestEffortReaderOfReliableWriterReceives) {
  Subprocess sub(
      Sub({kPeer, "sub", "--qos", "sensor_data", "--expect", "20", "--timeout", "5"}, 24));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 10s));
  auto pub = RunProcess(
      Pub({kPeer, "pub", "--qos", "default", "--count", "20", "--rate", "100"}, 24), 30s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_EQ(sub.Wait(30s), 0);
  auto summary = LastJsonLine(sub.out());
  EXPECT_EQ(summary["incompatible_qos"], 0);
  EXPECT_GT(summary["received"].get<int>(), 0);  // best effort: no promise of all 20
  EXPECT_TRUE(summary["in_order"]);
}

TEST(DdsMultiprocessTest, ReliableReaderOfBestEffortWriterIsReportedIncompatible) {
  Subprocess pub(
      Pub({kPeer, "pub", "--qos", "sensor_data", "--count", "50", "--rate", "10", "--linger", "10"},
          25));
  auto sub = RunProcess(
      Sub({kPeer, "sub", "--qos", "events", "--expect", "1", "--timeout", "4"}, 25), 20s);
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  auto summary = LastJsonLine(sub.out);
  EXPECT_EQ(summary["received"], 0);
  EXPECT_GE(summary["incompatible_qos"].get<int>(), 1);
  EXPECT_EQ(summary["policy"], "RELIABILITY");
  EXPECT_NE(sub.err.find("incompatible QoS (policy RELIABILITY)"), std::string::npos) << sub.err;
}

TEST(DdsMultiprocessTest, TransientLocalReaderOfVolatileWriterIsReportedIncompatible) {
  Subprocess pub(Pub({kPeer, "pub", "--qos", "command", "--count", "5", "--linger", "10"}, 26));
  auto sub =
      RunProcess(Sub({kPeer, "sub", "--qos", "state", "--expect", "1", "--timeout", "4"}, 26), 20s);
  auto summary = LastJsonLine(sub.out);
  EXPECT_EQ(summary["received"], 0);
  EXPECT_EQ(summary["policy"], "DURABILITY");
}

// The `status` profile: 2 s deadline and 2 s liveliness lease. A robot that goes quiet misses
// its deadline; one that dies is declared not alive.
TEST(DdsMultiprocessTest, SilentWriterMissesItsDeadline) {
  Subprocess sub(Sub({kPeer, "sub", "--qos", "status", "--expect", "1000", "--timeout", "8"}, 31));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 10s));
  // Publishes once, then stays alive but silent for 5 s.
  Subprocess pub(Pub({kPeer, "pub", "--qos", "status", "--count", "1", "--linger", "7"}, 31));
  ASSERT_EQ(sub.Wait(30s), 0) << sub.err();
  auto summary = LastJsonLine(sub.out());
  EXPECT_EQ(summary["received"], 1);
  EXPECT_GE(summary["deadline_missed"].get<int>(), 1);
  EXPECT_NE(sub.err().find("deadline missed"), std::string::npos) << sub.err();
}

TEST(DdsMultiprocessTest, KilledWriterLosesLiveliness) {
  Subprocess sub(Sub({kPeer, "sub", "--qos", "status", "--expect", "1000", "--timeout", "15"}, 32));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 10s));
  Subprocess pub(Pub({kPeer, "pub", "--qos", "status", "--count", "1", "--linger", "60",
                      "--wait-subscribers", "1"},
                     32));
  ASSERT_TRUE(pub.WaitForOutput("published", 15s));
  // The writer is known alive once its sample arrived; then a full lease more.
  ASSERT_TRUE(sub.WaitForOutput("first sample", 20s)) << sub.err();
  std::this_thread::sleep_for(2500ms);
  pub.Signal(SIGKILL);  // no goodbye on the wire: only the lease can tell
  ASSERT_EQ(sub.Wait(30s), 0) << sub.err();
  auto summary = LastJsonLine(sub.out());
  EXPECT_EQ(summary["received"], 1);
  EXPECT_EQ(summary["max_alive_writers"], 1);  // it was alive...
  EXPECT_EQ(summary["alive_writers"], 0);      // ...and the lease noticed its death
}

TEST(DdsMultiprocessTest, LargeImageSamplesArriveIntact) {
  Subprocess sub(Sub({kPeer, "sub", "--kind", "image", "--topic", "/robot1/image", "--qos",
                      "events", "--expect", "10", "--timeout", "30"},
                     27));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 10s));
  auto pub = RunProcess(Pub({kPeer, "pub", "--kind", "image", "--topic", "/robot1/image", "--qos",
                             "events", "--count", "10"},
                            27),
                        40s);
  ASSERT_EQ(pub.exit_code, 0) << pub.err;
  ASSERT_EQ(sub.Wait(40s), 0);
  auto summary = LastJsonLine(sub.out());
  EXPECT_EQ(summary["received"], 10);
  EXPECT_TRUE(summary["images_intact"]);
}

TEST(DdsMultiprocessTest, BadQosFileIsRejectedWithAPreciseMessage) {
  const std::string path = "/tmp/saviour_bad_qos_" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "profiles:\n  fast:\n    reliability: reliable\n    depth: lots\n";
  auto r = RunProcess(Pub({kPeer, "pub", "--qos", "fast", "--qos-file", path}, 28), 20s);
  std::remove(path.c_str());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ":4: profile 'fast': key 'depth': expected a positive integer, "
                              "got 'lots'"),
            std::string::npos)
      << r.err;
}

TEST(DdsMultiprocessTest, UnknownProfileIsRejected) {
  auto r = RunProcess(Pub({kPeer, "pub", "--qos", "warp_speed"}, 28), 20s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown QoS profile 'warp_speed'"), std::string::npos) << r.err;
}

// The acceptance line of the foundation issue: echo prints a real sample from another process.
TEST(TopicToolsTest, EchoPrintsAScanPublishedByAnotherProcess) {
  Subprocess pub(Pub({kSaviour, "topic", "pub", "/robot1/scan", "sensor_msgs/msg/LaserScan",
                      "{header: {frame_id: robot1/laser}, angle_min: -1.5, range_max: 20.0, "
                      "ranges: [1.25, 2.5, 20.0]}",
                      "--qos", "sensor_data", "--rate", "10"},
                     7));
  auto echo = RunProcess(
      Sub({kSaviour, "topic", "echo", "/robot1/scan", "--count", "1", "--json", "--timeout", "20"},
          7),
      30s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  auto sample = nlohmann::json::parse(echo.out.substr(0, echo.out.find('\n')));
  EXPECT_EQ(sample["header"]["frame_id"], "robot1/laser");
  EXPECT_EQ(sample["angle_min"], -1.5);
  EXPECT_EQ(sample["ranges"], nlohmann::json::parse("[1.25, 2.5, 20.0]"));
}

TEST(TopicToolsTest, EchoGetsTransientLocalStateAndListShowsTypes) {
  Subprocess pub(Pub({kPeer, "pub", "--qos", "state", "--topic", "/robot7/status", "--robots",
                      "robot7", "--count", "3", "--linger", "30"},
                     29));
  ASSERT_TRUE(pub.WaitForOutput("published 3", 15s));
  auto list = RunProcess(Sub({kSaviour, "topic", "list", "-t"}, 29), 20s);
  EXPECT_NE(list.out.find("/robot7/status [saviour_msgs/msg/RobotStatus]"), std::string::npos)
      << list.out;
  auto echo = RunProcess(
      Sub({kSaviour, "topic", "echo", "/robot7/status", "--count", "1", "--timeout", "20"}, 29),
      30s);
  ASSERT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_NE(echo.out.find("robot_id: 'robot7'"), std::string::npos) << echo.out;
  EXPECT_NE(echo.out.find("last_command_id: 2"), std::string::npos) << echo.out;
}

TEST(TopicToolsTest, HzMeasuresTheRate) {
  Subprocess pub(
      Pub({kSaviour, "topic", "pub", "/hz_test", "std_msgs/msg/Header", "{}", "--rate", "20"}, 30));
  auto hz = RunProcess(
      Sub({kSaviour, "topic", "hz", "/hz_test", "--reports", "3", "--timeout", "20"}, 30), 40s);
  ASSERT_EQ(hz.exit_code, 0) << hz.err;
  const size_t at = hz.out.rfind("average rate: ");
  ASSERT_NE(at, std::string::npos) << hz.out;
  const double rate = std::stod(hz.out.substr(at + 14));
  EXPECT_GT(rate, 5.0);  // a loose bound: tests do not assert timing
  EXPECT_LT(rate, 60.0);
}

TEST(TopicToolsTest, PubRejectsBadYamlAndUnknownTypes) {
  auto r = RunProcess(Args({kSaviour, "topic", "pub", "/x", "geometry_msgs/msg/Twist",
                            "{linear: {x: fast}}", "--count", "1"}),
                      20s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("field 'linear.x': expected a number, got 'fast'"), std::string::npos)
      << r.err;
  r = RunProcess(Args({kSaviour, "topic", "pub", "/x", "Twist", "{}", "--count", "1"}), 20s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean geometry_msgs/msg/Twist"), std::string::npos) << r.err;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const std::string& flag) { return arg.substr(flag.size()); };
    if (arg.rfind("--pub-dds=", 0) == 0) {
      kPubDds = value("--pub-dds=");
    } else if (arg.rfind("--sub-dds=", 0) == 0) {
      kSubDds = value("--sub-dds=");
    } else if (arg.rfind("--domain-offset=", 0) == 0) {
      kDomainOffset = std::stoi(value("--domain-offset="));
    } else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  return RUN_ALL_TESTS();
}
