// Supervisor: starts a LaunchDescription's processes in order, relays their output with a
// coloured name prefix and into one log file each, restarts the ones marked `respawn`, ends
// the launch when a `required` one exits, and shuts everything down in escalating steps
// (SIGINT, then SIGTERM, then SIGKILL, `shutdown_timeout` apart) so nothing is left running.
//
// Each child runs in its own process group (signals reach its children too) and gets
// PR_SET_PDEATHSIG, so even a killed launcher does not leave orphans. The host's DDS network
// configuration (network_config.h) goes to every child and into this process's environment,
// so the TopicWatcher's participants discover the way the children do. Single-threaded: Run()
// owns the calling thread and blocks SIGINT, SIGTERM and SIGCHLD in it while running.
#ifndef SAVIOUR_LAUNCH_SUPERVISOR_H_
#define SAVIOUR_LAUNCH_SUPERVISOR_H_

#include <functional>
#include <memory>
#include <string>

#include "saviour/launch/launch_description.h"

namespace saviour::launch {

// Answers "has a writer of this topic appeared in this domain?" for `wait_for`.
class TopicWatcher {
 public:
  virtual ~TopicWatcher() = default;
  // Polled; the first call for a (topic, domain, vendor) starts watching it. `vendor` is the
  // DDS of the component that waits ("" = the launcher's own): a secured watcher must be on
  // the writers' vendor to authenticate with them (docs/SECURITY.md, 'Mixed vendors').
  virtual bool WriterSeen(const std::string& topic, int domain, const std::string& vendor) = 0;
};

struct SupervisorOptions {
  std::string run_dir;                    // must exist: logs and generated configuration go here
  std::string host;                       // start only this host's components ("" = all of them)
  bool color = false;                     // ANSI colours in the prefixed output
  int output_fd = 1;                      // where prefixed output and launcher messages go
  TopicWatcher* topic_watcher = nullptr;  // needed when a component has `wait_for`
  // Preloaded into children so their stdout is line-buffered through the pipe ("" = none).
  std::string line_buffering_library;
};

class Supervisor {
 public:
  Supervisor(LaunchDescription description, SupervisorOptions options);
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Runs the launch to its end and returns its exit code: 0 after Ctrl-C or when every
  // component ended with 0; a required component's exit code; 1 on other failures.
  int Run();

  // Counters for tests and the final summary.
  int starts(const std::string& component) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_SUPERVISOR_H_
