// A secured link whose DDS Security handshake lost a message can stay unmatched for good
// (docs/SECURITY.md, 'Stalled handshakes'); only a new participant, that is a new process,
// gets past it. A component whose first input must arrive spins through SpinUnlessStalled
// and exits with kExitStalled when it returns false, so that the launcher's `respawn`
// starts it afresh.
#ifndef SAVIOUR_DDS_STALL_WATCHDOG_H_
#define SAVIOUR_DDS_STALL_WATCHDOG_H_

#include <chrono>
#include <functional>
#include <string>

#include "saviour/dds/node.h"

namespace saviour::dds {

constexpr int kExitStalled = 75;  // EX_TEMPFAIL of sysexits.h

// Spins `node`'s executor until Stop() or a signal, like Executor::Spin(). When the node is
// secured and `arrived()` (evaluated on the executor thread) does not hold within `timeout`
// of wall-clock time, says so on stderr, naming `awaited`, and returns false. Unsecured, or
// with a zero timeout, it waits as long as it takes.
bool SpinUnlessStalled(Node& node, std::chrono::seconds timeout, const std::string& awaited,
                       const std::function<bool()>& arrived);

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_STALL_WATCHDOG_H_
