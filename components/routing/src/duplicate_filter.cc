#include "saviour/routing/duplicate_filter.h"

namespace saviour::routing {

bool DuplicateFilter::FirstTime(const std::string& source, uint32_t n) {
  auto [it, fresh] = sources_.try_emplace(source);
  Window& w = it->second;
  if (fresh || uint64_t{n} + window_ <= w.highest) {  // new source, or it restarted
    w.highest = n;
    w.seen.assign(window_, false);
    w.seen[n % window_] = true;
    return true;
  }
  if (n > w.highest) {
    // Slots between the old and the new highest now belong to numbers not seen yet.
    const uint32_t gap = n - w.highest;
    for (uint32_t k = 1; k <= gap && k <= window_; ++k) w.seen[(w.highest + k) % window_] = false;
    w.highest = n;
    w.seen[n % window_] = true;
    return true;
  }
  if (w.seen[n % window_]) return false;
  w.seen[n % window_] = true;
  return true;
}

}  // namespace saviour::routing
