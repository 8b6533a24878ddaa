#include "saviour/routing/link_state.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <set>
#include <tuple>

namespace saviour::routing {
namespace {

// Quality of u's link to v as u reported it (0 if u's report omits v), or -1 if nothing is
// known of u.
double Reported(const std::map<std::string, LinkState>& states, const std::string& u,
                const std::string& v) {
  auto it = states.find(u);
  if (it == states.end()) return -1;
  for (const auto& link : it->second.links) {
    if (link.neighbour_id == v) return std::clamp<double>(link.quality, 0, 1);
  }
  return 0;
}

}  // namespace

bool LinkStateDatabase::Update(int64_t now_ns, const LinkState& state) {
  auto it = states_.find(state.node_id);
  if (it != states_.end() && state.sequence_number <= it->second.sequence_number) return false;
  states_[state.node_id] = state;
  received_ns_[state.node_id] = now_ns;
  return true;
}

bool LinkStateDatabase::Expire(int64_t now_ns) {
  bool removed = false;
  for (auto it = received_ns_.begin(); it != received_ns_.end();) {
    if (now_ns - it->second > max_age_ns_) {
      states_.erase(it->first);
      it = received_ns_.erase(it);
      removed = true;
    } else {
      ++it;
    }
  }
  return removed;
}

double LinkStateDatabase::Quality(const std::string& u, const std::string& v) const {
  const double uv = Reported(states_, u, v);
  const double vu = Reported(states_, v, u);
  if (uv < 0 && vu < 0) return 0;
  if (uv < 0) return vu;
  if (vu < 0) return uv;
  return std::min(uv, vu);
}

RoutingTable ComputeRoutes(const LinkStateDatabase& database, const std::string& self,
                           const RouteOptions& options) {
  // Every node either end of a reported link.
  std::set<std::string> nodes{self};
  for (const auto& [id, state] : database.states()) {
    nodes.insert(id);
    for (const auto& link : state.links) nodes.insert(link.neighbour_id);
  }
  auto link_cost = [&](const std::string& u, const std::string& v) {
    const double q = database.Quality(u, v);
    if (q < options.min_quality) return std::numeric_limits<double>::infinity();
    return 1.0 / (q * q) + options.hop_penalty;
  };

  struct Best {
    double cost = std::numeric_limits<double>::infinity();
    std::string previous;
    int hops = 0;
  };
  std::map<std::string, Best> best;
  best[self].cost = 0;
  using Item = std::tuple<double, std::string>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  open.emplace(0.0, self);
  std::set<std::string> done;
  while (!open.empty()) {
    auto [cost, u] = open.top();
    open.pop();
    if (!done.insert(u).second) continue;
    if (u != self && !options.relaying) continue;  // nobody forwards: paths end after one hop
    for (const auto& v : nodes) {
      if (done.count(v)) continue;
      const double c = cost + link_cost(u, v);
      auto& b = best[v];
      // Equal costs keep the path through the smaller previous id: deterministic everywhere.
      if (c < b.cost || (c == b.cost && u < b.previous)) {
        b.cost = c;
        b.previous = u;
        b.hops = best[u].hops + 1;
        open.emplace(c, v);
      }
    }
  }

  RoutingTable table;
  for (const auto& [id, b] : best) {
    if (id == self || b.cost == std::numeric_limits<double>::infinity()) continue;
    Route route;
    route.destination = id;
    route.cost = b.cost;
    route.hop_count = b.hops;
    for (std::string at = id; at != self; at = best[at].previous) route.path.push_back(at);
    route.path.push_back(self);
    std::reverse(route.path.begin(), route.path.end());
    route.next_hop = route.path[1];
    table[id] = std::move(route);
  }
  return table;
}

}  // namespace saviour::routing
