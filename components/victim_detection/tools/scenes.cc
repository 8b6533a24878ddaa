#include "scenes.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "saviour/simulator/building_generator.h"
#include "saviour/simulator/segment_index.h"

namespace saviour::victims {

namespace {

using simulator::Posture;
using simulator::SurfaceKind;
using simulator::Vec2;
using simulator::WorldSegment;

// Figure sizes of the simulator's camera (camera.cc FigureFor): width, height, photo fraction.
struct FigureSize {
  double width_m, height_m, photo_fraction;
};
FigureSize SizeOf(Posture p) {
  switch (p) {
    case Posture::kStanding:
      return {0.55, 1.70, 0.50};
    case Posture::kSitting:
      return {0.60, 1.15, 0.70};
    case Posture::kLying:
      return {1.70, 0.40, 0.50};
  }
  return {0.55, 1.70, 0.50};
}
// Rows of the photo that hold the head and shoulders (texture rows 0..120 of 205).
constexpr double kHeadShouldersOfPhoto = 0.585;

void AddBox(simulator::World* world, Vec2 centre, Vec2 size, SurfaceKind kind) {
  const Vec2 h = size / 2;
  const Vec2 c[4] = {centre + Vec2(-h.x(), -h.y()), centre + Vec2(h.x(), -h.y()),
                     centre + Vec2(h.x(), h.y()), centre + Vec2(-h.x(), h.y())};
  for (int i = 0; i < 4; ++i) world->segments.push_back({{c[i], c[(i + 1) % 4]}, kind});
}

// A triangle of rubble of about `r` around `p`.
void AddDebris(simulator::World* world, Vec2 p, double r) {
  const Vec2 c[3] = {p + Vec2(-r, 0), p + Vec2(r * 0.3, r), p + Vec2(r, -r * 0.4)};
  for (int i = 0; i < 3; ++i)
    world->segments.push_back({{c[i], c[(i + 1) % 3]}, SurfaceKind::kDebris});
}

const uint8_t kSkin[3] = {255, 0, 255}, kNonSkin[3] = {0, 255, 0};

}  // namespace

simulator::RgbaTexture SkinLabelTexture(const simulator::RgbaTexture& texture) {
  simulator::RgbaTexture out = texture;
  for (int y = 0; y < texture.height; ++y) {
    for (int x = 0; x < texture.width; ++x) {
      uint8_t* p = &out.rgba[(static_cast<size_t>(y) * texture.width + x) * 4];
      const int r = p[0], g = p[1], b = p[2];
      // The face and neck of the victim photo (measured on victim_person.png, in texture
      // fractions); the hairline above 0.09 is left out.
      const double s = (x + 0.5) / texture.width, t = (y + 0.5) / texture.height;
      const double ex = (s - 0.55) / 0.19, ey = (t - 0.2) / 0.16;
      const bool in_face = ex * ex + ey * ey < 1 && t > 0.09;
      const bool skin_colour = r > 95 && g > 40 && b > 20 && r > g + 15 && r > b + 15;
      const uint8_t* c = in_face && skin_colour ? kSkin : kNonSkin;
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
  }
  return out;
}

std::vector<SceneSpec> MakeSceneSpecs(int count, int empty_count, double min_m, double max_m,
                                      uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
  std::vector<SceneSpec> specs;
  for (int i = 0; i < count + empty_count; ++i) {
    SceneSpec s;
    s.index = i;
    s.victim = i < count;
    s.posture = static_cast<Posture>(i % 3);
    s.distance_m = uniform(min_m, max_m);
    s.bearing_rad = uniform(-0.42, 0.42);
    const bool back = s.posture != Posture::kLying && u01(rng) < 0.15;
    s.yaw_offset_rad = uniform(-1.0, 1.0) + (back ? M_PI : 0.0);
    if (s.posture == Posture::kLying) s.yaw_offset_rad = u01(rng) < 0.5 ? M_PI / 2 : -M_PI / 2;
    s.occluded = u01(rng) < 0.2;
    s.ambient = uniform(0.2, 0.5);
    s.light_range_m = uniform(3, 9);
    s.seed = rng();
    specs.push_back(s);
  }
  return specs;
}

SceneRenderer::SceneRenderer(std::vector<simulator::RgbaTexture> textures)
    : textures_(std::move(textures)) {
  for (const auto& t : textures_) label_textures_.push_back(SkinLabelTexture(t));
  laser_.range_noise_stddev_m = 0.01;
}

Scene SceneRenderer::Render(const SceneSpec& spec) const {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
  Scene scene;
  scene.spec = spec;
  scene.robot = {0, 0, 0};
  const Vec2 eye(camera_.mount_forward_m, 0);
  const Vec2 victim_at = eye + Vec2(spec.distance_m, spec.distance_m * std::tan(spec.bearing_rad));

  simulator::World world;
  world.name = "scene";
  const double back = victim_at.x() + uniform(0.6, 4.0);
  const double half_width = std::max(uniform(1.5, 4.0), std::abs(victim_at.y()) + 0.8);
  const double left = half_width * uniform(0.7, 1.3), right = -half_width * uniform(0.7, 1.3);
  const double lo_y = std::min(right, victim_at.y() - 0.8),
               hi_y = std::max(left, victim_at.y() + 0.8);
  world.segments.push_back({{{-1.5, lo_y}, {back, lo_y}}, SurfaceKind::kWall});
  world.segments.push_back({{{back, lo_y}, {back, hi_y}}, SurfaceKind::kWall});
  world.segments.push_back({{{back, hi_y}, {-1.5, hi_y}}, SurfaceKind::kWall});
  world.segments.push_back({{{-1.5, hi_y}, {-1.5, lo_y}}, SurfaceKind::kWall});
  world.wall_height_m = uniform(2.3, 3.0);
  if (u01(rng) < 0.6) {  // a closed door in the back wall
    const double y = uniform(lo_y + 0.6, hi_y - 0.6);
    world.segments.push_back(
        {{{back - 0.02, y - 0.45}, {back - 0.02, y + 0.45}}, SurfaceKind::kDoor});
  }
  if (u01(rng) < 0.6) {  // a closed door in a side wall
    const double x = uniform(0.5, back - 0.6), y = u01(rng) < 0.5 ? lo_y + 0.02 : hi_y - 0.02;
    world.segments.push_back({{{x - 0.45, y}, {x + 0.45, y}}, SurfaceKind::kDoor});
  }
  // Clutter away from the line of sight to the victim.
  auto clear_of_sight = [&](const Vec2& p, double r) {
    const Vec2 d = victim_at - eye;
    const double t = std::clamp((p - eye).dot(d) / d.squaredNorm(), 0.0, 1.2);
    return (eye + t * d - p).norm() > r + 0.6 && (p - Vec2(0, 0)).norm() > r + 0.7;
  };
  const int clutter = static_cast<int>(uniform(0, 4));
  std::vector<simulator::Circle> robots;
  for (int k = 0; k < clutter; ++k) {
    const Vec2 p(uniform(0.8, back - 0.4), uniform(lo_y + 0.4, hi_y - 0.4));
    const double kind = u01(rng);
    if (!clear_of_sight(p, 0.5)) continue;
    if (kind < 0.4) {
      AddBox(&world, p, {uniform(0.4, 1.2), uniform(0.4, 1.0)}, SurfaceKind::kObstacle);
    } else if (kind < 0.8) {
      AddDebris(&world, p, uniform(0.2, 0.5));
    } else {
      robots.push_back({p, 0.25});
    }
  }
  simulator::World unoccluded = world;
  if (spec.victim && spec.occluded) {
    const Vec2 at = victim_at - Vec2(uniform(0.3, 0.6), 0);
    if (spec.posture == Posture::kLying) {
      // Rubble over one end of a lying victim.
      const double side = u01(rng) < 0.5 ? -1 : 1;
      AddBox(&world, at + Vec2(0, side * 0.45), {0.3, 0.9}, SurfaceKind::kDebris);
    } else {
      AddBox(&world, at, {0.3, uniform(0.6, 1.2)}, SurfaceKind::kObstacle);
    }
  }
  if (spec.victim) {
    const Vec2 to_camera = eye - victim_at;
    const double yaw = std::atan2(to_camera.y(), to_camera.x()) + spec.yaw_offset_rad;
    simulator::Victim v{"victim", victim_at, yaw, spec.posture, 0};
    world.victims.push_back(v);
    unoccluded.victims.push_back(v);
  }
  simulator::CameraOptions options = camera_;
  options.ambient = spec.ambient;
  options.light_range_m = spec.light_range_m;
  const simulator::SegmentIndex index(world.segments);
  simulator::RgbImage image;
  simulator::Camera(options, textures_).Render(world, index, scene.robot, &image, robots);
  scene.rgb = cv::Mat(image.height, image.width, CV_8UC3, image.rgb.data()).clone();

  // Laser scan of the same room (the laser does not see victims).
  simulator::Laser(laser_).Scan(index, scene.robot, robots, &rng, &scene.scan);

  // Truth: skin labels from a flat-lit render with the label texture; victim pixels from the
  // difference with a render without the victim.
  scene.skin_labels = cv::Mat(image.height, image.width, CV_8UC1, cv::Scalar(0));
  if (!spec.victim) {
    scene.world = std::move(world);
    return scene;
  }
  simulator::CameraOptions flat = camera_;
  flat.ambient = 1.0;
  simulator::RgbImage label, without, unoccluded_image, unoccluded_without;
  simulator::Camera(flat, label_textures_).Render(world, index, scene.robot, &label, robots);
  simulator::World empty = world;
  empty.victims.clear();
  simulator::Camera(flat, label_textures_).Render(empty, index, scene.robot, &without, robots);
  const simulator::SegmentIndex unoccluded_index(unoccluded.segments);
  simulator::Camera(flat, label_textures_)
      .Render(unoccluded, unoccluded_index, scene.robot, &unoccluded_image, robots);
  simulator::World unoccluded_empty = unoccluded;
  unoccluded_empty.victims.clear();
  simulator::Camera(flat, label_textures_)
      .Render(unoccluded_empty, unoccluded_index, scene.robot, &unoccluded_without, robots);

  // The truth box, as the camera projects the figure (camera.cc).
  const double w = image.width, h = image.height;
  const double fx = (w / 2) / std::tan(camera_.horizontal_fov_rad / 2), fy = fx;
  const double cx = w / 2 - 0.5, cy = h / 2 - 0.5;
  const FigureSize size = SizeOf(spec.posture);
  const Vec2 rel = victim_at - eye;
  const double z = rel.x();
  const double u_center = cx - fx * rel.y() / z, half_w = fx * size.width_m / 2 / z;
  const double top = cy - fy * (size.height_m - camera_.height_m) / z;
  const double bottom = cy + fy * camera_.height_m / z;
  const double x0 = u_center - half_w + 0.5;  // pixel-edge coordinates
  if (spec.posture == Posture::kLying) {
    scene.anchor = {x0, top + 0.5, 2 * half_w, bottom - top};
  } else {
    scene.anchor = {x0, top + 0.5, 2 * half_w,
                    (bottom - top) * size.photo_fraction * kHeadShouldersOfPhoto};
  }
  const cv::Rect2d frame(0, 0, w, h);
  scene.in_view = (scene.anchor & frame).area() >= 0.8 * scene.anchor.area();

  int visible = 0, possible = 0;
  const cv::Rect anchor_px = cv::Rect(scene.anchor) & cv::Rect(0, 0, image.width, image.height);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const size_t i = (static_cast<size_t>(v) * image.width + u) * 3;
      const uint8_t* l = &label.rgb[i];
      const bool is_victim = !std::equal(l, l + 3, &without.rgb[i]);
      const bool could_be = !std::equal(&unoccluded_image.rgb[i], &unoccluded_image.rgb[i] + 3,
                                        &unoccluded_without.rgb[i]);
      if (anchor_px.contains({u, v})) {
        visible += is_victim;
        possible += could_be;
      }
      uint8_t& out = scene.skin_labels.at<uint8_t>(v, u);
      if (!is_victim) continue;
      if (std::equal(l, l + 3, kSkin)) {
        out = 255;
      } else if (l[0] == l[2] && l[0] > 0 && l[1] > 0 && std::abs(l[0] + l[1] - 255) <= 3) {
        out = 128;  // a blend of skin and non-skin labels at the face's edge
      }
    }
  }
  scene.visible_fraction = possible > 0 ? static_cast<double>(visible) / possible : 0;
  scene.world = std::move(world);
  return scene;
}

std::vector<Scene> SceneRenderer::RenderBuildingViews(int count, uint64_t seed) const {
  constexpr double kSide = 30;  // m, a few rooms on one or two corridors
  constexpr int kViewsPerBuilding = 20;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
  std::vector<Scene> views;
  while (static_cast<int>(views.size()) < count) {
    simulator::BuildingOptions building;
    building.width_m = building.height_m = kSide;
    building.corridor_spacing_m = 15;
    building.seed = rng();
    building.victims = 0;
    building.robot_starts = 0;
    simulator::World world = simulator::GenerateBuilding(building);
    const simulator::SegmentIndex walls(world.segments);
    // Clutter where it leaves a way round, and closed doors flush on both faces of some walls.
    const size_t wall_count = world.segments.size();
    for (int k = 0; k < 40; ++k) {
      const Vec2 p(uniform(1, kSide - 1), uniform(1, kSide - 1));
      if (walls.Clearance(p, 2) < 1.2) continue;
      if (u01(rng) < 0.5) {
        AddBox(&world, p, {uniform(0.4, 1.2), uniform(0.4, 1.0)}, SurfaceKind::kObstacle);
      } else {
        AddDebris(&world, p, uniform(0.2, 0.5));
      }
    }
    for (int k = 0; k < 12; ++k) {
      const simulator::Segment wall =
          world.segments[static_cast<size_t>(u01(rng) * wall_count) % wall_count].segment;
      const Vec2 along = wall.b - wall.a;
      const double length = along.norm();
      if (length < 1.4) continue;
      const Vec2 u = along / length, normal(-u.y(), u.x());
      const Vec2 centre = wall.a + along * uniform(0.6 / length, 1 - 0.6 / length);
      for (double side : {-0.02, 0.02}) {
        const Vec2 c = centre + side * normal;
        world.segments.push_back({{c - 0.45 * u, c + 0.45 * u}, SurfaceKind::kDoor});
      }
    }
    const simulator::SegmentIndex index(world.segments);
    for (int views_here = 0, attempt = 0;
         views_here < kViewsPerBuilding && attempt < 50 * kViewsPerBuilding &&
         static_cast<int>(views.size()) < count;
         ++attempt) {
      // Half the views from close to a wall, where a random heading often grazes it.
      const Vec2 p(uniform(0.5, kSide - 0.5), uniform(0.5, kSide - 0.5));
      const double clearance = index.Clearance(p, 3);
      if (clearance < 0.45 || (views_here % 2 == 0 && clearance > 0.9)) continue;
      Scene scene;
      scene.spec.index = static_cast<int>(views.size());
      scene.spec.victim = false;
      scene.spec.building_view = true;
      scene.spec.ambient = uniform(0.2, 0.5);
      scene.spec.light_range_m = uniform(3, 9);
      scene.spec.seed = rng();
      scene.robot = {p.x(), p.y(), uniform(-M_PI, M_PI)};
      // Up to two teammates in front, where they stand free.
      std::vector<simulator::Circle> robots;
      const int teammates = static_cast<int>(uniform(0, 3));
      for (int k = 0; k < teammates; ++k) {
        const double bearing = scene.robot.yaw_rad + uniform(-0.5, 0.5);
        const Vec2 at = p + uniform(1.0, 4.0) * Vec2(std::cos(bearing), std::sin(bearing));
        if (index.Clearance(at, 1) > 0.35) robots.push_back({at, 0.25});
      }
      simulator::CameraOptions options = camera_;
      options.ambient = scene.spec.ambient;
      options.light_range_m = scene.spec.light_range_m;
      simulator::RgbImage image;
      simulator::Camera(options, textures_).Render(world, index, scene.robot, &image, robots);
      scene.rgb = cv::Mat(image.height, image.width, CV_8UC3, image.rgb.data()).clone();
      scene.skin_labels = cv::Mat(image.height, image.width, CV_8UC1, cv::Scalar(0));
      std::mt19937_64 noise(scene.spec.seed);
      simulator::Laser(laser_).Scan(index, scene.robot, robots, &noise, &scene.scan);
      views.push_back(std::move(scene));
      ++views_here;
    }
  }
  // The world is left out of the views: the evaluation needs it only for a victim's position.
  return views;
}

}  // namespace saviour::victims
