#include "saviour/comstation/station_state.h"

#include <gtest/gtest.h>

namespace saviour::comstation {
namespace {

using nlohmann::json;

StationStateOptions TwoRobots() {
  StationStateOptions o;
  o.robots = {"robot1", "robot2"};
  return o;
}

TEST(StationStateTest, UpdatesAreDeltasPerClient) {
  StationState state(TwoRobots());
  state.SetNow(1'000'000'000);
  ASSERT_TRUE(state.OnPose("robot1", Pose2{Vec2(1, 2), 0.5}, 1));
  ASSERT_TRUE(state.OnPose("robot1", Pose2{Vec2(1.5, 2), 0.5}, 2));
  Cursor cursor;
  json first = state.Update(&cursor);
  EXPECT_EQ(first["robots"]["robot1"]["trajectory"].size(), 2u);
  EXPECT_DOUBLE_EQ(first["robots"]["robot1"]["x"].get<double>(), 1.5);
  EXPECT_TRUE(first.contains("map"));
  json second = state.Update(&cursor);
  EXPECT_EQ(second["robots"]["robot1"]["trajectory"].size(), 0u);  // nothing new
  EXPECT_FALSE(second.contains("map"));
  state.OnPose("robot1", Pose2{Vec2(1.52, 2), 0.5}, 3);  // closer than trajectory_step_m
  state.OnPose("robot1", Pose2{Vec2(2.0, 2), 0.5}, 4);
  json third = state.Update(&cursor);
  ASSERT_EQ(third["robots"]["robot1"]["trajectory"].size(), 1u);
  EXPECT_EQ(third["robots"]["robot1"]["trajectory_from"], 2);
  // Another client gets everything.
  Cursor other;
  EXPECT_EQ(state.Update(&other)["robots"]["robot1"]["trajectory"].size(), 3u);
}

TEST(StationStateTest, UnknownRobotsAndNanPosesAreRejected) {
  StationState state(TwoRobots());
  EXPECT_FALSE(state.OnPose("robot9", Pose2{Vec2(1, 2), 0}, 1));
  EXPECT_FALSE(state.OnPose("robot1", Pose2{Vec2(NAN, 2), 0}, 1));
  EXPECT_EQ(state.OnSegments("robot9", 1, {}, {}), SegmentUpdate::kRejected);
  Cursor cursor;
  EXPECT_FALSE(state.Update(&cursor)["robots"]["robot1"].contains("x"));
}

TEST(StationStateTest, MapRefreshFusesRastersAndScores) {
  StationState state(TwoRobots());
  const std::vector<Segment> walls = {{Vec2(0, 0), Vec2(10, 0), 1},
                                      {Vec2(10, 0), Vec2(10, 10), 1},
                                      {Vec2(10, 10), Vec2(0, 10), 1},
                                      {Vec2(0, 10), Vec2(0, 0), 1}};
  state.OnSegments("robot1", 1, Pose2{Vec2(5, 5), 0}, walls);
  state.OnSegments("robot2", 1, Pose2{Vec2(5, 5), 0}, walls);  // the same room, seen again
  const OccupancyGrid grid = state.RefreshMap();
  EXPECT_GT(grid.width, 0);
  EXPECT_EQ(state.Merged().size(), 4u);
  EXPECT_GE(state.Score(), 9.0);  // ~100 m^2 free: 1 point per 10 m^2
  Cursor cursor;
  json update = state.Update(&cursor);
  EXPECT_EQ(update["map"]["segments"].size(), 4u);
  EXPECT_TRUE(update.contains("grid"));
  EXPECT_FALSE(state.OverlayPng().empty());
  EXPECT_NE(state.MapSvg().find("<line"), std::string::npos);
}

TEST(StationStateTest, UnknownStartRobotIsAlignedAndItsPoseMoved) {
  StationStateOptions options = TwoRobots();
  options.unknown_start = {"robot2"};
  StationState state(options);
  auto s = [](double x0, double y0, double x1, double y1) {
    return Segment{Vec2(x0, y0), Vec2(x1, y1), 1.0};
  };
  const std::vector<Segment> building = {s(0, 0, 14, 0),  s(14, 0, 14, 6), s(14, 6, 8, 6),
                                         s(8, 6, 8, 11),  s(8, 11, 0, 11), s(0, 11, 0, 0),
                                         s(5, 0, 5, 2.5), s(5, 3.5, 5, 6), s(10, 0, 10, 2)};
  state.OnSegments("robot1", 1, Pose2{Vec2(2, 2), 0}, building);
  const Rigid2 truth{Vec2(2.0, 1.0), 0.3};
  std::vector<Segment> seen;
  for (const Segment& b : building)
    seen.push_back({truth.Inverse() * b.start, truth.Inverse() * b.end, 1});
  state.OnSegments("robot2", 1, Pose2{Vec2(0, 0), 0}, seen);
  state.OnPose("robot2", Pose2{Vec2(0, 0), 0}, 1);
  state.RefreshMap();
  ASSERT_TRUE(state.Aligned("robot2"));
  EXPECT_NEAR((state.MapFromRobot("robot2").translation - truth.translation).norm(), 0, 0.1);
  Cursor cursor;
  json update = state.Update(&cursor);
  EXPECT_NEAR(update["robots"]["robot2"]["x"].get<double>(), 2.0, 0.1);
  EXPECT_EQ(update["robots"]["robot2"]["alignment"].get<std::string>().rfind("aligned: (2.0", 0),
            0u)
      << update["robots"]["robot2"]["alignment"];
  // Fused: robot2's walls lie on robot1's, so the map did not double.
  EXPECT_LE(state.Merged().size(), building.size() + 2);
}

TEST(StationStateTest, VictimDeltasAndDecisions) {
  StationState state(TwoRobots());
  VictimObservation o;
  o.report_id = "robot1/1";
  o.robot_id = "robot1";
  o.position = Vec2(3, 4);
  o.confidence = 0.7;
  auto added = state.OnVictim(o);
  ASSERT_TRUE(added.ok());
  Cursor cursor;
  json first = state.Update(&cursor);
  ASSERT_EQ(first["victims"].size(), 1u);
  EXPECT_EQ(first["victims"][0]["status"], "reported");
  EXPECT_FALSE(state.Update(&cursor).contains("victims"));
  ASSERT_TRUE(state.ConfirmVictim(added.value().victim_id).ok());
  json after = state.Update(&cursor);
  ASSERT_EQ(after["victims"].size(), 1u);
  EXPECT_EQ(after["victims"][0]["status"], "confirmed");
  auto report = state.VictimAsReport(added.value().victim_id);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->report_id, "robot1/1");
  EXPECT_EQ(report->confidence, 1.0);
  EXPECT_GE(state.Score(), 50.0);
}

TEST(OrderTest, ValidOrdersParse) {
  const std::vector<std::string> robots = {"robot1", "robot2"};
  auto goal = ParseOrder(json::parse(R"({"op":"goal","robot":"robot1","x":3.5,"y":-2})"), robots);
  ASSERT_TRUE(goal.ok());
  EXPECT_EQ(goal.value().kind, Order::Kind::kGoal);
  EXPECT_EQ(goal.value().goal, Vec2(3.5, -2));
  auto path =
      ParseOrder(json::parse(R"({"op":"path","robot":"robot2","points":[[1,2],[3,4]]})"), robots);
  ASSERT_TRUE(path.ok());
  EXPECT_EQ(path.value().path.size(), 2u);
  auto stop_all = ParseOrder(json::parse(R"({"op":"stop","robot":"all"})"), robots);
  ASSERT_TRUE(stop_all.ok());
  auto mode = ParseOrder(json::parse(R"({"op":"mode","robot":"robot1","mode":"explore"})"), robots);
  ASSERT_TRUE(mode.ok());
  EXPECT_EQ(mode.value().mode, 1);
  auto teleop = ParseOrder(
      json::parse(R"({"op":"teleop","robot":"robot1","linear":0.3,"angular":-0.5})"), robots);
  ASSERT_TRUE(teleop.ok());
  auto confirm = ParseOrder(json::parse(R"({"op":"confirm","victim":"V1"})"), robots);
  ASSERT_TRUE(confirm.ok());
}

TEST(OrderTest, BadOrdersAreErrorsThatSayWhy) {
  const std::vector<std::string> robots = {"robot1"};
  auto error = [&](const std::string& text) {
    auto order = ParseOrder(json::parse(text), robots);
    return order.ok() ? std::string("(accepted)") : order.status().message();
  };
  EXPECT_NE(error(R"({"op":"goal","robot":"robot7","x":1,"y":1})").find("unknown robot"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"goal","robot":"robot1","x":"a","y":1})").find("not a number"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"goal","robot":"robot1","y":1})").find("missing 'x'"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"goal","robot":"robot1","x":1e300,"y":1})").find("out of range"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"fly","robot":"robot1"})").find("unknown op"), std::string::npos);
  EXPECT_NE(error(R"({"robot":"robot1"})").find("missing 'op'"), std::string::npos);
  EXPECT_NE(error(R"([1,2])").find("object"), std::string::npos);
  EXPECT_NE(error(R"({"op":"mode","robot":"robot1","mode":"dance"})").find("unknown mode"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"teleop","robot":"robot1","linear":9,"angular":0})").find("limits"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"path","robot":"robot1","points":[[1]]})").find("pairs"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"path","robot":"robot1","points":[]})").find("at least one"),
            std::string::npos);
  EXPECT_NE(error(R"({"op":"confirm"})").find("missing 'victim'"), std::string::npos);
  // NaN cannot be written in JSON; the nearest a browser gets is null, which is not a number.
  EXPECT_NE(error(R"({"op":"goal","robot":"robot1","x":null,"y":1})").find("not a number"),
            std::string::npos);
}

}  // namespace
}  // namespace saviour::comstation
