#include "saviour/victim_detection/skin_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace saviour::victims {
namespace {

// An image of `colour` with a little noise.
cv::Mat Patch(cv::Size size, cv::Vec3b colour, std::mt19937* rng) {
  std::normal_distribution<double> noise(0, 6);
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      for (int c = 0; c < 3; ++c) {
        m.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uint8_t>(colour[c] + noise(*rng));
      }
    }
  }
  return m;
}

const cv::Vec3b kSkin{210, 150, 120}, kWall{150, 160, 150}, kSuit{200, 90, 40};

SkinModel Learned() {
  std::mt19937 rng(42);
  SkinModel model;
  const cv::Mat skin = Patch({40, 40}, kSkin, &rng);
  EXPECT_TRUE(model.Accumulate(skin, cv::Mat(skin.size(), CV_8UC1, cv::Scalar(255))).ok());
  for (cv::Vec3b c : {kWall, kSuit}) {
    const cv::Mat other = Patch({40, 40}, c, &rng);
    EXPECT_TRUE(model.Accumulate(other, cv::Mat(other.size(), CV_8UC1, cv::Scalar(0))).ok());
  }
  EXPECT_TRUE(model.Finish().ok());
  return model;
}

TEST(SkinModelTest, BhattacharyyaIsOneForEqualAndZeroForDisjointHistograms) {
  cv::Mat p = cv::Mat::zeros(1, 8, CV_32F), q = cv::Mat::zeros(1, 8, CV_32F);
  p.at<float>(0) = 0.5f;
  p.at<float>(1) = 0.5f;
  q.at<float>(2) = 1.0f;
  EXPECT_NEAR(SkinModel::Bhattacharyya(p, p), 1.0, 1e-6);
  EXPECT_EQ(SkinModel::Bhattacharyya(p, q), 0.0);
  q.at<float>(1) = 1.0f;
  q.at<float>(2) = 0.0f;
  EXPECT_NEAR(SkinModel::Bhattacharyya(p, q), std::sqrt(0.5), 1e-6);
  EXPECT_EQ(SkinModel::Bhattacharyya(p, cv::Mat()), 0.0);  // mismatched: no similarity
}

TEST(SkinModelTest, LearnedHistogramsSeparateSkinFromBackground) {
  const SkinModel model = Learned();
  ASSERT_TRUE(model.Learned());
  EXPECT_EQ(model.skin_samples(), 1600);
  EXPECT_EQ(model.non_skin_samples(), 3200);
  std::mt19937 rng(7);
  const cv::Mat skin = Patch({20, 20}, kSkin, &rng), wall = Patch({20, 20}, kWall, &rng);
  EXPECT_GT(model.BhattacharyyaWithSkin(model.Histogram(skin)), 0.8);
  EXPECT_LT(model.BhattacharyyaWithSkin(model.Histogram(wall)), 0.1);
  EXPECT_GT(model.BhattacharyyaWithNonSkin(model.Histogram(wall)), 0.5);
}

TEST(SkinModelTest, RegionsFindTheSkinPatchOnlyAndDecideByBhattacharyya) {
  const SkinModel model = Learned();
  std::mt19937 rng(9);
  cv::Mat image = Patch({160, 120}, kWall, &rng);
  Patch({12, 16}, kSkin, &rng).copyTo(image(cv::Rect(50, 30, 12, 16)));
  Patch({30, 30}, kSuit, &rng).copyTo(image(cv::Rect(100, 60, 30, 30)));
  cv::Mat mask;
  const auto regions = model.Regions(image, &mask);
  int skin_regions = 0;
  for (const auto& r : regions) {
    if (!r.is_skin) continue;
    ++skin_regions;
    EXPECT_GE(r.bc_skin, model.options().min_bhattacharyya);
    EXPECT_GT(r.bc_skin, r.bc_non_skin);
    EXPECT_NEAR(r.box.x, 50, 2);
    EXPECT_NEAR(r.box.y, 30, 2);
  }
  EXPECT_EQ(skin_regions, 1);
  EXPECT_GT(cv::countNonZero(mask), 150);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(100, 60, 30, 30))), 0);
}

TEST(SkinModelTest, ARegionWhoseColoursAreNotSkinEnoughIsRejected) {
  SkinModel model = Learned();
  model.SetDecision(1.0, 0.999);  // demand a near-perfect match
  std::mt19937 rng(9);
  cv::Mat image = Patch({80, 60}, kWall, &rng);
  Patch({12, 16}, kSkin, &rng).copyTo(image(cv::Rect(20, 20, 12, 16)));
  for (const auto& r : model.Regions(image)) EXPECT_FALSE(r.is_skin);
}

TEST(SkinModelTest, SaveAndLoadKeepTheDecisions) {
  const SkinModel model = Learned();
  const std::string path = ::testing::TempDir() + "/skin.yml.gz";
  ASSERT_TRUE(model.Save(path).ok());
  auto loaded = SkinModel::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  std::mt19937 rng(3);
  const cv::Mat skin = Patch({20, 20}, kSkin, &rng);
  EXPECT_NEAR(loaded.value().BhattacharyyaWithSkin(loaded.value().Histogram(skin)),
              model.BhattacharyyaWithSkin(model.Histogram(skin)), 1e-6);
  EXPECT_EQ(cv::countNonZero(loaded.value().CandidateMask(skin) != model.CandidateMask(skin)), 0);
}

TEST(SkinModelTest, BadInputsAndFilesAreErrorsNotCrashes) {
  SkinModel model;
  EXPECT_FALSE(model.Finish().ok());  // no samples
  EXPECT_FALSE(model.Accumulate(cv::Mat(), cv::Mat()).ok());
  EXPECT_FALSE(model.Accumulate(cv::Mat(4, 4, CV_8UC3), cv::Mat(5, 4, CV_8UC1)).ok());
  EXPECT_FALSE(model.Accumulate(cv::Mat(4, 4, CV_8UC1), cv::Mat(4, 4, CV_8UC1)).ok());
  EXPECT_TRUE(model.Regions(cv::Mat(10, 10, CV_8UC3, cv::Scalar(1, 2, 3))).empty());  // unlearned
  EXPECT_FALSE(SkinModel::Load("/nonexistent/skin.yml").ok());
  const std::string path = ::testing::TempDir() + "/garbage.yml";
  std::ofstream(path) << "%YAML:1.0\nkind: saviour_skin_model\nbins_per_channel: 16\nskin: [1, 2\n";
  EXPECT_FALSE(SkinModel::Load(path).ok());
  std::ofstream(path, std::ios::trunc) << "not yaml at all {{{";
  EXPECT_FALSE(SkinModel::Load(path).ok());
  const SkinModel learned = Learned();
  EXPECT_TRUE(learned.CandidateMask(cv::Mat()).empty());
  EXPECT_TRUE(learned.Regions(cv::Mat(10, 10, CV_32FC3)).empty());
}

}  // namespace
}  // namespace saviour::victims
