#include "saviour/routing/token_bucket.h"

#include <algorithm>

namespace saviour::routing {

TokenBucket::TokenBucket(double rate_bytes_per_s, double burst_bytes)
    : rate_(rate_bytes_per_s), burst_(std::max(burst_bytes, 1.0)), tokens_(burst_) {}

void TokenBucket::Refill(int64_t now_ns) {
  if (last_ns_ >= 0 && now_ns > last_ns_) {
    tokens_ = std::min(burst_, tokens_ + rate_ * static_cast<double>(now_ns - last_ns_) * 1e-9);
  }
  if (now_ns > last_ns_) last_ns_ = now_ns;
}

bool TokenBucket::TryTake(int64_t now_ns, size_t bytes) {
  if (unlimited()) return true;
  Refill(now_ns);
  // A frame larger than the burst passes once the bucket is full, or it could never go.
  const double need = std::min(static_cast<double>(bytes), burst_);
  if (tokens_ < need) return false;
  tokens_ -= static_cast<double>(bytes);
  return true;
}

void TokenBucket::Take(int64_t now_ns, size_t bytes) {
  if (unlimited()) return;
  Refill(now_ns);
  tokens_ -= static_cast<double>(bytes);
}

double TokenBucket::available(int64_t now_ns) {
  if (unlimited()) return 1e18;
  Refill(now_ns);
  return tokens_;
}

}  // namespace saviour::routing
