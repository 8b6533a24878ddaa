#include "saviour/routing/reliable_delivery.h"

#include <algorithm>
#include <cmath>

namespace saviour::routing {

uint32_t ReliableSender::Add(int64_t now_ns, Frame frame) {
  const uint32_t number = next_++;
  frame.stream_epoch = epoch_;
  frame.stream_sequence_number = number;
  pending_[number] = Pending{std::move(frame), now_ns};
  while (pending_.size() > options_.max_pending) {
    pending_.erase(pending_.begin());
    ++dropped_;
  }
  return number;
}

void ReliableSender::Restore(int64_t now_ns, Frame frame) {
  const uint32_t number = frame.stream_sequence_number;
  frame.stream_epoch = epoch_;
  next_ = std::max(next_, number + 1);
  pending_[number] = Pending{std::move(frame), now_ns};
}

std::vector<uint32_t> ReliableSender::OnAck(uint32_t epoch, uint32_t cumulative,
                                            const std::vector<uint32_t>& selective) {
  std::vector<uint32_t> settled;
  if (epoch != epoch_) return settled;
  while (!pending_.empty() && pending_.begin()->first <= cumulative) {
    settled.push_back(pending_.begin()->first);
    pending_.erase(pending_.begin());
  }
  uint32_t highest = cumulative;
  for (uint32_t n : selective) {
    if (pending_.erase(n)) settled.push_back(n);
    highest = std::max(highest, n);
  }
  // What is still pending below a number that arrived was sent before it and lost: resend
  // it now rather than after the timeout. Only frames sent before the acknowledged one count.
  for (auto& [n, p] : pending_) {
    if (n >= highest) break;
    if (p.attempts > 0) p.resend_now = true;
  }
  return settled;
}

int64_t ReliableSender::Timeout(int attempts) const {
  const double s = std::min(options_.max_timeout_s,
                            options_.initial_timeout_s * std::pow(2.0, std::max(0, attempts - 1)));
  return static_cast<int64_t>(s * 1e9);
}

std::vector<ReliableSender::Pending*> ReliableSender::Due(int64_t now_ns) {
  std::vector<Pending*> due;
  for (auto& [n, p] : pending_) {
    if (p.attempts == 0 || p.resend_now || now_ns - p.last_sent_ns >= Timeout(p.attempts)) {
      due.push_back(&p);
    }
  }
  return due;
}

void ReliableSender::MarkSent(Pending* pending, int64_t now_ns) {
  pending->last_sent_ns = now_ns;
  ++pending->attempts;
  pending->resend_now = false;
}

void ReliableSender::ResetBackoff() {
  for (auto& [n, p] : pending_) {
    if (p.attempts > 0) p.resend_now = true;
  }
}

bool ReliableReceiver::Accept(uint32_t epoch, uint32_t number, uint32_t base) {
  if (!started_ || epoch != epoch_) {
    started_ = true;
    epoch_ = epoch;
    cumulative_ = 0;
    above_.clear();
  }
  if (base > cumulative_ + 1) {  // the source settled everything below base
    cumulative_ = base - 1;
    above_.erase(above_.begin(), above_.upper_bound(cumulative_));
  }
  const bool fresh = number > cumulative_ && above_.insert(number).second;
  while (!above_.empty() && *above_.begin() == cumulative_ + 1) {
    cumulative_ = *above_.begin();
    above_.erase(above_.begin());
  }
  return fresh;
}

std::vector<uint32_t> ReliableReceiver::Selective(size_t max) const {
  std::vector<uint32_t> out;
  for (auto it = above_.begin(); it != above_.end() && out.size() < max; ++it) out.push_back(*it);
  return out;
}

}  // namespace saviour::routing
