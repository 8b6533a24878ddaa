// Duplicate suppression for frames on the way: remembers, per source, which of the last
// `window` sequence numbers were seen. A jump back by the window or more means the source
// restarted (numbering from 1 again) and opens a fresh window. Not thread-safe.
#ifndef SAVIOUR_ROUTING_DUPLICATE_FILTER_H_
#define SAVIOUR_ROUTING_DUPLICATE_FILTER_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace saviour::routing {

class DuplicateFilter {
 public:
  explicit DuplicateFilter(uint32_t window = 4096) : window_(window) {}

  // True the first time (source, sequence_number) is offered.
  bool FirstTime(const std::string& source, uint32_t sequence_number);

 private:
  struct Window {
    uint32_t highest = 0;
    std::vector<bool> seen;  // seen[n % window]
  };
  uint32_t window_;
  std::map<std::string, Window> sources_;
};

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_DUPLICATE_FILTER_H_
