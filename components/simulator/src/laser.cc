#include "saviour/simulator/laser.h"

#include <algorithm>
#include <cmath>

namespace saviour::simulator {

Status Validate(const LaserOptions& o) {
  if (o.beams < 2 || o.beams > 1081) {
    return Status::Error("laser.beams must be in 2..1081");
  }
  if (!(o.fov_rad > 0 && o.fov_rad <= 2 * M_PI)) {
    return Status::Error("laser.fov_rad must be in (0, 2 pi]");
  }
  if (!(o.range_min_m >= 0 && o.range_max_m > o.range_min_m)) {
    return Status::Error("laser: need 0 <= range_min_m < range_max_m");
  }
  if (!(o.range_noise_stddev_m >= 0)) {
    return Status::Error("laser.range_noise_stddev_m < 0");
  }
  return Status();
}

void Laser::Scan(const SegmentIndex& index, const Pose2& robot_pose,
                 const std::vector<Circle>& bodies, std::mt19937_64* rng,
                 std::vector<float>* ranges_m) const {
  const Vec2 heading(std::cos(robot_pose.yaw_rad), std::sin(robot_pose.yaw_rad));
  const Vec2 origin = robot_pose.position() + heading * options_.mount_forward_m;
  const double max_range = options_.range_max_m;
  // Only bodies that can be within range are tested per beam.
  std::vector<const Circle*> near;
  for (const Circle& body : bodies) {
    if ((body.center - origin).norm() - body.radius_m < max_range) {
      near.push_back(&body);
    }
  }
  std::normal_distribution<double> noise(0.0, options_.range_noise_stddev_m);
  ranges_m->resize(options_.beams);
  for (int i = 0; i < options_.beams; ++i) {
    const double angle = robot_pose.yaw_rad + angle_min_rad() + i * angle_increment_rad();
    const Vec2 direction(std::cos(angle), std::sin(angle));
    double range = index.CastRay(origin, direction, max_range);
    for (const Circle* body : near) {
      if (auto t = RayCircleDistance(origin, direction, *body); t && *t < range) {
        range = *t;
      }
    }
    if (range < max_range) {
      // Draw noise only for returns, so the noise stream does not depend on free space.
      if (options_.range_noise_stddev_m > 0) {
        range += noise(*rng);
      }
      range = std::clamp(range, options_.range_min_m, max_range);
    }
    (*ranges_m)[i] = static_cast<float>(range);
  }
}

}  // namespace saviour::simulator
