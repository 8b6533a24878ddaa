// Camera: renders a robot's colour camera view of the 2D world (ray casting per image column,
// as a 2.5D renderer): walls, closed doors, obstacles and debris as textured vertical surfaces
// of their own heights, a tiled floor and a ceiling, other robots, and victims as upright figures
// (a photo of a person on a body; lying victims turned on their side, back views without a face),
// all with distance falloff and surface-angle lighting and a depth buffer, so victims are hidden by
// what stands in front of them. Immutable after construction; Render() is thread-safe.
#ifndef SAVIOUR_SIMULATOR_CAMERA_H_
#define SAVIOUR_SIMULATOR_CAMERA_H_

#include <cstdint>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/simulator/geometry.h"
#include "saviour/simulator/segment_index.h"
#include "saviour/simulator/world.h"

namespace saviour::simulator {

// 8-bit RGB, row-major, no padding (sensor_msgs/Image "rgb8").
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

// 8-bit RGBA, row-major: a victim appearance (the upper body of a person; alpha cuts it out).
struct RgbaTexture {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;
};

struct CameraOptions {
  int width = 320;
  int height = 240;
  double horizontal_fov_rad = 1.0471975511965976;  // 60 degrees; square pixels
  double height_m = 0.8;                           // lens above the floor, looking level
  double mount_forward_m = 0.2;                    // in front of the robot's centre
  double max_range_m = 20.0;
  double image_rate_hz = 5.0;       // sensor_msgs/Image
  double compressed_rate_hz = 1.0;  // sensor_msgs/CompressedImage (JPEG)
  double ambient = 0.35;            // light fraction independent of distance
  double light_range_m = 6.0;       // distance at which the distance-dependent light halves
};

Status Validate(const CameraOptions& options);

// The figure the camera draws for a victim, always turned to the lens: a lying one on its
// side, as wide as a person is tall.
struct VictimFigureSize {
  double width_m;
  double height_m;
};
VictimFigureSize FigureSizeOf(Posture posture);

class Camera {
 public:
  // Victim appearance k uses textures[k % size]; with none, figures get a plain drawn head.
  Camera(const CameraOptions& options, std::vector<RgbaTexture> victim_textures);

  // Renders the view of a robot at `robot_pose` into `image` (resized to width x height);
  // `other_robots` are drawn as red Pioneer-like bodies 0.5 m high.
  void Render(const World& world, const SegmentIndex& index, const Pose2& robot_pose,
              RgbImage* image, const std::vector<Circle>& other_robots = {}) const;

  const CameraOptions& options() const { return options_; }

 private:
  CameraOptions options_;
  std::vector<RgbaTexture> textures_;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_CAMERA_H_
