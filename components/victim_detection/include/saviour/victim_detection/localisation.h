// Localisation of a victim hypothesis: image column -> bearing (camera intrinsics and mount)
// -> range (the figure's apparent size or its floor contact, checked against the laser range
// along that bearing: a victim cannot be behind the wall the laser sees) -> robot frame -> map
// frame (the robot's pose). Pure functions; thread-safe.
#ifndef SAVIOUR_VICTIM_DETECTION_LOCALISATION_H_
#define SAVIOUR_VICTIM_DETECTION_LOCALISATION_H_

#include <optional>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/victim_detection/body_parts.h"

namespace saviour::victims {

struct Point2 {
  double x = 0, y = 0;
};

// A planar pose: position in m, yaw in rad counter-clockwise from +x.
struct Pose2D {
  double x = 0, y = 0, yaw = 0;
};

// A pinhole camera looking level along the robot's x axis (optical frame: z forward, x right,
// y down), mounted `mount_forward_m` ahead of the robot's centre, `height_m` above the floor.
struct CameraModel {
  int width = 320, height = 240;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels (CameraInfo K)
  double height_m = 0.8;
  double mount_forward_m = 0.2;
  // The simulator's camera: square pixels, principal point at the image centre.
  static CameraModel FromHorizontalFov(int width, int height, double horizontal_fov_rad,
                                       double height_m, double mount_forward_m);
};

// A laser scan in the robot frame: beam i at angle_min + i * increment (counter-clockwise),
// from a laser `mount_forward_m` ahead of the robot's centre.
struct ScanView {
  double angle_min_rad = 0, angle_increment_rad = 0;
  double range_min_m = 0, range_max_m = 0;
  double mount_forward_m = 0;
  std::vector<float> ranges_m;
};

struct LocalisationOptions {
  // Head-and-shoulders width and head height of an upright victim: sitting and standing
  // figures differ, and the height of the head above the floor tells them apart. The depth
  // comes from the head's height above the lens (the box's top row) when the hypothesis is
  // anchored on the trained upright detector (or has no parts); from the width when the head
  // is cut by the image's top border or the anchor was scaled from a stock cascade's part.
  double sitting_width_m = 0.60, sitting_height_m = 1.15;
  double standing_width_m = 0.55, standing_height_m = 1.70;
  double lying_length_m = 1.7;  // a lying victim's length ...
  double lying_height_m = 0.4;  // ... and height on its side
  // A lying figure's two depths (from its height, from its floor contact) disagreeing by more
  // than this ratio is not a figure on the floor: structure on a wall, a box's edge.
  double lying_depth_ratio = 1.4;
  double max_range_m = 8.0;  // farther estimates are rejected
  // An estimate more than this beyond the laser's range along its bearing is rejected. Not
  // less: the laser also hits low obstacles that hide only a victim's legs.
  double laser_margin_m = 1.0;
};

struct VictimFix {
  double bearing_rad = 0;  // robot frame, from the camera, left positive
  double depth_m = 0;      // along the optical axis
  double range_m = 0;      // from the robot's centre
  Point2 robot;            // robot frame (x forward, y left)
  Point2 map;
};

// Bearing of image column `u` (pixels, left positive), in the camera's frame.
double ColumnBearing(const CameraModel& camera, double u);
// Depth of an object `width_m` wide that spans `width_px` columns.
double DepthFromWidth(const CameraModel& camera, double width_px, double width_m);
// Depth of the floor seen at image row `v`; nullopt at or above the horizon.
std::optional<double> DepthFromFloorRow(const CameraModel& camera, double v);
// Point `depth_m` along the ray of column `u`, in the robot frame.
Point2 RobotFromCamera(const CameraModel& camera, double u, double depth_m);
Point2 MapFromRobot(const Pose2D& map_from_robot, const Point2& robot);
// The laser's range along the robot-frame bearing `bearing_rad` seen from the laser (smallest
// valid return of the three nearest beams); nullopt outside the scan or with no valid return.
std::optional<double> LaserRangeAlong(const ScanView& scan, double bearing_rad);

// Localises one hypothesis. Fails (with the reason) on a degenerate box, a box cut by the left
// or right image border, a camera model without intrinsics, a lying figure whose depths
// disagree (or that ends above the horizon), an estimate beyond max_range_m, or one more than
// laser_margin_m behind the laser's range along its bearing.
Result<VictimFix> Localise(const CameraModel& camera, const VictimHypothesis& hypothesis,
                           const Pose2D& map_from_robot, const ScanView* scan,
                           const LocalisationOptions& options);

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_LOCALISATION_H_
