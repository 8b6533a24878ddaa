#include "saviour/slam/line_extractor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "synthetic_world.h"

namespace saviour::slam {
namespace {

// True iff some segment lies on the wall a-b (both endpoints within tol of its line, direction
// within 1 degree) and covers at least `min_fraction` of it.
bool HasSegmentOn(const ExtractionResult& r, const Pose2& pose, const Eigen::Vector2d& a,
                  const Eigen::Vector2d& b, double tol, double min_fraction) {
  for (const Segment& s : r.segments) {
    const Segment w = TransformSegment(pose, s);
    const Eigen::Vector2d u = (b - a).normalized();
    const Eigen::Vector2d n(-u.y(), u.x());
    if (std::abs((w.start - a).dot(n)) > tol || std::abs((w.end - a).dot(n)) > tol) continue;
    if (std::abs(u.x() * w.direction().y() - u.y() * w.direction().x()) > std::sin(DegToRad(1.0))) {
      continue;
    }
    if (w.length() >= min_fraction * (b - a).norm()) return true;
  }
  return false;
}

TEST(LineExtractorTest, FindsTheFourWallsOfARoom) {
  std::mt19937 rng(42);
  const auto walls = testing::Room(-3, -2, 5, 4);
  const Pose2 pose(0.5, 0.3, DegToRad(45.0));  // sees the two far walls and parts of the others
  const LaserScan scan = testing::Cast(walls, pose, 361, 0.01, &rng);
  const ExtractionResult r = LineExtractor(CreateLineExtractorOptions()).Extract(scan);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(HasSegmentOn(r, pose, {5, -2}, {5, 4}, 0.03, 0.6));  // right wall, fully seen
  EXPECT_TRUE(HasSegmentOn(r, pose, {5, 4}, {-3, 4}, 0.03, 0.5));  // top wall
  for (const Segment& s : r.segments) {
    EXPECT_GE(s.num_points, 5);
    EXPECT_LT(s.rms_m, 0.02);
    EXPECT_NEAR(s.weight, s.length() / (s.rms_m + 0.01), 1e-9);
  }
  // Corners split walls: no segment bends round a corner (all are straight within noise).
  EXPECT_LE(r.segments.size(), 6u);
}

// Whichever way the beams turn, every segment has the sensor on its left: the face it saw.
TEST(LineExtractorTest, SegmentsFaceTheSensor) {
  std::mt19937 rng(7);
  const auto walls = testing::Room(-3, -2, 5, 4);
  LaserScan scan = testing::Cast(walls, Pose2(0.5, 0.3, 0.4), 361, 0.01, &rng);
  LaserScan reversed = scan;
  reversed.angle_min_rad =
      scan.angle_min_rad + scan.angle_increment_rad * (scan.ranges_m.size() - 1);
  reversed.angle_increment_rad = -scan.angle_increment_rad;
  std::reverse(reversed.ranges_m.begin(), reversed.ranges_m.end());
  for (const LaserScan& s : {scan, reversed}) {
    const ExtractionResult r = LineExtractor(CreateLineExtractorOptions()).Extract(s);
    ASSERT_TRUE(r.ok) << r.error;
    ASSERT_GE(r.segments.size(), 3u);
    for (const Segment& segment : r.segments) {
      EXPECT_GT(segment.normal().dot(-segment.start), 0.0);  // normal towards the origin
    }
  }
}

TEST(LineExtractorTest, EndpointsStopAtCorners) {
  const auto walls = testing::Room(0, 0, 4, 4);
  const Pose2 pose(2, 2, 0);
  std::mt19937 rng(1);
  const LaserScan scan = testing::Cast(walls, pose, 361, 0.0, &rng);
  const ExtractionResult r = LineExtractor(CreateLineExtractorOptions()).Extract(scan);
  ASSERT_TRUE(r.ok) << r.error;
  // The right wall x = 4 is seen from y = 0 to 4: segment from about (2,-2) to (2,2) robot frame.
  bool found = false;
  for (const Segment& s : r.segments) {
    if (std::abs(s.start.x() - 2.0) < 0.01 && std::abs(s.end.x() - 2.0) < 0.01) {
      found = true;
      EXPECT_NEAR(std::min(s.start.y(), s.end.y()), -2.0, 0.08);
      EXPECT_NEAR(std::max(s.start.y(), s.end.y()), 2.0, 0.08);
    }
  }
  EXPECT_TRUE(found);
}

TEST(LineExtractorTest, SkipsInvalidBeams) {
  const auto walls = testing::Room(-5, -5, 5, 5);
  std::mt19937 rng(3);
  LaserScan scan = testing::Cast(walls, Pose2(), 181, 0.005, &rng);
  // Sprinkle NaN, zero, negative and max-range beams: every 10th beam.
  for (size_t i = 0; i < scan.ranges_m.size(); i += 10) {
    const float bad[] = {std::numeric_limits<float>::quiet_NaN(), 0.0f, -1.0f, 50.0f};
    scan.ranges_m[i] = bad[(i / 10) % 4];
  }
  const ExtractionResult r = LineExtractor(CreateLineExtractorOptions()).Extract(scan);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.valid_beams, 181 - 19);
  EXPECT_TRUE(HasSegmentOn(r, Pose2(), {5, -5}, {5, 5}, 0.03, 0.8));
  for (const Eigen::Vector2d& p : r.points) EXPECT_TRUE(std::isfinite(p.x()) && p.norm() > 0.1);
}

TEST(LineExtractorTest, RejectsDegenerateScans) {
  const LineExtractor extractor(CreateLineExtractorOptions());
  LaserScan empty;
  ExtractionResult r = extractor.Extract(empty);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("too few valid beams"), std::string::npos);

  LaserScan no_return;
  no_return.ranges_m.assign(181, 50.0f);
  r = extractor.Extract(no_return);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("too few valid beams"), std::string::npos);

  // Scattered points (no three collinear neighbours): valid beams but no segment.
  LaserScan clutter;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> range(1.0f, 20.0f);
  for (int i = 0; i < 181; ++i) clutter.ranges_m.push_back(range(rng));
  r = extractor.Extract(clutter);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("too few segments"), std::string::npos);
}

// Short wall pieces (4 beams each, gaps between): only the clutter pass finds them.
TEST(LineExtractorTest, ClutteredScanIsSegmentedWithShorterRuns) {
  LaserScan scan;
  for (int i = 0; i < 181; ++i) {
    const int group = i / 7;
    if (i % 7 >= 4) {
      scan.ranges_m.push_back(50.0f);  // no return between the pieces
      continue;
    }
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    const double phi = scan.angle_min_rad + (group * 7 + 1.5) * scan.angle_increment_rad;
    const double d = group % 2 == 0 ? 6.0 : 8.0;  // alternate so pieces never join
    scan.ranges_m.push_back(static_cast<float>(d / std::cos(a - phi)));
  }
  LineExtractorOptions o = CreateLineExtractorOptions();
  o.clutter_min_points = 0;
  EXPECT_FALSE(LineExtractor(o).Extract(scan).ok);
  o.clutter_min_points = 4;
  const ExtractionResult r = LineExtractor(o).Extract(scan);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_GE(r.segments.size(), 20u);
  for (const Segment& s : r.segments) EXPECT_EQ(s.num_points, 4);
}

TEST(LineExtractorTest, FitLineIsTotalLeastSquares) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 20; ++i) pts.emplace_back(i * 0.1, 1.0 + i * 0.1 + (i % 2 ? 0.01 : -0.01));
  Eigen::Vector2d c, d;
  const double rms = FitLine(pts, 0, pts.size(), &c, &d);
  EXPECT_NEAR(std::abs(d.x()), std::sqrt(0.5), 1e-3);
  EXPECT_NEAR(std::abs(d.y()), std::sqrt(0.5), 1e-3);
  EXPECT_NEAR(rms, 0.01 / std::sqrt(2.0), 1e-3);
}

}  // namespace
}  // namespace saviour::slam
