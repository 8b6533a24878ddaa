// A token bucket: the radio's bandwidth cap on one link. Tokens are bytes, refilled at
// `rate_bytes_per_s` up to `burst_bytes`. Time is passed in, so tests and simulations
// control it.
#ifndef SAVIOUR_ROUTING_TOKEN_BUCKET_H_
#define SAVIOUR_ROUTING_TOKEN_BUCKET_H_

#include <cstddef>
#include <cstdint>

namespace saviour::routing {

class TokenBucket {
 public:
  // rate <= 0 means unlimited.
  TokenBucket(double rate_bytes_per_s, double burst_bytes);

  // Takes `bytes` if available at `now_ns`; false (and nothing taken) otherwise.
  bool TryTake(int64_t now_ns, size_t bytes);
  // Takes `bytes` unconditionally (control traffic); the balance may go negative, which
  // delays later frames by the time it takes to pay the debt.
  void Take(int64_t now_ns, size_t bytes);
  double available(int64_t now_ns);
  bool unlimited() const { return rate_ <= 0; }

 private:
  void Refill(int64_t now_ns);

  double rate_;
  double burst_;
  double tokens_;
  int64_t last_ns_ = -1;
};

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_TOKEN_BUCKET_H_
