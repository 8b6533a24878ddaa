#include "saviour/simulator/explorable_area.h"

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "saviour/simulator/segment_index.h"

namespace saviour::simulator {

double ExplorableArea(const World& world, double cell_m, double range_max_m) {
  if (world.robot_starts.empty() || cell_m <= 0) return 0;
  Vec2 lo, hi;
  world.Bounds(&lo, &hi);
  const int width = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_m)) + 1;
  const int height = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_m)) + 1;
  const SegmentIndex index(world.segments, 1.0, world.wall_thickness_m);
  auto centre = [&](int x, int y) -> Vec2 { return lo + cell_m * Vec2(x + 0.5, y + 0.5); };
  const Vec2 start = world.robot_starts.front().pose.position();
  const int sx = static_cast<int>(std::floor((start.x() - lo.x()) / cell_m));
  const int sy = static_cast<int>(std::floor((start.y() - lo.y()) / cell_m));
  if (sx < 0 || sy < 0 || sx >= width || sy >= height) return 0;
  // The floor: cell centres joined to their 4 neighbours by unobstructed moves.
  std::vector<uint8_t> reachable(static_cast<size_t>(width) * height, 0);
  std::vector<std::pair<int, int>> stack{{sx, sy}}, floor;
  reachable[static_cast<size_t>(sy) * width + sx] = 1;
  const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    floor.push_back({x, y});
    for (int k = 0; k < 4; ++k) {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
      uint8_t& r = reachable[static_cast<size_t>(ny) * width + nx];
      if (r) continue;
      const Vec2 direction(dx[k], dy[k]);
      if (index.CastRay(centre(x, y), direction, cell_m) < cell_m) continue;  // a wall between
      r = 1;
      stack.push_back({nx, ny});
    }
  }
  // What a laser on that floor can sweep, marked as the simulator marks explored cells
  // (Simulation::MarkExplored: 90 beams, cell/2 steps up to the return).
  std::vector<uint8_t> swept(reachable.size(), 0);
  int64_t count = 0;
  constexpr int kBeams = 90;
  for (const auto& [x, y] : floor) {
    const Vec2 from = centre(x, y);
    for (int b = 0; b < kBeams; ++b) {
      const double angle = 2 * M_PI * b / kBeams;
      const Vec2 direction(std::cos(angle), std::sin(angle));
      const double range = index.CastRay(from, direction, range_max_m);
      for (double t = 0; t < range; t += cell_m / 2) {
        const Vec2 p = from + t * direction - lo;
        const int cx = static_cast<int>(std::floor(p.x() / cell_m));
        const int cy = static_cast<int>(std::floor(p.y() / cell_m));
        if (cx < 0 || cy < 0 || cx >= width || cy >= height) break;
        uint8_t& c = swept[static_cast<size_t>(cy) * width + cx];
        if (!c) {
          c = 1;
          ++count;
        }
      }
    }
  }
  return static_cast<double>(count) * cell_m * cell_m;
}

}  // namespace saviour::simulator
