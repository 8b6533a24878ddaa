#include "saviour/victim_detection/victim_detector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

namespace saviour::victims {
namespace {

const std::string kModels = std::string(SAVIOUR_SOURCE_DIR) + "/components/victim_detection/models";

std::unique_ptr<VictimDetector> Detector(bool gating) {
  DetectorOptions options;
  options.skin_gating = gating;
  auto d =
      VictimDetector::Create(options, kModels, SAVIOUR_HAARCASCADES_DIR, SAVIOUR_LBPCASCADES_DIR);
  EXPECT_TRUE(d.ok()) << d.status().message();
  return d.ok() ? std::move(d).value() : nullptr;
}

TEST(VictimDetectorTest, CorruptOrEmptyImagesAreRejectedWithoutACrash) {
  auto detector = Detector(true);
  ASSERT_NE(detector, nullptr);
  EXPECT_FALSE(detector->Detect(cv::Mat()).ok());
  EXPECT_FALSE(detector->Detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0))).ok());
  EXPECT_FALSE(detector->Detect(cv::Mat(240, 320, CV_32FC3, cv::Scalar(0))).ok());
  EXPECT_FALSE(detector->Detect(cv::Mat(10, 320, CV_8UC3, cv::Scalar(0))).ok());
  const auto message = detector->Detect(cv::Mat()).status().message();
  EXPECT_NE(message.find("empty"), std::string::npos);
}

TEST(VictimDetectorTest, NoiseFlatAndOddSizedImagesGiveNoVictimAndNoCrash) {
  std::mt19937 rng(42);
  cv::theRNG().state = 42;
  for (bool gating : {true, false}) {
    auto detector = Detector(gating);
    ASSERT_NE(detector, nullptr);
    for (cv::Size size : {cv::Size(320, 240), cv::Size(33, 517), cv::Size(640, 32)}) {
      cv::Mat noise(size, CV_8UC3);
      cv::randu(noise, 0, 256);
      auto result = detector->Detect(noise);
      ASSERT_TRUE(result.ok()) << result.status().message();
      EXPECT_TRUE(result.value().victims.empty()) << size;
      auto flat = detector->Detect(cv::Mat(size, CV_8UC3, cv::Scalar(200, 150, 120)));
      ASSERT_TRUE(flat.ok());
      EXPECT_TRUE(flat.value().victims.empty()) << size;
    }
  }
}

TEST(VictimDetectorTest, MissingOrCorruptModelFilesAreNamed) {
  auto missing =
      VictimDetector::Create({}, "/nonexistent", SAVIOUR_HAARCASCADES_DIR, SAVIOUR_LBPCASCADES_DIR);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("/nonexistent"), std::string::npos);
  // Trained detectors asked for but not given.
  auto untrained = VictimDetector::FromModels({}, SkinModel(), HogDetector(), HogDetector(),
                                              SAVIOUR_HAARCASCADES_DIR, SAVIOUR_LBPCASCADES_DIR);
  EXPECT_FALSE(untrained.ok());
}

TEST(VictimDetectorTest, SearchAreasAroundSkinStayInsideTheImage) {
  const cv::Size image(320, 240);
  for (cv::Rect skin :
       {cv::Rect(0, 0, 10, 10), cv::Rect(310, 230, 10, 10), cv::Rect(150, 100, 20, 24)}) {
    const cv::Rect u = UprightSearchArea(skin, image), l = LyingSearchArea(skin, image);
    EXPECT_EQ(u & cv::Rect({0, 0}, image), u);
    EXPECT_EQ(l & cv::Rect({0, 0}, image), l);
    EXPECT_EQ(u & skin, skin & cv::Rect({0, 0}, image));  // contains the skin
    EXPECT_EQ(l & skin, skin & cv::Rect({0, 0}, image));
  }
}

TEST(VictimDetectorTest, ColourlessImagesAreToldFromColourOnes) {
  EXPECT_TRUE(IsColourless(cv::Mat(40, 40, CV_8UC3, cv::Scalar(90, 90, 90))));
  EXPECT_TRUE(IsColourless(cv::Mat(40, 40, CV_8UC3, cv::Scalar(90, 92, 91))));  // within 2 levels
  cv::Mat one_pixel(40, 40, CV_8UC3, cv::Scalar(90, 90, 90));
  one_pixel.at<cv::Vec3b>(39, 39) = {200, 150, 120};
  EXPECT_FALSE(IsColourless(one_pixel));
}

// The victim photo on a grey wall, in colour and as a grey image: in the grey one there is no
// skin to search near, so faces are searched in the whole image.
TEST(VictimDetectorTest, FacesAreFoundInAGreyImageWithoutSkin) {
  const cv::Mat rgba =
      cv::imread(std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/textures/victim_person.png",
                 cv::IMREAD_UNCHANGED);
  ASSERT_EQ(rgba.type(), CV_8UC4);
  cv::Mat scene(240, 320, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_BGRA2BGR);
  const cv::Rect place(90, 20, rgba.cols, rgba.rows);
  std::vector<cv::Mat> channels;
  cv::split(rgba, channels);
  bgr.copyTo(scene(place), channels[3]);
  cv::Mat rgb, grey, grey_rgb;
  cv::cvtColor(scene, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(scene, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(grey, grey_rgb, cv::COLOR_GRAY2RGB);
  auto detector = Detector(false);
  ASSERT_NE(detector, nullptr);
  auto has_face = [](const FrameDetections& d) {
    for (const auto& p : d.parts) {
      if (p.kind == PartKind::kFrontalFace) return true;
    }
    return false;
  };
  auto colour = detector->Detect(rgb);
  ASSERT_TRUE(colour.ok());
  const auto& regions = colour.value().skin;
  EXPECT_TRUE(std::any_of(regions.begin(), regions.end(), [](const auto& r) { return r.is_skin; }));
  EXPECT_TRUE(has_face(colour.value()));
  auto grey_result = detector->Detect(grey_rgb);
  ASSERT_TRUE(grey_result.ok());
  EXPECT_TRUE(has_face(grey_result.value()));
  EXPECT_FALSE(grey_result.value().victims.empty());
}

}  // namespace
}  // namespace saviour::victims
