#include "saviour/simulator/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saviour::simulator {

namespace {

struct Rgb {
  float r, g, b;
};

Rgb operator*(const Rgb& c, float k) { return {c.r * k, c.g * k, c.b * k}; }

// Deterministic value noise in [0, 1) from integer lattice coordinates.
float Hash(int x, int y, uint32_t seed) {
  uint32_t h = static_cast<uint32_t>(x) * 374761393u + static_cast<uint32_t>(y) * 668265263u +
               seed * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return static_cast<float>((h ^ (h >> 16)) & 0xffffff) / 16777216.0f;
}

// Smooth noise at a real position (bilinear between lattice values).
float Noise(double x, double y, uint32_t seed) {
  const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
  const float fx = static_cast<float>(x - ix), fy = static_cast<float>(y - iy);
  const float a = Hash(ix, iy, seed), b = Hash(ix + 1, iy, seed);
  const float c = Hash(ix, iy + 1, seed), d = Hash(ix + 1, iy + 1, seed);
  return (a + (b - a) * fx) + ((c + (d - c) * fx) - (a + (b - a) * fx)) * fy;
}

double SurfaceHeight(SurfaceKind kind, double wall_height_m) {
  switch (kind) {
    case SurfaceKind::kWall:
    case SurfaceKind::kDoor:
      return wall_height_m;
    case SurfaceKind::kObstacle:
      return 0.75;
    case SurfaceKind::kDebris:
      return 0.45;
  }
  return wall_height_m;
}

// Surface colour at position `s_m` along the segment and height `h_m` above the floor.
Rgb SurfaceColour(SurfaceKind kind, uint32_t segment, double s_m, double h_m) {
  switch (kind) {
    case SurfaceKind::kWall: {
      if (h_m < 0.1) {
        return {70, 62, 55};  // skirting board
      }
      // Each wall a slightly different paint, plaster grain, a rail at 1 m.
      const float tint = Hash(static_cast<int>(segment), 0, 7) * 0.12f;
      const float grain = 0.9f + 0.1f * Noise(s_m * 6, h_m * 6, segment);
      Rgb paint{(184 - 40 * tint) * grain, (192 + 20 * tint) * grain, (186 + 30 * tint) * grain};
      if (std::abs(h_m - 1.0) < 0.03) {
        paint = paint * 0.7f;
      }
      return paint;
    }
    case SurfaceKind::kDoor: {
      if (h_m > 2.0) {
        return {184, 192, 186};  // wall above the door
      }
      const float grain = 0.8f + 0.2f * Noise(s_m * 40, h_m * 3, segment);
      return Rgb{118, 74, 40} * grain;
    }
    case SurfaceKind::kObstacle: {
      const float grain = 0.85f + 0.15f * Noise(s_m * 10, h_m * 10, segment);
      return Rgb{80, 92, 112} * grain;
    }
    case SurfaceKind::kDebris: {
      const float grain = 0.55f + 0.45f * Noise(s_m * 14, h_m * 14, segment + 99);
      return Rgb{128, 120, 110} * grain;
    }
  }
  return {255, 0, 255};
}

Rgb FloorColour(double x_m, double y_m) {
  // 0.5 m tiles in two greys with grout, a little noise.
  const double u = x_m * 2, v = y_m * 2;
  const double fu = u - std::floor(u), fv = v - std::floor(v);
  if (fu < 0.04 || fv < 0.04) {
    return {82, 84, 88};
  }
  const bool dark = (static_cast<int>(std::floor(u)) + static_cast<int>(std::floor(v))) & 1;
  const float grain = 0.92f + 0.08f * Noise(x_m * 9, y_m * 9, 3);
  return (dark ? Rgb{112, 118, 124} : Rgb{138, 142, 146}) * grain;
}

// Bilinear sample of `texture` at (s, t) in [0, 1]^2; returns alpha in [0, 1].
float SampleBilinear(const RgbaTexture& texture, double s, double t, Rgb* colour) {
  const double x = std::clamp(s * texture.width - 0.5, 0.0, texture.width - 1.0);
  const double y = std::clamp(t * texture.height - 0.5, 0.0, texture.height - 1.0);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, texture.width - 1), y1 = std::min(y0 + 1, texture.height - 1);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  float out[4];
  for (int c = 0; c < 4; ++c) {
    auto at = [&](int px, int py) {
      return static_cast<float>(
          texture.rgba[(static_cast<size_t>(py) * texture.width + px) * 4 + c]);
    };
    const float top = at(x0, y0) + (at(x1, y0) - at(x0, y0)) * fx;
    const float bottom = at(x0, y1) + (at(x1, y1) - at(x0, y1)) * fx;
    out[c] = top + (bottom - top) * fy;
  }
  *colour = {out[0], out[1], out[2]};
  return out[3] / 255.0f;
}

struct Figure {
  double width_m, height_m;
  double photo_fraction;  // the top (or, lying, the head end) part showing the photo
  bool lying;
};

Figure FigureFor(Posture posture) {
  const VictimFigureSize size = FigureSizeOf(posture);
  const bool lying = posture == Posture::kLying;
  return {size.width_m, size.height_m, posture == Posture::kSitting ? 0.70 : 0.50, lying};
}

}  // namespace

VictimFigureSize FigureSizeOf(Posture posture) {
  switch (posture) {
    case Posture::kStanding:
      return {0.55, 1.70};
    case Posture::kSitting:
      return {0.60, 1.15};
    case Posture::kLying:
      return {1.70, 0.40};
  }
  return {0.55, 1.70};
}

Status Validate(const CameraOptions& o) {
  if (o.width < 16 || o.height < 16 || o.width > 4096 || o.height > 4096) {
    return Status::Error("camera: width and height must be in 16..4096");
  }
  if (!(o.horizontal_fov_rad > 0.1 && o.horizontal_fov_rad < 3.0)) {
    return Status::Error("camera.horizontal_fov_rad must be in (0.1, 3.0)");
  }
  if (!(o.height_m > 0 && o.max_range_m > 0 && o.image_rate_hz > 0 && o.compressed_rate_hz > 0)) {
    return Status::Error("camera: height_m, max_range_m and rates must be > 0");
  }
  if (!(o.ambient >= 0 && o.ambient <= 1 && o.light_range_m > 0)) {
    return Status::Error("camera: need 0 <= ambient <= 1 and light_range_m > 0");
  }
  return Status();
}

Camera::Camera(const CameraOptions& options, std::vector<RgbaTexture> victim_textures)
    : options_(options), textures_(std::move(victim_textures)) {}

void Camera::Render(const World& world, const SegmentIndex& index, const Pose2& robot_pose,
                    RgbImage* image, const std::vector<Circle>& other_robots) const {
  const int w = options_.width, h = options_.height;
  image->width = w;
  image->height = h;
  image->rgb.assign(static_cast<size_t>(w) * h * 3, 0);
  std::vector<float> depth(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());

  const double fx = (w / 2.0) / std::tan(options_.horizontal_fov_rad / 2), fy = fx;
  const double cx = w / 2.0 - 0.5, cy = h / 2.0 - 0.5;
  const double cam_h = options_.height_m, ceiling_h = world.wall_height_m;
  const Vec2 heading(std::cos(robot_pose.yaw_rad), std::sin(robot_pose.yaw_rad));
  const Vec2 left(-heading.y(), heading.x());
  const Vec2 eye = robot_pose.position() + heading * options_.mount_forward_m;
  auto light = [&](double distance_m) {
    const double q = distance_m / options_.light_range_m;
    return static_cast<float>(options_.ambient + (1 - options_.ambient) / (1 + q * q));
  };
  auto put = [&](int u, int v, const Rgb& c) {
    uint8_t* p = &image->rgb[(static_cast<size_t>(v) * w + u) * 3];
    p[0] = static_cast<uint8_t>(std::clamp(c.r, 0.0f, 255.0f));
    p[1] = static_cast<uint8_t>(std::clamp(c.g, 0.0f, 255.0f));
    p[2] = static_cast<uint8_t>(std::clamp(c.b, 0.0f, 255.0f));
  };

  // Floor and ceiling: each row is one depth (z, along the optical axis).
  for (int v = 0; v < h; ++v) {
    const bool floor = v > cy;
    const double rise = floor ? cam_h : ceiling_h - cam_h;
    const double z = rise * fy / std::abs(v - cy);
    if (z > options_.max_range_m) {
      continue;  // black in the distance
    }
    for (int u = 0; u < w; ++u) {
      const Vec2 p = eye + z * (heading + left * ((cx - u) / fx));
      const double distance = z * std::sqrt(1 + std::pow((cx - u) / fx, 2));
      const Rgb c = floor ? FloorColour(p.x(), p.y()) : Rgb{206, 206, 200};
      put(u, v, c * light(distance));
      depth[static_cast<size_t>(v) * w + u] = static_cast<float>(z);
    }
  }

  // Vertical surfaces, column by column, nearest first; a full-height wall ends the column.
  std::vector<SegmentIndex::RayHit> hits;
  for (int u = 0; u < w; ++u) {
    const Vec2 ray = heading + left * ((cx - u) / fx);  // forward component 1
    const double ray_norm = ray.norm();
    const Vec2 direction = ray / ray_norm;
    index.RayHits(eye, direction, options_.max_range_m * ray_norm, &hits);
    for (const auto& hit : hits) {
      const WorldSegment& segment = index.segments()[hit.segment];
      const double z = hit.distance_m / ray_norm;
      if (z > options_.max_range_m) {
        break;
      }
      const double top_h = SurfaceHeight(segment.kind, world.wall_height_m);
      const Vec2 edge = segment.segment.b - segment.segment.a;
      const double edge_norm = edge.norm();
      const Vec2 point = eye + direction * hit.distance_m;
      const double s = (point - segment.segment.a).norm();
      // Lambert-like: surfaces seen head-on are brighter than grazing ones.
      const double facing = edge_norm > 0 ? std::abs(Cross(edge / edge_norm, direction)) : 1.0;
      const float shade = light(hit.distance_m) * static_cast<float>(0.6 + 0.4 * facing);
      const int v0 = std::max(0, static_cast<int>(std::ceil(cy - fy * (top_h - cam_h) / z)));
      const int v1 = std::min(h - 1, static_cast<int>(std::floor(cy + fy * cam_h / z)));
      for (int v = v0; v <= v1; ++v) {
        float& d = depth[static_cast<size_t>(v) * w + u];
        if (z >= d) {
          continue;
        }
        d = static_cast<float>(z);
        const double height = cam_h + (cy - v) * z / fy;
        put(u, v, SurfaceColour(segment.kind, hit.segment, s, height) * shade);
      }
      if (top_h >= world.wall_height_m) {
        break;
      }
    }
  }

  // Other robots: billboards of their footprint's width, a red body under a black laser.
  for (const Circle& robot : other_robots) {
    const Vec2 rel = robot.center - eye;
    const double z = rel.dot(heading) - robot.radius_m;  // the near side of the body
    if (z < 0.1 || z > options_.max_range_m) {
      continue;
    }
    const double u_center = cx - fx * rel.dot(left) / z, half_w = fx * robot.radius_m / z;
    const int u0 = std::max(0, static_cast<int>(std::ceil(u_center - half_w)));
    const int u1 = std::min(w - 1, static_cast<int>(std::floor(u_center + half_w)));
    const double body_top_h = 0.32, laser_top_h = 0.5;
    const int v0 = std::max(0, static_cast<int>(std::ceil(cy - fy * (laser_top_h - cam_h) / z)));
    const int v1 = std::min(h - 1, static_cast<int>(std::floor(cy + fy * cam_h / z)));
    const float shade = light(rel.norm());
    for (int v = v0; v <= v1; ++v) {
      const double height = cam_h + (cy - v) * z / fy;
      for (int u = u0; u <= u1; ++u) {
        const double s = (u - (u_center - half_w)) / (2 * half_w);
        if (height > body_top_h && std::abs(s - 0.5) > 0.15) {
          continue;  // the laser is narrow
        }
        float& d = depth[static_cast<size_t>(v) * w + u];
        if (z >= d) {
          continue;
        }
        d = static_cast<float>(z);
        const bool wheel = height < 0.12 && (s < 0.25 || s > 0.75);
        const Rgb colour = height > body_top_h ? Rgb{30, 30, 34}
                           : wheel             ? Rgb{24, 24, 24}
                                               : Rgb{172, 32, 26};
        put(u, v, colour * shade);
      }
    }
  }

  // Victims: upright billboards facing the camera, depth-tested.
  for (const Victim& victim : world.victims) {
    const Vec2 rel = victim.position - eye;
    const double z = rel.dot(heading);
    if (z < 0.3 || z > options_.max_range_m) {
      continue;
    }
    const Figure figure = FigureFor(victim.posture);
    const double u_center = cx - fx * rel.dot(left) / z;
    const double half_w = fx * figure.width_m / 2 / z;
    const int u0 = std::max(0, static_cast<int>(std::ceil(u_center - half_w)));
    const int u1 = std::min(w - 1, static_cast<int>(std::floor(u_center + half_w)));
    const double top = cy - fy * (figure.height_m - cam_h) / z, bottom = cy + fy * cam_h / z;
    const int v0 = std::max(0, static_cast<int>(std::ceil(top)));
    const int v1 = std::min(h - 1, static_cast<int>(std::floor(bottom)));
    if (u0 > u1 || v0 > v1) {
      continue;
    }
    const Vec2 facing(std::cos(victim.yaw_rad), std::sin(victim.yaw_rad));
    // Upright victims face along their yaw; lying ones lie face up, seen from the side.
    const bool front = figure.lying || facing.dot(-rel) >= 0;
    // A lying victim's head points along its yaw: to the image's left or right.
    const bool head_left = facing.dot(left) > 0;
    const RgbaTexture* texture =
        textures_.empty() ? nullptr : &textures_[victim.appearance_id % textures_.size()];
    const float shade = light(rel.norm());
    for (int v = v0; v <= v1; ++v) {
      const double t = (v - top) / (bottom - top);  // 0 at the top, 1 at the floor
      for (int u = u0; u <= u1; ++u) {
        float& d = depth[static_cast<size_t>(v) * w + u];
        if (z >= d) {
          continue;
        }
        double s = (u - (u_center - half_w)) / (2 * half_w);  // 0 left, 1 right
        // Figure coordinates: a along the body from the head end, b across it.
        double a = t, b = s;
        if (figure.lying) {
          a = head_left ? s : 1 - s;
          b = head_left ? 1 - t : t;
        }
        Rgb colour;
        if (a < figure.photo_fraction) {
          const double ta = a / figure.photo_fraction;
          float alpha = 0;
          Rgb photo{0, 0, 0};
          if (texture) {
            alpha = SampleBilinear(*texture, b, ta, &photo);
          } else {
            // No photo: a skin-coloured head over an orange body.
            const double dx = (b - 0.5) / 0.22, dy = (ta - 0.22) / 0.2;
            if (dx * dx + dy * dy < 1) {
              photo = {224, 172, 140};
              alpha = 1;
            } else if (ta > 0.42 && std::abs(b - 0.5) < 0.45) {
              photo = {210, 95, 40};
              alpha = 1;
            }
          }
          if (alpha < 0.5f) {
            continue;
          }
          if (!front) {
            photo = ta < 0.42 ? Rgb{74, 52, 36} : Rgb{196, 90, 40};  // back: hair, suit
          }
          colour = photo;
        } else {
          // Legs: two trouser legs below the photo.
          const bool leg = (b > 0.18 && b < 0.47) || (b > 0.53 && b < 0.82);
          if (!leg) {
            continue;
          }
          colour = {46, 52, 78};
        }
        d = static_cast<float>(z);
        put(u, v, colour * shade);
      }
    }
  }
}

}  // namespace saviour::simulator
