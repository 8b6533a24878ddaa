// Scenes for training and evaluating the victim detector, rendered with the simulator's own
// camera (saviour::simulator::Camera) so the detector sees exactly what the robots see: a room
// of random size with doors, obstacles, debris and other robots, one victim (sitting, standing
// or lying; at a chosen distance, bearing and yaw; sometimes partly hidden behind an obstacle)
// or none, under varied lighting; or a view from anywhere in a generated building. Each scene
// comes with its truth: the victim's map position, its head-and-shoulders (upright) or figure
// (lying) box, how much of it is visible, and per-pixel skin labels. Deterministic for a seed.
// Thread-compatible.
#ifndef SAVIOUR_VICTIM_DETECTION_TOOLS_SCENES_H_
#define SAVIOUR_VICTIM_DETECTION_TOOLS_SCENES_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "saviour/simulator/camera.h"
#include "saviour/simulator/laser.h"
#include "saviour/simulator/world.h"

namespace saviour::victims {

struct SceneSpec {
  int index = 0;
  bool victim = true;
  simulator::Posture posture = simulator::Posture::kSitting;
  double distance_m = 2;      // along the optical axis, from the lens
  double bearing_rad = 0;     // of the victim from the optical axis, left positive
  double yaw_offset_rad = 0;  // upright: facing the camera plus this; |.| > pi/2 is a back view
  bool occluded = false;      // an obstacle between camera and victim hides part of it
  double ambient = 0.35, light_range_m = 6;
  uint64_t seed = 0;           // room layout
  bool building_view = false;  // a view without a victim from RenderBuildingViews
};

struct Scene {
  SceneSpec spec;
  simulator::World world;
  simulator::Pose2 robot;  // map = world frame here
  cv::Mat rgb;             // CV_8UC3, R-G-B
  cv::Mat skin_labels;     // CV_8UC1: 255 skin, 0 non-skin, 128 unlabelled
  cv::Rect2d anchor;       // truth box (head-and-shoulders or lying figure); empty if no victim
  double visible_fraction = 0;  // of the victim's pixels in `anchor`, compared with no occluder
  bool in_view = false;         // the anchor box lies inside the image
  std::vector<float> scan;      // laser ranges from the robot (simulator's laser, 181 beams)
};

// `count` scene specs: victims in the given postures at distances in [min_m, max_m], plus
// `empty_count` scenes without a victim. Same seed, same specs.
std::vector<SceneSpec> MakeSceneSpecs(int count, int empty_count, double min_m, double max_m,
                                      uint64_t seed);

class SceneRenderer {
 public:
  explicit SceneRenderer(std::vector<simulator::RgbaTexture> textures);
  Scene Render(const SceneSpec& spec) const;
  // `count` views without a victim from random free poses in generated buildings with
  // obstacles, debris, closed doors and teammates: walls at grazing angles, corners, doorways
  // and boxes, which a robot sees far more often than a victim while it explores (and where
  // a detector trained on room scenes alone made false reports). Same seed, same views.
  std::vector<Scene> RenderBuildingViews(int count, uint64_t seed) const;
  const simulator::CameraOptions& camera() const { return camera_; }
  const simulator::LaserOptions& laser() const { return laser_; }

 private:
  std::vector<simulator::RgbaTexture> textures_, label_textures_;
  simulator::CameraOptions camera_;
  simulator::LaserOptions laser_;
};

// Skin labels of a victim texture: the face and neck ellipse of the photo, where the colour is
// skin-like, is skin; the rest of the photo is not.
simulator::RgbaTexture SkinLabelTexture(const simulator::RgbaTexture& texture);

using simulator::PostureName;

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_TOOLS_SCENES_H_
