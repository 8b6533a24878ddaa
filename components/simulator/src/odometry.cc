#include "saviour/simulator/odometry.h"

#include <cmath>

namespace saviour::simulator {

Odometry::Odometry(const OdometryNoise& noise, std::mt19937_64* rng) : noise_(noise) {
  std::normal_distribution<double> unit(0.0, 1.0);
  linear_scale_ = 1 + noise.linear_scale_stddev * unit(*rng);
  angular_scale_ = 1 + noise.angular_scale_stddev * unit(*rng);
}

void Odometry::Update(const WheelMotion& wheels, double dt_s, std::mt19937_64* rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  const double distance = std::abs(wheels.forward_m);
  const double turned = std::abs(wheels.yaw_rad);
  // Variance proportional to distance (and angle): the sum over steps is independent of the
  // step length.
  double forward = wheels.forward_m * linear_scale_;
  double yaw = wheels.yaw_rad * angular_scale_;
  if (distance > 0) {
    forward += noise_.linear_stddev_m_per_sqrt_m * std::sqrt(distance) * unit(*rng);
    yaw += noise_.yaw_stddev_rad_per_sqrt_m * std::sqrt(distance) * unit(*rng);
  }
  if (turned > 0) {
    yaw += noise_.yaw_stddev_rad_per_sqrt_rad * std::sqrt(turned) * unit(*rng);
  }
  // Midpoint integration of the measured arc.
  const double mid = pose_.yaw_rad + yaw / 2;
  pose_.x_m += forward * std::cos(mid);
  pose_.y_m += forward * std::sin(mid);
  pose_.yaw_rad = NormalizeAngle(pose_.yaw_rad + yaw);
  linear_mps_ = forward / dt_s;
  angular_radps_ = yaw / dt_s;
}

}  // namespace saviour::simulator
