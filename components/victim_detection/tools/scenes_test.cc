// The trained detector on the simulator's own renderings: a victim in front of the camera is
// found and placed where it is; an empty room has none; the scene truth is consistent.
#include "scenes.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "saviour/victim_detection/localisation.h"
#include "saviour/victim_detection/victim_detector.h"
#include "textures.h"
#include "training.h"

namespace saviour::victims {
namespace {

const std::string kSource = SAVIOUR_SOURCE_DIR;

class ScenesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto textures = simulator::LoadVictimTextures(kSource + "/launch_configs/textures");
    ASSERT_TRUE(textures.ok()) << textures.status().message();
    renderer_ = std::make_unique<SceneRenderer>(std::move(textures).value());
    const std::string haar = SAVIOUR_HAARCASCADES_DIR;
    auto detector =
        VictimDetector::Create(DetectorOptions{}, kSource + "/components/victim_detection/models",
                               haar, haar + "/../lbpcascades");
    ASSERT_TRUE(detector.ok()) << detector.status().message();
    detector_ = std::move(detector).value();
  }

  SceneSpec Spec(simulator::Posture posture, double distance_m, double bearing_rad) {
    SceneSpec spec;
    spec.posture = posture;
    spec.distance_m = distance_m;
    spec.bearing_rad = bearing_rad;
    spec.yaw_offset_rad = posture == simulator::Posture::kLying ? M_PI / 2 : 0.2;
    spec.seed = 11;
    return spec;
  }

  std::unique_ptr<SceneRenderer> renderer_;
  std::unique_ptr<VictimDetector> detector_;
};

TEST_F(ScenesTest, TruthBoxAndSkinLabelsLieOnTheVictim) {
  const Scene scene = renderer_->Render(Spec(simulator::Posture::kSitting, 2.0, 0.1));
  ASSERT_TRUE(scene.in_view);
  EXPECT_GT(scene.visible_fraction, 0.99);
  const cv::Rect box(scene.anchor);
  const int skin = cv::countNonZero(scene.skin_labels == 255);
  EXPECT_GT(skin, 100);
  EXPECT_EQ(cv::countNonZero(scene.skin_labels(box) == 255), skin);  // all skin in the box
  EXPECT_LT(box.x + box.width / 2, 160);                             // the victim is left of centre
}

// One frame at a time (no fusion): each within 0.6 m, on average within 0.4 m (the evaluation's
// per-frame figures over 300 scenes are mean 0.18 m, 90th percentile 0.41 m).
TEST_F(ScenesTest, RenderedVictimsAreFoundAndPlacedNearWhereTheyAre) {
  const CameraModel camera = CameraModel::FromHorizontalFov(320, 240, M_PI / 3, 0.8, 0.2);
  double sum = 0;
  for (auto [posture, distance, bearing] : {std::tuple{simulator::Posture::kSitting, 2.0, 0.1},
                                            {simulator::Posture::kStanding, 3.0, -0.2},
                                            {simulator::Posture::kLying, 2.5, 0.0},
                                            {simulator::Posture::kSitting, 3.8, 0.3}}) {
    const Scene scene = renderer_->Render(Spec(posture, distance, bearing));
    auto result = detector_->Detect(scene.rgb);
    ASSERT_TRUE(result.ok());
    ASSERT_EQ(result.value().victims.size(), 1u)
        << PostureName(posture) << " at " << distance << " m";
    auto fix = Localise(camera, result.value().victims[0], {}, nullptr, {});
    ASSERT_TRUE(fix.ok());
    const auto truth = scene.world.victims[0].position;
    const double error = std::hypot(fix.value().map.x - truth.x(), fix.value().map.y - truth.y());
    EXPECT_LT(error, 0.6) << PostureName(posture) << " at " << distance << " m";
    sum += error;
  }
  EXPECT_LT(sum / 4, 0.4);
}

TEST_F(ScenesTest, EmptyRoomsHaveNoVictim) {
  for (const SceneSpec& spec : MakeSceneSpecs(0, 10, 1, 4, 99)) {
    const Scene scene = renderer_->Render(spec);
    EXPECT_FALSE(spec.victim);
    EXPECT_EQ(cv::countNonZero(scene.skin_labels), 0);
    auto result = detector_->Detect(scene.rgb);
    ASSERT_TRUE(result.ok());
    EXPECT_TRUE(result.value().victims.empty()) << "scene " << spec.index;
  }
}

// Views from the building (after training with them, the detector stays silent on them too).
TEST_F(ScenesTest, BuildingViewsAreVictimFreeViewsFromFreeSpaceAndReproducible) {
  const CameraModel camera = CameraModel::FromHorizontalFov(320, 240, M_PI / 3, 0.8, 0.2);
  const auto views = renderer_->RenderBuildingViews(12, 5);
  ASSERT_EQ(views.size(), 12u);
  const auto again = renderer_->RenderBuildingViews(12, 5);
  for (size_t i = 0; i < views.size(); ++i) {
    const Scene& v = views[i];
    EXPECT_TRUE(v.spec.building_view);
    EXPECT_FALSE(v.spec.victim);
    EXPECT_EQ(v.rgb.size(), cv::Size(320, 240));
    EXPECT_EQ(cv::countNonZero(v.skin_labels), 0);
    ASSERT_EQ(v.scan.size(), static_cast<size_t>(renderer_->laser().beams));
    // The robot stands free: no beam ends inside its own footprint.
    EXPECT_GT(*std::min_element(v.scan.begin(), v.scan.end()), 0.2f) << "view " << i;
    EXPECT_EQ(cv::countNonZero(v.rgb.reshape(1) != again[i].rgb.reshape(1)), 0);
    // As the node does it: every hypothesis localised against the view's own laser scan.
    auto result = detector_->Detect(v.rgb);
    ASSERT_TRUE(result.ok());
    const ScanView scan = ToScanView(v.scan, renderer_->laser());
    for (const auto& h : result.value().victims) {
      EXPECT_FALSE(Localise(camera, h, {}, &scan, {}).ok()) << "view " << i << ": " << h.Summary();
    }
  }
}

TEST_F(ScenesTest, SpecsAreReproducibleForASeed) {
  const auto a = MakeSceneSpecs(5, 2, 1, 4, 3), b = MakeSceneSpecs(5, 2, 1, 4, 3);
  ASSERT_EQ(a.size(), 7u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].distance_m, b[i].distance_m);
    EXPECT_EQ(a[i].seed, b[i].seed);
  }
  const Scene x = renderer_->Render(a[0]), y = renderer_->Render(b[0]);
  EXPECT_EQ(cv::countNonZero(x.rgb.reshape(1) != y.rgb.reshape(1)), 0);
}

}  // namespace
}  // namespace saviour::victims

namespace saviour::victims {
namespace {

const std::string kSourceDir = SAVIOUR_SOURCE_DIR;

// The training command's path end to end on a small set: models that load and find a victim.
TEST(TrainingTest, ASmallTrainingRunWritesModelsTheDetectorLoads) {
  auto textures = simulator::LoadVictimTextures(kSourceDir + "/launch_configs/textures");
  ASSERT_TRUE(textures.ok());
  const SceneRenderer renderer(std::move(textures).value());
  std::vector<Scene> scenes;
  for (const auto& spec : MakeSceneSpecs(90, 30, 1.5, 3.0, 7))
    scenes.push_back(renderer.Render(spec));
  const std::string dir = ::testing::TempDir() + "/victim_models";
  TrainOptions options;
  options.hard_negative_rounds = 1;
  ASSERT_TRUE(TrainModels(scenes, options, dir).ok());
  const std::string haar = SAVIOUR_HAARCASCADES_DIR;
  auto detector = VictimDetector::Create({}, dir, haar, haar + "/../lbpcascades");
  ASSERT_TRUE(detector.ok()) << detector.status().message();
  SceneSpec spec;
  spec.distance_m = 2.0;
  spec.seed = 3;
  auto result = detector.value()->Detect(renderer.Render(spec).rgb);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.value().victims.size(), 1u);
  // Nothing to learn from: a clear error.
  EXPECT_FALSE(TrainModels({}, options, dir).ok());
}

}  // namespace
}  // namespace saviour::victims
