#include "saviour/victim_detection/localisation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::victims {
namespace {

const CameraModel kCamera = CameraModel::FromHorizontalFov(320, 240, M_PI / 3, 0.8, 0.2);

// The head-and-shoulders box the simulator's camera draws for a sitting (0.6 m wide, 1.15 m
// high) or standing (0.55 m, 1.7 m) victim at (x, y) in the robot frame.
VictimHypothesis UprightAt(double x, double y, bool standing = false) {
  const double z = x - kCamera.mount_forward_m;
  const double width = standing ? 0.55 : 0.6, height = standing ? 1.7 : 1.15;
  const double u = kCamera.cx - kCamera.fx * y / z, half = kCamera.fx * width / 2 / z;
  const double top = kCamera.cy - kCamera.fy * (height - kCamera.height_m) / z;
  VictimHypothesis h;
  h.pose = BodyPose::kUpright;
  h.anchor_box = {u - half + 0.5, top + 0.5, 2 * half, 1.6 * half};  // pixel-edge coordinates
  return h;
}

TEST(LocalisationTest, IntrinsicsOfTheSimulatorCamera) {
  EXPECT_NEAR(kCamera.fx, 160 / std::tan(M_PI / 6), 1e-9);
  EXPECT_NEAR(kCamera.cx, 159.5, 1e-12);
  EXPECT_NEAR(ColumnBearing(kCamera, kCamera.cx), 0, 1e-12);
  // The left edge of the image (column -0.5) is half the field of view to the left.
  EXPECT_NEAR(ColumnBearing(kCamera, -0.5), M_PI / 6, 1e-9);
  EXPECT_NEAR(ColumnBearing(kCamera, 319.5), -M_PI / 6, 1e-9);
}

TEST(LocalisationTest, DepthFromWidthAndFromTheFloorRow) {
  EXPECT_NEAR(DepthFromWidth(kCamera, kCamera.fx * 0.5 / 2.0, 0.5), 2.0, 1e-12);
  // The floor 2 m ahead is seen 0.8 m below the axis: fy * 0.8 / 2 rows below the centre.
  auto d = DepthFromFloorRow(kCamera, kCamera.cy + kCamera.fy * 0.4);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 2.0, 1e-12);
  EXPECT_FALSE(DepthFromFloorRow(kCamera, kCamera.cy).has_value());  // horizon
  EXPECT_FALSE(DepthFromFloorRow(kCamera, 10).has_value());          // above it
}

TEST(LocalisationTest, AnUprightVictimIsPlacedWhereItWasDrawn) {
  for (auto [x, y, standing] : {std::tuple{2.0, 0.0, false},
                                {3.0, 1.0, true},
                                {4.2, -1.5, false},
                                {1.5, 0.2, false},
                                {3.5, 0.4, true}}) {
    auto fix = Localise(kCamera, UprightAt(x, y, standing), {}, nullptr, {});
    ASSERT_TRUE(fix.ok()) << fix.status().message();
    EXPECT_NEAR(fix.value().map.x, x, 1e-6);
    EXPECT_NEAR(fix.value().map.y, y, 1e-6);
    EXPECT_NEAR(fix.value().bearing_rad, std::atan2(y, x - 0.2), 1e-6);
  }
}

// The trained detector's box has its window's shape: around a standing figure's head and
// shoulders (taller than that shape) it comes out too wide, and its top row tells the depth.
// With the head above the image only the width is left.
TEST(LocalisationTest, AnUprightDepthComesFromTheHeadUnlessTheHeadIsCut) {
  VictimHypothesis wide = UprightAt(3.5, 0.2, /*standing=*/true);
  const double centre = wide.anchor_box.x + wide.anchor_box.width / 2;
  wide.anchor_box.width *= 1.12;
  wide.anchor_box.x = centre - wide.anchor_box.width / 2;
  auto fix = Localise(kCamera, wide, {}, nullptr, {});
  ASSERT_TRUE(fix.ok()) << fix.status().message();
  EXPECT_NEAR(fix.value().depth_m, 3.3, 1e-6);
  EXPECT_NEAR(fix.value().robot.y, 0.2, 0.02);

  // Anchored on a stock face cascade, the box is scaled from the face's width and its top is
  // no measure of the head: the width counts.
  VictimHypothesis face = wide;
  face.parts.push_back({PartKind::kFrontalFace, cv::Rect(150, 60, 20, 20), 1.0});
  fix = Localise(kCamera, face, {}, nullptr, {});
  ASSERT_TRUE(fix.ok()) << fix.status().message();
  EXPECT_NEAR(fix.value().depth_m, 3.3 / 1.12, 1e-6);

  VictimHypothesis cut = UprightAt(1.6, 0.1, /*standing=*/true);
  ASSERT_LT(cut.anchor_box.y, 0);  // the head is above the image
  cut.anchor_box.height += cut.anchor_box.y;
  cut.anchor_box.y = 0;
  fix = Localise(kCamera, cut, {}, nullptr, {});
  ASSERT_TRUE(fix.ok()) << fix.status().message();
  EXPECT_NEAR(fix.value().depth_m, 1.4, 1e-6);
}

TEST(LocalisationTest, TheRobotPoseTakesTheFixIntoTheMapFrame) {
  const Pose2D pose{10, 5, M_PI / 2};  // facing +y
  auto fix = Localise(kCamera, UprightAt(3, 1), pose, nullptr, {});
  ASSERT_TRUE(fix.ok());
  EXPECT_NEAR(fix.value().robot.x, 3, 1e-6);
  EXPECT_NEAR(fix.value().map.x, 10 - 1, 1e-6);  // robot-left is map -x
  EXPECT_NEAR(fix.value().map.y, 5 + 3, 1e-6);
  EXPECT_NEAR(fix.value().range_m, std::hypot(3, 1), 1e-6);
}

TEST(LocalisationTest, ALyingVictimIsPlacedByItsFloorContact) {
  // Lying 3 m ahead of the lens: 0.4 m high, its bottom on the floor.
  const double z = 3.0;
  VictimHypothesis h;
  h.pose = BodyPose::kLying;
  const double bottom = kCamera.cy + kCamera.fy * 0.8 / z,
               top = kCamera.cy - kCamera.fy * (0.4 - 0.8) / z;
  const double half = kCamera.fx * 1.7 / 2 / z;
  h.anchor_box = {kCamera.cx - half + 0.5, top + 0.5, 2 * half, bottom - top};
  auto fix = Localise(kCamera, h, {}, nullptr, {});
  ASSERT_TRUE(fix.ok());
  EXPECT_NEAR(fix.value().depth_m, z, 0.02);
  EXPECT_NEAR(fix.value().robot.y, 0, 1e-6);
  // A box fitted loosely (20 % too low, as the detector's often is) keeps its floor contact.
  h.anchor_box.y += 0.2 * h.anchor_box.height;
  h.anchor_box.height *= 0.8;
  fix = Localise(kCamera, h, {}, nullptr, {});
  ASSERT_TRUE(fix.ok());
  EXPECT_NEAR(fix.value().depth_m, z, 0.02);
}

// What the lying detector fires on in a building: a stripe on a wall, whose floor contact (if
// any) says one depth and its height another; and a near figure whose floor contact is below
// the image, where only its height counts.
TEST(LocalisationTest, ALyingFigureOffTheFloorIsRejectedAndOneCutByTheBottomIsKept) {
  VictimHypothesis h;
  h.pose = BodyPose::kLying;
  // 0.4 m high at 3 m by its height, but its bottom row is the floor at 6 m.
  const double height_px = kCamera.fy * 0.4 / 3.0, bottom = kCamera.cy + kCamera.fy * 0.8 / 6.0;
  h.anchor_box = {100, bottom - height_px, 120, height_px};
  auto fix = Localise(kCamera, h, {}, nullptr, {});
  ASSERT_FALSE(fix.ok());
  EXPECT_NE(fix.status().message().find("disagree"), std::string::npos);
  // Ending above the horizon: not on the floor at all.
  h.anchor_box = {100, kCamera.cy - 40, 120, 30};
  EXPECT_FALSE(Localise(kCamera, h, {}, nullptr, {}).ok());
  // 1.2 m ahead, 0.4 m high: its floor contact is below the image's bottom row.
  const double near_px = kCamera.fy * 0.4 / 1.2;
  h.anchor_box = {60, kCamera.height - near_px, 200, near_px};
  fix = Localise(kCamera, h, {}, nullptr, {});
  ASSERT_TRUE(fix.ok()) << fix.status().message();
  EXPECT_NEAR(fix.value().depth_m, 1.2, 0.01);
}

TEST(LocalisationTest, AnEstimateFarBehindTheWallTheLaserSeesIsRejected) {
  ScanView scan;
  scan.angle_min_rad = -M_PI / 2;
  scan.angle_increment_rad = M_PI / 180;
  scan.range_min_m = 0.1;
  scan.range_max_m = 20;
  scan.ranges_m.assign(181, 2.0f);  // a wall 2 m away everywhere
  // A (wrong) estimate at 4.2 m: more than the 1 m margin behind the wall.
  auto fix = Localise(kCamera, UprightAt(4.2, 0), {}, &scan, {});
  ASSERT_FALSE(fix.ok());
  EXPECT_NE(fix.status().message().find("behind the wall"), std::string::npos);
  // Within the margin (a low obstacle the laser hits in front of the victim): kept.
  auto near = Localise(kCamera, UprightAt(2.6, 0), {}, &scan, {});
  ASSERT_TRUE(near.ok());
  EXPECT_NEAR(near.value().range_m, 2.6, 1e-6);
}

TEST(LocalisationTest, LaserRangeSkipsInvalidBeamsAndBearingsOutsideTheScan) {
  ScanView scan;
  scan.angle_min_rad = -0.1;
  scan.angle_increment_rad = 0.1;
  scan.range_min_m = 0.1;
  scan.range_max_m = 10;
  scan.ranges_m = {5, NAN, 3};
  EXPECT_NEAR(*LaserRangeAlong(scan, 0.0), 3, 1e-6);
  EXPECT_FALSE(LaserRangeAlong(scan, 1.0).has_value());
  scan.ranges_m = {NAN, NAN, 0.0f};
  EXPECT_FALSE(LaserRangeAlong(scan, 0.0).has_value());
  EXPECT_FALSE(LaserRangeAlong(ScanView{}, 0.0).has_value());
}

TEST(LocalisationTest, DegenerateInputsAreErrors) {
  VictimHypothesis h;
  h.anchor_box = {10, 10, 0, 0};
  EXPECT_FALSE(Localise(kCamera, h, {}, nullptr, {}).ok());
  EXPECT_FALSE(Localise(CameraModel{}, UprightAt(2, 0), {}, nullptr, {}).ok());
  EXPECT_FALSE(Localise(kCamera, UprightAt(2, 0), {NAN, 0, 0}, nullptr, {}).ok());
  VictimHypothesis cut = UprightAt(1.5, 0.5);  // partly left of the image
  EXPECT_LT(cut.anchor_box.x, 0);
  EXPECT_FALSE(Localise(kCamera, cut, {}, nullptr, {}).ok());
  LocalisationOptions near;
  near.max_range_m = 1.0;
  EXPECT_FALSE(Localise(kCamera, UprightAt(3, 0), {}, nullptr, near).ok());
}

}  // namespace
}  // namespace saviour::victims
