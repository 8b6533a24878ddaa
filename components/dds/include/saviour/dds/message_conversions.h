// Conversions every node needs between ROS message fields and plain values: stamps and
// nanoseconds, planar yaw and quaternions.
#ifndef SAVIOUR_DDS_MESSAGE_CONVERSIONS_H_
#define SAVIOUR_DDS_MESSAGE_CONVERSIONS_H_

#include <cstdint>

#include "saviour/dds/generated_types.h"

namespace saviour::dds {

// Nanoseconds (sim time or Unix epoch) to a stamp; nanosec stays in [0, 1e9) for negatives.
builtin_interfaces::msg::Time StampFromNs(int64_t time_ns);
int64_t StampToNs(const builtin_interfaces::msg::Time& stamp);

// A rotation about z.
geometry_msgs::msg::Quaternion QuaternionFromYaw(double yaw_rad);
// The yaw of a rotation (roll and pitch ignored). False if the quaternion is not finite or
// far from unit length.
bool YawFromQuaternion(const geometry_msgs::msg::Quaternion& q, double* yaw_rad);

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_MESSAGE_CONVERSIONS_H_
