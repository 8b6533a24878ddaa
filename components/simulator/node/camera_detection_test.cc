// The camera gives a real detector real work: OpenCV's stock frontal-face cascade finds a
// victim rendered at close range, also after the JPEG round trip the station gets, and finds
// nothing in an empty corridor.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "conversion.h"
#include "saviour/simulator/camera.h"
#include "textures.h"

namespace saviour::simulator {
namespace {

World Corridor() {
  World world;
  world.segments = {{{{-2, -1.5}, {20, -1.5}}},
                    {{{-2, 1.5}, {20, 1.5}}},
                    {{{20, -1.5}, {20, 1.5}}},
                    {{{-2, -1.5}, {-2, 1.5}}}};
  return world;
}

cv::Mat Gray(const RgbImage& image) {
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  return gray;
}

class CameraDetectionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto texture = LoadTexture(SAVIOUR_SOURCE_DIR "/launch_configs/textures/victim_person.png");
    ASSERT_TRUE(texture.ok()) << texture.status().message();
    texture_ = std::move(texture).value();
    ASSERT_TRUE(faces_.load(SAVIOUR_HAARCASCADES_DIR "/haarcascade_frontalface_default.xml"));
  }

  RgbImage Render(const World& world) const {
    const SegmentIndex index(world.segments);
    RgbImage image;
    Camera(CameraOptions{}, {texture_}).Render(world, index, {0, 0, 0}, &image);
    return image;
  }

  std::vector<cv::Rect> Faces(const cv::Mat& gray) {
    std::vector<cv::Rect> found;
    faces_.detectMultiScale(gray, found, 1.1, 3, 0, cv::Size(24, 24));
    return found;
  }

  RgbaTexture texture_;
  cv::CascadeClassifier faces_;
};

TEST_F(CameraDetectionTest, FaceOfASittingVictimAtCloseRangeIsDetected) {
  // 0.9 to 1.3 m in front of the lens (mounted 0.2 m ahead of the robot's centre).
  for (double x : {1.1, 1.2, 1.3, 1.4, 1.5}) {
    World world = Corridor();
    world.victims = {{"v1", {x, 0.1}, M_PI, Posture::kSitting, 0}};  // facing the robot
    const auto faces = Faces(Gray(Render(world)));
    ASSERT_EQ(faces.size(), 1u) << "victim at x = " << x;
    // On the victim's head: left of centre (it is 0.1 m to the left), in the upper half.
    const cv::Point centre = (faces[0].tl() + faces[0].br()) / 2;
    EXPECT_NEAR(centre.x, 140, 20) << x;
    EXPECT_LT(centre.y, 110) << x;
  }
}

TEST_F(CameraDetectionTest, FaceSurvivesTheJpegTheStationGets) {
  World world = Corridor();
  world.victims = {{"v1", {1.3, 0.1}, M_PI, Posture::kSitting, 0}};
  const auto jpeg = ToCompressedImage(Render(world), 0, "robot1", 80);
  EXPECT_EQ(jpeg.format(), "jpeg");
  EXPECT_LT(jpeg.data().size(), 320u * 240 * 3 / 5);
  const cv::Mat gray = cv::imdecode(jpeg.data(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(gray.empty());
  EXPECT_EQ(Faces(gray).size(), 1u);
}

TEST_F(CameraDetectionTest, EmptyCorridorAndAVictimSeenFromBehindHaveNoFace) {
  EXPECT_TRUE(Faces(Gray(Render(Corridor()))).empty());
  World world = Corridor();
  world.victims = {{"v1", {1.3, 0.1}, 0.0, Posture::kSitting, 0}};  // facing away
  EXPECT_TRUE(Faces(Gray(Render(world))).empty());
}

}  // namespace
}  // namespace saviour::simulator
