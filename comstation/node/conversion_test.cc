#include "conversion.h"

#include <gtest/gtest.h>

#include "saviour/dds/message_conversions.h"

namespace saviour::comstation {
namespace {

TEST(ConversionTest, NonFiniteSegmentsAreDroppedAndCounted) {
  std::vector<saviour_msgs::msg::LineSegment> lines(3);
  lines[0].end().x(1.0);
  lines[1].end().x(NAN);
  lines[2].start().y(INFINITY);
  size_t dropped = 0;
  EXPECT_EQ(FromLineSegments(lines, &dropped).size(), 1u);
  EXPECT_EQ(dropped, 2u);
}

TEST(ConversionTest, PoseNeedsAFiniteUnitQuaternion) {
  geometry_msgs::msg::Pose pose;
  pose.orientation(dds::QuaternionFromYaw(0.7));
  pose.position().x(2.0);
  auto ok = FromPose(pose);
  ASSERT_TRUE(ok.ok());
  EXPECT_NEAR(ok.value().yaw_rad, 0.7, 1e-9);
  pose.orientation().w(0.0);
  pose.orientation().z(0.0);
  EXPECT_FALSE(FromPose(pose).ok());
  pose.orientation(dds::QuaternionFromYaw(0.0));
  pose.position().y(NAN);
  EXPECT_FALSE(FromPose(pose).ok());
}

TEST(ConversionTest, GoalGoesIntoTheRobotsOwnFrame) {
  Order order;
  order.kind = Order::Kind::kGoal;
  order.goal = Vec2(5, 1);
  const Rigid2 map_from_robot{Vec2(2, 1), 0.0};
  auto cmd = ToOperatorCommand(order, "robot2", 7, map_from_robot.Inverse(), 1'000'000'000);
  ASSERT_TRUE(cmd.ok());
  EXPECT_EQ(cmd.value().kind(), saviour_msgs::msg::OperatorCommand_Constants::KIND_GOAL);
  EXPECT_EQ(cmd.value().robot_id(), "robot2");
  EXPECT_EQ(cmd.value().command_id(), 7u);
  EXPECT_NEAR(cmd.value().goal().position().x(), 3.0, 1e-9);
  EXPECT_NEAR(cmd.value().goal().position().y(), 0.0, 1e-9);
  EXPECT_EQ(cmd.value().goal().orientation().w(), 1.0);
  EXPECT_EQ(cmd.value().header().frame_id(), "map");
  order.kind = Order::Kind::kConfirm;
  EXPECT_FALSE(ToOperatorCommand(order, "robot2", 8, {}, 0).ok());
}

TEST(ConversionTest, OccupancyGridKeepsRosConventions) {
  OccupancyGrid grid;
  grid.resolution_m = 0.1;
  grid.origin = Vec2(-1, -2);
  grid.width = 3;
  grid.height = 2;
  grid.data = {-1, 0, 100, 0, 0, -1};
  const auto msg = ToOccupancyGrid(grid, 5);
  EXPECT_EQ(msg.info().width(), 3u);
  EXPECT_EQ(msg.info().height(), 2u);
  EXPECT_FLOAT_EQ(msg.info().resolution(), 0.1f);
  EXPECT_EQ(msg.info().origin().position().y(), -2.0);
  EXPECT_EQ(msg.data(), grid.data);
  EXPECT_EQ(msg.header().frame_id(), "map");
}

TEST(ConversionTest, ForcesComeFromNavigationsArrows) {
  visualization_msgs::msg::MarkerArray array;
  visualization_msgs::msg::Marker m;
  m.ns("robot1/force/walls");
  geometry_msgs::msg::Point a, b;
  a.x(1.0);
  b.x(1.5);
  b.y(-0.25);
  m.points({a, b});
  array.markers().push_back(m);
  m.ns("robot1/other");
  array.markers().push_back(m);
  const auto forces = ForcesFromMarkers(array);
  ASSERT_EQ(forces.size(), 1u);
  EXPECT_NEAR(forces.at("walls").x(), 0.5, 1e-9);
  EXPECT_NEAR(forces.at("walls").y(), -0.25, 1e-9);
}

TEST(ConversionTest, OperatorMarkIsFlaggedAsOperatorEvidence) {
  VictimObservation v;
  v.report_id = "robot1/3";
  v.robot_id = "station";
  v.position = Vec2(1, 2);
  v.confidence = 1.0;
  const auto msg = ToVictimReport(v, 0);
  EXPECT_EQ(msg.victim_id(), "robot1/3");
  EXPECT_TRUE(msg.evidence() & saviour_msgs::msg::VictimReport_Constants::EVIDENCE_OPERATOR);
}

TEST(ConversionTest, SignalMatrixRowsBecomeEachNodesLinks) {
  saviour_msgs::msg::SignalMatrix m;
  m.node_ids({"robot1", "robot2", "station"});
  m.link_cutoff_dbm(-93.0f);
  m.signal_dbm({0, -60, -95, -60, 0, -80, -95, -80, 0});
  m.delivery_ratio({1, 0.99f, 0, 0.99f, 1, 0.7f, 0, 0.7f, 1});
  auto links = LinksFromSignalMatrix(m);
  ASSERT_EQ(links["robot1"].size(), 1u);  // robot1-station is below the cutoff
  EXPECT_EQ(links["robot1"][0].to, "robot2");
  ASSERT_EQ(links["station"].size(), 1u);
  EXPECT_EQ(links["station"][0].to, "robot2");
  EXPECT_FLOAT_EQ(links["station"][0].quality, 0.7f);
  m.signal_dbm({0, -60});  // malformed: not n x n
  EXPECT_TRUE(LinksFromSignalMatrix(m).empty());
}

}  // namespace
}  // namespace saviour::comstation
