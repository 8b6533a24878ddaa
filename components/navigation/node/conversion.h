// Messages to and from the navigation library's plain types.
#ifndef SAVIOUR_NAVIGATION_NODE_CONVERSION_H_
#define SAVIOUR_NAVIGATION_NODE_CONVERSION_H_

#include <map>
#include <string>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/status.h"
#include "saviour/navigation/navigator.h"

namespace saviour::navigation {

// The robot's pose from a PoseStamped; an error for a non-finite position or a bad quaternion.
Result<Pose2> FromPoseStamped(const geometry_msgs::msg::PoseStamped& msg);
Result<Pose2> FromPose(const geometry_msgs::msg::Pose& msg);

// Finite segments of a MapSegment/SegmentMap (the rest are dropped).
std::vector<Segment2> FromLineSegments(const std::vector<saviour_msgs::msg::LineSegment>& lines);

// An operator order; an error for an unknown kind or mode, or a non-finite goal.
Result<Order> FromOperatorCommand(const saviour_msgs::msg::OperatorCommand& msg);

// Accessibility input: the neighbours a LinkReport lists, placed where they were last heard of
// (`positions`: node id -> map position; unknown ones are skipped).
std::vector<Neighbour> FromLinkReport(const saviour_msgs::msg::LinkReport& msg,
                                      const std::map<std::string, Vec2>& positions);

// One arrow per force (and the total) from the robot, for the operator's view.
visualization_msgs::msg::MarkerArray ForceMarkers(const std::string& robot_id, const Pose2& pose,
                                                  const ForceBreakdown& forces, int64_t stamp_ns);

geometry_msgs::msg::PoseArray ToPoseArray(const std::vector<Vec2>& points, int64_t stamp_ns);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_NODE_CONVERSION_H_
