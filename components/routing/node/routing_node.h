// RoutingNode: the Router on DDS for one node (a robot or the station), and the only bridge
// between that node's own domain and the shared air domain. On its own domain it reads the
// simulator's signal matrix (its own row only) and the topics the forwarding plan sends, and
// publishes what arrives for it, its LinkReport(s) and its RouteTable; on the air domain it
// publishes and hears /air/frames. Every callback runs on one executor thread.
#ifndef SAVIOUR_ROUTING_NODE_ROUTING_NODE_H_
#define SAVIOUR_ROUTING_NODE_ROUTING_NODE_H_

#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "saviour/routing/forwarding_plan.h"
#include "saviour/routing/router.h"

namespace saviour::routing {

struct RoutingNodeOptions {
  dds::NodeOptions node;  // the node's own domain (onboard, or the station's)
  int air_domain = 0;
  std::vector<std::string> team;  // every robot id
  std::string rules_file;         // launch_configs/routing.yaml
  std::string state_dir;          // journal of must-deliver frames; "" keeps them in memory only
  double tick_s = 0.01;           // transmit scheduling period (node clock)
  RouterOptions router;           // self_id is the node id
};

class RoutingNode {
 public:
  static Result<std::unique_ptr<RoutingNode>> Create(RoutingNodeOptions options);
  ~RoutingNode();
  RoutingNode(const RoutingNode&) = delete;
  RoutingNode& operator=(const RoutingNode&) = delete;

  dds::Node& node() { return *node_; }
  const Router& router() const { return *router_; }
  std::string Summary() const;
  // The same counters as JSON (what `saviour report` reads from <state_dir>/<id>.stats.json).
  std::string StatsJson() const;

 private:
  explicit RoutingNode(RoutingNodeOptions options) : options_(std::move(options)) {}
  Status Init();
  Status CreateOutbound(const ForwardRule& rule);
  Status CreateInbound(const ForwardRule& rule);
  void OnSignalMatrix(const saviour_msgs::msg::SignalMatrix& matrix);
  void OnFrame(const saviour_msgs::msg::RadioFrame& message);
  void Tick();
  void PublishLinks();
  void Flush();
  void Warn(const std::string& what);

  RoutingNodeOptions options_;
  ForwardingPlan plan_;
  std::unique_ptr<Router> router_;
  std::deque<dds::TypeSupport> types_;  // serialised supports; outlive both participants
  std::unique_ptr<dds::Node> node_;
  std::unique_ptr<dds::Node> air_;  // runs on node_'s executor; destroyed first
  std::vector<std::shared_ptr<void>> subscriptions_;
  struct Inbound {
    ForwardRule rule;
    std::shared_ptr<dds::GenericPublisher> publisher;
  };
  std::map<std::string, Inbound> inbound_;  // by topic
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::RadioFrame>> air_pub_;
  std::map<std::string, std::shared_ptr<dds::Publisher<saviour_msgs::msg::LinkReport>>> links_pubs_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::RouteTable>> routes_pub_;
  std::vector<std::shared_ptr<dds::Timer>> timers_;
  std::set<std::string> warned_;
  uint64_t refused_ = 0;     // heard for a topic the plan does not deliver here
  uint64_t bad_frames_ = 0;  // malformed frames or matrices
  uint64_t published_ = 0;
  int64_t last_routes_ns_ = -1'000'000'000;
};

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_NODE_ROUTING_NODE_H_
