#include "saviour/slam/carmen_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "saviour/slam/trajectory_metrics.h"

namespace saviour::slam {
namespace {

std::string Flaser(int n, double range, const std::string& tail) {
  std::ostringstream s;
  s << "FLASER " << n;
  for (int i = 0; i < n; ++i) s << " " << range;
  s << " " << tail;
  return s.str();
}

struct Collected {
  std::vector<CarmenScan> scans;
  std::vector<std::pair<int, std::string>> problems;
  CarmenReadStats stats;
};

Collected Read(const std::string& text) {
  Collected c;
  std::istringstream in(text);
  c.stats = ReadCarmen(
      in, CarmenReadOptions(), [&](const CarmenScan& s) { c.scans.push_back(s); },
      [&](int line, const std::string& msg) { c.problems.emplace_back(line, msg); });
  return c;
}

TEST(CarmenReaderTest, ParsesFlaserFields) {
  const Collected c =
      Read("# comment\n" + Flaser(180, 2.5, "1 2 0.5 3 4 -0.25 1000.2 bench 1000.2") + "\n");
  ASSERT_EQ(c.scans.size(), 1u);
  EXPECT_TRUE(c.problems.empty());
  const CarmenScan& s = c.scans[0];
  EXPECT_EQ(s.scan.ranges_m.size(), 180u);
  EXPECT_FLOAT_EQ(s.scan.ranges_m[17], 2.5f);
  EXPECT_NEAR(s.scan.angle_min_rad, -kPi / 2, 1e-12);
  EXPECT_NEAR(RadToDeg(s.scan.angle_increment_rad), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.laser_pose.x, 1.0);
  EXPECT_DOUBLE_EQ(s.odometry_pose.x, 3.0);
  EXPECT_DOUBLE_EQ(s.odometry_pose.theta, -0.25);
  EXPECT_DOUBLE_EQ(s.time_s, 1000.2);
  EXPECT_EQ(s.line_number, 2);
  EXPECT_EQ(c.stats.ignored, 1);
}

TEST(CarmenReaderTest, AngularResolutionFollowsBeamCount) {
  for (const auto& [n, res] :
       {std::pair{181, 1.0}, std::pair{360, 0.5}, std::pair{361, 0.5}, std::pair{91, 2.0}}) {
    const Collected c = Read(Flaser(n, 1.0, "0 0 0 0 0 0 1 h 1") + "\n");
    ASSERT_EQ(c.scans.size(), 1u) << n;
    EXPECT_NEAR(RadToDeg(c.scans[0].scan.angle_increment_rad), res, 1e-12) << n;
  }
}

TEST(CarmenReaderTest, MalformedLinesAreReportedWithLineNumberAndSkipped) {
  const std::string good = Flaser(180, 2.0, "0 0 0 0 0 0 1000.0 bench 1000.0");
  std::string truncated = good.substr(0, good.size() / 2);
  std::string bad_number = good;
  bad_number.replace(bad_number.find(" 2 "), 3, " x2 ");
  const std::string text = good + "\n" +                                   // 1
                           truncated + "\n" +                              // 2: truncated
                           "FLASER\n" +                                    // 3: no count
                           "FLASER -5 1 2\n" +                             // 4: bad count
                           bad_number + "\n" +                             // 5: bad range
                           Flaser(3, 1.0, "0 0 nan 0 0 0 1 h 1") + "\n" +  // 6: bad pose
                           "ODOM 1 2 3 0 0 0 1 h 1\n" +  // 7: other message, ignored
                           "\n" +                        // 8: blank
                           good;                         // 9, no trailing newline
  const Collected c = Read(text);
  EXPECT_EQ(c.scans.size(), 2u);
  ASSERT_EQ(c.problems.size(), 5u);
  EXPECT_EQ(c.problems[0].first, 2);
  EXPECT_NE(c.problems[0].second.find("truncated"), std::string::npos);
  EXPECT_EQ(c.problems[1].first, 3);
  EXPECT_EQ(c.problems[2].first, 4);
  EXPECT_EQ(c.problems[3].first, 5);
  EXPECT_NE(c.problems[3].second.find("bad range"), std::string::npos);
  EXPECT_EQ(c.problems[4].first, 6);
  EXPECT_EQ(c.stats.skipped, 5);
  EXPECT_EQ(c.stats.ignored, 2);
  EXPECT_EQ(c.scans[1].line_number, 9);
}

TEST(CarmenReaderTest, BinaryGarbageDoesNotCrash) {
  std::string junk;
  for (int i = 0; i < 2000; ++i) junk.push_back(static_cast<char>((i * 7919) % 256));
  const Collected c = Read("FLASER 4 " + junk + "\n" + junk);
  EXPECT_TRUE(c.scans.empty());
}

TEST(TumWriterTest, RoundTripsThroughParser) {
  std::ostringstream out;
  WriteTumLine(out, 1000.2, Pose2(1.5, -2.25, DegToRad(135.0)));
  WriteTumLine(out, 1000.4, Pose2(0, 0, DegToRad(-170.0)));
  const auto poses = ParseTum(out.str());
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses[0].time_s, 1000.2, 1e-9);
  EXPECT_NEAR(poses[0].pose.x, 1.5, 1e-6);
  EXPECT_NEAR(poses[0].pose.y, -2.25, 1e-6);
  EXPECT_NEAR(RadToDeg(poses[0].pose.theta), 135.0, 1e-6);
  EXPECT_NEAR(RadToDeg(NormalizeAngle(poses[1].pose.theta)), -170.0, 1e-6);
  EXPECT_NE(out.str().find(" 0 0 0 "), std::string::npos);  // z, qx, qy
}

}  // namespace
}  // namespace saviour::slam
