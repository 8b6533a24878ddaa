#include "conversion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "saviour/dds/message_conversions.h"

namespace saviour::navigation {
namespace {

namespace C = saviour_msgs::msg::OperatorCommand_Constants;

TEST(ConversionTest, PosesAndBadPoses) {
  geometry_msgs::msg::PoseStamped msg;
  msg.pose().position().x(1.5);
  msg.pose().position().y(-2);
  msg.pose().orientation(dds::QuaternionFromYaw(0.7));
  auto pose = FromPoseStamped(msg);
  ASSERT_TRUE(pose.ok());
  EXPECT_DOUBLE_EQ(pose.value().position.x(), 1.5);
  EXPECT_NEAR(pose.value().yaw, 0.7, 1e-12);
  msg.pose().position().x(NAN);
  EXPECT_FALSE(FromPoseStamped(msg).ok());
  msg.pose().position().x(0.0);
  msg.pose().orientation().w(0.0);
  msg.pose().orientation().z(0.0);
  EXPECT_FALSE(FromPoseStamped(msg).ok());
}

TEST(ConversionTest, EveryCommandKindAndTheBadOnes) {
  saviour_msgs::msg::OperatorCommand msg;  // zero-initialised: a STOP
  ASSERT_TRUE(FromOperatorCommand(msg).ok());
  EXPECT_EQ(FromOperatorCommand(msg).value().kind, Order::Kind::kStop);
  msg.kind(C::KIND_GOAL);
  msg.goal().position().x(4);
  msg.goal().position().y(5);
  auto goal = FromOperatorCommand(msg);
  ASSERT_TRUE(goal.ok());
  EXPECT_EQ(goal.value().kind, Order::Kind::kGoal);
  EXPECT_EQ(goal.value().goal, Vec2(4, 5));
  msg.goal().position().y(INFINITY);
  EXPECT_FALSE(FromOperatorCommand(msg).ok());
  msg.kind(C::KIND_PATH);
  msg.path().resize(2);
  msg.path()[1].position().x(3);
  auto path = FromOperatorCommand(msg);
  ASSERT_TRUE(path.ok());
  EXPECT_EQ(path.value().path.size(), 2u);
  msg.kind(C::KIND_MODE);
  msg.mode(saviour_msgs::msg::RobotStatus_Constants::MODE_EXPLORE);
  EXPECT_EQ(FromOperatorCommand(msg).value().mode, Mode::kExplore);
  msg.mode(42);
  EXPECT_FALSE(FromOperatorCommand(msg).ok());
  msg.kind(C::KIND_TELEOP);
  EXPECT_EQ(FromOperatorCommand(msg).value().kind, Order::Kind::kTeleop);
  msg.kind(C::KIND_RESUME);
  EXPECT_EQ(FromOperatorCommand(msg).value().kind, Order::Kind::kResume);
  msg.kind(99);
  EXPECT_FALSE(FromOperatorCommand(msg).ok());
}

TEST(ConversionTest, SegmentsLinksAndMarkers) {
  std::vector<saviour_msgs::msg::LineSegment> lines(2);
  lines[0].end().x(2.0);
  lines[1].end().y(NAN);
  EXPECT_EQ(FromLineSegments(lines).size(), 1u);

  saviour_msgs::msg::LinkReport report;
  report.links().resize(2);
  report.links()[0].neighbour_id("station");
  report.links()[0].signal_dbm(-70);
  report.links()[1].neighbour_id("robot9");  // position unknown
  const auto neighbours = FromLinkReport(report, {{"station", Vec2(1, 2)}});
  ASSERT_EQ(neighbours.size(), 1u);
  EXPECT_EQ(neighbours[0].position, Vec2(1, 2));

  ForceBreakdown forces;
  forces.goal = Vec2(1, 0);
  const auto markers = ForceMarkers("robot1", Pose2{Vec2(2, 3), 0}, forces, 5);
  ASSERT_EQ(markers.markers().size(), 8u);
  EXPECT_EQ(markers.markers()[1].ns(), "robot1/force/goal");
  EXPECT_DOUBLE_EQ(markers.markers()[1].points()[1].x(), 3.0);
}

}  // namespace
}  // namespace saviour::navigation
