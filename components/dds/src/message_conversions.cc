#include "saviour/dds/message_conversions.h"

#include <cmath>

namespace saviour::dds {

builtin_interfaces::msg::Time StampFromNs(int64_t time_ns) {
  int64_t sec = time_ns / 1'000'000'000;
  int64_t nsec = time_ns % 1'000'000'000;
  if (nsec < 0) {
    nsec += 1'000'000'000;
    --sec;
  }
  builtin_interfaces::msg::Time stamp;
  stamp.sec(static_cast<int32_t>(sec));
  stamp.nanosec(static_cast<uint32_t>(nsec));
  return stamp;
}

int64_t StampToNs(const builtin_interfaces::msg::Time& stamp) {
  return static_cast<int64_t>(stamp.sec()) * 1'000'000'000 + stamp.nanosec();
}

geometry_msgs::msg::Quaternion QuaternionFromYaw(double yaw_rad) {
  geometry_msgs::msg::Quaternion q;
  q.x(0.0);
  q.y(0.0);
  q.z(std::sin(yaw_rad / 2));
  q.w(std::cos(yaw_rad / 2));
  return q;
}

bool YawFromQuaternion(const geometry_msgs::msg::Quaternion& q, double* yaw_rad) {
  const double x = q.x(), y = q.y(), z = q.z(), w = q.w();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(w)) {
    return false;
  }
  const double norm = std::sqrt(x * x + y * y + z * z + w * w);
  if (std::abs(norm - 1.0) > 0.1) return false;
  *yaw_rad = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return true;
}

}  // namespace saviour::dds
