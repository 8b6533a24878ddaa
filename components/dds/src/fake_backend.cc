#include "fake_backend.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <set>

namespace saviour::dds {
namespace {

struct StoredSample {
  std::vector<uint8_t> bytes;
  SampleInfo info;
};

class FakeReader;
class FakeWriter;

// One topic of one domain. All state is guarded by the bus mutex.
struct Channel {
  std::string type_name;
  std::set<FakeWriter*> writers;
  std::set<FakeReader*> readers;
};

std::mutex g_mutex;
std::map<std::pair<int, std::string>, Channel> g_channels;
uint8_t g_next_guid = 1;

std::string Incompatibility(const QosProfile& offered, const QosProfile& requested) {
  if (requested.reliability == QosProfile::Reliability::kReliable &&
      offered.reliability == QosProfile::Reliability::kBestEffort) {
    return "RELIABILITY";
  }
  if (requested.durability == QosProfile::Durability::kTransientLocal &&
      offered.durability == QosProfile::Durability::kVolatile) {
    return "DURABILITY";
  }
  if (requested.deadline_s &&
      (!offered.deadline_s || *offered.deadline_s > *requested.deadline_s)) {
    return "DEADLINE";
  }
  return "";
}

class FakeReader : public Reader {
 public:
  FakeReader(int domain, std::string topic, const TypeSupport& type, QosProfile qos,
             std::function<void()> on_data, EventCallback on_event)
      : domain_(domain),
        topic_(std::move(topic)),
        type_(type),
        qos_(std::move(qos)),
        on_data_(std::move(on_data)),
        on_event_(std::move(on_event)) {}
  ~FakeReader() override;

  bool TakeNext(void* sample, SampleInfo* info) override {
    while (true) {
      StoredSample stored;
      {
        std::lock_guard<std::recursive_mutex> lock(mutex_);
        if (queue_.empty()) return false;
        stored = std::move(queue_.front());
        queue_.pop_front();
      }
      if (type_.deserialize(stored.bytes.data(), stored.bytes.size(), sample)) {
        *info = stored.info;
        return true;
      }
    }
  }
  int MatchedWriters() const override { return matched_; }

  // Called with g_mutex held. Announces the sample holding the reader's lock, which TakeNext()
  // takes as well: Fast DDS calls on_data_available so, and a node must not deadlock on it.
  void Deliver(const StoredSample& sample) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (qos_.history == QosProfile::History::kKeepLast) {
      const int kept =
          static_cast<int>(std::count_if(queue_.begin(), queue_.end(), [&](const StoredSample& s) {
            return s.info.instance == sample.info.instance;
          }));
      if (kept >= qos_.depth) {
        auto oldest = std::find_if(queue_.begin(), queue_.end(), [&](const StoredSample& s) {
          return s.info.instance == sample.info.instance;
        });
        queue_.erase(oldest);
      }
    }
    queue_.push_back(sample);
    on_data_();
  }
  void Event(const EndpointEvent& e) {
    if (on_event_) on_event_(e);
  }

  int domain_;
  std::string topic_;
  const TypeSupport& type_;
  QosProfile qos_;
  int matched_ = 0;
  int incompatible_ = 0;

 private:
  std::function<void()> on_data_;
  EventCallback on_event_;
  std::recursive_mutex mutex_;
  std::deque<StoredSample> queue_;
};

class FakeWriter : public Writer {
 public:
  FakeWriter(int domain, std::string topic, const TypeSupport& type, QosProfile qos,
             EventCallback on_event)
      : domain_(domain),
        topic_(std::move(topic)),
        type_(type),
        qos_(std::move(qos)),
        on_event_(std::move(on_event)) {
    guid_.fill(0);
    guid_[15] = g_next_guid++;
  }
  ~FakeWriter() override;

  Status Write(const void* sample) override {
    StoredSample stored;
    stored.bytes.resize(type_.serialized_size(sample));
    if (type_.serialize(sample, stored.bytes.data(), stored.bytes.size()) == 0) {
      return Status::Error("cannot serialise a sample for " + topic_);
    }
    stored.info.source_timestamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::system_clock::now().time_since_epoch())
                                          .count();
    stored.info.writer_guid = guid_;
    if (type_.is_keyed) {
      uint8_t key[256] = {};
      const size_t n = type_.serialize_key(sample, key, sizeof(key));
      std::memcpy(stored.info.instance.data(), key, std::min<size_t>(n, 16));
    }
    std::lock_guard<std::mutex> lock(g_mutex);
    stored.info.sequence_number = ++sequence_;
    if (qos_.durability == QosProfile::Durability::kTransientLocal) Keep(stored);
    for (FakeReader* r : g_channels[{domain_, topic_}].readers) {
      if (Incompatibility(qos_, r->qos_).empty()) r->Deliver(stored);
    }
    return Status();
  }
  int MatchedReaders() const override { return matched_; }

  void Keep(const StoredSample& stored) {
    history_.push_back(stored);
    if (qos_.history == QosProfile::History::kKeepLast) {
      int kept = 0;
      for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
        kept += it->info.instance == stored.info.instance;
      }
      if (kept > qos_.depth) {
        history_.erase(std::find_if(history_.begin(), history_.end(), [&](const StoredSample& s) {
          return s.info.instance == stored.info.instance;
        }));
      }
    }
  }
  void Event(const EndpointEvent& e) {
    if (on_event_) on_event_(e);
  }

  int domain_;
  std::string topic_;
  const TypeSupport& type_;
  QosProfile qos_;
  std::deque<StoredSample> history_;
  int matched_ = 0;
  int incompatible_ = 0;

 private:
  EventCallback on_event_;
  std::array<uint8_t, 16> guid_;
  uint64_t sequence_ = 0;
};

// Matches a new pair; called with g_mutex held.
void Match(FakeWriter* w, FakeReader* r, bool reader_is_new) {
  const std::string policy = Incompatibility(w->qos_, r->qos_);
  if (!policy.empty()) {
    w->Event({EndpointEvent::Kind::kIncompatibleQos, ++w->incompatible_, policy});
    r->Event({EndpointEvent::Kind::kIncompatibleQos, ++r->incompatible_, policy});
    return;
  }
  w->Event({EndpointEvent::Kind::kMatched, ++w->matched_, ""});
  r->Event({EndpointEvent::Kind::kMatched, ++r->matched_, ""});
  if (reader_is_new && r->qos_.durability == QosProfile::Durability::kTransientLocal) {
    for (const auto& s : w->history_) r->Deliver(s);
  }
}

void Unmatch(FakeWriter* w, FakeReader* r) {
  if (!Incompatibility(w->qos_, r->qos_).empty()) return;
  w->Event({EndpointEvent::Kind::kMatched, --w->matched_, ""});
  r->Event({EndpointEvent::Kind::kMatched, --r->matched_, ""});
}

FakeReader::~FakeReader() {
  std::lock_guard<std::mutex> lock(g_mutex);
  Channel& c = g_channels[{domain_, topic_}];
  c.readers.erase(this);
  for (FakeWriter* w : c.writers) Unmatch(w, this);
}

FakeWriter::~FakeWriter() {
  std::lock_guard<std::mutex> lock(g_mutex);
  Channel& c = g_channels[{domain_, topic_}];
  c.writers.erase(this);
  for (FakeReader* r : c.readers) Unmatch(this, r);
}

class FakeParticipant : public Participant {
 public:
  explicit FakeParticipant(int domain) : domain_(domain) {}

  Result<std::unique_ptr<Writer>> CreateWriter(const std::string& topic, const TypeSupport& type,
                                               const QosProfile& qos,
                                               EventCallback on_event) override {
    auto writer = std::make_unique<FakeWriter>(domain_, topic, type, qos, std::move(on_event));
    std::lock_guard<std::mutex> lock(g_mutex);
    Channel& c = g_channels[{domain_, topic}];
    if (Status s = CheckType(c, topic, type); !s.ok()) return s;
    c.writers.insert(writer.get());
    for (FakeReader* r : c.readers) Match(writer.get(), r, false);
    return std::unique_ptr<Writer>(std::move(writer));
  }

  Result<std::unique_ptr<Reader>> CreateReader(const std::string& topic, const TypeSupport& type,
                                               const QosProfile& qos, std::function<void()> on_data,
                                               EventCallback on_event) override {
    auto reader = std::make_unique<FakeReader>(domain_, topic, type, qos, std::move(on_data),
                                               std::move(on_event));
    std::lock_guard<std::mutex> lock(g_mutex);
    Channel& c = g_channels[{domain_, topic}];
    if (Status s = CheckType(c, topic, type); !s.ok()) return s;
    c.readers.insert(reader.get());
    for (FakeWriter* w : c.writers) Match(w, reader.get(), true);
    return std::unique_ptr<Reader>(std::move(reader));
  }

  int domain_id() const override { return domain_; }

 private:
  static Status CheckType(Channel& c, const std::string& topic, const TypeSupport& type) {
    if (c.writers.empty() && c.readers.empty()) c.type_name = type.dds_name;
    if (c.type_name != type.dds_name) {
      return Status::Error("topic " + topic + " has type " + c.type_name + ", not " +
                           type.dds_name);
    }
    return Status();
  }
  int domain_;
};

class Fake : public Backend {
 public:
  std::string name() const override { return "fake"; }
  Result<std::unique_ptr<Participant>> CreateParticipant(
      const ParticipantOptions& options) override {
    return std::unique_ptr<Participant>(std::make_unique<FakeParticipant>(options.domain_id));
  }
};

}  // namespace

Backend& FakeBackend() {
  static Fake backend;
  return backend;
}

}  // namespace saviour::dds
