#include "routing_node.h"

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "conversion.h"
#include "saviour/dds/type_registry.h"

namespace saviour::routing {
namespace {

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::nanoseconds(static_cast<int64_t>(s * 1e9));
}

}  // namespace

Result<std::unique_ptr<RoutingNode>> RoutingNode::Create(RoutingNodeOptions options) {
  std::unique_ptr<RoutingNode> node(new RoutingNode(std::move(options)));
  if (Status s = node->Init(); !s.ok()) return s;
  return node;
}

RoutingNode::~RoutingNode() {
  // Endpoints before their participants, and the air node off the executor it shares.
  timers_.clear();
  subscriptions_.clear();
  inbound_.clear();
  air_pub_.reset();
  links_pubs_.clear();
  routes_pub_.reset();
  if (node_ && air_) node_->executor().Remove(*air_);
}

Status RoutingNode::Init() {
  const std::string& self = options_.router.self_id;
  auto plan = LoadForwardingPlan(options_.rules_file, self, options_.team);
  if (!plan.ok()) return plan.status();
  plan_ = std::move(plan).value();

  std::unique_ptr<Journal> journal;
  std::map<std::string, JournalStream> restored;
  if (!options_.state_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options_.state_dir, ec);
    auto opened = Journal::Open(options_.state_dir + "/" + self + ".journal", &restored);
    if (!opened.ok()) return opened.status();
    journal = std::move(opened).value();
  }
  router_ = std::make_unique<Router>(options_.router, std::move(journal), std::move(restored));

  dds::NodeOptions own = options_.node;
  if (own.name.empty()) own.name = "routing";
  auto node = dds::Node::Create(own);
  if (!node.ok()) return node.status();
  node_ = std::move(node).value();
  dds::NodeOptions air = own;
  air.domain_id = options_.air_domain;
  air.namespace_ = "";
  air.use_sim_time = false;  // the air has no clock; the router runs on the node's
  auto air_node = dds::Node::Create(air);
  if (!air_node.ok()) return air_node.status();
  air_ = std::move(air_node).value();
  node_->executor().Add(*air_);

  auto air_pub = air_->CreatePublisher<saviour_msgs::msg::RadioFrame>("/air/frames", "radio");
  if (!air_pub.ok()) return air_pub.status();
  air_pub_ = air_pub.value();
  auto frames = air_->CreateSubscription<saviour_msgs::msg::RadioFrame>(
      "/air/frames", "radio",
      [this](const saviour_msgs::msg::RadioFrame& m, const dds::SampleInfo&) { OnFrame(m); });
  if (!frames.ok()) return frames.status();
  subscriptions_.push_back(frames.value());

  auto matrix = node_->CreateSubscription<saviour_msgs::msg::SignalMatrix>(
      "/sim/signal_matrix", "state",
      [this](const saviour_msgs::msg::SignalMatrix& m, const dds::SampleInfo&) {
        OnSignalMatrix(m);
      });
  if (!matrix.ok()) return matrix.status();
  subscriptions_.push_back(matrix.value());

  for (const auto& rule : plan_.outbound) {
    if (Status s = CreateOutbound(rule); !s.ok()) return s;
  }
  for (const auto& [topic, rule] : plan_.inbound) {
    if (Status s = CreateInbound(rule); !s.ok()) return s;
  }

  // A robot tells its navigation about its own links; the station shows everyone's.
  std::vector<std::string> link_nodes{self};
  if (self == kStationId)
    link_nodes.insert(link_nodes.end(), options_.team.begin(), options_.team.end());
  for (const auto& id : link_nodes) {
    auto pub = node_->CreatePublisher<saviour_msgs::msg::LinkReport>("/" + id + "/links", "state");
    if (!pub.ok()) return pub.status();
    links_pubs_[id] = pub.value();
  }
  auto routes =
      node_->CreatePublisher<saviour_msgs::msg::RouteTable>("/" + self + "/routes", "state");
  if (!routes.ok()) return routes.status();
  routes_pub_ = routes.value();

  timers_.push_back(node_->CreateTimer(Seconds(options_.tick_s), [this] { Tick(); }));
  timers_.push_back(node_->CreateTimer(Seconds(1.0), [this] {
    PublishLinks();
    if (router_->TakeRoutesChanged()) {
      if (Status s = routes_pub_->Publish(
              ToRouteTable(options_.router.self_id, node_->NowNs(), router_->routes()));
          !s.ok()) {
        Warn("routes: " + s.message());
      }
    }
  }));
  return {};
}

Status RoutingNode::CreateOutbound(const ForwardRule& rule) {
  auto entry = dds::FindType(rule.type);
  if (!entry.ok()) return Status::Error(rule.topic + ": " + entry.status().message());
  types_.push_back(dds::MakeSerializedTypeSupport(*entry.value()->support));
  auto subscription = node_->CreateSerializedSubscription(
      rule.topic, types_.back(), rule.qos,
      [this, rule](const dds::SerializedSample& sample, const dds::SampleInfo&) {
        const int64_t now = node_->NowNs();
        for (const auto& destination : rule.destinations) {
          Outgoing m;
          m.topic = rule.topic;
          m.type = rule.type;
          m.payload = sample.bytes;
          m.stamp_ns = now;
          m.destination = destination;
          m.delivery_class = rule.delivery_class;
          m.priority = rule.priority;
          m.min_interval_s = rule.min_interval_s;
          m.max_age_s = rule.max_age_s;
          m.resend_on_reconnect = rule.resend_on_reconnect;
          router_->Send(now, std::move(m));
        }
      });
  if (!subscription.ok()) return subscription.status();
  subscriptions_.push_back(subscription.value());
  return {};
}

Status RoutingNode::CreateInbound(const ForwardRule& rule) {
  auto entry = dds::FindType(rule.type);
  if (!entry.ok()) return Status::Error(rule.topic + ": " + entry.status().message());
  types_.push_back(dds::MakeSerializedTypeSupport(*entry.value()->support));
  auto publisher = node_->CreateGenericPublisher(rule.topic, types_.back(), rule.qos);
  if (!publisher.ok()) return publisher.status();
  inbound_[rule.topic] = Inbound{rule, publisher.value()};
  return {};
}

void RoutingNode::OnSignalMatrix(const saviour_msgs::msg::SignalMatrix& matrix) {
  auto links = OwnLinks(matrix, options_.router.self_id);
  if (!links.ok()) {
    ++bad_frames_;
    Warn("signal matrix: " + links.status().message());
    return;
  }
  router_->UpdateLinks(node_->NowNs(), links.value());
  Flush();
}

void RoutingNode::OnFrame(const saviour_msgs::msg::RadioFrame& message) {
  auto frame = FromMessage(message);
  if (!frame.ok()) {
    ++bad_frames_;
    Warn("air: " + frame.status().message());
    return;
  }
  router_->Receive(node_->NowNs(), frame.value());
}

void RoutingNode::Tick() {
  router_->Tick(node_->NowNs());
  Flush();
}

void RoutingNode::Flush() {
  // The table goes out when it changes, at most every 0.2 s (a flapping link must not flood).
  const int64_t now_ns = node_->NowNs();
  if (now_ns - last_routes_ns_ >= 200'000'000 && router_->TakeRoutesChanged()) {
    last_routes_ns_ = now_ns;
    if (Status s =
            routes_pub_->Publish(ToRouteTable(options_.router.self_id, now_ns, router_->routes()));
        !s.ok()) {
      Warn("routes: " + s.message());
    }
  }
  for (const Frame& f : router_->TakeTransmissions()) {
    if (Status s = air_pub_->Publish(ToMessage(f)); !s.ok()) Warn("air: " + s.message());
  }
  for (Delivery& d : router_->TakeDeliveries()) {
    auto it = inbound_.find(d.topic);
    if (it == inbound_.end() || it->second.rule.type != d.type) {
      ++refused_;
      Warn("refused " + d.topic + " (" + d.type + ") from " + d.source +
           ": not in the forwarding plan for " + options_.router.self_id);
      continue;
    }
    // A lifespan does not survive re-publishing: stale latest-only samples end here.
    const ForwardRule& rule = it->second.rule;
    if (rule.max_age_s > 0 && now_ns - d.stamp_ns > static_cast<int64_t>(rule.max_age_s * 1e9)) {
      continue;
    }
    dds::SerializedSample sample;
    sample.bytes = std::move(d.payload);
    if (Status s = it->second.publisher->Publish(&sample); !s.ok()) {
      Warn(d.topic + ": " + s.message());
      continue;
    }
    ++published_;
  }
}

void RoutingNode::PublishLinks() {
  for (const auto& [id, pub] : links_pubs_) {
    auto it = router_->link_state().states().find(id);
    if (it == router_->link_state().states().end()) continue;
    if (Status s = pub->Publish(ToLinkReport(it->second)); !s.ok()) Warn("links: " + s.message());
  }
}

void RoutingNode::Warn(const std::string& what) {
  // Once per distinct message: a flapping peer must not flood the log.
  if (warned_.size() < 100 && warned_.insert(what).second) node_->logger().Warn("{}", what);
}

std::string RoutingNode::Summary() const {
  const RouterCounters& c = router_->counters();
  const double total = static_cast<double>(c.data_bytes_sent + c.control_bytes_sent);
  std::ostringstream out;
  out << "routing " << options_.router.self_id << ": sent " << c.frames_sent << " frames ("
      << c.data_bytes_sent << " data bytes, " << c.control_bytes_sent << " control bytes, overhead "
      << (total > 0 ? 100.0 * static_cast<double>(c.control_bytes_sent) / total : 0.0)
      << " %), retransmissions " << c.retransmissions << ", heard " << c.frames_heard
      << ", lost on the link " << c.dropped_by_link << ", duplicates " << c.duplicates
      << ", forwarded " << c.forwarded << ", delivered " << c.delivered << ", published "
      << published_ << ", refused " << refused_ << ", bad " << bad_frames_ << ", route changes "
      << c.route_changes << ", unacknowledged " << router_->unacknowledged() << "\n";
  return out.str();
}

std::string RoutingNode::StatsJson() const {
  const RouterCounters& c = router_->counters();
  const nlohmann::json stats = {{"id", options_.router.self_id},
                                {"frames_sent", c.frames_sent},
                                {"data_bytes_sent", c.data_bytes_sent},
                                {"control_bytes_sent", c.control_bytes_sent},
                                {"retransmissions", c.retransmissions},
                                {"frames_heard", c.frames_heard},
                                {"dropped_by_link", c.dropped_by_link},
                                {"duplicates", c.duplicates},
                                {"forwarded", c.forwarded},
                                {"ttl_expired", c.ttl_expired},
                                {"relay_dropped", c.relay_dropped},
                                {"delivered", c.delivered},
                                {"stale_dropped", c.stale_dropped},
                                {"reliable_dropped", c.reliable_dropped},
                                {"route_changes", c.route_changes},
                                {"journal_errors", c.journal_errors},
                                {"published", published_},
                                {"refused", refused_},
                                {"bad_frames", bad_frames_},
                                {"unacknowledged", router_->unacknowledged()}};
  return stats.dump(2) + "\n";
}

}  // namespace saviour::routing
