// Conversions between the simulator library's types and Saviour's IDL messages; the only
// place the simulator touches generated types besides sim_node.cc. Pure functions; thread-safe.
#ifndef SAVIOUR_SIMULATOR_NODE_CONVERSION_H_
#define SAVIOUR_SIMULATOR_NODE_CONVERSION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/simulator/simulation.h"

namespace saviour::simulator {

// Fills `scan` in place (its ranges buffer is reused). frame_id "<robot>/laser".
void FillLaserScan(const Laser& laser, const std::vector<float>& ranges_m, int64_t stamp_ns,
                   const std::string& robot_id, double scan_period_s,
                   sensor_msgs::msg::LaserScan* scan);

// Pose in "<robot>/odom", twist in "<robot>/base_link".
nav_msgs::msg::Odometry ToOdometry(const Odometry& odometry, int64_t stamp_ns,
                                   const std::string& robot_id);

sensor_msgs::msg::BatteryState ToBatteryState(const Battery& battery, int64_t stamp_ns,
                                              const std::string& robot_id);

saviour_msgs::msg::SignalMatrix ToSignalMatrix(const std::vector<std::string>& node_ids,
                                               const std::vector<float>& signal_dbm,
                                               const std::vector<float>& delivery_ratio,
                                               double cutoff_dbm, int64_t stamp_ns);

saviour_msgs::msg::GroundTruth ToGroundTruth(const Simulation& simulation, int64_t stamp_ns);

// rgb8, frame "<robot>/camera" (optical: z forward, x right, y down).
sensor_msgs::msg::Image ToImage(const RgbImage& image, int64_t stamp_ns,
                                const std::string& robot_id);

// JPEG at `quality` (1..100), format "jpeg".
sensor_msgs::msg::CompressedImage ToCompressedImage(const RgbImage& image, int64_t stamp_ns,
                                                    const std::string& robot_id, int quality);

// A Twist as a drive command (linear.x, angular.z); non-finite values give a stop.
VelocityCommand FromTwist(const geometry_msgs::msg::Twist& twist);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_NODE_CONVERSION_H_
