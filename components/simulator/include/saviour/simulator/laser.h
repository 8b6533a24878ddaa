// Laser: a planar range finder (SICK LMS200-like) ray-cast against a SegmentIndex and other
// robots' footprints, with Gaussian range noise. Beams that hit nothing within range report
// exactly range_max_m. Immutable after construction; Scan() is safe to call concurrently with
// distinct random generators.
#ifndef SAVIOUR_SIMULATOR_LASER_H_
#define SAVIOUR_SIMULATOR_LASER_H_

#include <random>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/simulator/geometry.h"
#include "saviour/simulator/segment_index.h"

namespace saviour::simulator {

struct LaserOptions {
  int beams = 181;  // 2..1081, evenly spread over fov_rad, first at -fov/2
  double fov_rad = M_PI;
  double range_min_m = 0.1;
  double range_max_m = 20.0;
  double range_noise_stddev_m = 0.01;
  double mount_forward_m = 0.0;  // sensor position in front of the robot's centre
};

// Checks the options; an error names the bad field.
Status Validate(const LaserOptions& options);

class Laser {
 public:
  explicit Laser(const LaserOptions& options) : options_(options) {}

  double angle_min_rad() const { return -options_.fov_rad / 2; }
  double angle_increment_rad() const { return options_.fov_rad / (options_.beams - 1); }
  const LaserOptions& options() const { return options_; }

  // Fills `ranges_m` (resized to beams) for a robot at `robot_pose`; `bodies` are other robots.
  // Noise comes from `rng`; noisy ranges are clamped into [range_min_m, range_max_m].
  void Scan(const SegmentIndex& index, const Pose2& robot_pose, const std::vector<Circle>& bodies,
            std::mt19937_64* rng, std::vector<float>* ranges_m) const;

 private:
  LaserOptions options_;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_LASER_H_
