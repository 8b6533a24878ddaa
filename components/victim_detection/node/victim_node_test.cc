// VictimNode on the in-process fake backend: rendered camera frames of a victim with a pose
// give one fused report; corrupt images and frames without a pose give none and no crash.
#include "victim_node.h"

#include <gtest/gtest.h>

#include "conversion.h"
#include "scenes.h"
#include "textures.h"

namespace saviour::victims {
namespace {

using namespace std::chrono_literals;
const std::string kSource = SAVIOUR_SOURCE_DIR;

class VictimNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    VictimNodeOptions options;
    options.robot = "robot1";
    options.models_dir = kSource + "/components/victim_detection/models";
    options.haar_dir = SAVIOUR_HAARCASCADES_DIR;
    options.lbp_dir = options.haar_dir + "/../lbpcascades";
    options.node.backend = "fake";
    options.node.domain_id = 3;
    auto node = VictimNode::Create(options);
    ASSERT_TRUE(node.ok()) << node.status().message();
    node_ = std::move(node).value();
    dds::NodeOptions listener_options;
    listener_options.name = "listener";
    listener_options.backend = "fake";
    listener_options.domain_id = 3;
    listener_ = std::move(dds::Node::Create(listener_options)).value();
    auto sub = listener_->CreateSubscription<saviour_msgs::msg::VictimReport>(
        "/robot1/victims", "events",
        [this](const saviour_msgs::msg::VictimReport& r, const dds::SampleInfo&) {
          reports_.push_back(r);
        });
    ASSERT_TRUE(sub.ok());
    subscription_ = sub.value();
    auto textures = simulator::LoadVictimTextures(kSource + "/launch_configs/textures");
    ASSERT_TRUE(textures.ok());
    renderer_ = std::make_unique<SceneRenderer>(std::move(textures).value());
  }

  sensor_msgs::msg::Image ImageOf(const cv::Mat& rgb, int64_t stamp_ns) {
    sensor_msgs::msg::Image m;
    m.header().stamp(TimeFromNs(stamp_ns));
    m.encoding("rgb8");
    m.width(rgb.cols);
    m.height(rgb.rows);
    m.step(rgb.cols * 3);
    m.data().assign(rgb.data, rgb.data + rgb.total() * 3);
    return m;
  }

  void Pose(double x, double y, double yaw, int64_t stamp_ns) {
    geometry_msgs::msg::PoseStamped p;
    p.header().stamp(TimeFromNs(stamp_ns));
    p.header().frame_id("map");
    p.pose().position().x(x);
    p.pose().position().y(y);
    p.pose().orientation().z(std::sin(yaw / 2));
    p.pose().orientation().w(std::cos(yaw / 2));
    node_->OnPose(p);
  }

  // A sitting victim 2.5 m ahead, slightly left.
  Scene SittingVictimAhead() {
    SceneSpec spec;
    spec.posture = simulator::Posture::kSitting;
    spec.distance_m = 2.5;
    spec.bearing_rad = 0.1;
    spec.seed = 5;
    return renderer_->Render(spec);
  }

  std::unique_ptr<VictimNode> node_;
  std::unique_ptr<dds::Node> listener_;
  std::shared_ptr<dds::Subscription<saviour_msgs::msg::VictimReport>> subscription_;
  std::vector<saviour_msgs::msg::VictimReport> reports_;
  std::unique_ptr<SceneRenderer> renderer_;
};

TEST_F(VictimNodeTest, FramesOfOneVictimGiveOneFusedVictimInTheMapFrame) {
  const Scene scene = SittingVictimAhead();
  // The robot stands at (10, 20) facing +y: the scene's robot frame rotated into the map.
  for (int frame = 0; frame < 8; ++frame) {
    const int64_t t = 1'000'000'000 + frame * 200'000'000LL;
    Pose(10, 20, M_PI / 2, t);
    node_->OnImage(ImageOf(scene.rgb, t));
  }
  listener_->executor().SpinUntil([&] { return reports_.size() >= 2; }, 5s);
  ASSERT_FALSE(reports_.empty());
  for (const auto& r : reports_) EXPECT_EQ(r.victim_id(), "robot1/1");
  EXPECT_EQ(node_->reports(), static_cast<int>(reports_.size()));
  EXPECT_LE(reports_.size(), 2u);                      // probable, then definite
  const auto truth = scene.world.victims[0].position;  // robot frame of the scene
  const double map_x = 10 - truth.y(), map_y = 20 + truth.x();
  const auto& last = reports_.back();
  EXPECT_NEAR(last.position().x(), map_x, 0.5);
  EXPECT_NEAR(last.position().y(), map_y, 0.5);
  EXPECT_GT(last.confidence(), 0.9f);
  EXPECT_FALSE(last.snapshot().data().empty());
}

TEST_F(VictimNodeTest, AVictimBeyondTheReportingRangeIsACueNotAReport) {
  std::vector<saviour_msgs::msg::VictimReport> cues;
  auto sub = listener_->CreateSubscription<saviour_msgs::msg::VictimReport>(
      "/robot1/victim_cues", "sensor_data",
      [&](const saviour_msgs::msg::VictimReport& r, const dds::SampleInfo&) { cues.push_back(r); });
  ASSERT_TRUE(sub.ok());
  SceneSpec spec;
  spec.posture = simulator::Posture::kSitting;
  spec.distance_m = 3.6;  // beyond localisation.max_range_m (2.8), within cue_range_m (4.5)
  spec.bearing_rad = 0.1;
  spec.seed = 5;
  const Scene scene = renderer_->Render(spec);
  for (int frame = 0; frame < 8; ++frame) {
    const int64_t t = 1'000'000'000 + frame * 200'000'000LL;
    Pose(0, 0, 0, t);
    node_->OnImage(ImageOf(scene.rgb, t));
  }
  // sensor_data keeps the last few: the listener, not spinning meanwhile, gets the newest.
  listener_->executor().SpinUntil([&] { return cues.size() >= 3; }, 5s);
  EXPECT_EQ(node_->reports(), 0);
  EXPECT_TRUE(reports_.empty());
  ASSERT_GE(cues.size(), 3u);
  EXPECT_GE(node_->cues(), static_cast<int>(cues.size()));
  const auto truth = scene.world.victims[0].position;  // the scene's robot frame is the map's
  for (const auto& cue : cues) {
    EXPECT_EQ(cue.victim_id(), "robot1/cue");
    EXPECT_NEAR(cue.position().x(), truth.x(), 0.8);
    EXPECT_NEAR(cue.position().y(), truth.y(), 0.8);
    EXPECT_TRUE(cue.snapshot().data().empty());
  }
}

// SLAM's pose of an image's time arrives after the image, and the robot is turning: the image
// waits for it and is localised with the pose interpolated to its stamp, not with the nearest.
TEST_F(VictimNodeTest, AnImageWaitsForItsPoseAndTakesThePoseOfItsTime) {
  const Scene scene = SittingVictimAhead();
  // At the image's time the robot stands at (10, 20) facing +y, as in the test above; 150 ms
  // before it was 0.3 m back and turned 0.45 rad right, 50 ms after 0.1 m on and 0.15 rad left.
  for (int frame = 0; frame < 8; ++frame) {
    const int64_t t = 1'000'000'000 + frame * 200'000'000LL;
    Pose(10, 19.7, M_PI / 2 - 0.45, t - 150'000'000);
    node_->OnImage(ImageOf(scene.rgb, t));
    EXPECT_EQ(node_->tracker().victims().size(), frame == 0 ? 0u : 1u) << "waits, frame " << frame;
    Pose(10, 20.1, M_PI / 2 + 0.15, t + 50'000'000);
  }
  listener_->executor().SpinUntil([&] { return reports_.size() >= 2; }, 5s);
  ASSERT_FALSE(reports_.empty());
  EXPECT_EQ(node_->images_without_pose(), 0);
  const auto truth = scene.world.victims[0].position;
  const double map_x = 10 - truth.y(), map_y = 20 + truth.x();
  // The nearest pose (the later one) would put it 0.4 m off to the left.
  EXPECT_NEAR(reports_.back().position().x(), map_x, 0.15);
  EXPECT_NEAR(reports_.back().position().y(), map_y, 0.25);
}

TEST_F(VictimNodeTest, CorruptImagesAndImagesWithoutAPoseAreSkipped) {
  sensor_msgs::msg::Image bad;
  bad.encoding("rgb8");
  bad.width(320);
  bad.height(240);
  bad.step(960);
  bad.data().resize(100);
  node_->OnImage(bad);
  EXPECT_EQ(node_->rejected_images(), 1);
  bad.encoding("yuv422");
  node_->OnImage(bad);
  EXPECT_EQ(node_->rejected_images(), 2);
  SceneSpec spec;
  spec.distance_m = 2;
  const Scene scene = renderer_->Render(spec);
  // Images newer than every pose wait for a pose at or after their time.
  node_->OnImage(ImageOf(scene.rgb, 5'000'000'000));  // no pose at all
  Pose(0, 0, 0, 1'000'000'000);
  node_->OnImage(ImageOf(scene.rgb, 5'000'000'000));  // pose 4 s older
  EXPECT_EQ(node_->images_without_pose(), 0);
  Pose(0, 0, 0, 9'000'000'000);  // both: poses 4 s either side
  EXPECT_EQ(node_->images(), 4);
  EXPECT_EQ(node_->images_without_pose(), 2);
  // Past max_waiting_images (5), the oldest goes ahead with the poses there are.
  for (int i = 0; i < 6; ++i) node_->OnImage(ImageOf(scene.rgb, 20'000'000'000 + i));
  EXPECT_EQ(node_->images_without_pose(), 3);
  EXPECT_TRUE(node_->tracker().victims().empty());
  EXPECT_EQ(node_->reports(), 0);
}

TEST_F(VictimNodeTest, UnknownParametersAreErrors) {
  dds::Parameters parameters;
  ASSERT_TRUE(parameters.SetFromArgument("tracker.gate_m:=0.8").ok());
  VictimNodeOptions options;
  ASSERT_TRUE(ApplyParameters(parameters, &options).ok());
  EXPECT_EQ(options.tracker.gate_m, 0.8);
  ASSERT_TRUE(parameters.SetFromArgument("detector.hog_stride_px:=8").ok());
  ASSERT_TRUE(ApplyParameters(parameters, &options).ok());
  EXPECT_EQ(options.detector.hog_stride_px, 8);
  ASSERT_TRUE(parameters.SetFromArgument("detector.hog_stride_px:=6").ok());
  EXPECT_FALSE(ApplyParameters(parameters, &options).ok());
  ASSERT_TRUE(parameters.SetFromArgument("detector.hog_stride_px:=8").ok());
  ASSERT_TRUE(parameters.SetFromArgument("tracker.gait_m:=0.8").ok());
  EXPECT_FALSE(ApplyParameters(parameters, &options).ok());
}

}  // namespace
}  // namespace saviour::victims
