// `saviour bag` as real processes on real DDS, with Foxglove's MCAP and CDR readers
// (tests/wire/check_mcap.mjs, npm) as the independent judge of every file written here.
// Domains 75-84 belong to these tests.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "saviour/slam/carmen_reader.h"
#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kFixture = std::string(SAVIOUR_TEST_BIN_DIR) + "/wire_fixture";
const std::string kCheck = std::string(SAVIOUR_SOURCE_DIR) + "/tests/wire/check_mcap.mjs";
const std::string kAces = std::string(SAVIOUR_SOURCE_DIR) + "/tests/data/slam/aces_first150.clf";

std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "/bag_process_" + std::to_string(getpid()) + "_" + name;
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// Runs the independent checker; returns its verdict with its output for the failure message.
testing::AssertionResult CheckedByFoxglove(const std::string& mcap, const std::string& expected) {
  auto check = RunProcess({SAVIOUR_NODE, kCheck, mcap, expected}, 120s);
  if (check.exit_code == 0 && check.out.rfind("OK ", 0) == 0) {
    return testing::AssertionSuccess() << check.out;
  }
  return testing::AssertionFailure() << "check_mcap.mjs exit " << check.exit_code << "\n"
                                     << check.out << check.err;
}

// wire_fixture publishes one sample of every IDL type (transient-local); the recorder joins
// later, gets them all, and is stopped with Ctrl-C (SIGINT), which must close the file.
struct Recording {
  std::string file, manifest;
};

Recording RecordEveryType(const std::string& backend, int domain) {
  Recording r{Temp(backend + ".mcap"), Temp(backend + ".jsonl")};
  Subprocess fixture({kFixture, "--domain", std::to_string(domain)});
  EXPECT_TRUE(fixture.WaitForOutput("ready", 30s)) << fixture.err();
  const int types = Count(fixture.out(), "\"topic\":\"/wire/");
  EXPECT_GE(types, 43);
  Subprocess record({kSaviour, "bag", "record", "-o", r.file, "--domain", std::to_string(domain),
                     "--all", "--dds", backend});
  // One "recording" line per topic once its reader exists; a line names a topic once.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (Count(record.out(), "recording /wire/") < types &&
         std::chrono::steady_clock::now() < deadline) {
    record.WaitForOutput("recording /wire/visualization_msgs/UVCoordinate", 1s);
  }
  EXPECT_EQ(Count(record.out(), "recording /wire/"), types) << record.out() << record.err();
  // Transient-local samples arrive right after matching; leave ample room on a loaded machine.
  std::this_thread::sleep_for(4s);
  record.Signal(SIGINT);
  EXPECT_EQ(record.Wait(30s), 0) << record.err();
  EXPECT_NE(record.err().find("recorded " + std::to_string(types) + " messages"), std::string::npos)
      << record.err();
  EXPECT_NE(record.err().find("dropped 0"), std::string::npos) << record.err();
  WriteText(r.manifest, fixture.out());
  return r;
}

class BagRecordTest : public ::testing::TestWithParam<std::pair<std::string, int>> {};

// The first "Done when" item: every type recorded off the wire, read by @mcap/core (summary,
// indexes, CRCs) and decoded from the embedded ros2msg/omgidl schema with the values sent.
TEST_P(BagRecordTest, EveryTypeIsRecordedAndFoxgloveDecodesItFromTheEmbeddedSchema) {
  const auto [backend, domain] = GetParam();
  const Recording r = RecordEveryType(backend, domain);
  EXPECT_TRUE(CheckedByFoxglove(r.file, r.manifest));

  auto info = RunProcess({kSaviour, "bag", "info", r.file, "--json"}, 30s);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_TRUE(json["complete"].get<bool>());
  EXPECT_TRUE(json["problems"].empty());
  bool saw_segments = false;
  for (const auto& t : json["topics"]) {
    EXPECT_EQ(t["encoding"], "cdr");
    EXPECT_EQ(t["metadata"]["domain_id"], std::to_string(domain));
    EXPECT_EQ(t["metadata"]["qos.durability"], "transient_local");
    EXPECT_EQ(t["count"], 1);
    const std::string type = t["type"];
    EXPECT_EQ(t["schema_encoding"], type.rfind("saviour_msgs/", 0) == 0 ? "omgidl" : "ros2msg");
    if (t["topic"] == "/wire/saviour_msgs/MapSegment") {
      saw_segments = true;
      EXPECT_EQ(t["metadata"]["dds_type"], "saviour_msgs::msg::dds_::MapSegment_");
    }
  }
  EXPECT_TRUE(saw_segments);
  std::remove(r.file.c_str());
  std::remove(r.manifest.c_str());
}

INSTANTIATE_TEST_SUITE_P(Backends, BagRecordTest,
                         ::testing::Values(std::make_pair(std::string("fastdds"), 75),
                                           std::make_pair(std::string("cyclonedds"), 76)),
                         [](const auto& test_info) { return test_info.param.first; });

// Topic selection: names, --regex and --exclude decide what is recorded.
TEST(BagRecordSelectTest, RegexExcludeAndNamesSelectTopics) {
  const std::string file = Temp("select.mcap");
  Subprocess fixture({kFixture, "--domain", "84"});
  ASSERT_TRUE(fixture.WaitForOutput("ready", 30s)) << fixture.err();
  Subprocess record({kSaviour, "bag", "record", "-o", file, "--domain", "84",
                     "/wire/std_msgs/Header", "--regex", "saviour_msgs/", "--exclude", "Map"});
  const int expected = 15 - 2 + 1;  // 15 saviour_msgs types without MapSegment and
                                    // SegmentMap, plus the Header named on the command line
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (Count(record.out(), "recording /wire/") < expected &&
         std::chrono::steady_clock::now() < deadline) {
    record.WaitForOutput("\x01", 1s);
  }
  std::this_thread::sleep_for(4s);
  record.Signal(SIGINT);
  ASSERT_EQ(record.Wait(30s), 0) << record.err();
  EXPECT_EQ(Count(record.out(), "recording /wire/"), expected) << record.out();
  EXPECT_EQ(Count(record.out(), "recording /wire/saviour_msgs/"), expected - 1);
  EXPECT_EQ(Count(record.out(), "Map"), 0) << record.out();
  EXPECT_EQ(Count(record.out(), "recording /wire/std_msgs/Header "), 1);
  EXPECT_EQ(Count(record.out(), "recording /wire/sensor_msgs/"), 0);
  std::remove(file.c_str());
}

// A recorder killed outright (SIGKILL: no chance to close the file) loses at most the last
// flush interval: what it had for a second is on disk, `bag info` reads it, and `bag recover`
// makes a complete file whose every message Foxglove decodes to what was sent.
TEST(BagRecordCrashTest, KilledRecorderLosesNothingOlderThanTheFlushInterval) {
  const std::string file = Temp("killed.mcap");
  Subprocess fixture({kFixture, "--domain", "82"});
  ASSERT_TRUE(fixture.WaitForOutput("ready", 30s)) << fixture.err();
  const int types = Count(fixture.out(), "\"topic\":\"/wire/");
  Subprocess record({kSaviour, "bag", "record", "-o", file, "--domain", "82", "--all"});
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (Count(record.out(), "recording /wire/") < types &&
         std::chrono::steady_clock::now() < deadline) {
    record.WaitForOutput("recording /wire/visualization_msgs/UVCoordinate", 1s);
  }
  std::this_thread::sleep_for(5s);  // several flush intervals (1 s) after the last sample
  record.Signal(SIGKILL);
  record.Wait(10s);

  auto info = RunProcess({kSaviour, "bag", "info", file, "--json"}, 30s);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_FALSE(json["complete"].get<bool>());
  EXPECT_EQ(json["messages"].get<int>(), types);

  const std::string fixed = Temp("killed_fixed.mcap");
  auto recover = RunProcess({kSaviour, "bag", "recover", file, "-o", fixed}, 60s);
  ASSERT_EQ(recover.exit_code, 0) << recover.err;
  const std::string manifest = Temp("killed.jsonl");
  WriteText(manifest, fixture.out());
  EXPECT_TRUE(CheckedByFoxglove(fixed, manifest));
  for (const auto& f : {file, fixed, manifest}) std::remove(f.c_str());
}

// --max-bag-size splits the recording; every piece stands alone (schemas and channels
// repeated) and together they hold every message once.
TEST(BagRecordSplitTest, SplitFilesEachStandAloneAndTogetherHoldEverything) {
  const std::string base = Temp("split.mcap");
  Subprocess fixture({kFixture, "--domain", "79"});
  ASSERT_TRUE(fixture.WaitForOutput("ready", 30s)) << fixture.err();
  const int types = Count(fixture.out(), "\"topic\":\"/wire/");
  Subprocess record({kSaviour, "bag", "record", "-o", base, "--domain", "79", "--all",
                     "--max-bag-size", "40000", "--chunk-size", "1"});
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (Count(record.out(), "recording /wire/") < types &&
         std::chrono::steady_clock::now() < deadline) {
    record.WaitForOutput("recording /wire/visualization_msgs/UVCoordinate", 1s);
  }
  std::this_thread::sleep_for(4s);
  record.Signal(SIGINT);
  ASSERT_EQ(record.Wait(30s), 0) << record.err();
  const std::string stem = base.substr(0, base.size() - 5);
  int total = 0, files = 0;
  for (int i = 0;; ++i) {
    const std::string piece = stem + "_" + std::to_string(i) + ".mcap";
    if (!std::ifstream(piece)) break;
    ++files;
    auto info = RunProcess({kSaviour, "bag", "info", piece, "--json"}, 30s);
    ASSERT_EQ(info.exit_code, 0) << info.err;
    const auto json = nlohmann::json::parse(info.out);
    EXPECT_TRUE(json["complete"].get<bool>()) << piece;
    total += json["messages"].get<int>();
    if (i == 1) {
      EXPECT_TRUE(CheckedByFoxglove(piece, "-"));
    }
    std::remove(piece.c_str());
  }
  EXPECT_GE(files, 2);
  EXPECT_EQ(total, types);
}

// Replay keeps the recorded QoS: a subscriber that joins after the player published still
// gets the transient-local samples, byte for byte what the original publisher sent.
class BagPlayLateJoinerTest : public ::testing::TestWithParam<std::tuple<std::string, int, int>> {};

TEST_P(BagPlayLateJoinerTest, TransientLocalSamplesReachALateJoinerUnchanged) {
  const auto [backend, record_domain, play_domain] = GetParam();
  const Recording r = RecordEveryType(backend, record_domain);
  const std::string domain = std::to_string(play_domain);
  Subprocess play({kSaviour, "bag", "play", r.file, "--domain", domain, "--keep-alive", "60",
                   "--no-keyboard", "--dds", backend});
  // The recording spans about a second; the echo below joins well after it was all published.
  std::this_thread::sleep_for(5s);
  for (const char* topic : {"/wire/saviour_msgs/MapSegment", "/wire/sensor_msgs/LaserScan"}) {
    auto echo = RunProcess({kSaviour, "topic", "echo", topic, "--domain", domain, "--count", "1",
                            "--json", "--timeout", "30"},
                           45s);
    ASSERT_EQ(echo.exit_code, 0) << topic << ": " << echo.err << play.err();
    std::string wanted;
    std::ifstream in(r.manifest);
    for (std::string line; std::getline(in, line);) {
      if (line.find(std::string("\"topic\":\"") + topic + "\"") != std::string::npos) {
        wanted = nlohmann::json::parse(line)["expected"].dump();
      }
    }
    EXPECT_EQ(nlohmann::json::parse(echo.out.substr(0, echo.out.find('\n'))).dump(), wanted)
        << topic;
  }
  play.Signal(SIGINT);
  EXPECT_EQ(play.Wait(30s), 0) << play.err();
  std::remove(r.file.c_str());
  std::remove(r.manifest.c_str());
}

// The recorder and the player on each vendor; the late subscriber is always Fast DDS.
INSTANTIATE_TEST_SUITE_P(Backends, BagPlayLateJoinerTest,
                         ::testing::Values(std::make_tuple(std::string("fastdds"), 77, 78),
                                           std::make_tuple(std::string("cyclonedds"), 80, 83)),
                         [](const auto& test_info) { return std::get<0>(test_info.param); });

// A recording cut short (a crash) is readable up to its last complete chunk; `bag recover`
// turns it into a complete file that the independent reader accepts.
TEST(BagRecoverTest, CutRecordingIsRepairedIntoAValidFile) {
  const std::string full = Temp("aces_full.mcap");
  auto convert = RunProcess(
      {kSaviour, "bag", "convert", "--carmen", kAces, "-o", full, "--chunk-size", "16"}, 60s);
  ASSERT_EQ(convert.exit_code, 0) << convert.err;
  std::ifstream in(full, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string cut = Temp("aces_cut.mcap");
  WriteText(cut, bytes.substr(0, bytes.size() * 2 / 3));

  auto info = RunProcess({kSaviour, "bag", "info", cut, "--json"}, 30s);
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_FALSE(json["complete"].get<bool>());
  EXPECT_FALSE(json["problems"].empty());
  const int readable = json["messages"];
  EXPECT_GT(readable, 100);
  EXPECT_LT(readable, 300);

  const std::string fixed = Temp("aces_fixed.mcap");
  auto recover = RunProcess({kSaviour, "bag", "recover", cut, "-o", fixed}, 60s);
  ASSERT_EQ(recover.exit_code, 0) << recover.err;
  EXPECT_NE(recover.err.find("recovered " + std::to_string(readable) + " messages"),
            std::string::npos)
      << recover.err;
  EXPECT_TRUE(CheckedByFoxglove(fixed, "-"));
  for (const auto& f : {full, cut, fixed}) std::remove(f.c_str());
}

nlohmann::ordered_json Stamp(double time_s, const std::string& frame) {
  const auto ns = static_cast<uint64_t>(std::llround(time_s * 1e9));
  return {{"stamp", {{"sec", ns / 1000000000ull}, {"nanosec", ns % 1000000000ull}}},
          {"frame_id", frame}};
}

// The converted CARMEN log decodes in Foxglove's reader to the log's own numbers, derived
// here straight from the log (not through the converter).
TEST(BagConvertTest, CarmenLogDecodesToTheLogsRangesAndPoses) {
  const std::string out = Temp("aces.mcap");
  auto convert = RunProcess({kSaviour, "bag", "convert", "--carmen", kAces, "-o", out, "--robot",
                             "robot1", "--compression", "lz4"},
                            60s);
  ASSERT_EQ(convert.exit_code, 0) << convert.err;
  EXPECT_NE(convert.err.find("converted 150 scans"), std::string::npos) << convert.err;

  std::ifstream log(kAces);
  std::string expected;
  saviour::slam::ReadCarmen(
      log, {},
      [&](const saviour::slam::CarmenScan& s) {
        const size_t n = s.scan.ranges_m.size();
        nlohmann::ordered_json scan = {
            {"header", Stamp(s.time_s, "robot1/laser")},
            {"angle_min", static_cast<float>(s.scan.angle_min_rad)},
            {"angle_max",
             static_cast<float>(s.scan.angle_min_rad + s.scan.angle_increment_rad * (n - 1))},
            {"angle_increment", static_cast<float>(s.scan.angle_increment_rad)},
            {"time_increment", 0.0},
            {"scan_time", 0.0},
            {"range_min", 0.0},
            {"range_max", static_cast<float>(49.9)},
            {"ranges", s.scan.ranges_m},
            {"intensities", nlohmann::ordered_json::array()}};
        expected +=
            nlohmann::ordered_json{{"topic", "/robot1/scan"}, {"expected", scan}}.dump() + "\n";
        const std::vector<double> zeros(36, 0.0);
        const nlohmann::ordered_json v0 = {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}};
        nlohmann::ordered_json odom = {
            {"header", Stamp(s.time_s, "robot1/odom")},
            {"child_frame_id", "robot1/base_link"},
            {"pose",
             {{"pose",
               {{"position", {{"x", s.odometry_pose.x}, {"y", s.odometry_pose.y}, {"z", 0.0}}},
                {"orientation",
                 {{"x", 0.0},
                  {"y", 0.0},
                  {"z", std::sin(s.odometry_pose.theta / 2)},
                  {"w", std::cos(s.odometry_pose.theta / 2)}}}}},
              {"covariance", zeros}}},
            {"twist", {{"twist", {{"linear", v0}, {"angular", v0}}}, {"covariance", zeros}}}};
        expected +=
            nlohmann::ordered_json{{"topic", "/robot1/odom"}, {"expected", odom}}.dump() + "\n";
      },
      nullptr);
  const std::string expected_path = Temp("aces.jsonl");
  WriteText(expected_path, expected);
  EXPECT_TRUE(CheckedByFoxglove(out, expected_path));
  std::remove(out.c_str());
  std::remove(expected_path.c_str());
}

// play's window, topic selection and remapping: scans 10..15 s into the converted log, on a
// new name, arrive with the log's own ranges.
TEST(BagPlayTest, WindowTopicsAndRemapSelectWhatIsPublished) {
  const std::string file = Temp("aces_play.mcap");
  ASSERT_EQ(RunProcess({kSaviour, "bag", "convert", "--carmen", kAces, "-o", file}, 60s).exit_code,
            0);
  std::map<uint64_t, std::vector<float>> log_ranges;
  std::ifstream log(kAces);
  saviour::slam::ReadCarmen(
      log, {},
      [&](const saviour::slam::CarmenScan& s) {
        log_ranges[static_cast<uint64_t>(std::llround(s.time_s * 1e9))] = s.scan.ranges_m;
      },
      nullptr);
  // The subscriber first (best-effort, volatile: it must be there when the player starts).
  Subprocess echo({kSaviour, "topic", "echo", "/r9/scan", "--domain", "81", "--type",
                   "sensor_msgs/msg/LaserScan", "--qos", "sensor_data", "--count", "20", "--json",
                   "--timeout", "90"});
  std::this_thread::sleep_for(1s);
  auto play = RunProcess({kSaviour, "bag", "play", file, "--domain", "81", "--start-offset", "10",
                          "--duration", "5", "--rate", "2", "--topics", "/robot1/scan", "--remap",
                          "/robot1/scan:=/r9/scan", "--delay", "3", "--no-keyboard"},
                         60s);
  ASSERT_EQ(play.exit_code, 0) << play.err;
  EXPECT_NE(play.err.find("published 26 messages"), std::string::npos) << play.err;
  ASSERT_EQ(echo.Wait(60s), 0) << echo.err();
  std::istringstream lines(echo.out());
  int checked = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto scan = nlohmann::json::parse(line);
    const uint64_t ns = scan["header"]["stamp"]["sec"].get<uint64_t>() * 1000000000ull +
                        scan["header"]["stamp"]["nanosec"].get<uint64_t>();
    EXPECT_GE(ns, 1010000000000ull);
    EXPECT_LE(ns, 1015000000000ull);
    ASSERT_TRUE(log_ranges.count(ns)) << ns;
    EXPECT_EQ(scan["ranges"].get<std::vector<float>>(), log_ranges[ns]);
    ++checked;
  }
  EXPECT_EQ(checked, 20);
  std::remove(file.c_str());
}

TEST(BagCliTest, BadInputGivesAClearErrorNotACrash) {
  const std::string junk = Temp("junk.mcap");
  WriteText(junk, "definitely not an mcap file");
  auto info = RunProcess({kSaviour, "bag", "info", junk}, 30s);
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.err.find("not an MCAP file"), std::string::npos) << info.err;
  auto play = RunProcess({kSaviour, "bag", "play", junk + ".missing", "--no-keyboard"}, 30s);
  EXPECT_EQ(play.exit_code, 1);
  EXPECT_NE(play.err.find("cannot open"), std::string::npos) << play.err;
  auto remap = RunProcess({kSaviour, "bag", "play", junk, "--remap", "nonsense"}, 30s);
  EXPECT_EQ(remap.exit_code, 2);
  auto record = RunProcess({kSaviour, "bag", "record", "-o", "/nonexistent/dir/x.mcap", "--domain",
                            "79", "--duration", "1"},
                           30s);
  EXPECT_EQ(record.exit_code, 1);
  EXPECT_NE(record.err.find("cannot create"), std::string::npos) << record.err;
  auto regex = RunProcess(
      {kSaviour, "bag", "record", "-o", Temp("r.mcap"), "--regex", "(", "--domain", "79"}, 30s);
  EXPECT_EQ(regex.exit_code, 1);
  EXPECT_NE(regex.err.find("bad regular expression"), std::string::npos) << regex.err;
  std::remove(junk.c_str());
}

}  // namespace
