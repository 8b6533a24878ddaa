// What crosses the air (docs/ROUTING.md): the forwarding rules of launch_configs/routing.yaml,
// expanded for one node of a team. A robot applies the `robots:` rules to its own topics
// (`{self}` is its id); the station applies the `station:` rules, once per robot for rules
// naming `{robot}`. Destinations are node ids, `station`, `team` (every robot but the
// sender) or `{robot}`. What a node may receive — and publish on its own domain — is every
// other node's rule that names it as a destination; anything else heard is refused.
#ifndef SAVIOUR_ROUTING_FORWARDING_PLAN_H_
#define SAVIOUR_ROUTING_FORWARDING_PLAN_H_

#include <map>
#include <string>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/routing/frame.h"

namespace saviour::routing {

inline constexpr char kStationId[] = "station";

struct ForwardRule {
  std::string topic;  // expanded ROS name, e.g. "/robot1/victims"
  std::string type;   // ROS type, e.g. "saviour_msgs/msg/VictimReport"
  std::string qos;    // QoS profile on both ends' domains
  DeliveryClass delivery_class = DeliveryClass::kLatestOnly;
  std::vector<std::string> destinations;  // expanded node ids
  int priority = -1;                      // -1: by class
  double min_interval_s = 0;              // latest-only rate limit
  double max_age_s = 0;                   // latest-only staleness limit (also on arrival)
  bool resend_on_reconnect = false;
};

struct ForwardingPlan {
  std::vector<ForwardRule> outbound;           // subscribed here, sent over the air
  std::map<std::string, ForwardRule> inbound;  // by topic: received and published here
};

// `self` is a robot id of `team` or "station"; `team` lists every robot id.
Result<ForwardingPlan> LoadForwardingPlan(const std::string& path, const std::string& self,
                                          const std::vector<std::string>& team);
Result<ForwardingPlan> ParseForwardingPlan(const std::string& yaml_text,
                                           const std::string& file_name, const std::string& self,
                                           const std::vector<std::string>& team);

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_FORWARDING_PLAN_H_
