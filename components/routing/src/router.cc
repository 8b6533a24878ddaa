#include "saviour/routing/router.h"

#include <algorithm>
#include <cmath>

namespace saviour::routing {
namespace {

// splitmix64 over the bytes of the inputs: the per-frame radio decision.
uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
uint64_t Mix(uint64_t h, const std::string& s) {
  for (unsigned char c : s) h = Mix(h ^ c);
  return Mix(h ^ 0xff);
}

bool Reliable(DeliveryClass c) {
  return c == DeliveryClass::kReliable || c == DeliveryClass::kMustDeliver;
}

}  // namespace

size_t Frame::AirBytes() const {
  // RTPS DATA submessage and CDR framing of the fixed fields, then the variable ones.
  constexpr size_t kHeader = 96;
  return kHeader + source.size() + destination.size() + next_hop.size() + previous_hop.size() +
         inner_topic.size() + inner_type.size() + payload.size() + 4 * selective_acks.size() +
         (link_state ? 16 + 40 * link_state->links.size() : 0);
}

int DefaultPriority(DeliveryClass delivery_class) {
  switch (delivery_class) {
    case DeliveryClass::kControl:
      return 0;
    case DeliveryClass::kMustDeliver:
      return 1;
    case DeliveryClass::kReliable:
      return 2;
    case DeliveryClass::kLatestOnly:
      break;
  }
  return 3;
}

Router::Router(RouterOptions options, std::unique_ptr<Journal> journal,
               std::map<std::string, JournalStream> restored)
    : options_(std::move(options)),
      journal_(std::move(journal)),
      restored_(std::move(restored)),
      database_(options_.link_state_max_age_s) {
  for (auto& [destination, stream] : restored_) {
    ReliableSender sender(stream.epoch, options_.retransmit);
    for (auto& frame : stream.pending) sender.Restore(0, std::move(frame));
    sender.ContinueFrom(stream.next_number);  // even if nothing is pending
    senders_.emplace(StreamKey{destination, DeliveryClass::kMustDeliver}, std::move(sender));
  }
}

ReliableSender& Router::SenderFor(const std::string& destination, DeliveryClass c) {
  auto it = senders_.find({destination, c});
  if (it == senders_.end()) {
    it =
        senders_
            .emplace(StreamKey{destination, c}, ReliableSender(options_.epoch, options_.retransmit))
            .first;
  }
  return it->second;
}

size_t Router::unacknowledged() const {
  size_t n = 0;
  for (const auto& [key, sender] : senders_) n += sender.pending();
  return n;
}

void Router::UpdateLinks(int64_t now_ns, const std::vector<LinkMeasurement>& links) {
  // A neighbour that appeared or vanished, or moved by change_quality, is news to flood now.
  auto quality_of = [](const std::vector<LinkMeasurement>& v, const std::string& id) {
    for (const auto& l : v) {
      if (l.neighbour_id == id) return static_cast<double>(l.quality);
    }
    return -1.0;
  };
  bool changed = links.size() != links_.size();
  for (const auto& l : links) {
    const double before = quality_of(links_, l.neighbour_id);
    if (before < 0 || std::abs(before - l.quality) >= options_.link_state_change_quality) {
      changed = true;
    }
  }
  links_ = links;
  LinkState own{options_.self_id, now_ns, ++link_state_number_, links_};
  database_.Update(now_ns, own);
  if (changed) flood_requested_ = true;
  RecomputeRoutes(now_ns);
}

void Router::RecomputeRoutes(int64_t now_ns) {
  RoutingTable table = ComputeRoutes(database_, options_.self_id, options_.routes);
  if (table == routes_) return;
  // Destinations reachable again: what waited for them goes now.
  for (const auto& [destination, route] : table) {
    if (routes_.count(destination)) continue;
    for (auto& [key, sender] : senders_) {
      if (std::get<0>(key) == destination) sender.ResetBackoff();
    }
    for (auto& [key, slot] : latest_) {
      if (std::get<0>(key) == destination && slot.resend_on_reconnect) slot.fresh = true;
    }
  }
  // Only real changes of next hop or reachability count; cost jitter does not.
  bool moved = table.size() != routes_.size();
  for (const auto& [destination, route] : table) {
    auto it = routes_.find(destination);
    if (it == routes_.end() || it->second.next_hop != route.next_hop) moved = true;
  }
  if (moved) ++counters_.route_changes;
  routes_ = std::move(table);
  routes_changed_ = true;
  (void)now_ns;
}

bool Router::TakeRoutesChanged() {
  const bool changed = routes_changed_;
  routes_changed_ = false;
  return changed;
}

double Router::MeasuredQuality(const std::string& neighbour) const {
  for (const auto& l : links_) {
    if (l.neighbour_id == neighbour) return std::clamp<double>(l.quality, 0, 1);
  }
  return 0;
}

bool Router::LinkDelivers(const Frame& frame) const {
  if (!options_.emulate_links) return true;
  const double p = MeasuredQuality(frame.previous_hop) * (1.0 - options_.air_loss);
  if (p <= 0) return false;
  uint64_t h = Mix(options_.seed);
  h = Mix(h, options_.self_id);
  h = Mix(h, frame.previous_hop);
  h = Mix(h, frame.source);
  h = Mix(h ^ frame.sequence_number);
  h = Mix(h ^ frame.hop_count);
  const double u = static_cast<double>(h >> 11) * 0x1.0p-53;
  return u < p;
}

void Router::Send(int64_t now_ns, Outgoing m) {
  Frame f;
  f.stamp_ns = m.stamp_ns;
  f.source = options_.self_id;
  f.destination = m.destination;
  f.delivery_class = m.delivery_class;
  f.inner_topic = std::move(m.topic);
  f.inner_type = std::move(m.type);
  f.payload = std::move(m.payload);
  if (Reliable(m.delivery_class)) {
    if (m.delivery_class == DeliveryClass::kMustDeliver) f.flags |= kFlagAckRequested;
    ReliableSender& sender = SenderFor(m.destination, m.delivery_class);
    if (m.delivery_class == DeliveryClass::kMustDeliver && journal_) {
      f.stream_epoch = sender.epoch();
      f.stream_sequence_number = sender.next_number();  // what Add() will give it
      if (!journal_->Added(f).ok()) ++counters_.journal_errors;
    }
    const size_t dropped_before = sender.dropped();
    sender.Add(now_ns, std::move(f));
    counters_.reliable_dropped += sender.dropped() - dropped_before;
    return;
  }
  LatestSlot& slot = latest_[{m.destination, f.inner_topic}];
  slot.frame = std::move(f);
  slot.priority = m.priority >= 0 ? m.priority : DefaultPriority(m.delivery_class);
  slot.min_interval_ns = static_cast<int64_t>(m.min_interval_s * 1e9);
  slot.max_age_ns = static_cast<int64_t>(m.max_age_s * 1e9);
  slot.resend_on_reconnect = m.resend_on_reconnect;
  slot.fresh = true;
}

void Router::Receive(int64_t now_ns, const Frame& frame) {
  if (frame.previous_hop == options_.self_id || frame.source == options_.self_id) return;
  if (frame.next_hop != options_.self_id && frame.next_hop != kBroadcast) return;
  if (!LinkDelivers(frame)) {
    ++counters_.dropped_by_link;
    return;
  }
  ++counters_.frames_heard;
  if (!duplicates_.FirstTime(frame.source, frame.sequence_number)) {
    ++counters_.duplicates;
    return;
  }
  if (frame.flags & kFlagLinkState) {
    if (!frame.link_state || !database_.Update(now_ns, *frame.link_state)) return;
    RecomputeRoutes(now_ns);
    const bool others_to_tell =
        links_.size() > 1 || (links_.size() == 1 && links_[0].neighbour_id != frame.previous_hop);
    if (options_.routes.relaying && frame.ttl > 1 && others_to_tell) {
      Frame copy = frame;
      --copy.ttl;
      ++copy.hop_count;
      control_queue_.push_back(std::move(copy));
    }
    return;
  }
  if (frame.destination != options_.self_id) {
    if (!options_.routes.relaying) return;
    if (frame.ttl <= 1) {
      ++counters_.ttl_expired;
      return;
    }
    Frame copy = frame;
    --copy.ttl;
    ++copy.hop_count;
    relay_queue_.push_back({std::move(copy), now_ns});
    if (relay_queue_.size() > options_.relay_queue_limit) {
      relay_queue_.pop_front();
      ++counters_.relay_dropped;
    }
    return;
  }
  if (frame.flags & kFlagIsAck) {
    auto it = senders_.find({frame.source, frame.delivery_class});
    if (it == senders_.end()) return;
    const auto settled =
        it->second.OnAck(frame.stream_epoch, frame.ack_sequence_number, frame.selective_acks);
    if (frame.delivery_class == DeliveryClass::kMustDeliver && journal_) {
      for (uint32_t n : settled) {
        if (!journal_->Settled(frame.source, frame.stream_epoch, n).ok()) {
          ++counters_.journal_errors;
        }
      }
    }
    return;
  }
  if (Reliable(frame.delivery_class)) {
    ReliableReceiver& receiver = receivers_[{frame.source, frame.delivery_class}];
    const bool fresh =
        receiver.Accept(frame.stream_epoch, frame.stream_sequence_number, frame.stream_base);
    if (receiver.unacknowledged++ == 0) receiver.first_unacknowledged_ns = now_ns;
    if (!fresh) {
      ++counters_.duplicates;
      return;
    }
  }
  ++counters_.delivered;
  deliveries_.push_back({frame.source, frame.inner_topic, frame.inner_type, frame.payload,
                         frame.stamp_ns, frame.delivery_class, frame.hop_count + 1});
}

void Router::FloodOwnLinkState(int64_t now_ns) {
  Frame f;
  f.stamp_ns = now_ns;
  f.source = options_.self_id;
  f.destination = kBroadcast;
  f.next_hop = kBroadcast;
  f.flags = kFlagLinkState;
  f.delivery_class = DeliveryClass::kControl;
  f.link_state = LinkState{options_.self_id, now_ns, link_state_number_, links_};
  control_queue_.push_back(std::move(f));
  last_flood_ns_ = now_ns;
  flood_requested_ = false;
}

void Router::SendAck(const std::string& to, DeliveryClass c, ReliableReceiver* receiver) {
  Frame f;
  f.source = options_.self_id;
  f.destination = to;
  f.flags = kFlagIsAck;
  f.delivery_class = c;
  f.stream_epoch = receiver->epoch();
  f.ack_sequence_number = receiver->cumulative();
  f.selective_acks = receiver->Selective(options_.max_selective_acks);
  control_queue_.push_back(std::move(f));
  receiver->unacknowledged = 0;
}

void Router::QueueAcks(int64_t now_ns) {
  const auto delay = static_cast<int64_t>(options_.reliable_ack_delay_s * 1e9);
  for (auto& [key, receiver] : receivers_) {
    if (receiver.unacknowledged == 0) continue;
    const auto& [source, c] = key;
    if (c == DeliveryClass::kMustDeliver ||
        receiver.unacknowledged >= options_.reliable_ack_every ||
        now_ns - receiver.first_unacknowledged_ns >= delay) {
      SendAck(source, c, &receiver);
    }
  }
}

void Router::Tick(int64_t now_ns) {
  if (database_.Expire(now_ns)) RecomputeRoutes(now_ns);
  const auto period = static_cast<int64_t>(options_.link_state_period_s * 1e9);
  const auto min_interval = static_cast<int64_t>(options_.link_state_min_interval_s * 1e9);
  if (!links_.empty() || link_state_number_ > 0) {
    if (last_flood_ns_ < 0 || now_ns - last_flood_ns_ >= period ||
        (flood_requested_ && now_ns - last_flood_ns_ >= min_interval)) {
      FloodOwnLinkState(now_ns);
    }
  }
  QueueAcks(now_ns);
  Transmit(now_ns);
}

TokenBucket& Router::BucketFor(const std::string& next_hop) {
  auto it = buckets_.find(next_hop);
  if (it == buckets_.end()) {
    it = buckets_
             .emplace(next_hop,
                      TokenBucket(options_.link_bandwidth_bytes_per_s, options_.link_burst_bytes))
             .first;
  }
  return it->second;
}

bool Router::Emit(int64_t now_ns, Frame frame, const std::string& next_hop, bool control,
                  bool own) {
  TokenBucket& bucket = BucketFor(next_hop);
  const size_t bytes = frame.AirBytes();
  if (control) {
    bucket.Take(now_ns, bytes);
  } else if (!bucket.TryTake(now_ns, bytes)) {
    return false;
  }
  if (own) {
    frame.sequence_number = ++transmission_number_;
    frame.ttl = options_.ttl;
    frame.hop_count = 0;
  }
  frame.next_hop = next_hop;
  frame.previous_hop = options_.self_id;
  ++counters_.frames_sent;
  (control ? counters_.control_bytes_sent : counters_.data_bytes_sent) += bytes;
  transmissions_.push_back(std::move(frame));
  return true;
}

void Router::Transmit(int64_t now_ns) {
  auto next_hop_to = [&](const std::string& destination) -> const std::string* {
    auto it = routes_.find(destination);
    return it == routes_.end() ? nullptr : &it->second.next_hop;
  };

  // Control first, never held back by the cap (it pays its debt from the bucket).
  while (!control_queue_.empty()) {
    Frame f = std::move(control_queue_.front());
    control_queue_.pop_front();
    const bool own = f.source == options_.self_id;
    if (f.next_hop == kBroadcast && f.destination == kBroadcast) {
      Emit(now_ns, std::move(f), kBroadcast, true, own);
    } else if (const std::string* hop = next_hop_to(f.destination)) {
      Emit(now_ns, std::move(f), *hop, true, own);
    }
  }

  // Everything else competes by priority, then age.
  struct Candidate {
    int priority;
    int64_t queued_ns;
    int kind;  // 0 reliable, 1 latest, 2 relayed
    void* item;
  };
  std::vector<Candidate> candidates;
  for (auto& [key, sender] : senders_) {
    if (!next_hop_to(std::get<0>(key))) continue;
    for (auto* p : sender.Due(now_ns)) {
      candidates.push_back({DefaultPriority(std::get<1>(key)), p->queued_ns, 0, p});
    }
  }
  for (auto it = latest_.begin(); it != latest_.end();) {
    LatestSlot& slot = it->second;
    if (slot.fresh && slot.max_age_ns > 0 && now_ns - slot.frame.stamp_ns > slot.max_age_ns) {
      slot.fresh = false;
      ++counters_.stale_dropped;
    }
    if (slot.fresh && next_hop_to(std::get<0>(it->first)) &&
        (slot.last_sent_ns < 0 || now_ns - slot.last_sent_ns >= slot.min_interval_ns)) {
      candidates.push_back({slot.priority, slot.frame.stamp_ns, 1, &slot});
    }
    ++it;
  }
  const auto relay_wait = static_cast<int64_t>(options_.relay_wait_s * 1e9);
  for (auto it = relay_queue_.begin(); it != relay_queue_.end();) {
    if (!next_hop_to(it->frame.destination) && now_ns - it->queued_ns > relay_wait) {
      it = relay_queue_.erase(it);
      ++counters_.relay_dropped;
      continue;
    }
    if (next_hop_to(it->frame.destination)) {
      candidates.push_back({DefaultPriority(it->frame.delivery_class), it->queued_ns, 2, &*it});
    }
    ++it;
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return std::tie(a.priority, a.queued_ns) < std::tie(b.priority, b.queued_ns);
  });

  bool relayed_any = false;
  for (const Candidate& c : candidates) {
    if (c.kind == 0) {
      auto* p = static_cast<ReliableSender::Pending*>(c.item);
      const std::string& hop = *next_hop_to(p->frame.destination);
      Frame f = p->frame;
      f.stream_base = SenderFor(f.destination, f.delivery_class).base();
      if (p->attempts > 0) f.flags |= kFlagRetransmission;
      if (!Emit(now_ns, std::move(f), hop, false, true)) continue;
      if (p->attempts > 0) ++counters_.retransmissions;
      SenderFor(p->frame.destination, p->frame.delivery_class).MarkSent(p, now_ns);
    } else if (c.kind == 1) {
      auto* slot = static_cast<LatestSlot*>(c.item);
      if (!Emit(now_ns, slot->frame, *next_hop_to(slot->frame.destination), false, true)) continue;
      slot->fresh = false;
      slot->last_sent_ns = now_ns;
    } else {
      auto* r = static_cast<Relayed*>(c.item);
      if (!Emit(now_ns, r->frame, *next_hop_to(r->frame.destination), false, false)) continue;
      ++counters_.forwarded;
      r->sent = true;
      relayed_any = true;
    }
  }
  if (relayed_any) {
    relay_queue_.erase(std::remove_if(relay_queue_.begin(), relay_queue_.end(),
                                      [](const Relayed& r) { return r.sent; }),
                       relay_queue_.end());
  }
}

std::vector<Frame> Router::TakeTransmissions() { return std::exchange(transmissions_, {}); }
std::vector<Delivery> Router::TakeDeliveries() { return std::exchange(deliveries_, {}); }

}  // namespace saviour::routing
