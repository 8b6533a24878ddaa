#include "conversion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::slam {
namespace {

sensor_msgs::msg::LaserScan Scan(size_t beams, float range) {
  sensor_msgs::msg::LaserScan msg;
  msg.header().stamp(StampFromNs(2'500'000'000));
  msg.angle_min(static_cast<float>(-kPi / 2));
  msg.angle_increment(static_cast<float>(kPi / (beams - 1)));
  msg.angle_max(static_cast<float>(-kPi / 2 + (beams - 1) * (kPi / (beams - 1))));
  msg.range_min(0.1f);
  msg.range_max(20.0f);
  msg.ranges().assign(beams, range);
  return msg;
}

Segment Seg(double x0, double y0, double x1, double y1) {
  Segment s;
  s.start = {x0, y0};
  s.end = {x1, y1};
  s.rms_m = 0.01;
  s.num_points = 12;
  s.weight = s.length() / 0.02;
  return s;
}

TEST(SlamConversionTest, AGoodScanConvertsBeamForBeam) {
  sensor_msgs::msg::LaserScan msg = Scan(181, 3.0f);
  msg.ranges()[5] = 0.05f;  // below range_min: no return
  msg.ranges()[6] = INFINITY;
  msg.ranges()[7] = NAN;  // one NaN is tolerated, as no return
  LaserScan scan;
  std::string detail;
  ASSERT_EQ(FromLaserScan(msg, {}, &scan, &detail), ScanProblem::kNone) << detail;
  ASSERT_EQ(scan.ranges_m.size(), 181u);
  EXPECT_NEAR(scan.angle_min_rad, -kPi / 2, 1e-6);
  EXPECT_NEAR(scan.angle_increment_rad, kPi / 180, 1e-6);
  EXPECT_EQ(scan.max_range_m, 20.0);
  EXPECT_EQ(scan.ranges_m[0], 3.0f);
  EXPECT_TRUE(std::isnan(scan.ranges_m[5]));
  EXPECT_TRUE(std::isnan(scan.ranges_m[6]));
  EXPECT_TRUE(std::isnan(scan.ranges_m[7]));
}

TEST(SlamConversionTest, BadScansAreNamed) {
  LaserScan scan;
  std::string detail;
  ScanCheckOptions expect181;
  expect181.expected_beams = 181;

  sensor_msgs::msg::LaserScan nan = Scan(181, 3.0f);
  for (int i = 0; i < 40; ++i) nan.ranges()[i] = NAN;
  EXPECT_EQ(FromLaserScan(nan, {}, &scan, &detail), ScanProblem::kTooManyNan);
  EXPECT_NE(detail.find("40 of 181"), std::string::npos) << detail;

  EXPECT_EQ(FromLaserScan(Scan(181, 20.0f), {}, &scan, &detail), ScanProblem::kNoReturns);
  EXPECT_EQ(FromLaserScan(Scan(181, INFINITY), {}, &scan, &detail), ScanProblem::kNoReturns);

  sensor_msgs::msg::LaserScan short_scan = Scan(181, 3.0f);
  short_scan.ranges().resize(90);  // angles say 181
  EXPECT_EQ(FromLaserScan(short_scan, {}, &scan, &detail), ScanProblem::kWrongBeamCount);
  EXPECT_NE(detail.find("90 ranges"), std::string::npos) << detail;
  // Self-consistent, but not the beam count this robot's laser has.
  EXPECT_EQ(FromLaserScan(Scan(361, 3.0f), expect181, &scan, &detail),
            ScanProblem::kWrongBeamCount);
  EXPECT_EQ(FromLaserScan(Scan(361, 3.0f), {}, &scan, &detail), ScanProblem::kNone);

  sensor_msgs::msg::LaserScan geometry = Scan(181, 3.0f);
  geometry.angle_increment(0.0f);
  EXPECT_EQ(FromLaserScan(geometry, {}, &scan, &detail), ScanProblem::kBadGeometry);
  geometry = Scan(181, 3.0f);
  geometry.range_max(NAN);
  EXPECT_EQ(FromLaserScan(geometry, {}, &scan, &detail), ScanProblem::kBadGeometry);
  geometry = Scan(181, 3.0f);
  geometry.angle_min(NAN);
  EXPECT_EQ(FromLaserScan(geometry, {}, &scan, &detail), ScanProblem::kBadGeometry);
  EXPECT_EQ(FromLaserScan(sensor_msgs::msg::LaserScan(), {}, &scan, &detail),
            ScanProblem::kBadGeometry);
  EXPECT_STREQ(ScanProblemName(ScanProblem::kTooManyNan), "nan");
}

TEST(SlamConversionTest, OdometryPoseAndItsFailures) {
  nav_msgs::msg::Odometry msg;
  msg.pose().pose().position().x(1.5);
  msg.pose().pose().position().y(-2.0);
  msg.pose().pose().orientation(QuaternionFromYaw(0.7));
  Pose2 pose;
  std::string detail;
  ASSERT_TRUE(FromOdometry(msg, &pose, &detail));
  EXPECT_EQ(pose.x, 1.5);
  EXPECT_EQ(pose.y, -2.0);
  EXPECT_NEAR(pose.theta, 0.7, 1e-12);
  msg.pose().pose().position().x(NAN);
  EXPECT_FALSE(FromOdometry(msg, &pose, &detail));
  msg.pose().pose().position().x(0.0);
  msg.pose().pose().orientation().w(0.0);
  msg.pose().pose().orientation().z(0.0);
  EXPECT_FALSE(FromOdometry(msg, &pose, &detail));
}

TEST(SlamConversionTest, PoseAndMapOdometryAreInTheMapFrame) {
  const Pose2 p(3.0, 4.0, 1.0);
  const auto stamped = ToPoseStamped(p, 7'100'000'000);
  EXPECT_EQ(stamped.header().frame_id(), "map");
  EXPECT_EQ(stamped.header().stamp().sec(), 7);
  EXPECT_EQ(stamped.header().stamp().nanosec(), 100'000'000u);
  EXPECT_EQ(stamped.pose().position().x(), 3.0);
  double yaw = 0.0;
  ASSERT_TRUE(YawFromQuaternion(stamped.pose().orientation(), &yaw));
  EXPECT_NEAR(yaw, 1.0, 1e-12);

  geometry_msgs::msg::Twist twist;
  twist.linear().x(0.4);
  twist.angular().z(-0.2);
  const auto odom = ToMapOdometry(p, 7'100'000'000, "robot2", twist);
  EXPECT_EQ(odom.header().frame_id(), "map");
  EXPECT_EQ(odom.child_frame_id(), "robot2/base_link");
  EXPECT_EQ(odom.pose().pose().position().y(), 4.0);
  EXPECT_EQ(odom.twist().twist().linear().x(), 0.4);
  EXPECT_EQ(odom.twist().twist().angular().z(), -0.2);
  EXPECT_GT(odom.pose().covariance()[0], 0.0);
}

TEST(SlamConversionTest, MapSegmentsAndTheSegmentMapCarryEndpointsAndFitStatistics) {
  const auto msg =
      ToMapSegment("robot1", 42, 1'000'000'000, Pose2(1, 2, 0), {Seg(0, 0, 2, 0), Seg(2, 0, 2, 3)});
  EXPECT_EQ(msg.robot_id(), "robot1");
  EXPECT_EQ(msg.sequence_number(), 42u);
  EXPECT_EQ(msg.header().frame_id(), "map");
  EXPECT_EQ(msg.robot_pose().position().y(), 2.0);
  ASSERT_EQ(msg.segments().size(), 2u);
  EXPECT_EQ(msg.segments()[1].start().x(), 2.0);
  EXPECT_EQ(msg.segments()[1].end().y(), 3.0);
  EXPECT_EQ(msg.segments()[1].end().z(), 0.0);
  EXPECT_FLOAT_EQ(msg.segments()[0].rms_residual(), 0.01f);
  EXPECT_EQ(msg.segments()[0].point_count(), 12u);
  EXPECT_FLOAT_EQ(msg.segments()[0].weight(), 100.0f);

  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 2, 0), 0);
  map.Insert(Seg(1.9, 0.0, 4, 0.0), 1);  // fuses: one alive segment 0..4
  map.Insert(Seg(5, 5, 5, 8), 1);
  const auto full = ToSegmentMap("robot1", 7, 2'000'000'000, map);
  EXPECT_EQ(full.last_sequence_number(), 7u);
  EXPECT_EQ(full.header().frame_id(), "map");
  ASSERT_EQ(full.segments().size(), 2u);  // dead (fused) segments are left out
}

TEST(SlamConversionTest, PathIsThinnedButKeepsTheLastPose) {
  std::vector<TrajectoryPoint> trajectory;
  for (int i = 0; i <= 100; ++i) {
    TrajectoryPoint p;
    p.time_s = 0.1 * i;
    p.pose = Pose2(0.01 * i, 0.0, 0.0);  // 1 cm steps, 1 m in all
    trajectory.push_back(p);
  }
  trajectory.back().pose.x = 1.005;
  const auto path = ToPath(trajectory, 10'000'000'000, 0.095);
  EXPECT_EQ(path.header().frame_id(), "map");
  ASSERT_EQ(path.poses().size(), 11u);  // 0, 0.1, ..., 0.9 and the last
  EXPECT_EQ(path.poses().back().pose().position().x(), 1.005);
  EXPECT_EQ(path.poses().back().header().stamp().sec(), 10);
  EXPECT_EQ(ToPath({}, 0, 0.1).poses().size(), 0u);
}

TEST(SlamConversionTest, MarkersShowSegmentsPoseAndTrajectory) {
  SegmentMap map(CreateSegmentMapOptions());
  map.Insert(Seg(0, 0, 2, 0), 0);
  map.Insert(Seg(5, 5, 5, 8), 0);
  std::vector<TrajectoryPoint> trajectory(2);
  trajectory[1].pose = Pose2(1, 0, 0);
  const auto path = ToPath(trajectory, 0, 0.1);
  const auto markers = ToMarkers("robot1", 0, map, Pose2(1, 0, 0), path);
  ASSERT_EQ(markers.markers().size(), 3u);
  const auto& segments = markers.markers()[0];
  EXPECT_EQ(segments.ns(), "robot1/segments");
  EXPECT_EQ(segments.type(), visualization_msgs::msg::Marker_Constants::LINE_LIST);
  EXPECT_EQ(segments.points().size(), 4u);
  EXPECT_EQ(segments.header().frame_id(), "map");
  EXPECT_GT(segments.color().a(), 0.0f);
  EXPECT_EQ(markers.markers()[1].type(), visualization_msgs::msg::Marker_Constants::ARROW);
  EXPECT_EQ(markers.markers()[1].pose().position().x(), 1.0);
  EXPECT_EQ(markers.markers()[2].points().size(), 2u);
}

}  // namespace
}  // namespace saviour::slam
