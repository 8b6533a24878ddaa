#include "saviour/simulator/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::simulator {
namespace {

// Renders `world` from the origin looking along +x.
RgbImage View(const World& world) {
  const SegmentIndex index(world.segments);
  const Camera camera(CameraOptions{}, {});
  RgbImage image;
  camera.Render(world, index, {0, 0, 0}, &image);
  return image;
}

const uint8_t* Pixel(const RgbImage& image, int u, int v) {
  return &image.rgb[(static_cast<size_t>(v) * image.width + u) * 3];
}

bool SamePixel(const RgbImage& a, const RgbImage& b, int u, int v) {
  return std::equal(Pixel(a, u, v), Pixel(a, u, v) + 3, Pixel(b, u, v));
}

int Brightness(const RgbImage& image, int u, int v) {
  const uint8_t* p = Pixel(image, u, v);
  return p[0] + p[1] + p[2];
}

TEST(CameraTest, EmptyWorldShowsCeilingAboveAndFloorBelowTheHorizon) {
  const RgbImage image = View(World{});
  ASSERT_EQ(image.width, 320);
  ASSERT_EQ(image.height, 240);
  ASSERT_EQ(image.rgb.size(), 320u * 240 * 3);
  // Right at the horizon the floor is beyond max range: black. Near the bottom: lit floor.
  EXPECT_EQ(Brightness(image, 160, 120), 0);
  EXPECT_GT(Brightness(image, 160, 239), 200);
  EXPECT_GT(Brightness(image, 160, 0), 200);  // ceiling
}

TEST(CameraTest, WallAheadCoversTheRowsGeometrySays) {
  World empty, walled;
  walled.segments = {{{{2.2, -5}, {2.2, 5}}}};  // 2 m in front of the lens (mounted 0.2 m ahead)
  const RgbImage a = View(empty), b = View(walled);
  // fx = 160 / tan(30 deg) = 277.1; the wall's foot is at row 119.5 + 277.1 * 0.8 / 2 = 230.3.
  for (int v = 0; v <= 229; ++v) {
    EXPECT_FALSE(SamePixel(a, b, 160, v)) << v;
  }
  for (int v = 232; v < 240; ++v) {
    EXPECT_TRUE(SamePixel(a, b, 160, v)) << v;
  }
}

TEST(CameraTest, FartherWallsAreDarker) {
  World near_world, far_world;
  near_world.segments = {{{{1.2, -5}, {1.2, 5}}}};
  far_world.segments = {{{{8.2, -50}, {8.2, 50}}}};
  EXPECT_GT(Brightness(View(near_world), 160, 110), Brightness(View(far_world), 160, 110) + 60);
}

TEST(CameraTest, VictimsAreDrawnAndHiddenByWhatIsInFront) {
  World base;
  base.victims = {{"v1", {3.2, 0}, M_PI, Posture::kStanding, 0}};  // facing the camera
  World none;
  const RgbImage with_victim = View(base), without = View(none);
  // Head: 1.4 m high at z = 3 m -> row 119.5 - 277.1 * 0.6 / 3 = 64.
  EXPECT_FALSE(SamePixel(with_victim, without, 160, 64));

  // A 0.75 m obstacle at 1.5 m hides the legs but not the head.
  World occluded = base, obstacle_only;
  occluded.segments = obstacle_only.segments = {{{{1.7, -1}, {1.7, 1}}, SurfaceKind::kObstacle}};
  const RgbImage a = View(occluded), b = View(obstacle_only);
  EXPECT_FALSE(SamePixel(a, b, 160, 64));
  EXPECT_TRUE(SamePixel(a, b, 160, 200));

  // Behind a full wall the victim is not seen at all.
  World hidden = base, wall_only;
  hidden.segments = wall_only.segments = {{{{2.7, -5}, {2.7, 5}}}};
  EXPECT_EQ(View(hidden).rgb, View(wall_only).rgb);
}

TEST(CameraTest, VictimSeenFromBehindHasNoFace) {
  World front, back;
  front.victims = {{"v1", {2.2, 0}, M_PI, Posture::kStanding, 0}};
  back.victims = {{"v1", {2.2, 0}, 0.0, Posture::kStanding, 0}};
  // The drawn head (no photo texture) is skin-coloured from the front only.
  // Head centre: 1.51 m high at z = 2 m -> row 119.5 - 277.1 * 0.71 / 2 = 21.
  const RgbImage front_view = View(front), back_view = View(back);
  const uint8_t* f = Pixel(front_view, 160, 21);
  const uint8_t* b = Pixel(back_view, 160, 21);
  EXPECT_GT(f[0], b[0] + 40);
}

TEST(CameraTest, OtherRobotsAreDrawnLowAndRed) {
  const World world;
  const SegmentIndex index(world.segments);
  const Camera camera(CameraOptions{}, {});
  RgbImage with_robot, without;
  camera.Render(world, index, {0, 0, 0}, &with_robot, {Circle{{2.5, 0}, 0.3}});
  camera.Render(world, index, {0, 0, 0}, &without);
  // Near side 2 m from the lens: the body (0.1-0.32 m high) covers rows 119.5 + 277.1 *
  // (0.8 - h) / 2, i.e. 185-216; nothing is drawn above the laser (0.5 m, row 161).
  const uint8_t* body = Pixel(with_robot, 160, 200);
  EXPECT_GT(body[0], 2 * body[1]);
  EXPECT_TRUE(SamePixel(with_robot, without, 160, 150));
}

TEST(CameraTest, OptionsAreValidated) {
  CameraOptions options;
  EXPECT_TRUE(Validate(options).ok());
  options.width = 8;
  EXPECT_FALSE(Validate(options).ok());
}

}  // namespace
}  // namespace saviour::simulator
