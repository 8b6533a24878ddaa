// ROS 2 naming rules for topics, namespaces and nodes, and the mapping onto DDS topic names
// ("/robot1/scan" <-> "rt/robot1/scan"). Pure functions.
#ifndef SAVIOUR_DDS_NAMES_H_
#define SAVIOUR_DDS_NAMES_H_

#include <string>

#include "saviour/dds/status.h"

namespace saviour::dds {

// Resolves `topic` against a node's namespace and name: "scan" in "/robot1" is
// "/robot1/scan", "/clock" stays, "~/debug" is "/robot1/slam/debug". Rejects names ROS 2
// rejects (empty, "//", trailing "/", characters other than [A-Za-z0-9_/~], a token starting
// with a digit).
Result<std::string> ResolveTopicName(const std::string& topic, const std::string& node_namespace,
                                     const std::string& node_name);

// A valid namespace: "" or "/" -> "/", "robot1" -> "/robot1".
Result<std::string> NormalizeNamespace(const std::string& ns);

// "/robot1/scan" -> "rt/robot1/scan".
std::string DdsTopicName(const std::string& ros_topic);
// "rt/robot1/scan" -> "/robot1/scan"; names without the ROS prefix are returned unchanged.
std::string RosTopicName(const std::string& dds_topic);

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_NAMES_H_
