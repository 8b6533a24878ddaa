// Executor: runs every callback of the nodes added to it — subscriptions, timers, QoS events —
// on the one thread that calls Spin(), so component code needs no locks of its own.
// Notify()/Post()/Stop() are thread-safe; Spin*() must be called from one thread at a time.
#ifndef SAVIOUR_DDS_EXECUTOR_H_
#define SAVIOUR_DDS_EXECUTOR_H_

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace saviour::dds {

class Node;

// Something the executor runs when it is ready (a subscription with samples waiting).
class Waitable {
 public:
  virtual ~Waitable() = default;
  virtual void Execute() = 0;

 private:
  friend class Executor;
  bool queued_ = false;  // guarded by the executor's mutex
};

class Executor {
 public:
  Executor();
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  // Adds a node; its callbacks run here from now on. The node must outlive its membership.
  void Add(Node& node);
  void Remove(Node& node);

  // Runs callbacks until Stop() or SIGINT/SIGTERM.
  void Spin();
  // Runs callbacks until `done()` holds, Stop(), a signal, or `timeout`. Returns done().
  // `done` is evaluated after each batch of callbacks and at least every 20 ms.
  bool SpinUntil(const std::function<bool()>& done, std::chrono::nanoseconds timeout);
  // Runs what is ready now, waiting at most `timeout` for the first piece of work.
  void SpinOnce(std::chrono::nanoseconds timeout);
  void Stop();

  // Marks `waitable` ready (once, until it runs). Safe from any thread.
  void Notify(const std::weak_ptr<Waitable>& waitable);
  // Queues a one-off callback. Safe from any thread.
  void Post(std::function<void()> work);

  // True once SIGINT or SIGTERM arrived (process-wide). Installs the handlers on first use.
  static bool ShutdownRequested();

 private:
  using Clock = std::chrono::steady_clock;
  // Runs ready work; returns whether anything ran. Waits until `deadline` if nothing is ready.
  bool RunReady(Clock::time_point deadline);

  std::mutex mutex_;
  std::condition_variable wake_;
  // Strong references: a backend thread that marks work ready must never end up holding the
  // last reference, or the subscription (and its DDS reader) would be destroyed inside the
  // reader's own listener, which deadlocks Cyclone and Fast DDS alike.
  std::deque<std::shared_ptr<Waitable>> ready_;
  std::deque<std::function<void()>> posted_;
  std::vector<Node*> nodes_;
  bool stop_ = false;
  std::shared_ptr<Executor*> self_;  // handed to the signal watcher
};

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_EXECUTOR_H_
