// End-to-end reliability for the kReliable and kMustDeliver classes: a stream per (source,
// destination, class) numbered from 1. The receiver reports what arrived as a cumulative
// number plus selective numbers above it (SACK); the sender resends what is missing — the
// holes behind a later acknowledgement at once, anything else after a timeout that backs off
// while nothing is heard. So after a disconnection the destination's acknowledgements tell
// the source exactly what it missed, and the source repairs it as soon as a path exists.
// Neither class is ordered: payloads are delivered as they arrive. Not thread-safe.
#ifndef SAVIOUR_ROUTING_RELIABLE_DELIVERY_H_
#define SAVIOUR_ROUTING_RELIABLE_DELIVERY_H_

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "saviour/routing/frame.h"

namespace saviour::routing {

struct RetransmitOptions {
  double initial_timeout_s = 1.0;  // first resend of an unacknowledged frame
  double max_timeout_s = 8.0;      // the backoff doubles up to this
  size_t max_pending = 20000;      // a longer backlog drops its oldest frames (counted)
};

class ReliableSender {
 public:
  struct Pending {
    Frame frame;  // complete but for the per-transmission fields the router fills
    int64_t queued_ns = 0;
    int64_t last_sent_ns = -1;
    int attempts = 0;
    bool resend_now = false;  // a later number was acknowledged: this one was lost
  };

  ReliableSender(uint32_t epoch, RetransmitOptions options) : epoch_(epoch), options_(options) {}

  // Queues `frame` under the next number (set in the frame); returns the number.
  uint32_t Add(int64_t now_ns, Frame frame);
  // Re-queues a frame restored from the journal under its old number.
  void Restore(int64_t now_ns, Frame frame);
  // Numbers new frames from `next` on (at least), as a restored stream must.
  void ContinueFrom(uint32_t next) { next_ = std::max(next_, next); }

  // Applies an acknowledgement; returns the numbers it settled. Other epochs are ignored.
  std::vector<uint32_t> OnAck(uint32_t epoch, uint32_t cumulative,
                              const std::vector<uint32_t>& selective);

  // Frames to transmit at now_ns, oldest first: never sent, holes, or timed out.
  std::vector<Pending*> Due(int64_t now_ns);
  void MarkSent(Pending* pending, int64_t now_ns);
  // A path to the destination appeared again: resend everything pending right away.
  void ResetBackoff();

  uint32_t epoch() const { return epoch_; }
  // Lowest unacknowledged number (the next one if nothing is pending).
  uint32_t base() const { return pending_.empty() ? next_ : pending_.begin()->first; }
  uint32_t next_number() const { return next_; }
  size_t pending() const { return pending_.size(); }
  uint64_t dropped() const { return dropped_; }

 private:
  int64_t Timeout(int attempts) const;

  uint32_t epoch_;
  RetransmitOptions options_;
  uint32_t next_ = 1;
  std::map<uint32_t, Pending> pending_;
  uint64_t dropped_ = 0;
};

class ReliableReceiver {
 public:
  // Records an arriving number; true if its payload is new and must be delivered (a
  // duplicate still needs acknowledging). A new epoch restarts the stream.
  bool Accept(uint32_t epoch, uint32_t number, uint32_t base);

  uint32_t epoch() const { return epoch_; }
  uint32_t cumulative() const { return cumulative_; }
  // Up to `max` selectively received numbers above the cumulative one, lowest first.
  std::vector<uint32_t> Selective(size_t max) const;

  // Acknowledgement bookkeeping for the router: arrivals since the last acknowledgement.
  int unacknowledged = 0;
  int64_t first_unacknowledged_ns = 0;

 private:
  uint32_t epoch_ = 0;
  bool started_ = false;
  uint32_t cumulative_ = 0;
  std::set<uint32_t> above_;
};

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_RELIABLE_DELIVERY_H_
