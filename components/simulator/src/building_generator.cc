#include "saviour/simulator/building_generator.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "saviour/simulator/segment_index.h"

namespace saviour::simulator {

namespace {

struct Rect {
  double x0, y0, x1, y1;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

class Builder {
 public:
  Builder(const BuildingOptions& options, World* world)
      : o_(options), world_(world), rng_(options.seed) {}

  // A wall from a to b (axis-aligned) with one door gap of door_width_m at a random place.
  void WallWithDoor(const Vec2& a, const Vec2& b) {
    const double length = (b - a).norm();
    if (length < o_.door_width_m + 0.5) {
      Wall(a, b);
      return;
    }
    std::uniform_real_distribution<double> at(0.25, length - o_.door_width_m - 0.25);
    const double start = at(rng_);
    const Vec2 dir = (b - a) / length;
    Wall(a, a + dir * start);
    Wall(a + dir * (start + o_.door_width_m), b);
  }

  void Wall(const Vec2& a, const Vec2& b) {
    world_->segments.push_back({{a, b}, SurfaceKind::kWall});
  }

  // Splits `room` recursively; each dividing wall gets a door, so every room is reachable.
  void Split(const Rect& room) {
    const bool split_x = room.width() >= room.height();
    const double side = split_x ? room.width() : room.height();
    if (side < o_.max_room_m) {
      rooms_.push_back(room);
      return;
    }
    std::uniform_real_distribution<double> at(o_.min_room_m, side - o_.min_room_m);
    const double cut = at(rng_);
    if (split_x) {
      const double x = room.x0 + cut;
      WallWithDoor({x, room.y0}, {x, room.y1});
      Split({room.x0, room.y0, x, room.y1});
      Split({x, room.y0, room.x1, room.y1});
    } else {
      const double y = room.y0 + cut;
      WallWithDoor({room.x0, y}, {room.x1, y});
      Split({room.x0, room.y0, room.x1, y});
      Split({room.x0, y, room.x1, room.y1});
    }
  }

  void Build() {
    const double w = o_.width_m, h = o_.height_m, half = o_.corridor_width_m / 2;
    // Corridor centre lines; blocks of rooms fill the space between them.
    std::vector<double> xs, ys;
    for (double x = o_.corridor_spacing_m / 2; x < w; x += o_.corridor_spacing_m) {
      xs.push_back(x);
    }
    for (double y = o_.corridor_spacing_m / 2; y < h; y += o_.corridor_spacing_m) {
      ys.push_back(y);
    }
    // Outer walls.
    Wall({0, 0}, {w, 0});
    Wall({w, 0}, {w, h});
    Wall({w, h}, {0, h});
    Wall({0, h}, {0, 0});
    std::vector<double> bx{0}, by{0};
    for (double x : xs) {
      bx.push_back(x - half);
      bx.push_back(x + half);
    }
    for (double y : ys) {
      by.push_back(y - half);
      by.push_back(y + half);
    }
    bx.push_back(w);
    by.push_back(h);
    for (size_t i = 0; i + 1 < bx.size(); i += 2) {
      for (size_t j = 0; j + 1 < by.size(); j += 2) {
        const Rect block{bx[i], by[j], bx[i + 1], by[j + 1]};
        if (block.width() < 2 * o_.min_room_m || block.height() < 2 * o_.min_room_m) {
          continue;
        }
        // Block walls facing corridors, each with a door; the building's outer wall has none.
        if (block.y0 > 0) {
          WallWithDoor({block.x0, block.y0}, {block.x1, block.y0});
        }
        if (block.y1 < h) {
          WallWithDoor({block.x0, block.y1}, {block.x1, block.y1});
        }
        if (block.x0 > 0) {
          WallWithDoor({block.x0, block.y0}, {block.x0, block.y1});
        }
        if (block.x1 < w) {
          WallWithDoor({block.x1, block.y0}, {block.x1, block.y1});
        }
        Split(block);
      }
    }
    // The station and the robots at the first corridor crossing.
    const Vec2 crossing(xs.empty() ? w / 2 : xs.front(), ys.empty() ? h / 2 : ys.front());
    world_->station_position = crossing;
    for (int k = 0; k < o_.robot_starts; ++k) {
      RobotStart start;
      start.id = "robot" + std::to_string(k + 1);
      // Along the corridor, 1 m apart, heading away from the crossing.
      start.pose = {crossing.x() + 1.0 + k * 1.0, crossing.y() + (k % 2 ? 0.6 : -0.6), 0.0};
      world_->robot_starts.push_back(start);
    }
    PlaceVictims();
  }

  void PlaceVictims() {
    if (rooms_.empty()) {
      return;
    }
    const SegmentIndex index(world_->segments, 2.0);
    std::uniform_int_distribution<size_t> room_of(0, rooms_.size() - 1);
    std::uniform_real_distribution<double> unit(0, 1);
    std::uniform_int_distribution<int> posture(0, 2), appearance(0, 7);
    int placed = 0;
    for (int attempt = 0; placed < o_.victims && attempt < o_.victims * 50; ++attempt) {
      const Rect& r = rooms_[room_of(rng_)];
      const Vec2 p(r.x0 + unit(rng_) * r.width(), r.y0 + unit(rng_) * r.height());
      if (index.Clearance(p, 1.0) < 0.8) {
        continue;
      }
      Victim v;
      v.id = "victim" + std::to_string(++placed);
      v.position = p;
      v.yaw_rad = NormalizeAngle(unit(rng_) * 2 * M_PI);
      v.posture = static_cast<Posture>(posture(rng_));
      v.appearance_id = appearance(rng_);
      world_->victims.push_back(v);
    }
  }

 private:
  const BuildingOptions& o_;
  World* world_;
  std::mt19937_64 rng_;
  std::vector<Rect> rooms_;
};

}  // namespace

World GenerateBuilding(const BuildingOptions& options) {
  World world;
  world.name = "random_building";
  world.source = "generated:random_building seed=" + std::to_string(options.seed);
  world.radio.path_loss_exponent = 1.8;
  Builder(options, &world).Build();
  return world;
}

}  // namespace saviour::simulator
