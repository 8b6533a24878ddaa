// Self-describing schemas for recorded topics, built from the IDL in the type registry:
// `ros2msg` text (with the "MSG: pkg/Type" sections of every dependency, as rosbag2 writes
// them) for ROS 2 standard types, and `omgidl` text (the type's IDL and its includes, with the
// preprocessor lines removed) for saviour_msgs. Pure functions of the registry; thread-safe.
#ifndef SAVIOUR_BAG_NODE_SCHEMAS_H_
#define SAVIOUR_BAG_NODE_SCHEMAS_H_

#include <string>

#include "saviour/dds/status.h"

namespace saviour::bag {

struct SchemaText {
  std::string name;      // "sensor_msgs/msg/LaserScan" or "saviour_msgs::msg::dds_::MapSegment_"
  std::string encoding;  // "ros2msg" or "omgidl"
  std::string data;
};

// The schema of a registry type given by ROS or DDS name; an error for unknown types.
Result<SchemaText> SchemaForType(const std::string& type_name);

}  // namespace saviour::bag

#endif  // SAVIOUR_BAG_NODE_SCHEMAS_H_
