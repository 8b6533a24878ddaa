#include "conversion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::simulator {
namespace {

World Room() {
  World world;
  world.name = "room";
  world.segments = {
      {{{0, 0}, {10, 0}}}, {{{10, 0}, {10, 8}}}, {{{10, 8}, {0, 8}}}, {{{0, 8}, {0, 0}}}};
  world.robot_starts = {{"robot1", {2, 4, 0.5}}};
  world.victims = {{"v1", {7, 7}, 0, Posture::kStanding, 1}};
  return world;
}

TEST(ConversionTest, LaserScanDescribesTheBeams) {
  const Laser laser(LaserOptions{});
  sensor_msgs::msg::LaserScan scan;
  std::vector<float> ranges(181, 3.0f);
  FillLaserScan(laser, ranges, 1'500'000'000, "robot1", 0.1, &scan);
  EXPECT_EQ(scan.header().frame_id(), "robot1/laser");
  EXPECT_EQ(scan.header().stamp().sec(), 1);
  EXPECT_NEAR(scan.angle_min(), -M_PI / 2, 1e-6);
  EXPECT_NEAR(scan.angle_max(), M_PI / 2, 1e-6);
  EXPECT_NEAR(scan.angle_increment(), M_PI / 180, 1e-7);
  EXPECT_EQ(scan.range_max(), 20.0f);
  EXPECT_EQ(scan.ranges(), ranges);
}

TEST(ConversionTest, OdometryBatterySignalsAndGroundTruth) {
  SimulationOptions options;
  options.odometry = {0, 0, 0, 0, 0};
  auto sim = Simulation::Create(Room(), options).value();
  for (int i = 0; i < 100; ++i) {
    sim->SetCommand(0, {0.5, 0});
    sim->Step(nullptr);
  }
  const auto odom = ToOdometry(sim->odometry(0), sim->time_ns(), "robot1");
  EXPECT_EQ(odom.header().frame_id(), "robot1/odom");
  EXPECT_EQ(odom.child_frame_id(), "robot1/base_link");
  EXPECT_GT(odom.pose().pose().position().x(), 0.1);
  EXPECT_NEAR(odom.pose().pose().position().y(), 0, 1e-12);  // odom frame: along its own x
  EXPECT_NEAR(odom.twist().twist().linear().x(), 0.5, 1e-9);

  const auto battery = ToBatteryState(sim->battery(0), sim->time_ns(), "robot1");
  EXPECT_LT(battery.percentage(), 1.0f);
  EXPECT_LT(battery.current(), 0.0f);
  EXPECT_TRUE(battery.present());

  const auto matrix =
      ToSignalMatrix({"robot1", "station"}, {0, -60, -61, 0}, {1, 1, 1, 1}, -93, sim->time_ns());
  EXPECT_EQ(matrix.node_ids().size(), 2u);
  EXPECT_EQ(matrix.signal_dbm()[1], -60.0f);
  EXPECT_EQ(matrix.link_cutoff_dbm(), -93.0f);

  const auto truth = ToGroundTruth(*sim, sim->time_ns());
  ASSERT_EQ(truth.robots().size(), 1u);
  EXPECT_EQ(truth.robots()[0].robot_id(), "robot1");
  EXPECT_NEAR(truth.robots()[0].pose().position().x(), sim->truth(0).pose.x_m, 1e-12);
  ASSERT_EQ(truth.victims().size(), 1u);
  EXPECT_EQ(truth.victims()[0].posture(),
            saviour_msgs::msg::VictimTruth_Constants::POSTURE_STANDING);
  EXPECT_EQ(truth.header().frame_id(), "world");
}

TEST(ConversionTest, NonFiniteTwistStopsTheRobot) {
  geometry_msgs::msg::Twist twist;
  twist.linear().x(NAN);
  twist.angular().z(1.0);
  const VelocityCommand c = FromTwist(twist);
  EXPECT_EQ(c.linear_mps, 0.0);
  EXPECT_EQ(c.angular_radps, 0.0);
}

}  // namespace
}  // namespace saviour::simulator
