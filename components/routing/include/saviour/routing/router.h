// Router: one node's routing layer (paper section 5), the pure core of `saviour routing node`.
// It keeps this node's measured links, floods them as link state, builds the signal-strength
// graph and its shortest paths, carries local samples to their destinations hop by hop with
// the delivery class each topic asks for, forwards other nodes' frames, and emulates the
// radio: a frame from a neighbour arrives only with the probability the propagation model
// gives that link (and an extra `air_loss`), decided by a hash of the seed and the frame so a
// run is reproducible; each link's bandwidth is capped by a token bucket, and when it is
// short, frames go by priority (acknowledgements and link state, then must-deliver, reliable,
// latest-only, and the topics marked lowest such as images).
//
// Time is passed in (the mission clock); the caller feeds measurements, local samples and
// heard frames, calls Tick() every few milliseconds, and takes the frames to transmit and the
// samples to deliver locally. Not thread-safe.
#ifndef SAVIOUR_ROUTING_ROUTER_H_
#define SAVIOUR_ROUTING_ROUTER_H_

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "saviour/routing/duplicate_filter.h"
#include "saviour/routing/frame.h"
#include "saviour/routing/journal.h"
#include "saviour/routing/link_state.h"
#include "saviour/routing/reliable_delivery.h"
#include "saviour/routing/token_bucket.h"

namespace saviour::routing {

struct RouterOptions {
  std::string self_id;
  uint64_t seed = 1;
  // Names this run's streams, so receivers notice a restart: give every start of the process a
  // new one (the node takes the wall clock). Must-deliver streams restored from the journal
  // keep theirs.
  uint32_t epoch = 1;
  uint8_t ttl = 16;
  // Link state: flooded every period, and at once (but at most every min_interval) when a
  // neighbour appears or vanishes or a link's quality moves by change_quality, so routes
  // follow a change within one measurement; the period only refreshes. A node re-floods a
  // neighbour's report only if it has other neighbours to tell.
  double link_state_period_s = 2.0;
  double link_state_min_interval_s = 0.2;
  double link_state_change_quality = 0.5;
  double link_state_max_age_s = 5.0;
  RouteOptions routes;
  RetransmitOptions retransmit;
  // Reliable streams are acknowledged after this delay or this many arrivals, whichever comes
  // first; must-deliver frames at once.
  double reliable_ack_delay_s = 0.5;
  int reliable_ack_every = 64;
  size_t max_selective_acks = 64;
  // The radio: per-link bandwidth (<= 0: unlimited) and extra loss per hop on top of the
  // propagation model's delivery ratio.
  double link_bandwidth_bytes_per_s = 200e3;
  double link_burst_bytes = 32e3;
  double air_loss = 0;
  bool emulate_links = true;
  size_t relay_queue_limit = 2000;
  double relay_wait_s = 5.0;  // a frame to forward waits this long for a route
};

// A local sample to carry over the air.
struct Outgoing {
  std::string topic;
  std::string type;
  std::vector<uint8_t> payload;
  int64_t stamp_ns = 0;
  std::string destination;
  DeliveryClass delivery_class = DeliveryClass::kLatestOnly;
  int priority = -1;  // lower goes first; -1: by class (must 1, reliable 2, latest-only 3)
  // Latest-only: at most one frame per interval (the newest sample wins), none older than
  // max_age (0: no limit), and the last one again when the destination becomes reachable.
  double min_interval_s = 0;
  double max_age_s = 0;
  bool resend_on_reconnect = false;
};

// A sample that reached this node as its destination.
struct Delivery {
  std::string source;
  std::string topic;
  std::string type;
  std::vector<uint8_t> payload;
  int64_t stamp_ns = 0;
  DeliveryClass delivery_class = DeliveryClass::kLatestOnly;
  int hop_count = 0;
};

struct RouterCounters {
  uint64_t frames_sent = 0;
  uint64_t data_bytes_sent = 0;     // payload-carrying frames, own and forwarded
  uint64_t control_bytes_sent = 0;  // link state and acknowledgements
  uint64_t retransmissions = 0;
  uint64_t frames_heard = 0;     // addressed to this node (or to all)
  uint64_t dropped_by_link = 0;  // the emulated radio lost them
  uint64_t duplicates = 0;
  uint64_t forwarded = 0;
  uint64_t ttl_expired = 0;
  uint64_t relay_dropped = 0;  // no route in time, or the relay queue was full
  uint64_t delivered = 0;
  uint64_t stale_dropped = 0;     // latest-only samples past max_age
  uint64_t reliable_dropped = 0;  // backlog beyond max_pending
  uint64_t route_changes = 0;
  uint64_t journal_errors = 0;
};

class Router {
 public:
  // `journal` (may be null) persists must-deliver frames; its contents are restored here.
  Router(RouterOptions options, std::unique_ptr<Journal> journal = nullptr,
         std::map<std::string, JournalStream> restored = {});

  // This node's measured links (from the propagation model's row for this node).
  void UpdateLinks(int64_t now_ns, const std::vector<LinkMeasurement>& links);
  // Queues a local sample for its destination.
  void Send(int64_t now_ns, Outgoing message);
  // A frame heard on the air.
  void Receive(int64_t now_ns, const Frame& frame);
  // Link-state floods, acknowledgements, retransmissions and the transmit queue.
  void Tick(int64_t now_ns);

  std::vector<Frame> TakeTransmissions();
  std::vector<Delivery> TakeDeliveries();
  // True once after the routing table changed.
  bool TakeRoutesChanged();

  const std::string& self() const { return options_.self_id; }
  const RoutingTable& routes() const { return routes_; }
  const LinkStateDatabase& link_state() const { return database_; }
  const std::vector<LinkMeasurement>& links() const { return links_; }
  const RouterCounters& counters() const { return counters_; }
  // Must-deliver and reliable frames not yet acknowledged, over all destinations.
  size_t unacknowledged() const;

 private:
  using StreamKey = std::tuple<std::string, DeliveryClass>;  // peer, class
  struct LatestSlot {
    Frame frame;
    int priority = 3;
    int64_t min_interval_ns = 0;
    int64_t max_age_ns = 0;
    bool resend_on_reconnect = false;
    bool fresh = false;  // not sent since it was replaced
    int64_t last_sent_ns = -1;
  };
  struct Relayed {
    Frame frame;
    int64_t queued_ns;
    bool sent = false;
  };

  ReliableSender& SenderFor(const std::string& destination, DeliveryClass delivery_class);
  void FloodOwnLinkState(int64_t now_ns);
  void RecomputeRoutes(int64_t now_ns);
  bool LinkDelivers(const Frame& frame) const;
  double MeasuredQuality(const std::string& neighbour) const;
  void QueueAcks(int64_t now_ns);
  void SendAck(const std::string& to, DeliveryClass delivery_class, ReliableReceiver* receiver);
  void Transmit(int64_t now_ns);
  // Fills the per-transmission fields and hands the frame to the radio if the link has room.
  bool Emit(int64_t now_ns, Frame frame, const std::string& next_hop, bool control, bool own);
  TokenBucket& BucketFor(const std::string& next_hop);

  RouterOptions options_;
  std::unique_ptr<Journal> journal_;
  std::map<std::string, JournalStream> restored_;
  uint32_t transmission_number_ = 0;

  std::vector<LinkMeasurement> links_;
  uint32_t link_state_number_ = 0;
  int64_t last_flood_ns_ = -1;
  bool flood_requested_ = false;
  LinkStateDatabase database_;
  RoutingTable routes_;
  bool routes_changed_ = false;

  DuplicateFilter duplicates_;
  std::map<StreamKey, ReliableSender> senders_;
  std::map<StreamKey, ReliableReceiver> receivers_;
  std::map<std::tuple<std::string, std::string>, LatestSlot> latest_;  // destination, topic
  std::deque<Relayed> relay_queue_;
  std::deque<Frame> control_queue_;
  std::map<std::string, TokenBucket> buckets_;

  std::vector<Frame> transmissions_;
  std::vector<Delivery> deliveries_;
  RouterCounters counters_;
};

// Priority a class gets unless the topic sets one.
int DefaultPriority(DeliveryClass delivery_class);

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_ROUTER_H_
