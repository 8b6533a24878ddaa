#include "conversion.h"

#include <cmath>

#include "saviour/dds/message_conversions.h"
#include "saviour/dds/typed_support.h"

namespace saviour::routing {

saviour_msgs::msg::LinkReport ToLinkReport(const LinkState& state) {
  saviour_msgs::msg::LinkReport report;
  report.robot_id(state.node_id);
  report.header().stamp(dds::StampFromNs(state.stamp_ns));
  report.sequence_number(state.sequence_number);
  for (const auto& l : state.links) {
    saviour_msgs::msg::LinkMeasurement m;
    m.neighbour_id(l.neighbour_id);
    m.signal_dbm(l.signal_dbm);
    m.quality(l.quality);
    report.links().push_back(m);
  }
  return report;
}

LinkState FromLinkReport(const saviour_msgs::msg::LinkReport& report) {
  LinkState state;
  state.node_id = report.robot_id();
  state.stamp_ns = dds::StampToNs(report.header().stamp());
  state.sequence_number = report.sequence_number();
  for (const auto& m : report.links()) {
    state.links.push_back({m.neighbour_id(), m.signal_dbm(), m.quality()});
  }
  return state;
}

saviour_msgs::msg::RadioFrame ToMessage(const Frame& f) {
  saviour_msgs::msg::RadioFrame m;
  m.header().stamp(dds::StampFromNs(f.stamp_ns));
  m.source(f.source);
  m.destination(f.destination);
  m.next_hop(f.next_hop);
  m.previous_hop(f.previous_hop);
  m.sequence_number(f.sequence_number);
  m.ttl(f.ttl);
  m.hop_count(f.hop_count);
  m.flags(f.flags);
  m.delivery_class(static_cast<uint8_t>(f.delivery_class));
  m.stream_epoch(f.stream_epoch);
  m.stream_sequence_number(f.stream_sequence_number);
  m.stream_base(f.stream_base);
  m.ack_sequence_number(f.ack_sequence_number);
  m.selective_acks(f.selective_acks);
  m.inner_topic(f.inner_topic);
  m.inner_type(f.inner_type);
  if (f.link_state) {
    const auto report = ToLinkReport(*f.link_state);
    const dds::TypeSupport& type = dds::TypeSupportOf<saviour_msgs::msg::LinkReport>();
    std::vector<uint8_t> bytes(type.serialized_size(&report));
    bytes.resize(type.serialize(&report, bytes.data(), bytes.size()));
    m.inner_type(type.ros_name);
    m.payload(std::move(bytes));
  } else {
    m.payload(f.payload);
  }
  return m;
}

Result<Frame> FromMessage(const saviour_msgs::msg::RadioFrame& m) {
  Frame f;
  f.stamp_ns = dds::StampToNs(m.header().stamp());
  f.source = m.source();
  f.destination = m.destination();
  f.next_hop = m.next_hop();
  f.previous_hop = m.previous_hop();
  f.sequence_number = m.sequence_number();
  f.ttl = m.ttl();
  f.hop_count = m.hop_count();
  f.flags = m.flags();
  if (m.delivery_class() > static_cast<uint8_t>(DeliveryClass::kControl)) {
    return Status::Error("frame from '" + m.source() + "' has unknown delivery class " +
                         std::to_string(m.delivery_class()));
  }
  f.delivery_class = static_cast<DeliveryClass>(m.delivery_class());
  f.stream_epoch = m.stream_epoch();
  f.stream_sequence_number = m.stream_sequence_number();
  f.stream_base = m.stream_base();
  f.ack_sequence_number = m.ack_sequence_number();
  f.selective_acks = m.selective_acks();
  f.inner_topic = m.inner_topic();
  f.inner_type = m.inner_type();
  if (f.source.empty() || f.next_hop.empty()) {
    return Status::Error("frame without source or next hop");
  }
  if (f.flags & kFlagLinkState) {
    saviour_msgs::msg::LinkReport report;
    const dds::TypeSupport& type = dds::TypeSupportOf<saviour_msgs::msg::LinkReport>();
    if (!type.deserialize(m.payload().data(), m.payload().size(), &report)) {
      return Status::Error("link state from '" + m.source() + "' does not parse");
    }
    f.link_state = FromLinkReport(report);
  } else {
    f.payload = m.payload();
  }
  return f;
}

saviour_msgs::msg::RouteTable ToRouteTable(const std::string& self, int64_t stamp_ns,
                                           const RoutingTable& table) {
  saviour_msgs::msg::RouteTable m;
  m.robot_id(self);
  m.header().stamp(dds::StampFromNs(stamp_ns));
  for (const auto& [destination, route] : table) {
    saviour_msgs::msg::Route r;
    r.destination(destination);
    r.next_hop(route.next_hop);
    r.cost(static_cast<float>(route.cost));
    r.hop_count(static_cast<uint8_t>(route.hop_count));
    r.path(route.path);
    m.routes().push_back(r);
  }
  return m;
}

Result<std::vector<LinkMeasurement>> OwnLinks(const saviour_msgs::msg::SignalMatrix& matrix,
                                              const std::string& self) {
  const auto& ids = matrix.node_ids();
  const size_t n = ids.size();
  if (matrix.signal_dbm().size() != n * n || matrix.delivery_ratio().size() != n * n) {
    return Status::Error("signal matrix of " + std::to_string(n) + " nodes has " +
                         std::to_string(matrix.signal_dbm().size()) + " signals and " +
                         std::to_string(matrix.delivery_ratio().size()) + " ratios");
  }
  size_t row = n;
  for (size_t i = 0; i < n; ++i) {
    if (ids[i] == self) row = i;
  }
  if (row == n) return Status::Error("'" + self + "' is not in the signal matrix");
  std::vector<LinkMeasurement> links;
  for (size_t j = 0; j < n; ++j) {
    if (j == row) continue;
    const float signal = matrix.signal_dbm()[row * n + j];
    const float ratio = matrix.delivery_ratio()[row * n + j];
    if (!std::isfinite(signal) || !std::isfinite(ratio)) {
      return Status::Error("signal matrix has a non-finite entry for " + self + " -> " + ids[j]);
    }
    if (ratio > 0) links.push_back({ids[j], signal, std::min(ratio, 1.0f)});
  }
  return links;
}

}  // namespace saviour::routing
