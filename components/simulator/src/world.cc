#include "saviour/simulator/world.h"

namespace saviour::simulator {

const char* PostureName(Posture posture) {
  switch (posture) {
    case Posture::kLying:
      return "lying";
    case Posture::kSitting:
      return "sitting";
    case Posture::kStanding:
      return "standing";
  }
  return "?";
}

void World::Bounds(Vec2* min, Vec2* max) const {
  Vec2 lo = station_position, hi = station_position;
  auto add = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& s : segments) {
    add(s.segment.a);
    add(s.segment.b);
  }
  for (const auto& v : victims) {
    add(v.position);
  }
  for (const auto& r : robot_starts) {
    add(r.pose.position());
  }
  *min = lo;
  *max = hi;
}

}  // namespace saviour::simulator
