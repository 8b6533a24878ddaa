// Conversions between the station's domain types (saviour/comstation) and the IDL messages.
// Only node/ code includes generated types. Pure functions.
#ifndef SAVIOUR_COMSTATION_NODE_CONVERSION_H_
#define SAVIOUR_COMSTATION_NODE_CONVERSION_H_

#include <map>
#include <string>
#include <vector>

#include "saviour/comstation/station_state.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/status.h"

namespace saviour::comstation {

Result<Pose2> FromPose(const geometry_msgs::msg::Pose& msg);
// Non-finite segments are dropped (counted in *dropped if given).
std::vector<Segment> FromLineSegments(const std::vector<saviour_msgs::msg::LineSegment>& lines,
                                      size_t* dropped = nullptr);
RobotStatusInfo FromRobotStatus(const saviour_msgs::msg::RobotStatus& msg);
VictimObservation FromVictimReport(const saviour_msgs::msg::VictimReport& msg);
std::vector<Link> FromLinkReport(const saviour_msgs::msg::LinkReport& msg);
// The simulator's radio state as each node's measured links (its row, links above the cutoff):
// what routing would report, for the --direct debugging mode only.
std::map<std::string, std::vector<Link>> LinksFromSignalMatrix(
    const saviour_msgs::msg::SignalMatrix& msg);
std::vector<Route> FromRouteTable(const saviour_msgs::msg::RouteTable& msg);
// Force arrows of navigation's markers (namespace "<robot>/force/<name>"): name -> vector.
std::map<std::string, Vec2> ForcesFromMarkers(const visualization_msgs::msg::MarkerArray& msg);

// An order as the OperatorCommand for `robot`, in that robot's own frame (`robot_from_map`).
// Victim decisions and teleop velocity samples are not commands (returns an error).
Result<saviour_msgs::msg::OperatorCommand> ToOperatorCommand(const Order& order,
                                                             const std::string& robot,
                                                             uint32_t command_id,
                                                             const Rigid2& robot_from_map,
                                                             int64_t stamp_ns);
geometry_msgs::msg::Twist ToTwist(double linear_mps, double angular_radps);
saviour_msgs::msg::VictimReport ToVictimReport(const VictimObservation& victim, int64_t stamp_ns);
nav_msgs::msg::OccupancyGrid ToOccupancyGrid(const OccupancyGrid& grid, int64_t stamp_ns);
// The merged segments (one LINE_LIST per robot colour), robots and victims for Foxglove.
visualization_msgs::msg::MarkerArray ToMarkers(
    const std::vector<MergedSegment>& segments,
    const std::vector<std::pair<std::string, Pose2>>& robots,
    const std::vector<std::pair<std::string, Vec2>>& victims, int64_t stamp_ns);

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_NODE_CONVERSION_H_
