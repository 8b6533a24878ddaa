#include "carmen_convert.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/typed_support.h"
#include "saviour/slam/carmen_reader.h"
#include "saviour/slam/segment_slam.h"

namespace saviour::bag {
namespace {

const std::string kLog = std::string(SAVIOUR_SLAM_TEST_DATA_DIR) + "/aces_first150.clf";

TEST(CarmenConvert, ScansAndPosesReadBackExactly) {
  const std::string out = ::testing::TempDir() + "/carmen_" + std::to_string(getpid()) + ".mcap";
  CarmenConvertOptions options;
  options.input = kLog;
  options.output = out;
  options.robot = "robot3";
  auto stats = ConvertCarmen(options);
  ASSERT_TRUE(stats.ok()) << stats.status().message();
  EXPECT_EQ(stats.value().scans, 150);

  std::vector<slam::CarmenScan> expected;
  std::ifstream in(kLog);
  slam::ReadCarmen(
      in, {}, [&](const slam::CarmenScan& s) { expected.push_back(s); }, nullptr);
  ASSERT_EQ(expected.size(), 150u);

  auto reader = McapReader::Open(out);
  ASSERT_TRUE(reader.ok());
  const Summary summary = reader.value()->ReadSummary(nullptr);
  ASSERT_TRUE(summary.present);
  ASSERT_EQ(summary.channels.size(), 2u);
  EXPECT_EQ(summary.channels[0].topic, "/robot3/scan");
  EXPECT_EQ(summary.channels[1].topic, "/robot3/odom");
  EXPECT_EQ(summary.channels[0].metadata.at("qos_profile"), "sensor_data");

  size_t scans = 0, odoms = 0;
  sensor_msgs::msg::LaserScan scan;
  nav_msgs::msg::Odometry odom;
  std::vector<Problem> problems;
  reader.value()->Scan(
      [&](const MessageView& m, const ScanResult&) {
        if (m.channel_id == 0) {
          const auto& e = expected.at(scans++);
          EXPECT_TRUE(
              dds::TypeSupportOf<sensor_msgs::msg::LaserScan>().deserialize(m.data, m.size, &scan));
          EXPECT_EQ(scan.ranges(), e.scan.ranges_m) << "scan " << scans;
          EXPECT_EQ(scan.angle_min(), static_cast<float>(e.scan.angle_min_rad));
          EXPECT_EQ(scan.angle_increment(), static_cast<float>(e.scan.angle_increment_rad));
          EXPECT_EQ(m.log_time_ns, CarmenTimeNs(e.time_s));
          const uint64_t stamp =
              static_cast<uint64_t>(scan.header().stamp().sec()) * 1000000000ull +
              scan.header().stamp().nanosec();
          EXPECT_EQ(stamp, CarmenTimeNs(e.time_s));
          EXPECT_NEAR(static_cast<double>(stamp) / 1e9, e.time_s, 1e-6);
          EXPECT_EQ(scan.header().frame_id(), "robot3/laser");
        } else {
          const auto& e = expected.at(odoms++);
          EXPECT_TRUE(
              dds::TypeSupportOf<nav_msgs::msg::Odometry>().deserialize(m.data, m.size, &odom));
          const auto& p = odom.pose().pose();
          EXPECT_EQ(p.position().x(), e.odometry_pose.x);
          EXPECT_EQ(p.position().y(), e.odometry_pose.y);
          const double theta = 2 * std::atan2(p.orientation().z(), p.orientation().w());
          EXPECT_NEAR(std::remainder(theta - e.odometry_pose.theta, 2 * M_PI), 0.0, 1e-12);
          EXPECT_EQ(m.log_time_ns, CarmenTimeNs(e.time_s));
        }
        return true;
      },
      [&](const Problem& p) { problems.push_back(p); });
  EXPECT_EQ(scans, 150u);
  EXPECT_EQ(odoms, 150u);
  EXPECT_TRUE(problems.empty());
  std::remove(out.c_str());
}

// What a SLAM node fed from the converted log gets: the scans and odometry back out of the
// MCAP, through the ROS messages' own field types (float32 angles), into the SLAM library.
// Its trajectory must match `saviour slam run --carmen` on the log itself (the same
// pipeline as slam_main.cc: every scan, then OptimizeAll).
TEST(CarmenConvert, SlamOnTheConvertedLogMatchesSlamOnTheLog) {
  const std::string out =
      ::testing::TempDir() + "/carmen_slam_" + std::to_string(getpid()) + ".mcap";
  CarmenConvertOptions options;
  options.input = kLog;
  options.output = out;
  ASSERT_TRUE(ConvertCarmen(options).ok());

  std::vector<slam::CarmenScan> from_log;
  std::ifstream in(kLog);
  slam::ReadCarmen(
      in, {}, [&](const slam::CarmenScan& s) { from_log.push_back(s); }, nullptr);

  std::vector<slam::CarmenScan> from_bag;
  sensor_msgs::msg::LaserScan scan;
  nav_msgs::msg::Odometry odom;
  McapReader::Open(out).value()->Scan(
      [&](const MessageView& m, const ScanResult&) {
        if (m.channel_id == 0) {
          EXPECT_TRUE(
              dds::TypeSupportOf<sensor_msgs::msg::LaserScan>().deserialize(m.data, m.size, &scan));
          slam::CarmenScan s;
          s.scan.angle_min_rad = scan.angle_min();
          s.scan.angle_increment_rad = scan.angle_increment();
          s.scan.max_range_m = scan.range_max();
          s.scan.ranges_m = scan.ranges();
          s.time_s = scan.header().stamp().sec() + scan.header().stamp().nanosec() * 1e-9;
          from_bag.push_back(s);
        } else {
          EXPECT_TRUE(
              dds::TypeSupportOf<nav_msgs::msg::Odometry>().deserialize(m.data, m.size, &odom));
          const auto& p = odom.pose().pose();
          from_bag.back().odometry_pose =
              slam::Pose2(p.position().x(), p.position().y(),
                          2 * std::atan2(p.orientation().z(), p.orientation().w()));
        }
        return true;
      },
      nullptr);
  ASSERT_EQ(from_bag.size(), from_log.size());

  auto run = [](const std::vector<slam::CarmenScan>& scans) {
    slam::SegmentSlam slam(slam::CreateSegmentSlamOptions());
    for (const auto& s : scans) slam.AddScan(s.scan, s.odometry_pose, s.time_s);
    slam.OptimizeAll();
    return slam.Trajectory();
  };
  const auto live = run(from_log);
  const auto replayed = run(from_bag);
  ASSERT_EQ(live.size(), replayed.size());
  double max_position_m = 0, max_angle_rad = 0, max_time_s = 0;
  for (size_t i = 0; i < live.size(); ++i) {
    max_position_m = std::max(max_position_m, std::hypot(live[i].pose.x - replayed[i].pose.x,
                                                         live[i].pose.y - replayed[i].pose.y));
    max_angle_rad =
        std::max(max_angle_rad,
                 std::abs(std::remainder(live[i].pose.theta - replayed[i].pose.theta, 2 * M_PI)));
    max_time_s = std::max(max_time_s, std::abs(live[i].time_s - replayed[i].time_s));
  }
  // The only differences the conversion may introduce: -90 deg and the beam spacing as
  // float32 (1e-8 rad), the time to the ns. SLAM must not turn them into anything visible.
  EXPECT_LT(max_position_m, 1e-4);
  EXPECT_LT(max_angle_rad, 1e-5);
  EXPECT_LT(max_time_s, 1e-6);
  std::cout << "SLAM on the converted log vs on the log: max position difference " << max_position_m
            << " m, max heading difference " << max_angle_rad << " rad over " << live.size()
            << " poses\n";
  std::remove(out.c_str());
}

TEST(CarmenConvert, MissingOrEmptyLogIsAnError) {
  const std::string dir = ::testing::TempDir() + "/carmen_bad_" + std::to_string(getpid());
  CarmenConvertOptions options;
  options.input = dir + ".missing.clf";
  options.output = dir + ".mcap";
  EXPECT_FALSE(ConvertCarmen(options).ok());
  {
    std::ofstream empty(dir + ".clf");
    empty << "# nothing but a comment\nFLASER 3 1.0 oops\n";
  }
  options.input = dir + ".clf";
  auto result = ConvertCarmen(options);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("no FLASER scan"), std::string::npos);
  std::remove((dir + ".clf").c_str());
  std::remove((dir + ".mcap").c_str());
}

}  // namespace
}  // namespace saviour::bag
