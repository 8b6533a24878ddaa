#include "player.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "qos_metadata.h"
#include "rosgraph_msgs/msg/Clock.h"
#include "saviour/bag/mcap.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/names.h"
#include "saviour/dds/node.h"
#include "saviour/dds/type_registry.h"

namespace saviour::bag {
namespace {

using Clock = std::chrono::steady_clock;

// Puts a terminal stdin into key-at-a-time mode for the player's lifetime.
class RawKeyboard {
 public:
  explicit RawKeyboard(bool enable) {
    if (!enable || !isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawKeyboard() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  // The next key pressed, or 0.
  char Poll() const {
    if (!active_) return 0;
    char c = 0;
    return ::read(STDIN_FILENO, &c, 1) == 1 ? c : 0;
  }
  bool active() const { return active_; }

 private:
  termios saved_{};
  bool active_ = false;
};

struct Output {
  dds::GenericPublisher* publisher = nullptr;
  bool skip = false;
};

}  // namespace

Result<PlayStats> Play(const PlayOptions& options) {
  if (!(options.rate > 0)) return Status::Error("--rate must be positive");
  if (options.start_offset_s < 0) return Status::Error("--start-offset must not be negative");
  if (options.duration_s && !(*options.duration_s > 0)) {
    return Status::Error("--duration must be positive");
  }
  auto opened = McapReader::Open(options.input);
  if (!opened.ok()) return opened.status();
  const McapReader& reader = *opened.value();
  auto warn = [&](const Problem& p) {
    std::cerr << "warning: " << options.input << ": " << p.message << "\n";
  };
  const Summary summary = reader.ReadSummary(options.quiet ? ProblemCallback() : warn);

  std::set<std::string> wanted(options.topics.begin(), options.topics.end());
  std::deque<dds::TypeSupport> types;  // referred to by the writers: outlive the nodes
  std::map<int, std::unique_ptr<dds::Node>> nodes;
  // Nodes go before the types they use, in any order (each has its own executor).
  struct ClearNodes {
    std::map<int, std::unique_ptr<dds::Node>>& nodes;
    ~ClearNodes() { nodes.clear(); }
  } clear_nodes{nodes};
  std::vector<std::shared_ptr<dds::GenericPublisher>> publishers;
  std::map<int, std::shared_ptr<dds::Publisher<rosgraph_msgs::msg::Clock>>> clocks;
  std::map<uint16_t, Output> outputs;

  auto node_for = [&](int domain) -> Result<dds::Node*> {
    auto it = nodes.find(domain);
    if (it != nodes.end()) return it->second.get();
    dds::NodeOptions node_options;
    node_options.name = "saviour_bag_play_" + std::to_string(getpid());
    node_options.domain_id = domain;
    node_options.backend = options.backend;
    auto node = dds::Node::Create(std::move(node_options));
    if (!node.ok()) return node.status();
    dds::Node* raw = node.value().get();
    nodes[domain] = std::move(node).value();
    if (options.clock) {
      auto clock = raw->CreatePublisher<rosgraph_msgs::msg::Clock>("/clock", "clock");
      if (!clock.ok()) return clock.status();
      clocks[domain] = clock.value();
    }
    return raw;
  };

  // Creates the publisher of a channel (or marks it skipped); errors are fatal.
  auto prepare = [&](const Channel& ch) -> Status {
    if (outputs.count(ch.id)) return Status();
    Output& out = outputs[ch.id];
    if (!wanted.empty() && !wanted.count(ch.topic)) {
      out.skip = true;
      return Status();
    }
    int domain = 0;
    if (options.domain) {
      domain = *options.domain;
    } else if (auto it = ch.metadata.find("domain_id"); it != ch.metadata.end()) {
      domain = std::atoi(it->second.c_str());
    }
    auto node = node_for(domain);
    if (!node.ok()) return node.status();
    std::string type_name;
    for (const char* key : {"dds_type", "topic_type"}) {
      if (auto it = ch.metadata.find(key); it != ch.metadata.end()) {
        type_name = it->second;
        break;
      }
    }
    if (type_name.empty()) {
      for (const auto& schema : summary.schemas) {
        if (schema.id == ch.schema_id) type_name = schema.name;
      }
    }
    auto entry = dds::FindType(type_name);
    if (entry.ok()) {
      types.push_back(dds::MakeSerializedTypeSupport(*entry.value()->support));
    } else if (!type_name.empty()) {
      types.push_back(dds::MakeSerializedTypeSupport(type_name));
      std::cerr << "warning: " << ch.topic << ": type " << type_name
                << " is unknown here; published unkeyed under that name\n";
    } else {
      std::cerr << "warning: " << ch.topic << ": no type recorded; skipped\n";
      out.skip = true;
      return Status();
    }
    std::string topic = ch.topic;
    if (auto it = options.remaps.find(topic); it != options.remaps.end()) topic = it->second;
    const dds::QosProfile qos = QosFromMetadata(ch.metadata);
    auto pub = node.value()->CreateGenericPublisher(topic, types.back(), qos);
    if (!pub.ok()) return Status::Error(ch.topic + ": " + pub.status().message());
    out.publisher = pub.value().get();
    publishers.push_back(pub.value());
    if (!options.quiet) {
      std::cerr << "playing " << ch.topic << (topic != ch.topic ? " as " + topic : "") << " domain "
                << domain << " qos " << qos.name << "\n";
    }
    return Status();
  };
  for (const auto& ch : summary.channels) {
    if (Status s = prepare(ch); !s.ok()) return s;
  }
  if (options.clock && nodes.empty()) {
    if (auto n = node_for(options.domain.value_or(0)); !n.ok()) return n.status();
  }
  if (options.delay_s > 0) {
    std::this_thread::sleep_for(
        std::chrono::nanoseconds(static_cast<int64_t>(options.delay_s * 1e9)));
  }

  RawKeyboard keyboard(options.keyboard);
  const bool tty = isatty(STDERR_FILENO);
  if (keyboard.active() && !options.quiet) {
    std::cerr << "keys: space pause/resume, s step, q quit\n";
  }
  PlayStats stats;
  const uint64_t bag_start = summary.has_statistics && summary.statistics.message_count > 0
                                 ? summary.statistics.message_start_time_ns
                                 : 0;  // else: the first message's time
  const uint64_t bag_end = summary.has_statistics ? summary.statistics.message_end_time_ns : 0;
  bool quit = false;
  bool paused = false;
  int steps = 0;
  dds::SerializedSample sample;
  rosgraph_msgs::msg::Clock clock_msg;
  const int64_t clock_period_ns = static_cast<int64_t>(1e9 / std::max(1.0, options.clock_hz));

  do {
    uint64_t first_ns = bag_start;  // bag time that maps onto `wall_start`
    bool started = false;
    Clock::time_point wall_start;
    Clock::time_point next_clock;
    Clock::duration paused_total{};
    Clock::time_point paused_at;  // when the current pause began (outlives one message)
    Clock::time_point last_progress;
    auto publish_clock = [&](uint64_t bag_ns) {
      clock_msg.clock().sec(static_cast<int32_t>(bag_ns / 1000000000ull));
      clock_msg.clock().nanosec(static_cast<uint32_t>(bag_ns % 1000000000ull));
      for (auto& [domain, pub] : clocks) (void)pub->Publish(clock_msg);
    };
    auto bag_now = [&](Clock::time_point now) {
      const double elapsed =
          std::chrono::duration<double, std::nano>(now - wall_start - paused_total).count();
      return first_ns + static_cast<uint64_t>(std::max(0.0, elapsed * options.rate));
    };
    auto progress = [&](uint64_t bag_ns, bool force) {
      if (options.quiet || !tty) return;
      const auto now = Clock::now();
      if (!force && now - last_progress < std::chrono::milliseconds(250)) return;
      last_progress = now;
      const double t = (static_cast<double>(bag_ns) - static_cast<double>(first_ns)) / 1e9 +
                       options.start_offset_s;
      const double total = bag_end > bag_start ? (bag_end - bag_start) / 1e9 : 0;
      std::fprintf(stderr, "\r%s bag time %.3f / %.3f s  published %llu  ",
                   paused ? "[PAUSED] " : "[RUNNING]", t, total,
                   static_cast<unsigned long long>(stats.published));
    };

    const ScanResult scan = reader.Scan(
        [&](const MessageView& m, const ScanResult& so_far) {
          if (!outputs.count(m.channel_id)) {
            if (Status s = prepare(so_far.channels.at(m.channel_id)); !s.ok()) {
              std::cerr << "error: " << s.message() << "\n";
              quit = true;
              return false;
            }
          }
          const Output& out = outputs.at(m.channel_id);
          if (out.skip) return true;
          if (!started) {
            if (first_ns == 0) first_ns = m.log_time_ns;
            first_ns += static_cast<uint64_t>(options.start_offset_s * 1e9);
            wall_start = Clock::now();
            next_clock = wall_start;
            started = true;
          }
          if (m.log_time_ns < first_ns) return true;  // before --start-offset
          if (options.duration_s &&
              m.log_time_ns > first_ns + static_cast<uint64_t>(*options.duration_s * 1e9)) {
            return false;
          }
          auto due_time = [&] {
            return wall_start + paused_total +
                   std::chrono::nanoseconds(static_cast<int64_t>(
                       static_cast<double>(m.log_time_ns - first_ns) / options.rate));
          };
          while (true) {
            if (dds::Executor::ShutdownRequested()) {
              quit = true;
              return false;
            }
            switch (keyboard.Poll()) {
              case ' ':
                paused = !paused;
                if (paused) {
                  paused_at = Clock::now();
                } else {
                  paused_total += Clock::now() - paused_at;
                }
                progress(bag_now(Clock::now()), true);
                break;
              case 's':
                if (paused) ++steps;
                break;
              case 'q':
                quit = true;
                return false;
              default:
                break;
            }
            if (paused) {
              if (steps > 0) {
                --steps;
                break;  // publish this one now
              }
              std::this_thread::sleep_for(std::chrono::milliseconds(20));
              continue;
            }
            const auto now = Clock::now();
            if (options.clock && now >= next_clock) {
              publish_clock(std::min(bag_now(now), m.log_time_ns));
              next_clock += std::chrono::nanoseconds(clock_period_ns);
              if (next_clock < now) next_clock = now + std::chrono::nanoseconds(clock_period_ns);
            }
            const auto due_now = due_time();
            if (now >= due_now) break;
            auto wake = std::min(due_now, now + std::chrono::milliseconds(20));
            if (options.clock) wake = std::min(wake, next_clock);
            // Sleep to just before the deadline, then spin: sleeps overshoot by tens of µs.
            const auto spin = std::chrono::microseconds(200);
            if (wake - now > spin) {
              std::this_thread::sleep_until(wake - spin);
            } else {
              while (Clock::now() < wake) {
              }
            }
          }
          const auto now = Clock::now();
          const auto target = due_time();
          sample.bytes.assign(m.data, m.data + m.size);
          if (out.publisher->Publish(&sample).ok()) {
            ++stats.published;
            if (!paused) {
              stats.lateness_ns.push_back(
                  std::chrono::duration_cast<std::chrono::nanoseconds>(now - target).count());
            }
          } else {
            ++stats.publish_errors;
          }
          progress(m.log_time_ns, false);
          return true;
        },
        options.quiet ? ProblemCallback() : warn);
    (void)scan;
    ++stats.loops;
    if (!options.quiet && tty) std::fprintf(stderr, "\n");
  } while (options.loop && !quit && !dds::Executor::ShutdownRequested() && stats.published > 0);

  // Reliable samples still in flight go out, and late joiners can still get transient-local
  // samples, before the writers are deleted.
  const auto linger = std::chrono::milliseconds(200) +
                      std::chrono::nanoseconds(static_cast<int64_t>(options.keep_alive_s * 1e9));
  const auto until = Clock::now() + linger;
  while (Clock::now() < until && !(quit && dds::Executor::ShutdownRequested())) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (dds::Executor::ShutdownRequested()) break;
  }
  return stats;
}

}  // namespace saviour::bag
