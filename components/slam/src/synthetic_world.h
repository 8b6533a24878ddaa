// Test helper: a 2D world of wall segments and a ray-casting laser with seeded Gaussian range
// noise, for unit tests with known answers. Not part of the library's API.
#ifndef SAVIOUR_SLAM_SYNTHETIC_WORLD_H_
#define SAVIOUR_SLAM_SYNTHETIC_WORLD_H_

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam::testing {

struct Wall {
  Eigen::Vector2d a, b;
};

// An axis-aligned rectangle room [x0, x1] x [y0, y1] as four walls.
inline std::vector<Wall> Room(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}}, {{x1, y0}, {x1, y1}}, {{x1, y1}, {x0, y1}}, {{x0, y1}, {x0, y0}}};
}

// An L-shaped room with a pillar: corners of several directions, including a 30 degree wall.
inline std::vector<Wall> LRoom() {
  std::vector<Wall> w = {{{0, 0}, {10, 0}}, {{10, 0}, {10, 4}}, {{10, 4}, {5, 4}},
                         {{5, 4}, {5, 9}},  {{5, 9}, {0, 9}},   {{0, 9}, {0, 0}},
                         {{2, 5}, {3, 5}},  {{3, 5}, {3, 6}},   {{3, 6}, {2, 6}},
                         {{2, 6}, {2, 5}},  {{7, 1}, {8.73, 2}}};
  return w;
}

// A long corridor along x, 2 m wide, without visible ends.
inline std::vector<Wall> Corridor() { return {{{-100, -1}, {100, -1}}, {{-100, 1}, {100, 1}}}; }

// Casts `beams` rays over -90..90 deg (res 180/beams deg, as the CARMEN logs) from `pose`.
inline LaserScan Cast(const std::vector<Wall>& walls, const Pose2& pose, int beams, double noise_m,
                      std::mt19937* rng, double max_range_m = 50.0) {
  LaserScan scan;
  scan.angle_min_rad = -kPi / 2.0;
  scan.angle_increment_rad = DegToRad(beams >= 360 ? 0.5 : 1.0);
  scan.max_range_m = max_range_m;
  std::normal_distribution<double> noise(0.0, noise_m);
  for (int i = 0; i < beams; ++i) {
    const double a = pose.theta + scan.angle_min_rad + i * scan.angle_increment_rad;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const Eigen::Vector2d o = pose.translation();
    double best = max_range_m;
    for (const Wall& w : walls) {
      const Eigen::Vector2d e = w.b - w.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const Eigen::Vector2d ao = w.a - o;
      const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;
      const double s = (ao.x() * d.y() - ao.y() * d.x()) / den;
      if (t > 0 && s >= 0 && s <= 1 && t < best) best = t;
    }
    if (best < max_range_m && noise_m > 0) best += noise(*rng);
    scan.ranges_m.push_back(static_cast<float>(best));
  }
  return scan;
}

}  // namespace saviour::slam::testing

#endif  // SAVIOUR_SLAM_SYNTHETIC_WORLD_H_
