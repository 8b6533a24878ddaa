#include "saviour/report/report_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "saviour/simulator/world_file.h"

namespace saviour::report {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class ReportWriterTest : public ::testing::Test {
 protected:
  ReportWriterTest() {
    auto world = simulator::ParseWorld(
        "name: room\nrobots:\n  - {id: robot1, pose: [1, 1, 0]}\n"
        "walls:\n  - {polyline: [[0, 0], [4, 0], [4, 4], [0, 4]], closed: true}\n"
        "victims:\n  - {id: v1, position: [3, 3]}\n",
        "room.yaml");
    EXPECT_TRUE(world.ok()) << world.status().message();
    world_ = world.value();
    RobotRecord& robot = record_.robots["robot1"];
    for (int i = 0; i < 20; ++i) {
      robot.truth.push_back({i * 100000000LL, Vec2(1 + 0.1 * i, 1), 0});
      robot.estimate.push_back({i * 100000000LL, Vec2(1 + 0.1 * i, 1.05), 0});
    }
    record_.victims = {{"robot1/1", "robot1", 1000000000, Vec2(3.1, 3), 0.9f, 3,
                        "skin 0.8 <b>face</b> 0.9", std::string("\xff\xd8jpeg bytes", 12)}};
    record_.map = {{"robot1", Vec2(0, 0), Vec2(4, 0)}, {"robot1", Vec2(4, 0), Vec2(4, 4)}};
    record_.map_from_station = true;
    record_.explored = {{0, 2}, {1, 6}, {2, 9}};
    record_.flows = {{"/robot1/map_segments", 40, 40}, {"/robot1/victims", 2, 2, 1, 1}};
    score_ = ScoreMission(record_, world_);
    inputs_.world = &world_;
    inputs_.record = &record_;
    inputs_.score = &score_;
    inputs_.recording = "/runs/1/mission.mcap";
    inputs_.components = {{"components",
                           {{{"name", "robot1/slam"},
                             {"exit_code", 0},
                             {"cpu_s", 3.5},
                             {"run_s", 10.0},
                             {"cpu_percent", 35.0},
                             {"peak_rss_mb", 40.0}}}}};
    inputs_.radio = {{{"id", "robot1"}, {"frames_sent", 120}, {"forwarded", 7}}};
    dir_ = fs::temp_directory_path() / ("report_writer_test_" + std::to_string(getpid()));
  }
  ~ReportWriterTest() override { fs::remove_all(dir_); }

  simulator::World world_;
  MissionRecord record_;
  MissionScore score_;
  ReportInputs inputs_;
  fs::path dir_;
};

TEST_F(ReportWriterTest, WritesThePagesTheFiguresAndThePhotos) {
  ASSERT_TRUE(WriteReport(dir_.string(), inputs_).ok());
  for (const char* file : {"index.html", "report.json", "map.svg", "explored.svg"}) {
    EXPECT_TRUE(fs::exists(dir_ / file)) << file;
  }
  EXPECT_EQ(ReadFile(dir_ / "victims" / "robot1_1.jpg"), std::string("\xff\xd8jpeg bytes", 12));
  const nlohmann::json report = nlohmann::json::parse(ReadFile(dir_ / "report.json"));
  EXPECT_EQ(report["victims"]["found"], 1);
  EXPECT_EQ(report["victims"]["photos"]["robot1/1"], "victims/robot1_1.jpg");
  EXPECT_NEAR(report["robots"][0]["ate_rmse_m"].get<double>(), 0.05, 1e-9);
  EXPECT_EQ(report["components"][0]["name"], "robot1/slam");
  EXPECT_EQ(report["radio"]["nodes"][0]["forwarded"], 7);
  EXPECT_EQ(report["radio"]["flows"][1]["distinct_at_station"], 1);
  EXPECT_EQ(report["map"]["segments"], 2);
  const std::string html = ReadFile(dir_ / "index.html");
  EXPECT_THAT(html, HasSubstr("<img src=\"map.svg\""));
  EXPECT_THAT(html, HasSubstr("src=\"victims/robot1_1.jpg\""));
  EXPECT_THAT(html, HasSubstr("robot1/slam"));
  EXPECT_THAT(html, HasSubstr("<th>first in view (s)</th>"));
  EXPECT_EQ(report["victims"]["sightings"][0]["true_id"], "v1");
  // Text from the recording is escaped, not markup.
  EXPECT_THAT(html, HasSubstr("&lt;b&gt;face&lt;/b&gt;"));
  EXPECT_THAT(html, Not(HasSubstr("<b>face")));
}

TEST_F(ReportWriterTest, TheMapDrawsTheWorldTheMergedMapAndBothPaths) {
  const std::string svg = RenderMapSvg(world_, record_, score_);
  // Four walls on the left, two merged segments on the right.
  EXPECT_EQ(Count(svg, "<line "), 4 + 2);
  EXPECT_EQ(Count(svg, "<polyline "), 2);  // the true and the SLAM path
  EXPECT_THAT(svg, HasSubstr("Station's merged map"));
  EXPECT_THAT(svg, HasSubstr(">v1</text>"));
  EXPECT_THAT(svg, HasSubstr(">robot1/1</text>"));
}

TEST_F(ReportWriterTest, TheExplorationPlotEndsAtTheLastSample) {
  const std::string svg = RenderExploredSvg(score_);
  EXPECT_EQ(Count(svg, "<polyline "), 1);
  EXPECT_THAT(svg, HasSubstr("16 m²"));
  EXPECT_THAT(SummaryText(inputs_), HasSubstr("1 of 1 found, 0 false (0 in a camera's view)"));
  EXPECT_THAT(SummaryText(inputs_), HasSubstr("/robot1/map_segments delivered 100.0 %"));
}

TEST_F(ReportWriterTest, AFolderThatCannotBeMadeIsAnError) {
  std::ofstream(dir_.string() + ".file") << "x";
  const Status status = WriteReport(dir_.string() + ".file/report", inputs_);
  EXPECT_FALSE(status.ok());
  fs::remove(dir_.string() + ".file");
}

}  // namespace
}  // namespace saviour::report
