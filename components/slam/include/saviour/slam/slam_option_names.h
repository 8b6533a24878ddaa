// Named access to the commonly tuned fields of SegmentSlamOptions, so the offline tool
// (`--set name=value`) and the DDS node (`-p name:=value`) accept the same names. Pure
// functions over a caller-owned struct; thread-compatible.
#ifndef SAVIOUR_SLAM_SLAM_OPTION_NAMES_H_
#define SAVIOUR_SLAM_SLAM_OPTION_NAMES_H_

#include <string>
#include <vector>

#include "saviour/slam/segment_slam.h"

namespace saviour::slam {

enum class OptionKind { kNumber, kInteger, kFlag };

// Sets the option `name` (e.g. "submap_radius_m", "line.min_points", "loop_closure") to
// `value`; integers are rounded, flags are value != 0. Returns false if `name` is unknown or
// `value` is not finite (`options` is then unchanged).
bool SetSlamOption(const std::string& name, double value, SegmentSlamOptions* options);

// The kind of option `name`; false if unknown.
bool SlamOptionKind(const std::string& name, OptionKind* kind);

// Every name SetSlamOption accepts, sorted.
std::vector<std::string> SlamOptionNames();

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_SLAM_OPTION_NAMES_H_
