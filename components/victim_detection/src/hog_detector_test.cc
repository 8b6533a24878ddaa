#include "saviour/victim_detection/hog_detector.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>

namespace saviour::victims {
namespace {

// A bright ring on a dark noisy background: the positive class.
cv::Mat Ring(cv::Size size, std::mt19937* rng) {
  cv::Mat m(size, CV_8UC1);
  cv::randu(m, 0, 40);
  cv::circle(m, {size.width / 2, size.height / 2}, size.height / 3, 220, 2);
  (void)rng;
  return m;
}

cv::Mat Clutter(cv::Size size, std::mt19937* rng) {
  cv::Mat m(size, CV_8UC1);
  cv::randu(m, 0, 40);
  std::uniform_int_distribution<int> x(0, size.width - 1), y(0, size.height - 1);
  for (int i = 0; i < 3; ++i) cv::line(m, {x(*rng), y(*rng)}, {x(*rng), y(*rng)}, 200, 2);
  return m;
}

TEST(HogDetectorTest, TrainedDetectorFindsThePatternWhereItIs) {
  std::mt19937 rng(42);
  cv::theRNG().state = 42;
  std::vector<cv::Mat> positives, negatives;
  for (int i = 0; i < 60; ++i) positives.push_back(Ring({40, 32}, &rng));
  for (int i = 0; i < 200; ++i) negatives.push_back(Clutter({40, 32}, &rng));
  HogTrainOptions options;
  auto detector = HogDetector::Train(positives, negatives, options);
  ASSERT_TRUE(detector.ok()) << detector.status().message();
  EXPECT_GT(detector.value().Score(Ring({40, 32}, &rng)), 0);
  EXPECT_LT(detector.value().Score(Clutter({40, 32}, &rng)), 0);

  cv::Mat scene = Clutter({200, 120}, &rng);
  Ring({80, 64}, &rng).copyTo(scene(cv::Rect(100, 40, 80, 64)));  // twice the window
  const auto found = detector.value().Detect(scene, 0.0);
  ASSERT_FALSE(found.empty());
  const cv::Rect best = found.front().box;
  EXPECT_GT((best & cv::Rect(100, 40, 80, 64)).area(), 0.5 * best.area());

  // Round trip through a file.
  const std::string path = ::testing::TempDir() + "/hog.yml.gz";
  ASSERT_TRUE(detector.value().Save(path).ok());
  auto loaded = HogDetector::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_NEAR(loaded.value().Score(positives[0]), detector.value().Score(positives[0]), 1e-4);
}

TEST(HogDetectorTest, BadTrainingInputsAndFilesAreErrors) {
  HogTrainOptions bad;
  bad.window = {30, 32};  // not a multiple of the cell
  EXPECT_FALSE(
      HogDetector::Train({cv::Mat(32, 40, CV_8UC1)}, {cv::Mat(32, 40, CV_8UC1)}, bad).ok());
  EXPECT_FALSE(HogDetector::Train({}, {cv::Mat(32, 40, CV_8UC1)}, {}).ok());
  EXPECT_FALSE(HogDetector::Train({cv::Mat()}, {cv::Mat(32, 40, CV_8UC1)}, {}).ok());
  EXPECT_FALSE(HogDetector::Load("/nonexistent.yml").ok());
  const std::string path = ::testing::TempDir() + "/bad_hog.yml";
  std::ofstream(path) << "%YAML:1.0\nkind: saviour_hog_detector\nwindow: [40, 32]\n"
                         "weights: !!opencv-matrix\n  rows: 1\n  cols: 3\n  dt: f\n"
                         "  data: [1, 2, 3]\n";
  EXPECT_FALSE(HogDetector::Load(path).ok());  // wrong length
  const HogDetector untrained;
  EXPECT_TRUE(untrained.Detect(cv::Mat(100, 100, CV_8UC1), 0).empty());
}

TEST(HogDetectorTest, SuppressionKeepsTheStrongestOfOverlappingBoxes) {
  const auto kept = SuppressOverlaps(
      {{{0, 0, 40, 32}, 0.5}, {{4, 2, 40, 32}, 0.9}, {{100, 0, 40, 32}, 0.1}}, 0.4);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].score, 0.9);
  EXPECT_EQ(kept[1].box.x, 100);
}

}  // namespace
}  // namespace saviour::victims
