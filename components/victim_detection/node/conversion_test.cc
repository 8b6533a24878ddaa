#include "conversion.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

namespace saviour::victims {
namespace {

sensor_msgs::msg::Image Image(const std::string& encoding, uint32_t w, uint32_t h) {
  sensor_msgs::msg::Image m;
  m.encoding(encoding);
  m.width(w);
  m.height(h);
  m.step(w * 3);
  m.data().assign(static_cast<size_t>(w) * h * 3, 0);
  return m;
}

TEST(VictimConversionTest, Rgb8AndBgr8ImagesBecomeRgbMatrices) {
  auto m = Image("rgb8", 4, 2);
  m.data()[0] = 10;  // R of the first pixel
  m.data()[2] = 30;  // B
  auto rgb = ImageToRgb(m);
  ASSERT_TRUE(rgb.ok());
  EXPECT_EQ(rgb.value().at<cv::Vec3b>(0, 0), cv::Vec3b(10, 0, 30));
  m.encoding("bgr8");
  auto swapped = ImageToRgb(m);
  ASSERT_TRUE(swapped.ok());
  EXPECT_EQ(swapped.value().at<cv::Vec3b>(0, 0), cv::Vec3b(30, 0, 10));
}

TEST(VictimConversionTest, CorruptImagesAreRejectedWithAReason) {
  EXPECT_FALSE(ImageToRgb(Image("mono8", 4, 2)).ok());
  EXPECT_FALSE(ImageToRgb(Image("rgb8", 0, 0)).ok());
  auto short_data = Image("rgb8", 4, 2);
  short_data.data().resize(5);
  auto r = ImageToRgb(short_data);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("bytes"), std::string::npos);
  auto bad_step = Image("rgb8", 4, 2);
  bad_step.step(3);
  EXPECT_FALSE(ImageToRgb(bad_step).ok());
  auto huge = Image("rgb8", 1, 1);
  huge.width(100000);
  EXPECT_FALSE(ImageToRgb(huge).ok());
}

TEST(VictimConversionTest, PoseYawComesFromTheQuaternion) {
  geometry_msgs::msg::PoseStamped p;
  p.pose().position().x(1.5);
  p.pose().position().y(-2);
  p.pose().orientation().z(std::sin(0.7 / 2));
  p.pose().orientation().w(std::cos(0.7 / 2));
  auto pose = PoseFromMessage(p);
  ASSERT_TRUE(pose.ok());
  EXPECT_NEAR(pose.value().x, 1.5, 1e-12);
  EXPECT_NEAR(pose.value().yaw, 0.7, 1e-9);
  p.pose().position().x(NAN);
  EXPECT_FALSE(PoseFromMessage(p).ok());
}

TEST(VictimConversionTest, AReportCarriesTheFusedVictimAndASnapshot) {
  TrackedVictim v;
  v.id = "robot1/3";
  v.position = {4, 5};
  v.confidence = 0.97;
  v.evidence = kEvidenceFace | kEvidenceUpperBody;
  v.state = VictimState::kDefinite;
  v.hits = 6;
  v.summary = "upright 0.97: upright_hog 1.40";
  const cv::Mat rgb(240, 320, CV_8UC3, cv::Scalar(200, 100, 50));
  const auto r = ToVictimReport(v, "robot1", 12'500'000'000, rgb, 80);
  EXPECT_EQ(r.victim_id(), "robot1/3");
  EXPECT_EQ(r.robot_id(), "robot1");
  EXPECT_EQ(r.header().frame_id(), "map");
  EXPECT_EQ(r.header().stamp().sec(), 12);
  EXPECT_EQ(r.header().stamp().nanosec(), 500'000'000u);
  EXPECT_EQ(r.position().x(), 4);
  EXPECT_GT(r.position_covariance()[0], 0);
  EXPECT_FLOAT_EQ(r.confidence(), 0.97f);
  EXPECT_EQ(r.evidence(), 6u);
  EXPECT_NE(r.detector().find("definite after 6"), std::string::npos);
  EXPECT_EQ(r.snapshot().format(), "jpeg");
  const cv::Mat decoded = cv::imdecode(r.snapshot().data(), cv::IMREAD_COLOR);
  ASSERT_EQ(decoded.size(), rgb.size());
  EXPECT_NEAR(decoded.at<cv::Vec3b>(120, 160)[0], 50, 4);  // BGR on disk
}

}  // namespace
}  // namespace saviour::victims
