#include "saviour/dds/stall_watchdog.h"

#include <cstdio>

namespace saviour::dds {

bool SpinUnlessStalled(Node& node, std::chrono::seconds timeout, const std::string& awaited,
                       const std::function<bool()>& arrived) {
  Executor& executor = node.executor();
  if (node.enclave().empty() || timeout.count() <= 0) {
    executor.Spin();
    return true;
  }
  const auto start = std::chrono::steady_clock::now();
  if (!executor.SpinUntil(arrived, timeout)) {
    // A signal or Stop() ends the wait early, and is an ordinary end.
    if (Executor::ShutdownRequested() || std::chrono::steady_clock::now() - start < timeout) {
      return true;
    }
    std::fprintf(stderr,
                 "%s: no %s within %lld s on a secured link: a DDS Security handshake has "
                 "likely stalled (docs/SECURITY.md, 'Stalled handshakes'); exiting with %d "
                 "for a fresh participant\n",
                 node.enclave().c_str(), awaited.c_str(), static_cast<long long>(timeout.count()),
                 kExitStalled);
    return false;
  }
  executor.Spin();
  return true;
}

}  // namespace saviour::dds
