#include "carmen_convert.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/typed_support.h"
#include "saviour/slam/carmen_reader.h"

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
