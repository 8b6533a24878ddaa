// The navigation node's options: which robot, who its teammates are, and every gain and
// threshold of the navigator, filled from parameters (names in README.md).
#ifndef SAVIOUR_NAVIGATION_NODE_NAVIGATION_NODE_OPTIONS_H_
#define SAVIOUR_NAVIGATION_NODE_NAVIGATION_NODE_OPTIONS_H_

#include <cmath>
#include <string>
#include <vector>

#include "saviour/dds/node.h"
#include "saviour/navigation/navigator.h"

namespace saviour::navigation {

struct NavigationNodeOptions {
  std::string robot_id = "robot1";
  std::vector<std::string> teammates;  // other robots' ids: their status and victims
  NavigatorOptions navigator;
  double control_rate_hz = 10;
  double status_rate_hz = 1;
  double markers_rate_hz = 2;
  // Where the station is (map frame), for the accessibility force; NaN = unknown.
  double station_x_m = std::nan("");
  double station_y_m = std::nan("");
  dds::NodeOptions node;
};

// Applies the parameters that are set over `defaults`; unknown names are an error.
Result<NavigatorOptions> NavigatorOptionsFromParameters(const dds::Parameters& parameters,
                                                        NavigatorOptions defaults);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_NODE_NAVIGATION_NODE_OPTIONS_H_
