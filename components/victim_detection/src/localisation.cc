#include "saviour/victim_detection/localisation.h"

#include <algorithm>
#include <cmath>

namespace saviour::victims {

CameraModel CameraModel::FromHorizontalFov(int width, int height, double horizontal_fov_rad,
                                           double height_m, double mount_forward_m) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = (width / 2.0) / std::tan(horizontal_fov_rad / 2);
  // Pixel centres: column u covers [u, u + 1), so the optical axis is at (w - 1) / 2.
  c.cx = width / 2.0 - 0.5;
  c.cy = height / 2.0 - 0.5;
  c.height_m = height_m;
  c.mount_forward_m = mount_forward_m;
  return c;
}

double ColumnBearing(const CameraModel& camera, double u) {
  return std::atan2(camera.cx - u, camera.fx);
}

double DepthFromWidth(const CameraModel& camera, double width_px, double width_m) {
  return camera.fx * width_m / width_px;
}

std::optional<double> DepthFromFloorRow(const CameraModel& camera, double v) {
  if (v <= camera.cy + 1) return std::nullopt;
  return camera.height_m * camera.fy / (v - camera.cy);
}

Point2 RobotFromCamera(const CameraModel& camera, double u, double depth_m) {
  return {camera.mount_forward_m + depth_m, depth_m * (camera.cx - u) / camera.fx};
}

Point2 MapFromRobot(const Pose2D& pose, const Point2& p) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y};
}

std::optional<double> LaserRangeAlong(const ScanView& scan, double bearing_rad) {
  if (scan.ranges_m.empty() || !(scan.angle_increment_rad > 0)) return std::nullopt;
  const double index = (bearing_rad - scan.angle_min_rad) / scan.angle_increment_rad;
  const int n = static_cast<int>(scan.ranges_m.size());
  const int centre = static_cast<int>(std::lround(index));
  if (centre < 0 || centre >= n) return std::nullopt;
  std::optional<double> best;
  for (int i = std::max(0, centre - 1); i <= std::min(n - 1, centre + 1); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < scan.range_min_m || r > scan.range_max_m) continue;
    if (!best || r < *best) best = r;
  }
  return best;
}

Result<VictimFix> Localise(const CameraModel& camera, const VictimHypothesis& h, const Pose2D& pose,
                           const ScanView* scan, const LocalisationOptions& options) {
  if (!(camera.fx > 0 && camera.fy > 0)) return Status::Error("localise: camera has no intrinsics");
  const cv::Rect2d& box = h.anchor_box;
  if (!(box.width >= 2 && box.height >= 2) || !std::isfinite(box.x) || !std::isfinite(box.y)) {
    return Status::Error("localise: degenerate box");
  }
  // A box cut by the left or right image border has lost the width the range comes from.
  if (box.x < 1 || box.x + box.width > camera.width - 1) {
    return Status::Error("localise: box cut by the image border");
  }
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
    return Status::Error("localise: robot pose is not finite");
  }
  double depth;
  if (h.pose == BodyPose::kUpright) {
    // Take the head height that the box's top and the depth agree on, sitting or standing.
    // Rows from the optical axis up to the box's top edge (pixel-centre coordinates).
    const double head_rows = camera.cy - (box.y - 0.5);
    const double mean_width = 0.5 * (options.sitting_width_m + options.standing_width_m);
    const double rough = DepthFromWidth(camera, box.width, mean_width);
    const double head_m = camera.height_m + head_rows * rough / camera.fy;
    const bool standing = head_m > 0.5 * (options.sitting_height_m + options.standing_height_m);
    const double head_above_camera_m =
        (standing ? options.standing_height_m : options.sitting_height_m) - camera.height_m;
    // Only the trained detector's box is fitted to the head's top; the anchors made from stock
    // cascades' faces and bodies are scaled from their widths.
    const bool top_is_head = h.parts.empty() || h.parts.front().kind == PartKind::kUprightTrained;
    if (top_is_head && box.y >= 1 && head_above_camera_m > 0 && head_rows > 1) {
      // The head's height above the lens is the longer lever, and the box's width is the
      // detector's window scaled, which fits a standing figure's head and shoulders loosely.
      depth = camera.fy * head_above_camera_m / head_rows;
    } else {
      // A stock cascade's anchor, or the head cut by the image's top border: only the width.
      depth = DepthFromWidth(camera, box.width,
                             standing ? options.standing_width_m : options.sitting_width_m);
    }
  } else {
    // Lying on the floor: its height and where it touches the floor both tell the depth, and
    // must agree. The floor contact is the one to keep (the detector's box fits the figure's
    // bottom edge more tightly than its height); a box cut by the image's bottom border only
    // has the height.
    const double from_height = camera.fy * options.lying_height_m / box.height;
    const double bottom = box.y + box.height;  // pixel-edge coordinates
    if (bottom >= camera.height - 1) {
      depth = from_height;
    } else {
      const auto from_floor = DepthFromFloorRow(camera, bottom - 0.5);
      if (!from_floor) return Status::Error("localise: lying figure above the floor");
      const double ratio = std::max(from_height, *from_floor) / std::min(from_height, *from_floor);
      if (ratio > options.lying_depth_ratio) {
        return Status::Error("localise: lying figure's height and floor contact disagree");
      }
      depth = *from_floor;
    }
  }
  const double u = box.x + box.width / 2 - 0.5;  // pixel-centre convention of CameraModel
  VictimFix fix;
  fix.bearing_rad = ColumnBearing(camera, u);
  fix.depth_m = depth;
  fix.robot = RobotFromCamera(camera, u, depth);
  if (scan) {
    const double lx = fix.robot.x - scan->mount_forward_m, ly = fix.robot.y;
    const double laser_bearing = std::atan2(ly, lx), distance = std::hypot(lx, ly);
    if (auto wall = LaserRangeAlong(*scan, laser_bearing);
        wall && distance > *wall + options.laser_margin_m) {
      // Well behind what the laser sees along that bearing: no victim can be there, so the
      // detection (or its range) is wrong.
      return Status::Error("localise: estimate behind the wall the laser sees");
    }
  }
  fix.range_m = std::hypot(fix.robot.x, fix.robot.y);
  if (!(fix.range_m <= options.max_range_m)) {
    return Status::Error("localise: estimate beyond max_range_m");
  }
  fix.map = MapFromRobot(pose, fix.robot);
  return fix;
}

}  // namespace saviour::victims
