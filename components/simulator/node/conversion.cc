#include "conversion.h"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "saviour/dds/message_conversions.h"

namespace saviour::simulator {

void FillLaserScan(const Laser& laser, const std::vector<float>& ranges_m, int64_t stamp_ns,
                   const std::string& robot_id, double scan_period_s,
                   sensor_msgs::msg::LaserScan* scan) {
  scan->header().stamp(dds::StampFromNs(stamp_ns));
  scan->header().frame_id(robot_id + "/laser");
  const LaserOptions& o = laser.options();
  scan->angle_min(static_cast<float>(laser.angle_min_rad()));
  scan->angle_max(
      static_cast<float>(laser.angle_min_rad() + (o.beams - 1) * laser.angle_increment_rad()));
  scan->angle_increment(static_cast<float>(laser.angle_increment_rad()));
  scan->time_increment(0.0f);  // all beams are cast at the same instant
  scan->scan_time(static_cast<float>(scan_period_s));
  scan->range_min(static_cast<float>(o.range_min_m));
  scan->range_max(static_cast<float>(o.range_max_m));
  scan->ranges().assign(ranges_m.begin(), ranges_m.end());
  scan->intensities().clear();
}

nav_msgs::msg::Odometry ToOdometry(const Odometry& odometry, int64_t stamp_ns,
                                   const std::string& robot_id) {
  nav_msgs::msg::Odometry msg;
  msg.header().stamp(dds::StampFromNs(stamp_ns));
  msg.header().frame_id(robot_id + "/odom");
  msg.child_frame_id(robot_id + "/base_link");
  const Pose2& p = odometry.pose();
  msg.pose().pose().position().x(p.x_m);
  msg.pose().pose().position().y(p.y_m);
  msg.pose().pose().orientation(dds::QuaternionFromYaw(p.yaw_rad));
  // Diagonal covariances of the order of the noise model; z, roll and pitch are fixed.
  std::array<double, 36> pose_cov{};
  pose_cov[0] = pose_cov[7] = 0.01;
  pose_cov[14] = pose_cov[21] = pose_cov[28] = 1e6;
  pose_cov[35] = 0.01;
  msg.pose().covariance(pose_cov);
  msg.twist().twist().linear().x(odometry.linear_mps());
  msg.twist().twist().angular().z(odometry.angular_radps());
  std::array<double, 36> twist_cov{};
  twist_cov[0] = twist_cov[35] = 1e-3;
  twist_cov[7] = twist_cov[14] = twist_cov[21] = twist_cov[28] = 1e6;
  msg.twist().covariance(twist_cov);
  return msg;
}

sensor_msgs::msg::BatteryState ToBatteryState(const Battery& battery, int64_t stamp_ns,
                                              const std::string& robot_id) {
  namespace constants = sensor_msgs::msg::BatteryState_Constants;
  sensor_msgs::msg::BatteryState msg;
  msg.header().stamp(dds::StampFromNs(stamp_ns));
  msg.header().frame_id(robot_id + "/base_link");
  msg.voltage(static_cast<float>(battery.voltage_v()));
  msg.temperature(NAN);
  msg.current(static_cast<float>(-battery.current_a()));  // negative: discharging (ROS convention)
  msg.charge(static_cast<float>(battery.charge_ah()));
  msg.capacity(static_cast<float>(battery.capacity_ah()));
  msg.design_capacity(static_cast<float>(battery.capacity_ah()));
  msg.percentage(static_cast<float>(battery.fraction()));
  msg.power_supply_status(constants::POWER_SUPPLY_STATUS_DISCHARGING);
  msg.power_supply_health(battery.empty() ? constants::POWER_SUPPLY_HEALTH_DEAD
                                          : constants::POWER_SUPPLY_HEALTH_GOOD);
  msg.power_supply_technology(constants::POWER_SUPPLY_TECHNOLOGY_UNKNOWN);
  msg.present(true);
  return msg;
}

saviour_msgs::msg::SignalMatrix ToSignalMatrix(const std::vector<std::string>& node_ids,
                                               const std::vector<float>& signal_dbm,
                                               const std::vector<float>& delivery_ratio,
                                               double cutoff_dbm, int64_t stamp_ns) {
  saviour_msgs::msg::SignalMatrix msg;
  msg.header().stamp(dds::StampFromNs(stamp_ns));
  msg.header().frame_id("world");
  msg.node_ids(node_ids);
  msg.link_cutoff_dbm(static_cast<float>(cutoff_dbm));
  msg.signal_dbm(signal_dbm);
  msg.delivery_ratio(delivery_ratio);
  return msg;
}

saviour_msgs::msg::GroundTruth ToGroundTruth(const Simulation& simulation, int64_t stamp_ns) {
  saviour_msgs::msg::GroundTruth msg;
  msg.header().stamp(dds::StampFromNs(stamp_ns));
  msg.header().frame_id("world");
  for (int k = 0; k < simulation.robot_count(); ++k) {
    const DriveState& truth = simulation.truth(k);
    saviour_msgs::msg::RobotTruth robot;
    robot.robot_id(simulation.robot_id(k));
    robot.pose().position().x(truth.pose.x_m);
    robot.pose().position().y(truth.pose.y_m);
    robot.pose().orientation(dds::QuaternionFromYaw(truth.pose.yaw_rad));
    robot.twist().linear().x(truth.linear_mps);
    robot.twist().angular().z(truth.angular_radps);
    robot.collisions(truth.collisions);
    msg.robots().push_back(robot);
  }
  for (size_t i = 0; i < simulation.world().victims.size(); ++i) {
    const Victim& v = simulation.world().victims[i];
    saviour_msgs::msg::VictimTruth victim;
    victim.victim_id(v.id);
    victim.position().x(v.position.x());
    victim.position().y(v.position.y());
    victim.posture(static_cast<uint8_t>(v.posture));
    victim.found(simulation.victim_found(static_cast<int>(i)));
    msg.victims().push_back(victim);
  }
  msg.explored_area_m2(simulation.explored_area_m2());
  return msg;
}

sensor_msgs::msg::Image ToImage(const RgbImage& image, int64_t stamp_ns,
                                const std::string& robot_id) {
  sensor_msgs::msg::Image msg;
  msg.header().stamp(dds::StampFromNs(stamp_ns));
  msg.header().frame_id(robot_id + "/camera");
  msg.width(static_cast<uint32_t>(image.width));
  msg.height(static_cast<uint32_t>(image.height));
  msg.encoding("rgb8");
  msg.is_bigendian(0);
  msg.step(static_cast<uint32_t>(image.width * 3));
  msg.data(image.rgb);
  return msg;
}

sensor_msgs::msg::CompressedImage ToCompressedImage(const RgbImage& image, int64_t stamp_ns,
                                                    const std::string& robot_id, int quality) {
  sensor_msgs::msg::CompressedImage msg;
  msg.header().stamp(dds::StampFromNs(stamp_ns));
  msg.header().frame_id(robot_id + "/camera");
  msg.format("jpeg");
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::imencode(".jpg", bgr, msg.data(), {cv::IMWRITE_JPEG_QUALITY, quality});
  return msg;
}

VelocityCommand FromTwist(const geometry_msgs::msg::Twist& twist) {
  const double v = twist.linear().x(), w = twist.angular().z();
  if (!std::isfinite(v) || !std::isfinite(w)) {
    return {};
  }
  return {v, w};
}

}  // namespace saviour::simulator
