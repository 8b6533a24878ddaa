// Conversions between Saviour's IDL messages and the victim detection library's types; with
// victim_node.cc the only code here that touches generated types. Pure functions; thread-safe.
#ifndef SAVIOUR_VICTIM_DETECTION_NODE_CONVERSION_H_
#define SAVIOUR_VICTIM_DETECTION_NODE_CONVERSION_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/status.h"
#include "saviour/victim_detection/localisation.h"
#include "saviour/victim_detection/victim_tracker.h"

namespace saviour::victims {

int64_t StampNs(const builtin_interfaces::msg::Time& time);
builtin_interfaces::msg::Time TimeFromNs(int64_t time_ns);

// An rgb8 or bgr8 image as an R-G-B CV_8UC3 matrix (copied). Fails on another encoding, a
// size that does not match the data, or a step shorter than a row.
Result<cv::Mat> ImageToRgb(const sensor_msgs::msg::Image& image);

// The pose's position and yaw (from the quaternion); fails on non-finite values.
Result<Pose2D> PoseFromMessage(const geometry_msgs::msg::PoseStamped& pose);

ScanView ScanFromMessage(const sensor_msgs::msg::LaserScan& scan, double mount_forward_m);

// A report of `victim` by `robot_id`, stamped `stamp_ns`, frame "map", with a JPEG of `rgb`
// (quality 1..100; empty image: no snapshot).
saviour_msgs::msg::VictimReport ToVictimReport(const TrackedVictim& victim,
                                               const std::string& robot_id, int64_t stamp_ns,
                                               const cv::Mat& rgb, int jpeg_quality);

// A victim cue: one detection beyond the reporting range, as `/<robot>/victim_cues` carries it
// (victim_id "<robot_id>/cue", no snapshot, covariance unknown).
saviour_msgs::msg::VictimReport ToVictimCue(const Observation& observation,
                                            const std::string& robot_id, int64_t stamp_ns);

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_NODE_CONVERSION_H_
