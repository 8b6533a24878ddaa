#include "recorder.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <thread>
#include <variant>

#include "saviour/dds/names.h"
#include "saviour/dds/node.h"
#include "saviour/dds/type_registry.h"
#include "schemas.h"

namespace saviour::bag {
namespace {

using dds::DiscoveredEndpoint;
using Clock = std::chrono::steady_clock;

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct QueuedMessage {
  uint16_t channel;
  uint32_t sequence;
  uint64_t log_ns, publish_ns;
  std::vector<uint8_t> bytes;
};

struct QueuedChannel {
  uint16_t id;
  SchemaText schema;  // empty name: no schema (a type this build does not know)
  std::string topic;
  std::map<std::string, std::string> metadata;
};

// Samples and new channels on their way to the writer thread, in arrival order.
class WriteQueue {
 public:
  explicit WriteQueue(size_t max_bytes) : max_bytes_(max_bytes) {}

  // Called on DDS receive threads; never blocks on the disk.
  void PushMessage(QueuedMessage m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (bytes_ + m.bytes.size() > max_bytes_) {
      ++dropped_;
      return;
    }
    bytes_ += m.bytes.size();
    items_.emplace_back(std::move(m));
    // Wake the writer only when it sleeps: a futex call per sample costs the receive thread.
    if (waiting_) wake_.notify_one();
  }
  void PushChannel(QueuedChannel c) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.emplace_back(std::move(c));
    if (waiting_) wake_.notify_one();
  }
  void Stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    wake_.notify_one();
  }
  // Takes everything queued, waiting up to `timeout`; false once stopped and drained.
  bool Take(std::deque<std::variant<QueuedMessage, QueuedChannel>>* out,
            std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    waiting_ = true;
    wake_.wait_for(lock, timeout, [&] { return !items_.empty() || stopped_; });
    waiting_ = false;
    out->swap(items_);
    bytes_ = 0;
    return !(stopped_ && out->empty());
  }
  uint64_t dropped() {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::variant<QueuedMessage, QueuedChannel>> items_;
  size_t bytes_ = 0;
  size_t max_bytes_;
  uint64_t dropped_ = 0;
  bool stopped_ = false;
  bool waiting_ = false;
};

// Owns the MCAP file(s): runs on its own thread.
class FileWriter {
 public:
  explicit FileWriter(const RecordOptions& options) : options_(options) {}

  Status OpenNext() {
    if (writer_) {
      if (Status s = writer_->Close(); !s.ok()) return s;
    }
    std::string path = options_.output;
    if (options_.max_file_bytes > 0 || options_.max_file_duration_s > 0) {
      const size_t dot = path.rfind(".mcap");
      const std::string stem = dot == std::string::npos ? path : path.substr(0, dot);
      path = stem + "_" + std::to_string(files_.size()) + ".mcap";
    }
    auto writer = McapWriter::Open(path, options_.writer);
    if (!writer.ok()) return writer.status();
    writer_ = std::move(writer).value();
    files_.push_back(path);
    schema_ids_.clear();
    file_start_ns_ = 0;
    // Every file describes itself: the channels seen so far, with the same ids.
    for (const auto& c : channels_) {
      if (Status s = AddChannel(c); !s.ok()) return s;
    }
    return Status();
  }

  Status Handle(QueuedChannel& c) {
    channels_.push_back(c);
    return AddChannel(c);
  }

  Status Handle(QueuedMessage& m) {
    // A file holds at least one message, however large its schemas and channels alone are.
    const bool split =
        writer_->message_count() > 0 &&
        ((options_.max_file_bytes > 0 && writer_->file_bytes() >= options_.max_file_bytes) ||
         (options_.max_file_duration_s > 0 && file_start_ns_ != 0 &&
          static_cast<double>(m.log_ns - file_start_ns_) >= options_.max_file_duration_s * 1e9));
    if (split) {
      if (Status s = OpenNext(); !s.ok()) return s;
    }
    if (file_start_ns_ == 0) file_start_ns_ = m.log_ns;
    ++messages_;
    bytes_ += m.bytes.size();
    return writer_->Write(m.channel, m.sequence, m.log_ns, m.publish_ns, m.bytes.data(),
                          m.bytes.size());
  }

  Status Flush() { return writer_ ? writer_->Flush() : Status(); }
  Status Close() { return writer_ ? writer_->Close() : Status(); }
  uint64_t messages() const { return messages_; }
  uint64_t bytes() const { return bytes_; }
  const std::vector<std::string>& files() const { return files_; }

 private:
  Status AddChannel(const QueuedChannel& c) {
    uint16_t schema = 0;
    if (!c.schema.name.empty()) {
      auto it = schema_ids_.find(c.schema.name);
      if (it == schema_ids_.end()) {
        auto id = writer_->AddSchema(c.schema.name, c.schema.encoding, c.schema.data);
        if (!id.ok()) return id.status();
        it = schema_ids_.emplace(c.schema.name, id.value()).first;
      }
      schema = it->second;
    }
    auto id = writer_->AddChannel(schema, c.topic, "cdr", c.metadata);
    if (!id.ok()) return id.status();
    if (id.value() != c.id) return Status::Error("channel ids out of step (internal error)");
    return Status();
  }

  const RecordOptions& options_;
  std::unique_ptr<McapWriter> writer_;
  std::vector<QueuedChannel> channels_;
  std::map<std::string, uint16_t> schema_ids_;
  std::vector<std::string> files_;
  uint64_t file_start_ns_ = 0;
  uint64_t messages_ = 0, bytes_ = 0;
};

// What discovery has seen in one domain; filled on backend threads.
class Graph {
 public:
  void OnEndpoint(const DiscoveredEndpoint& e) {
    if (e.kind != DiscoveredEndpoint::Kind::kWriter) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (e.alive) {
      writers_[e.guid] = e;
    } else {
      writers_.erase(e.guid);
    }
  }
  struct Topic {
    std::set<std::string> types;
    bool reliable = false, transient_local = false;
  };
  std::map<std::string, Topic> Topics() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::map<std::string, Topic> topics;
    for (const auto& [guid, e] : writers_) {
      auto& t = topics[e.topic_name];
      t.types.insert(e.type_name);
      t.reliable |= e.reliable;
      t.transient_local |= e.transient_local;
    }
    return topics;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::array<uint8_t, 16>, DiscoveredEndpoint> writers_;
};

struct DomainNode {
  int domain = 0;
  std::shared_ptr<Graph> graph = std::make_shared<Graph>();
  std::unique_ptr<dds::Node> node;
};

}  // namespace

Result<RecordStats> Record(const RecordOptions& options) {
  if (options.output.empty()) return Status::Error("no output file (-o FILE.mcap)");
  if (options.domains.empty()) return Status::Error("no domain to record");
  std::optional<std::regex> include, exclude;
  try {
    if (!options.regex.empty()) include.emplace(options.regex);
    if (!options.exclude.empty()) exclude.emplace(options.exclude);
  } catch (const std::regex_error& e) {
    return Status::Error(std::string("bad regular expression: ") + e.what());
  }
  std::set<std::string> wanted;
  for (const auto& t : options.topics) {
    auto resolved = dds::ResolveTopicName(t, "/", "bag");
    if (!resolved.ok()) return resolved.status();
    wanted.insert(resolved.value());
  }
  const bool select_all = options.all || (wanted.empty() && !include);

  // The file first: a recorder that cannot write should fail before it subscribes.
  WriteQueue queue(options.max_queue_bytes);
  FileWriter file(options);
  if (Status s = file.OpenNext(); !s.ok()) return s;

  std::deque<dds::TypeSupport> raw_types;  // referred to by the readers: outlive the nodes
  std::vector<DomainNode> domains;
  // Nodes leave the first node's executor before it goes: destroy them last to first.
  struct ReverseClear {
    std::vector<DomainNode>& v;
    ~ReverseClear() {
      while (!v.empty()) v.pop_back();
    }
  } clear_domains{domains};
  for (int d : options.domains) {
    DomainNode dn;
    dn.domain = d;
    dds::NodeOptions node_options;
    node_options.name = "saviour_bag_record_" + std::to_string(getpid());
    node_options.domain_id = d;
    node_options.backend = options.backend;
    std::weak_ptr<Graph> graph = dn.graph;
    node_options.on_discovery = [graph](const DiscoveredEndpoint& e) {
      if (auto g = graph.lock()) g->OnEndpoint(e);
    };
    auto node = dds::Node::Create(std::move(node_options));
    if (!node.ok()) return node.status();
    dn.node = std::move(node).value();
    domains.push_back(std::move(dn));
  }
  dds::Executor& executor = domains[0].node->executor();
  for (size_t i = 1; i < domains.size(); ++i) executor.Add(*domains[i].node);

  Status write_status;  // the writer thread's; read after join
  std::atomic<bool> write_failed{false};
  std::thread writer_thread([&] {
    std::deque<std::variant<QueuedMessage, QueuedChannel>> batch;
    auto last_flush = Clock::now();
    const auto interval = std::chrono::nanoseconds(
        static_cast<int64_t>(std::max(0.01, options.flush_interval_s) * 1e9));
    while (queue.Take(&batch, interval)) {
      for (auto& item : batch) {
        if (!write_status.ok()) break;
        write_status = std::visit([&](auto& v) { return file.Handle(v); }, item);
      }
      if (!write_status.ok()) write_failed = true;
      batch.clear();
      if (write_status.ok() && Clock::now() - last_flush >= interval) {
        write_status = file.Flush();
        last_flush = Clock::now();
      }
    }
    Status closed = file.Close();
    if (write_status.ok()) write_status = closed;
  });

  std::vector<std::shared_ptr<dds::Subscription<dds::SerializedSample>>> subscriptions;
  std::set<std::pair<int, std::string>> subscribed;
  std::set<std::string> warned;
  uint16_t next_channel = 0;
  Status subscribe_status;

  auto discover = [&] {
    for (auto& dn : domains) {
      for (const auto& [dds_topic, info] : dn.graph->Topics()) {
        if (dds_topic.rfind("rt/", 0) != 0) continue;  // ROS topics only
        const std::string topic = dds::RosTopicName(dds_topic);
        if (subscribed.count({dn.domain, topic})) continue;
        const bool selected =
            select_all || wanted.count(topic) || (include && std::regex_search(topic, *include));
        if (!selected || (exclude && std::regex_search(topic, *exclude))) continue;
        const std::string type_name = *info.types.begin();
        if (info.types.size() > 1 && warned.insert(topic).second) {
          std::cerr << "warning: " << topic << " is published with several types; recording "
                    << type_name << "\n";
        }
        subscribed.insert({dn.domain, topic});
        auto entry = dds::FindType(type_name);
        QueuedChannel channel;
        channel.id = next_channel;
        channel.topic = topic;
        if (entry.ok()) {
          raw_types.push_back(*entry.value()->support);
          auto schema = SchemaForType(type_name);
          if (schema.ok()) {
            channel.schema = schema.value();
          } else {
            std::cerr << "warning: " << topic << ": no schema (" << schema.status().message()
                      << ")\n";
          }
          channel.metadata["topic_type"] = entry.value()->support->ros_name;
        } else {
          // Unknown to this build: still recorded byte for byte, without a schema.
          raw_types.push_back(dds::MakeSerializedTypeSupport(type_name));
          channel.metadata["topic_type"] = type_name;
          std::cerr << "warning: " << topic << ": type " << type_name
                    << " is not in idl/; recorded without a schema\n";
        }
        const dds::QosProfile qos =
            InferProfile(topic, info.reliable, info.transient_local, dn.node->qos_profiles());
        channel.metadata["dds_type"] = type_name;
        channel.metadata["dds_topic"] = dds_topic;
        channel.metadata["domain_id"] = std::to_string(dn.domain);
        PutQos(qos, &channel.metadata);
        // The reader asks for no timing policies (they would not match every writer) and keeps
        // everything a transient-local writer replays.
        dds::QosProfile reader_qos = qos;
        reader_qos.name = "bag record (" + qos.name + ")";
        reader_qos.deadline_s.reset();
        reader_qos.lifespan_s.reset();
        reader_qos.liveliness_lease_s.reset();
        reader_qos.liveliness = dds::QosProfile::Liveliness::kAutomatic;
        reader_qos.history = dds::QosProfile::History::kKeepLast;
        reader_qos.depth = std::max(qos.depth, 1000);
        queue.PushChannel(channel);
        const uint16_t id = next_channel++;
        dds::SubscriptionOptions sub_options;
        sub_options.run_on_receive_thread = true;  // only queues: never blocks
        auto sub = dn.node->CreateSerializedSubscription(
            topic, raw_types.back(), reader_qos,
            [&queue, id](const dds::SerializedSample& s, const dds::SampleInfo& sample_info) {
              QueuedMessage m{id,
                              static_cast<uint32_t>(sample_info.sequence_number),
                              static_cast<uint64_t>(WallNs()),
                              static_cast<uint64_t>(sample_info.source_timestamp_ns),
                              {}};
              // The subscription's sample is refilled by the next take: moving its bytes out
              // saves copying every image a second time.
              m.bytes.swap(const_cast<dds::SerializedSample&>(s).bytes);
              queue.PushMessage(std::move(m));
            },
            sub_options);
        if (!sub.ok()) {
          std::cerr << "warning: cannot subscribe to " << topic << ": " << sub.status().message()
                    << "\n";
          continue;
        }
        subscriptions.push_back(sub.value());
        if (!options.quiet) {
          std::cout << "recording " << topic << " [" << channel.metadata["topic_type"]
                    << "] domain " << dn.domain << " qos " << qos.name << std::endl;
        }
      }
    }
  };
  auto discovery_timer = domains[0].node->CreateTimer(std::chrono::milliseconds(100), discover);
  const bool tty = isatty(STDERR_FILENO);
  auto progress_timer = domains[0].node->CreateTimer(std::chrono::seconds(1), [&] {
    if (options.quiet || !tty) return;
    std::fprintf(stderr, "\rrecording: %zu topics, %llu dropped ", subscriptions.size(),
                 static_cast<unsigned long long>(queue.dropped()));
  });
  discover();
  const auto limit = options.duration_s
                         ? std::chrono::nanoseconds(static_cast<int64_t>(*options.duration_s * 1e9))
                         : std::chrono::nanoseconds(std::chrono::hours(24 * 365 * 10));
  executor.SpinUntil([&] { return write_failed.load(); }, limit);

  RecordStats stats;
  for (const auto& sub : subscriptions) stats.lost += sub->counters().samples_lost;
  discovery_timer->Cancel();
  progress_timer->Cancel();
  subscriptions.clear();  // no more samples: the queue holds the last ones
  queue.Stop();
  writer_thread.join();
  if (!options.quiet && tty) std::fprintf(stderr, "\n");
  if (!write_status.ok()) return write_status;
  stats.messages = file.messages();
  stats.bytes = file.bytes();
  stats.dropped = queue.dropped();
  stats.topics = static_cast<int>(subscribed.size());
  stats.files = file.files();
  return stats;
}

}  // namespace saviour::bag
