#include "saviour/dds/executor.h"

#include <execinfo.h>
#include <semaphore.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstring>
#include <set>
#include <thread>

#include "saviour/dds/node.h"

namespace saviour::dds {
namespace {

// SIGINT/SIGTERM: the handler only posts a semaphore (async-signal-safe); a watcher thread
// then wakes every executor, which return from Spin() on their own threads.
std::atomic<bool> g_shutdown{false};
sem_t g_signal_semaphore;
std::mutex g_executors_mutex;
std::set<Executor*> g_executors;

void OnSignal(int) {
  g_shutdown.store(true);
  sem_post(&g_signal_semaphore);
}

// A crash writes its stack to stderr (the component's log) and then dies of the same signal,
// so a segfault seen once on a CI machine says where it happened. Names come from the dynamic
// symbol tables (saviour_executable exports the programs' own); addr2line resolves the rest.
void OnCrash(int signal_number) {
  const char* name = signal_number == SIGSEGV  ? "SIGSEGV"
                     : signal_number == SIGBUS ? "SIGBUS"
                     : signal_number == SIGFPE ? "SIGFPE"
                     : signal_number == SIGILL ? "SIGILL"
                                               : "SIGABRT";
  auto print = [](const char* text) { (void)!write(STDERR_FILENO, text, std::strlen(text)); };
  print("\n*** ");
  print(name);
  print("; stack:\n");
  void* frames[64];
  backtrace_symbols_fd(frames, backtrace(frames, 64), STDERR_FILENO);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

void InstallSignalHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    sem_init(&g_signal_semaphore, 0, 0);
    struct sigaction action = {};
    action.sa_handler = &OnSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    void* warm_up[1];
    backtrace(warm_up, 1);  // loads libgcc now: the first call may allocate
    struct sigaction crash = {};
    crash.sa_handler = &OnCrash;
    sigemptyset(&crash.sa_mask);
    crash.sa_flags = SA_RESETHAND;
    for (int signal_number : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) {
      sigaction(signal_number, &crash, nullptr);
    }
    std::thread([] {
      while (true) {
        while (sem_wait(&g_signal_semaphore) != 0) {
        }
        std::lock_guard<std::mutex> lock(g_executors_mutex);
        for (Executor* e : g_executors) e->Stop();
      }
    }).detach();
  });
}

}  // namespace

Executor::Executor() {
  InstallSignalHandlers();
  std::lock_guard<std::mutex> lock(g_executors_mutex);
  g_executors.insert(this);
}

Executor::~Executor() {
  {
    std::lock_guard<std::mutex> lock(g_executors_mutex);
    g_executors.erase(this);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (Node* node : nodes_) node->SetExecutor(nullptr);
}

bool Executor::ShutdownRequested() {
  InstallSignalHandlers();
  return g_shutdown.load();
}

void Executor::Add(Node& node) {
  node.SetExecutor(this);
  std::lock_guard<std::mutex> lock(mutex_);
  if (std::find(nodes_.begin(), nodes_.end(), &node) == nodes_.end()) nodes_.push_back(&node);
}

void Executor::Remove(Node& node) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    nodes_.erase(std::remove(nodes_.begin(), nodes_.end(), &node), nodes_.end());
  }
  node.SetExecutor(nullptr);
}

void Executor::Notify(const std::weak_ptr<Waitable>& waitable) {
  auto strong = waitable.lock();
  if (!strong) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (strong->queued_) {
      // Let go while the queue, which holds a reference, cannot be drained: once unlocked,
      // the executor may run it and the owner drop theirs, making `strong` the last one, and
      // the subscription would be destroyed here, on a DDS thread inside its own reader's
      // callback (Cyclone then waits for that callback to return: a deadlock).
      strong.reset();
      return;
    }
    strong->queued_ = true;
    ready_.push_back(std::move(strong));
  }
  wake_.notify_one();
}

void Executor::Post(std::function<void()> work) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    posted_.push_back(std::move(work));
  }
  wake_.notify_one();
}

void Executor::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
}

bool Executor::RunReady(Clock::time_point deadline) {
  // Timers first: they may be overdue while samples kept arriving.
  Clock::time_point next_timer = Clock::time_point::max();
  std::vector<Node*> nodes;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    nodes = nodes_;
  }
  for (Node* node : nodes) next_timer = std::min(next_timer, node->RunDueTimers());

  std::deque<std::shared_ptr<Waitable>> ready;
  std::deque<std::function<void()>> posted;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const Clock::time_point until = std::min(deadline, next_timer);
    wake_.wait_until(lock, until, [&] { return stop_ || !ready_.empty() || !posted_.empty(); });
    ready.swap(ready_);
    posted.swap(posted_);
    for (auto& w : ready) w->queued_ = false;
  }
  for (auto& work : posted) work();
  // A waitable whose owner let go meanwhile is dropped here, on this thread, unexecuted.
  for (auto& w : ready) {
    if (w.use_count() > 1) w->Execute();
  }
  return !ready.empty() || !posted.empty();
}

void Executor::SpinOnce(std::chrono::nanoseconds timeout) { RunReady(Clock::now() + timeout); }

void Executor::Spin() {
  SpinUntil([] { return false; }, std::chrono::hours(24 * 365 * 100));
}

bool Executor::SpinUntil(const std::function<bool()>& done, std::chrono::nanoseconds timeout) {
  const Clock::time_point deadline = Clock::now() + timeout;
  while (!done()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) {
        stop_ = false;  // consumed: a later Spin runs again
        break;
      }
    }
    if (g_shutdown.load() || Clock::now() >= deadline) break;
    // `done` may depend on state no callback announces (discovery, other threads): look
    // again at least every 20 ms.
    RunReady(std::min(deadline, Clock::now() + std::chrono::milliseconds(20)));
  }
  return done();
}

}  // namespace saviour::dds
