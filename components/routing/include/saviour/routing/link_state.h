// The signal-strength graph (paper section 5): every node's flooded link state, aged out when
// its reports stop, and shortest paths over it whose cost counts both noise and hops:
//
//   cost(u, v) = 1 / (q_uv * q_vu) + hop_penalty
//
// the expected transmissions of a frame and its acknowledgement (ETX) plus a constant per hop,
// so a clean two-hop path can beat a lossy direct link but three clean hops do not beat two.
// A link counts with the worse quality its two ends report, so either end dropping it (the one
// that noticed first) removes it at once; while one end has not been heard from at all, the
// other's report stands alone. Not thread-safe.
#ifndef SAVIOUR_ROUTING_LINK_STATE_H_
#define SAVIOUR_ROUTING_LINK_STATE_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "saviour/routing/frame.h"

namespace saviour::routing {

struct RouteOptions {
  double hop_penalty = 0.5;
  double min_quality = 0.05;  // weaker links are treated as absent
  bool relaying = true;       // false: only direct neighbours are reachable
};

struct Route {
  std::string destination;
  std::string next_hop;
  double cost = 0;
  int hop_count = 0;
  std::vector<std::string> path;  // owner first, destination last

  bool operator==(const Route& o) const {
    return destination == o.destination && next_hop == o.next_hop && cost == o.cost &&
           hop_count == o.hop_count && path == o.path;
  }
};

// Routes by destination.
using RoutingTable = std::map<std::string, Route>;

class LinkStateDatabase {
 public:
  explicit LinkStateDatabase(double max_age_s = 3.5) : max_age_ns_(max_age_s * 1e9) {}

  // Stores `state` if its sequence number is newer than what is known of its node; returns
  // whether stored. A restarted node (numbering from 1 again) is heard once its old state aged
  // out.
  bool Update(int64_t now_ns, const LinkState& state);
  // Forgets nodes not heard from for max_age; returns whether anything was removed.
  bool Expire(int64_t now_ns);

  const std::map<std::string, LinkState>& states() const { return states_; }
  // Quality of the link u-v as the graph uses it (0 if absent).
  double Quality(const std::string& u, const std::string& v) const;

 private:
  int64_t max_age_ns_;
  std::map<std::string, LinkState> states_;
  std::map<std::string, int64_t> received_ns_;
};

// Dijkstra from `self` over `database` (self's own state must be in it). Ties break by node id
// so every node computes the same paths from the same state.
RoutingTable ComputeRoutes(const LinkStateDatabase& database, const std::string& self,
                           const RouteOptions& options);

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_LINK_STATE_H_
