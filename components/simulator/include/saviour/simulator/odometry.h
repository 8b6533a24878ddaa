// Wheel odometry with slip and drift: integrates what the wheels did (WheelMotion) with a
// per-robot systematic scale error (wheel radius, track width) drawn once, plus random errors
// whose variance grows with distance driven and angle turned, as real dead reckoning does.
// The pose is in the robot's odom frame, which starts at its start pose. Not thread-safe.
#ifndef SAVIOUR_SIMULATOR_ODOMETRY_H_
#define SAVIOUR_SIMULATOR_ODOMETRY_H_

#include <random>

#include "saviour/simulator/diff_drive.h"
#include "saviour/simulator/geometry.h"

namespace saviour::simulator {

struct OdometryNoise {
  double linear_scale_stddev = 0.01;          // systematic, fraction of distance
  double angular_scale_stddev = 0.02;         // systematic, fraction of angle turned
  double linear_stddev_m_per_sqrt_m = 0.01;   // random, per sqrt(m) driven
  double yaw_stddev_rad_per_sqrt_m = 0.005;   // random heading drift from driving
  double yaw_stddev_rad_per_sqrt_rad = 0.01;  // random heading error from turning
};

class Odometry {
 public:
  // Draws the robot's systematic errors from `rng`.
  Odometry(const OdometryNoise& noise, std::mt19937_64* rng);

  // Integrates one step of wheel motion lasting dt_s (> 0); noise from `rng`.
  void Update(const WheelMotion& wheels, double dt_s, std::mt19937_64* rng);

  const Pose2& pose() const { return pose_; }        // odom frame
  double linear_mps() const { return linear_mps_; }  // measured, base frame
  double angular_radps() const { return angular_radps_; }
  double linear_scale() const { return linear_scale_; }  // 1 + systematic error
  double angular_scale() const { return angular_scale_; }

 private:
  OdometryNoise noise_;
  double linear_scale_ = 1, angular_scale_ = 1;
  Pose2 pose_;
  double linear_mps_ = 0, angular_radps_ = 0;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_ODOMETRY_H_
