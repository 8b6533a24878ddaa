// Conversions between the SLAM library's types and Saviour's IDL messages, and the checks
// that keep bad sensor samples out of SegmentSlam. The only code besides slam_node.cc that
// touches generated types. Pure functions; thread-safe.
#ifndef SAVIOUR_SLAM_NODE_CONVERSION_H_
#define SAVIOUR_SLAM_NODE_CONVERSION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/message_conversions.h"
#include "saviour/slam/segment_map.h"
#include "saviour/slam/segment_slam.h"
#include "saviour/slam/types.h"

namespace saviour::slam {

// Stamps and yaw: the shared helpers (saviour/dds/message_conversions.h).
using dds::QuaternionFromYaw;
using dds::StampFromNs;
using dds::StampToNs;
using dds::YawFromQuaternion;

// Why a LaserScan was not handed to SLAM.
enum class ScanProblem {
  kNone = 0,
  kBadGeometry,     // angle_min/angle_increment/range_max not finite, increment <= 0, ...
  kWrongBeamCount,  // ranges disagree with angle_min/max/increment or with the expected count
  kTooManyNan,      // more than max_nan_fraction of the ranges are NaN
  kNoReturns,       // no beam has a valid return (all max-range, Inf or below range_min)
  kCount
};
// Short name for logs and counters: "bad_geometry", "wrong_beam_count", "nan", "no_returns".
const char* ScanProblemName(ScanProblem problem);

struct ScanCheckOptions {
  int expected_beams = 0;         // 0: any count consistent with the scan's own angles
  double max_nan_fraction = 0.1;  // NaN beams up to this fraction are treated as no return
};

// Converts `msg` into `scan` if it passes the checks; otherwise returns the problem and a
// human-readable `detail`. Ranges below range_min or not finite become NaN (no return); the
// library treats ranges >= max_range_m as no return too.
ScanProblem FromLaserScan(const sensor_msgs::msg::LaserScan& msg, const ScanCheckOptions& options,
                          LaserScan* scan, std::string* detail);

// Pose of the odometry message as a Pose2 in its odometry frame. False (with `detail`) if the
// position or orientation is not finite or the quaternion is not a rotation.
bool FromOdometry(const nav_msgs::msg::Odometry& msg, Pose2* pose, std::string* detail);

// map_from_robot as a PoseStamped in frame "map".
geometry_msgs::msg::PoseStamped ToPoseStamped(const Pose2& map_from_robot, int64_t stamp_ns);

// The SLAM pose as an Odometry in "map" with child "<robot>/base_link"; the twist is the
// wheel odometry's (base_link frame, so unchanged by the map correction).
nav_msgs::msg::Odometry ToMapOdometry(const Pose2& map_from_robot, int64_t stamp_ns,
                                      const std::string& robot_id,
                                      const geometry_msgs::msg::Twist& twist);

saviour_msgs::msg::LineSegment ToLineSegment(const Segment& segment);

saviour_msgs::msg::MapSegment ToMapSegment(const std::string& robot_id, uint32_t sequence_number,
                                           int64_t stamp_ns, const Pose2& map_from_robot,
                                           const std::vector<Segment>& segments);

// The alive segments of `map`.
saviour_msgs::msg::SegmentMap ToSegmentMap(const std::string& robot_id,
                                           uint32_t last_sequence_number, int64_t stamp_ns,
                                           const SegmentMap& map);

// The trajectory in "map", thinned so consecutive poses are at least `min_spacing_m` or
// 5 degrees apart (the last pose is always kept); each pose keeps its scan's stamp.
nav_msgs::msg::Path ToPath(const std::vector<TrajectoryPoint>& trajectory, int64_t stamp_ns,
                           double min_spacing_m);

// For viewers (Foxglove, RViz): the map's segments (LINE_LIST, ns "<robot>/segments"), the
// current pose (ARROW, "<robot>/pose") and the path (LINE_STRIP, "<robot>/trajectory").
visualization_msgs::msg::MarkerArray ToMarkers(const std::string& robot_id, int64_t stamp_ns,
                                               const SegmentMap& map, const Pose2& map_from_robot,
                                               const nav_msgs::msg::Path& path);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_NODE_CONVERSION_H_
