#include "saviour/victim_detection/body_parts.h"

#include <gtest/gtest.h>

namespace saviour::victims {
namespace {

SkinRegion Skin(cv::Rect box) {
  SkinRegion r;
  r.box = box;
  r.pixels = box.area();
  r.bc_skin = 0.9;
  r.is_skin = true;
  return r;
}

TEST(BodyPartsTest, AFaceInsideTrainedHeadAndShouldersMakesOneStrongerHypothesis) {
  CombinerOptions options;
  const PartCandidate upright{PartKind::kUprightTrained, {100, 50, 60, 48}, 0.5};
  // A face about 0.3 of the box width, in its upper half, a little right of centre.
  const PartCandidate face{PartKind::kFrontalFace, {126, 58, 18, 18}, 5};
  const auto alone = CombineParts({upright}, {}, options);
  ASSERT_EQ(alone.size(), 1u);
  const auto both = CombineParts({upright, face}, {Skin({128, 60, 14, 16})}, options);
  ASSERT_EQ(both.size(), 1u);
  EXPECT_GT(both[0].confidence, alone[0].confidence);
  EXPECT_EQ(both[0].parts.size(), 2u);
  EXPECT_EQ(both[0].skin_regions, 1);
  EXPECT_EQ(both[0].evidence,
            kEvidenceFace | kEvidenceUpperBody | kEvidenceFullBody | kEvidenceSkin);
  EXPECT_EQ(both[0].pose, BodyPose::kUpright);
  EXPECT_NEAR(both[0].anchor_box.x, 100, 1e-9);  // anchored on the strongest part
  EXPECT_NE(both[0].Summary().find("upright_hog"), std::string::npos);
}

TEST(BodyPartsTest, SkinAloneOrWeakPartsAloneMakeNoVictim) {
  CombinerOptions options;
  EXPECT_TRUE(CombineParts({}, {Skin({10, 10, 20, 20})}, options).empty());
  // A lower body alone is too weak; a trained detection far below its threshold too.
  EXPECT_TRUE(CombineParts({{PartKind::kLowerBody, {0, 100, 40, 60}, 3}}, {}, options).empty());
  EXPECT_TRUE(
      CombineParts({{PartKind::kUprightTrained, {0, 0, 40, 32}, -2.0}}, {}, options).empty());
}

TEST(BodyPartsTest, PartsThatDoNotFitTogetherStaySeparateVictims) {
  CombinerOptions options;
  const auto out = CombineParts({{PartKind::kUprightTrained, {10, 50, 50, 40}, 1.0},
                                 {PartKind::kUprightTrained, {200, 60, 50, 40}, 0.8},
                                 {PartKind::kLyingTrained, {60, 200, 120, 30}, 1.0}},
                                {}, options);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_GE(out[0].confidence, out[1].confidence);
  EXPECT_GE(out[1].confidence, out[2].confidence);
  int lying = 0;
  for (const auto& h : out) lying += h.pose == BodyPose::kLying;
  EXPECT_EQ(lying, 1);
}

TEST(BodyPartsTest, ALyingDetectionOnTheBodyBelowAnUprightVictimIsThatVictim) {
  CombinerOptions options;
  const auto out = CombineParts({{PartKind::kUprightTrained, {100, 40, 50, 40}, 1.5},
                                 {PartKind::kLyingTrained, {90, 120, 100, 25}, 1.2}},
                                {}, options);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].pose, BodyPose::kUpright);
}

TEST(BodyPartsTest, ConfidenceRisesWithTheTrainedMargin) {
  CombinerOptions options;
  const double low = PartProbability({PartKind::kUprightTrained, {0, 0, 40, 32}, 0.0}, options);
  const double high = PartProbability({PartKind::kUprightTrained, {0, 0, 40, 32}, 1.0}, options);
  EXPECT_GT(high, low);
  EXPECT_GT(high, 0.95);
  EXPECT_LT(low, 0.9);
}

TEST(BodyPartsTest, FaceImpliesAHeadAndShouldersBoxAroundIt) {
  BodyPose pose;
  const cv::Rect2d a = AnchorFromPart({PartKind::kFrontalFace, {100, 40, 20, 20}, 3}, &pose);
  EXPECT_EQ(pose, BodyPose::kUpright);
  EXPECT_NEAR(a.width, 20 / 0.3, 1e-9);
  EXPECT_TRUE(a.contains({110, 50}));  // the face centre is inside, in the upper half
  EXPECT_LT(50 - a.y, a.height / 2);
}

TEST(BodyPartsTest, MissingCascadeFilesAreAnError) {
  StockCascades cascades;
  const Status s = cascades.Load("/nonexistent", "/nonexistent");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("opencv-data"), std::string::npos);
  EXPECT_TRUE(cascades.Faces(cv::Mat(), {}).empty());
}

TEST(BodyPartsTest, StockCascadesLoadFromOpencvData) {
  StockCascades cascades;
  ASSERT_TRUE(cascades.Load(SAVIOUR_HAARCASCADES_DIR, SAVIOUR_LBPCASCADES_DIR).ok());
  const cv::Mat flat(240, 320, CV_8UC1, cv::Scalar(128));
  EXPECT_TRUE(cascades.Faces(flat, {}).empty());
  EXPECT_TRUE(cascades.Bodies(flat).empty());
}

}  // namespace
}  // namespace saviour::victims
