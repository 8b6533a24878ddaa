#include "saviour/comstation/map_alignment.h"

#include <gtest/gtest.h>

#include <random>

namespace saviour::comstation {
namespace {

// An L-shaped building with rooms of different sizes, so no symmetry gives a second answer.
std::vector<Segment> Building() {
  auto s = [](double x0, double y0, double x1, double y1) {
    return Segment{Vec2(x0, y0), Vec2(x1, y1), 1.0};
  };
  return {s(0, 0, 14, 0),  s(14, 0, 14, 6), s(14, 6, 8, 6),  s(8, 6, 8, 11),       s(8, 11, 0, 11),
          s(0, 11, 0, 0),  s(5, 0, 5, 2.5), s(5, 3.5, 5, 6), s(0, 6, 3.5, 6),      s(4.5, 6, 8, 6),
          s(10, 0, 10, 2), s(10, 3, 10, 6), s(2, 8, 3, 8),   s(11.5, 1, 12.5, 1.6)};
}

TEST(MapAlignmentTest, RecoversAKnownOffset) {
  const std::vector<Segment> reference = Building();
  // robot2 started at an unknown pose: its map is the building seen in its own frame, i.e.
  // moved by the inverse of the true map_from_robot, cut into pieces and a little noisy.
  const Rigid2 truth{Vec2(3.2, -1.5), 0.6};
  const Rigid2 robot_from_map = truth.Inverse();
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Segment> robot;
  for (const Segment& s : reference) {
    // Only part of each wall (the robot saw some of it), in 2 pieces.
    const Vec2 a = s.start + 0.1 * (s.end - s.start), m = s.start + 0.5 * (s.end - s.start),
               b = s.start + 0.85 * (s.end - s.start);
    for (auto [p, q] : {std::pair{a, m}, std::pair{m, b}}) {
      robot.push_back(Segment{robot_from_map * p + Vec2(noise(rng), noise(rng)),
                              robot_from_map * q + Vec2(noise(rng), noise(rng)), 1.0});
    }
  }
  auto result = AlignSegments(robot, reference);
  ASSERT_TRUE(result.ok()) << result.status().message();
  const Rigid2& found = result.value().reference_from_robot;
  EXPECT_NEAR(found.translation.x(), truth.translation.x(), 0.08);
  EXPECT_NEAR(found.translation.y(), truth.translation.y(), 0.08);
  EXPECT_NEAR(WrapAngle(found.yaw_rad - truth.yaw_rad), 0.0, 0.02);
  EXPECT_GT(result.value().inlier_fraction, 0.8);
}

TEST(MapAlignmentTest, RecoversAnOffsetWithAHalfTurn) {
  const std::vector<Segment> reference = Building();
  const Rigid2 truth{Vec2(-4.0, 7.5), 2.9};
  std::vector<Segment> robot;
  for (const Segment& s : reference) {
    robot.push_back({truth.Inverse() * s.start, truth.Inverse() * s.end, 1.0});
  }
  auto result = AlignSegments(robot, reference);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_NEAR((result.value().reference_from_robot.translation - truth.translation).norm(), 0.0,
              0.08);
  EXPECT_NEAR(WrapAngle(result.value().reference_from_robot.yaw_rad - truth.yaw_rad), 0.0, 0.02);
}

TEST(MapAlignmentTest, RefusesAMapThatFitsTurnedAsWell) {
  // A robot that has seen only one corner of a square room: it fits each of the four corners.
  auto s = [](double x0, double y0, double x1, double y1) {
    return Segment{Vec2(x0, y0), Vec2(x1, y1), 1.0};
  };
  const std::vector<Segment> room = {s(0, 0, 8, 0), s(8, 0, 8, 8), s(8, 8, 0, 8), s(0, 8, 0, 0)};
  const std::vector<Segment> corner = {s(1, 1, 5, 1), s(1, 1, 1, 5)};
  auto result = AlignSegments(corner, room);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.status().message().find("ambiguous"), std::string::npos)
      << result.status().message();
}

TEST(MapAlignmentTest, RefusesTooLittleMapAndUnrelatedMaps) {
  auto tiny = AlignSegments({Segment{Vec2(0, 0), Vec2(1, 0), 1.0}}, Building());
  EXPECT_FALSE(tiny.ok());
  // A map of a different place (a zig-zag) does not fit the building anywhere well.
  std::vector<Segment> other;
  for (int i = 0; i < 8; ++i) {
    other.push_back({Vec2(i * 1.3, (i % 2) * 1.7), Vec2((i + 1) * 1.3, ((i + 1) % 2) * 1.7), 1.0});
  }
  auto unrelated = AlignSegments(other, Building());
  EXPECT_FALSE(unrelated.ok());
  auto nan = AlignSegments({Segment{Vec2(0, 0), Vec2(NAN, 0), 1.0}}, Building());
  EXPECT_FALSE(nan.ok());
}

}  // namespace
}  // namespace saviour::comstation
