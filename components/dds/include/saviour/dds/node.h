// Node: a component's presence on DDS (cf. rclcpp::Node) — name, namespace, domain, its
// parameters and QoS profiles, a logger, a clock (wall or /clock sim time), and the publishers,
// subscriptions and timers it creates. Callbacks run on the Executor the node is added to.
//
// Create nodes, publishers and subscriptions from one thread; Publish() is thread-safe.
#ifndef SAVIOUR_DDS_NODE_H_
#define SAVIOUR_DDS_NODE_H_

#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "saviour/dds/backend.h"
#include "saviour/dds/executor.h"
#include "saviour/dds/log.h"
#include "saviour/dds/parameters.h"
#include "saviour/dds/qos.h"
#include "saviour/dds/typed_support.h"

namespace saviour::dds {

struct NodeOptions {
  std::string name;
  std::string namespace_;  // "/robot1"
  int domain_id = 0;
  std::string backend;   // "" = $SAVIOUR_DDS or "fastdds"
  std::string qos_file;  // "" = $SAVIOUR_QOS_FILE or the built-in profiles
  Parameters parameters;
  bool use_sim_time = false;  // timers and Now() follow /clock
  std::optional<LogLevel> log_level;
  // DDS Security (docs/SECURITY.md): the keystore folder ("" = $SAVIOUR_KEYSTORE; neither set =
  // security off) and the enclave in it ("" = $SAVIOUR_ENCLAVE, else the node's full name,
  // e.g. /robot1/navigation).
  std::string keystore;
  std::string enclave;
  // Called on a backend thread for every endpoint discovered in the domain (tools).
  std::function<void(const DiscoveredEndpoint&)> on_discovery;
};

// Parses the standard node arguments: --name N --namespace NS --domain D --dds VENDOR
// --qos-file F --params-file F (repeatable) -p name:=value (repeatable) --use-sim-time
// --log-level L --keystore DIR --enclave NAME. Unknown arguments are an error. `defaults` provides
// the name and fallbacks; $SAVIOUR_DOMAIN_ID and $SAVIOUR_NAMESPACE (set by `saviour launch`) come
// before the arguments.
Result<NodeOptions> ParseNodeArguments(int argc, const char* const* argv, NodeOptions defaults);
// The same for the arguments a command-line parser left over (CLI11's remaining()).
Result<NodeOptions> ParseNodeArguments(const std::vector<std::string>& arguments,
                                       NodeOptions defaults);

// Counters every endpoint keeps; read them from the executor thread.
struct EndpointCounters {
  int matched = 0;
  int incompatible_qos = 0;
  std::string last_incompatible_policy;
  int deadline_missed = 0;
  int alive_writers = 0;
  int samples_lost = 0;
};

// Names a QoS profile of the node's profile set, or gives one directly (tools that adapt to
// what they discover).
class QosSpec {
 public:
  QosSpec(const char* profile) : name_(profile) {}               // NOLINT: implicit by design
  QosSpec(std::string profile) : name_(std::move(profile)) {}    // NOLINT
  QosSpec(QosProfile profile) : profile_(std::move(profile)) {}  // NOLINT
  const std::string& name() const { return profile_ ? profile_->name : name_; }
  const std::optional<QosProfile>& profile() const { return profile_; }

 private:
  std::string name_;
  std::optional<QosProfile> profile_;
};

// A publisher of a type chosen at run time (its TypeSupport); Publisher<T> is the typed face.
class GenericPublisher {
 public:
  // Publishes a sample of the publisher's type; thread-safe.
  Status Publish(const void* sample) { return writer_->Write(sample); }
  int MatchedSubscriptions() const { return writer_->MatchedReaders(); }
  const std::string& topic() const { return topic_; }
  const EndpointCounters& counters() const { return *counters_; }

 protected:
  friend class Node;
  GenericPublisher(std::string topic, std::unique_ptr<Writer> writer,
                   std::shared_ptr<EndpointCounters> counters)
      : topic_(std::move(topic)), writer_(std::move(writer)), counters_(std::move(counters)) {}
  std::string topic_;
  std::unique_ptr<Writer> writer_;
  std::shared_ptr<EndpointCounters> counters_;
};

template <class T>
class Publisher : public GenericPublisher {
 public:
  Status Publish(const T& message) { return writer_->Write(&message); }

 private:
  friend class Node;
  using GenericPublisher::GenericPublisher;
};

struct SubscriptionOptions {
  // Runs the callback on the DDS thread that received the sample instead of the executor's,
  // saving one thread hand-off per sample (see docs/PERFORMANCE.md). The callback then runs
  // concurrently with the executor's callbacks and must do its own locking; callbacks of one
  // subscription never overlap. It must not block: a reliable Publish from it can deadlock
  // once that writer's history is full, because the blocked thread is the one that would
  // process the acknowledgements. For latency-critical relays only.
  bool run_on_receive_thread = false;
};

// Untyped subscription: the executor drains it; typed callers use Subscription<T>.
class SubscriptionBase : public Waitable {
 public:
  const std::string& topic() const { return topic_; }
  int MatchedPublications() const { return reader_->MatchedWriters(); }
  const EndpointCounters& counters() const { return *counters_; }

 protected:
  SubscriptionBase(std::string topic, const TypeSupport& type)
      : topic_(std::move(topic)), type_(type), counters_(std::make_shared<EndpointCounters>()) {}
  ~SubscriptionBase() override;
  friend class Node;
  std::string topic_;
  const TypeSupport& type_;
  std::unique_ptr<Reader> reader_;
  std::shared_ptr<EndpointCounters> counters_;

  // Subscription<T>'s destructor calls this first: after it, no receive thread is inside
  // Execute() or will enter it.
  void CloseInline();

 private:
  // run_on_receive_thread: the vendor's callback runs Execute() through the gate, on the thread
  // that announces data, one thread at a time, never waiting for another. The vendor announces
  // data holding its reader lock, which Execute()'s take needs too: a thread that waited here
  // for one inside Execute() could hold the lock that one waits for. The callback holds the
  // gate, not the subscription, so a receive thread never destroys a reader in its own callback.
  struct InlineGate {
    void Run();
    std::mutex mutex;                    // held by the thread inside Execute()
    std::atomic<bool> pending{false};    // data announced since that thread last took
    SubscriptionBase* target = nullptr;  // set once the reader is stored; null once closed
  };
  std::shared_ptr<InlineGate> inline_gate_;
};

template <class T>
class Subscription : public SubscriptionBase {
 public:
  using Callback = std::function<void(const T&, const SampleInfo&)>;
  Subscription(std::string topic, const TypeSupport& type, Callback callback)
      : SubscriptionBase(std::move(topic), type), callback_(std::move(callback)) {}
  ~Subscription() override { CloseInline(); }  // before callback_ and sample_ go

  void Execute() override {
    if (!reader_) return;  // data announced before Attach() stored the reader
    SampleInfo info;
    while (reader_->TakeNext(&sample_, &info)) callback_(sample_, info);
  }

 private:
  Callback callback_;
  T sample_;  // reused: no allocation per sample once sequences have grown
};

// A periodic callback in the node's clock; runs on the executor thread.
class Timer {
 public:
  const std::chrono::nanoseconds& period() const { return period_; }
  void Cancel() { cancelled_ = true; }

 private:
  friend class Node;
  Timer(std::chrono::nanoseconds period, std::function<void()> callback, int64_t first_ns)
      : period_(period), callback_(std::move(callback)), next_ns_(first_ns) {}
  std::chrono::nanoseconds period_;
  std::function<void()> callback_;
  int64_t next_ns_;  // in the node's clock
  bool cancelled_ = false;
};

class Node {
 public:
  // Creates the node and its DDS participant; fails on a bad namespace, unknown backend,
  // unreadable QoS file, or a participant the vendor refuses.
  static Result<std::unique_ptr<Node>> Create(NodeOptions options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  const std::string& name() const { return options_.name; }
  const std::string& namespace_() const { return options_.namespace_; }
  int domain_id() const { return options_.domain_id; }
  const Logger& logger() const { return logger_; }
  const Parameters& parameters() const { return options_.parameters; }
  const QosProfileSet& qos_profiles() const { return *qos_; }
  Backend& backend() const { return *backend_; }
  Participant& participant() const { return *participant_; }

  // The node's time in ns since the Unix epoch: wall time, or the last /clock with sim time.
  int64_t NowNs() const;
  bool use_sim_time() const { return options_.use_sim_time; }
  // The enclave this node's participant authenticates as; empty when security is off.
  const std::string& enclave() const { return security_enclave_; }

  // Parameter lookup that logs and returns `fallback` on a bad value.
  template <class T>
  T Param(const std::string& name, const T& fallback) const {
    auto value = options_.parameters.Get<T>(name, fallback);
    if (!value.ok()) {
      logger_.Error("{}; using the default", value.status().message());
      return fallback;
    }
    return value.value();
  }

  template <class T>
  Result<std::shared_ptr<Publisher<T>>> CreatePublisher(const std::string& topic,
                                                        const QosSpec& qos) {
    std::shared_ptr<Publisher<T>> publisher(new Publisher<T>("", nullptr, nullptr));
    if (Status s = AttachWriter(publisher.get(), topic, TypeSupportOf<T>(), qos); !s.ok()) {
      return s;
    }
    return publisher;
  }

  // A publisher of the type `type` (from the type registry); samples are of that type.
  Result<std::shared_ptr<GenericPublisher>> CreateGenericPublisher(const std::string& topic,
                                                                   const TypeSupport& type,
                                                                   const QosSpec& qos);

  template <class T>
  Result<std::shared_ptr<Subscription<T>>> CreateSubscription(
      const std::string& topic, const QosSpec& qos, typename Subscription<T>::Callback callback,
      const SubscriptionOptions& options = {}) {
    auto subscription =
        std::make_shared<Subscription<T>>("", TypeSupportOf<T>(), std::move(callback));
    if (Status s = Attach(subscription, topic, qos, options); !s.ok()) return s;
    return subscription;
  }

  // A subscription that keeps payloads serialised (for recorders and generic tools); `type`
  // (typed, or from MakeSerializedTypeSupport(dds_name)) must outlive the node.
  Result<std::shared_ptr<Subscription<SerializedSample>>> CreateSerializedSubscription(
      const std::string& topic, const TypeSupport& type, const QosSpec& qos,
      Subscription<SerializedSample>::Callback callback, const SubscriptionOptions& options = {});

  // Calls `callback` every `period` of the node's clock, first one period from now.
  std::shared_ptr<Timer> CreateTimer(std::chrono::nanoseconds period,
                                     std::function<void()> callback);

  // The executor this node's callbacks run on (its own until added to another).
  Executor& executor() { return *executor_; }

 private:
  friend class Executor;
  explicit Node(NodeOptions options);
  Status Init();
  Status Prepare(const std::string& topic, const QosSpec& spec, std::string* resolved,
                 QosProfile* qos) const;
  Status Attach(const std::shared_ptr<SubscriptionBase>& subscription, const std::string& topic,
                const QosSpec& qos, const SubscriptionOptions& options = {});
  Status AttachWriter(GenericPublisher* publisher, const std::string& topic,
                      const TypeSupport& type, const QosSpec& qos);
  static std::string DdsName(const std::string& ros_topic);
  // Fills the participant's security files from the keystore and enclave, if security is on.
  Status ResolveSecurity(ParticipantOptions* participant);
  // `refused` with a pointer to the permissions when security may be why.
  Status SecurityHint(const Status& refused, const char* verb, const std::string& topic) const;
  EventCallback EventSink(const std::string& topic, std::shared_ptr<EndpointCounters> counters);
  // Runs timers that are due; returns the wall-clock time of the next deadline (or max).
  std::chrono::steady_clock::time_point RunDueTimers();
  void SetExecutor(Executor* executor);

  NodeOptions options_;
  Logger logger_;
  std::deque<TypeSupport> raw_types_;  // outlives participant_, which refers to them
  Backend* backend_ = nullptr;
  std::unique_ptr<Participant> participant_;
  const QosProfileSet* qos_ = nullptr;
  std::unique_ptr<QosProfileSet> owned_qos_;
  std::unique_ptr<Executor> own_executor_;
  Executor* executor_ = nullptr;
  std::vector<std::weak_ptr<Timer>> timers_;
  std::atomic<int64_t> sim_time_ns_{0};
  std::shared_ptr<void> clock_subscription_;
  std::string security_enclave_;
  std::string security_keystore_;
};

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_NODE_H_
