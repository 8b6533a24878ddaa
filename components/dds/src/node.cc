#include "saviour/dds/node.h"

#include <openssl/crypto.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "rosgraph_msgs/msg/Clock.h"
#include "saviour/dds/domain_ports.h"
#include "saviour/dds/generated_types.h"
#include "saviour/dds/names.h"
#include "saviour/security/keystore.h"

namespace saviour::dds {
namespace {

// Both vendors' DDS Security uses OpenSSL, which by default frees itself in an atexit handler.
// A vendor receive thread still decrypting at exit then used a freed lock: saviour-sim died of
// SIGSEGV in CRYPTO_THREAD_read_lock under AESGCMGMAC_Transform::compute_sessionkey
// (docs/SECURITY.md). OpenSSL's memory is left to the operating system instead; this must be
// the process's first OpenSSL call, so it runs while the program starts.
[[maybe_unused]] const bool kOpenSslWithoutAtExit =
    OPENSSL_init_crypto(OPENSSL_INIT_NO_ATEXIT, nullptr) == 1;

}  // namespace

SubscriptionBase::~SubscriptionBase() { CloseInline(); }

void SubscriptionBase::CloseInline() {
  if (!inline_gate_) return;
  std::lock_guard<std::mutex> lock(inline_gate_->mutex);  // waits for a thread inside Execute()
  inline_gate_->target = nullptr;
}

void SubscriptionBase::InlineGate::Run() {
  pending.store(true);
  while (pending.load()) {
    std::unique_lock<std::mutex> lock(mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;  // the thread inside sees `pending` and takes again
    pending.store(false);
    if (target == nullptr) return;  // not attached yet (Attach() takes then) or closed
    target->Execute();
  }
}

Result<NodeOptions> ParseNodeArguments(const std::vector<std::string>& arguments,
                                       NodeOptions defaults) {
  std::vector<const char*> argv{"node"};
  for (const std::string& argument : arguments) argv.push_back(argument.c_str());
  return ParseNodeArguments(static_cast<int>(argv.size()), argv.data(), std::move(defaults));
}

Result<NodeOptions> ParseNodeArguments(int argc, const char* const* argv, NodeOptions defaults) {
  NodeOptions options = std::move(defaults);
  // A launcher sets these for every component it starts; the arguments below override them.
  if (const char* domain = std::getenv("SAVIOUR_DOMAIN_ID")) {
    char* end = nullptr;
    const long value = std::strtol(domain, &end, 10);
    if (end == domain || *end != '\0' || value < 0 || value > 232) {
      return Status::Error(std::string("SAVIOUR_DOMAIN_ID '") + domain +
                           "': expected an integer 0..232");
    }
    options.domain_id = static_cast<int>(value);
  }
  if (const char* ns = std::getenv("SAVIOUR_NAMESPACE")) options.namespace_ = ns;
  std::vector<std::string> param_files;
  std::vector<std::string> assignments;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* out) -> Status {
      if (i + 1 >= argc) return Status::Error("argument " + arg + " needs a value");
      *out = argv[++i];
      return Status();
    };
    std::string v;
    Status s;
    if (arg == "--name") {
      s = value(&options.name);
    } else if (arg == "--namespace") {
      s = value(&options.namespace_);
    } else if (arg == "--domain") {
      s = value(&v);
      char* end = nullptr;
      long domain = std::strtol(v.c_str(), &end, 10);
      if (s.ok() && (end == v.c_str() || *end != '\0' || domain < 0 || domain > 232)) {
        s = Status::Error("--domain '" + v + "': expected an integer 0..232");
      }
      options.domain_id = static_cast<int>(domain);
    } else if (arg == "--dds") {
      s = value(&options.backend);
    } else if (arg == "--qos-file") {
      s = value(&options.qos_file);
    } else if (arg == "--params-file") {
      s = value(&v);
      param_files.push_back(v);
    } else if (arg == "-p" || arg == "--param") {
      s = value(&v);
      assignments.push_back(v);
    } else if (arg == "--keystore") {
      s = value(&options.keystore);
    } else if (arg == "--enclave") {
      s = value(&options.enclave);
    } else if (arg == "--use-sim-time") {
      options.use_sim_time = true;
    } else if (arg == "--log-level") {
      s = value(&v);
      options.log_level = ParseLogLevel(v);
      if (s.ok() && !options.log_level) {
        s = Status::Error("--log-level '" + v + "': expected debug, info, warn or error");
      }
    } else {
      s = Status::Error(
          "unknown argument '" + arg +
          "' (node arguments: --name --namespace --domain --dds --qos-file "
          "--params-file -p name:=value --use-sim-time --log-level --keystore --enclave)");
    }
    if (!s.ok()) return s;
  }
  for (const auto& file : param_files) {
    if (Status s = options.parameters.LoadFile(file, options.name); !s.ok()) return s;
  }
  for (const auto& assignment : assignments) {
    if (Status s = options.parameters.SetFromArgument(assignment); !s.ok()) return s;
  }
  if (options.parameters.Has("use_sim_time")) {
    options.use_sim_time = options.parameters.Get<bool>("use_sim_time", false).value();
  }
  return options;
}

Node::Node(NodeOptions options)
    : options_(std::move(options)),
      logger_(options_.name, options_.log_level.value_or(Logger::DefaultLevel())) {}

Node::~Node() {
  if (executor_ != nullptr && executor_ != own_executor_.get()) executor_->Remove(*this);
  clock_subscription_.reset();
}

Result<std::unique_ptr<Node>> Node::Create(NodeOptions options) {
  auto ns = NormalizeNamespace(options.namespace_);
  if (!ns.ok()) return ns.status();
  options.namespace_ = ns.value();
  if (options.name.empty()) return Status::Error("node name is empty");
  std::unique_ptr<Node> node(new Node(std::move(options)));
  if (Status s = node->Init(); !s.ok()) return s;
  return node;
}

Status Node::Init() {
  const std::string display = options_.namespace_ == "/"
                                  ? options_.name
                                  : options_.namespace_.substr(1) + "." + options_.name;
  logger_ = Logger(display, logger_.level());

  std::string qos_file = options_.qos_file;
  if (qos_file.empty() && std::getenv("SAVIOUR_QOS_FILE"))
    qos_file = std::getenv("SAVIOUR_QOS_FILE");
  if (qos_file.empty()) {
    qos_ = &QosProfileSet::BuiltIn();
  } else {
    auto loaded = QosProfileSet::LoadFile(qos_file);
    if (!loaded.ok()) return loaded.status();
    owned_qos_ = std::make_unique<QosProfileSet>(std::move(loaded).value());
    qos_ = owned_qos_.get();
  }

  auto backend = GetBackend(options_.backend);
  if (!backend.ok()) return backend.status();
  backend_ = backend.value();
  ParticipantOptions participant_options;
  participant_options.domain_id = options_.domain_id;
  participant_options.name =
      options_.namespace_ == "/" ? options_.name : options_.namespace_ + "/" + options_.name;
  participant_options.on_discovery = options_.on_discovery;
  if (Status s = ResolveSecurity(&participant_options); !s.ok()) return s;
  if (participant_options.security && backend_->name() == "fake") {
    // Silently unsecured would be worse than refusing: the fake bus has no DDS Security.
    return Status::Error("the fake backend has no DDS Security; unset the keystore (enclave " +
                         security_enclave_ + ") or use fastdds or cyclonedds");
  }
  // Before the vendor binds its own sockets there, which share the ports.
  const std::string taken_ports =
      backend_->name() == "fake" ? std::string() : DescribeTakenDomainPorts(options_.domain_id);
  auto participant = backend_->CreateParticipant(participant_options);
  if (!participant.ok()) {
    std::string failure = participant.status().message();
    if (!security_enclave_.empty()) {
      // The vendor's own log says what its plugins refused, in its words; say it in ours.
      const Status diagnosis = security::DiagnoseEnclave(security_keystore_, security_enclave_,
                                                         static_cast<int64_t>(std::time(nullptr)));
      failure += "; DDS Security refused enclave " + security_enclave_ + ": " +
                 (diagnosis.ok() ? "the keystore " + security_keystore_ +
                                       " checks out, so see the vendor's log above"
                                 : diagnosis.message());
    }
    if (!taken_ports.empty()) failure += "; " + taken_ports;
    return Status::Error(failure);
  }
  if (!taken_ports.empty()) logger_.Warn("{}", taken_ports);
  if (!security_enclave_.empty()) {
    logger_.Debug("DDS Security on: enclave {} of keystore {}", security_enclave_,
                  security_keystore_);
  }
  participant_ = std::move(participant).value();

  own_executor_ = std::make_unique<Executor>();
  own_executor_->Add(*this);

  if (options_.use_sim_time) {
    auto clock = CreateSubscription<rosgraph_msgs::msg::Clock>(
        "/clock", "clock", [this](const rosgraph_msgs::msg::Clock& msg, const SampleInfo&) {
          const int64_t ns =
              static_cast<int64_t>(msg.clock().sec()) * 1000000000LL + msg.clock().nanosec();
          // Time only moves forward; a replayed or restarted clock is logged, not obeyed.
          if (ns < sim_time_ns_.load()) {
            logger_.Warn("/clock went back from {} to {} ns; ignored", sim_time_ns_.load(), ns);
            return;
          }
          sim_time_ns_.store(ns);
        });
    if (!clock.ok()) return clock.status();
    clock_subscription_ = clock.value();
  }
  return Status();
}

Status Node::ResolveSecurity(ParticipantOptions* participant) {
  std::string keystore = options_.keystore;
  if (keystore.empty() && std::getenv("SAVIOUR_KEYSTORE"))
    keystore = std::getenv("SAVIOUR_KEYSTORE");
  if (keystore.empty()) return Status();  // security off
  std::string enclave = options_.enclave;
  if (enclave.empty() && std::getenv("SAVIOUR_ENCLAVE")) enclave = std::getenv("SAVIOUR_ENCLAVE");
  if (enclave.empty()) {
    enclave = options_.namespace_ == "/" ? "/" + options_.name
                                         : options_.namespace_ + "/" + options_.name;
  }
  if (!security::IsValidEnclaveName(enclave)) {
    return Status::Error("enclave '" + enclave + "' is not a valid name (e.g. /robot1/navigation)");
  }
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(keystore, ec).lexically_normal().string();
  const security::EnclaveFiles files = security::FilesOf(absolute, enclave);
  if (!std::filesystem::is_directory(files.folder)) {
    return Status::Error("security is on (keystore " + keystore + ") but enclave " + enclave +
                         " is not in it: run `saviour keystore add " + keystore + " " + enclave +
                         "`");
  }
  SecurityFiles security;
  security.enclave = enclave;
  security.identity_ca = files.identity_ca;
  security.certificate = files.certificate;
  security.private_key = files.private_key;
  security.permissions_ca = files.permissions_ca;
  security.governance = files.governance;
  security.permissions = files.permissions;
  participant->security = security;
  security_enclave_ = enclave;
  security_keystore_ = absolute;
  return Status();
}

void Node::SetExecutor(Executor* executor) {
  // Leaving another executor falls back to the node's own.
  executor_ = executor != nullptr ? executor : own_executor_.get();
}

int64_t Node::NowNs() const {
  if (options_.use_sim_time) return sim_time_ns_.load();
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string Node::DdsName(const std::string& ros_topic) { return DdsTopicName(ros_topic); }

Status Node::Prepare(const std::string& topic, const QosSpec& spec, std::string* resolved,
                     QosProfile* qos) const {
  auto name = ResolveTopicName(topic, options_.namespace_, options_.name);
  if (!name.ok()) return name.status();
  if (spec.profile()) {
    *qos = *spec.profile();
  } else {
    auto found = qos_->Get(spec.name());
    if (!found.ok()) return found.status();
    *qos = found.value();
  }
  *resolved = name.value();
  return Status();
}

Status Node::AttachWriter(GenericPublisher* publisher, const std::string& topic,
                          const TypeSupport& type, const QosSpec& spec) {
  QosProfile qos;
  if (Status s = Prepare(topic, spec, &publisher->topic_, &qos); !s.ok()) return s;
  publisher->counters_ = std::make_shared<EndpointCounters>();
  auto writer = participant_->CreateWriter(DdsName(publisher->topic_), type, qos,
                                           EventSink(publisher->topic_, publisher->counters_));
  if (!writer.ok()) return SecurityHint(writer.status(), "publish", publisher->topic_);
  publisher->writer_ = std::move(writer).value();
  return Status();
}

Result<std::shared_ptr<GenericPublisher>> Node::CreateGenericPublisher(const std::string& topic,
                                                                       const TypeSupport& type,
                                                                       const QosSpec& qos) {
  std::shared_ptr<GenericPublisher> publisher(new GenericPublisher("", nullptr, nullptr));
  if (Status s = AttachWriter(publisher.get(), topic, type, qos); !s.ok()) return s;
  return publisher;
}

EventCallback Node::EventSink(const std::string& topic,
                              std::shared_ptr<EndpointCounters> counters) {
  // Runs on a backend thread: hand the event to the executor, which updates the counters and
  // logs on the node's thread.
  return [this, topic, counters](const EndpointEvent& event) {
    executor_->Post([this, topic, counters, event] {
      switch (event.kind) {
        case EndpointEvent::Kind::kMatched:
          counters->matched = event.count;
          break;
        case EndpointEvent::Kind::kIncompatibleQos:
          counters->incompatible_qos = event.count;
          counters->last_incompatible_policy = event.policy;
          logger_.Warn("{}: a remote endpoint has incompatible QoS (policy {}); not matched", topic,
                       event.policy);
          break;
        case EndpointEvent::Kind::kDeadlineMissed:
          counters->deadline_missed = event.count;
          logger_.Warn("{}: deadline missed ({} in total)", topic, event.count);
          break;
        case EndpointEvent::Kind::kLivelinessChanged:
          counters->alive_writers = event.count;
          break;
        case EndpointEvent::Kind::kSampleLost:
          counters->samples_lost = event.count;
          break;
      }
    });
  };
}

Status Node::SecurityHint(const Status& refused, const char* verb, const std::string& topic) const {
  if (security_enclave_.empty()) return refused;
  return Status::Error(refused.message() + " (DDS Security is on: the permissions of enclave " +
                       security_enclave_ + " in " + security_keystore_ + " may not let it " + verb +
                       " " + topic + "; see its permissions.xml)");
}

Status Node::Attach(const std::shared_ptr<SubscriptionBase>& subscription, const std::string& topic,
                    const QosSpec& spec, const SubscriptionOptions& options) {
  QosProfile qos;
  if (Status s = Prepare(topic, spec, &subscription->topic_, &qos); !s.ok()) return s;
  std::function<void()> on_data;
  if (options.run_on_receive_thread) {
    subscription->inline_gate_ = std::make_shared<SubscriptionBase::InlineGate>();
    on_data = [gate = subscription->inline_gate_] { gate->Run(); };
  } else {
    on_data = [this, weak = std::weak_ptr<Waitable>(subscription)] { executor_->Notify(weak); };
  }
  auto reader = participant_->CreateReader(
      DdsName(subscription->topic_), subscription->type_, qos, std::move(on_data),
      EventSink(subscription->topic_, subscription->counters_));
  if (!reader.ok()) return SecurityHint(reader.status(), "subscribe to", subscription->topic_);
  if (options.run_on_receive_thread) {
    // Samples announced before now wait in the reader: store it, open the gate, take them.
    SubscriptionBase::InlineGate& gate = *subscription->inline_gate_;
    {
      std::lock_guard<std::mutex> lock(gate.mutex);  // a thread inside finds no target: brief
      subscription->reader_ = std::move(reader).value();
      gate.target = subscription.get();
    }
    gate.Run();
  } else {
    subscription->reader_ = std::move(reader).value();
  }
  return Status();
}

Result<std::shared_ptr<Subscription<SerializedSample>>> Node::CreateSerializedSubscription(
    const std::string& topic, const TypeSupport& type, const QosSpec& qos,
    Subscription<SerializedSample>::Callback callback, const SubscriptionOptions& options) {
  raw_types_.push_back(MakeSerializedTypeSupport(type));
  auto subscription =
      std::make_shared<Subscription<SerializedSample>>("", raw_types_.back(), std::move(callback));
  if (Status s = Attach(subscription, topic, qos, options); !s.ok()) return s;
  return subscription;
}

std::shared_ptr<Timer> Node::CreateTimer(std::chrono::nanoseconds period,
                                         std::function<void()> callback) {
  std::shared_ptr<Timer> timer(new Timer(period, std::move(callback), NowNs() + period.count()));
  timers_.push_back(timer);
  executor_->Post([] {});  // wake the executor so it learns the new deadline
  return timer;
}

std::chrono::steady_clock::time_point Node::RunDueTimers() {
  auto next = std::chrono::steady_clock::time_point::max();
  const int64_t now_ns = NowNs();
  for (auto it = timers_.begin(); it != timers_.end();) {
    auto timer = it->lock();
    if (!timer || timer->cancelled_) {
      it = timers_.erase(it);
      continue;
    }
    if (options_.use_sim_time && now_ns == 0) {  // no /clock yet: sim time has not started
      ++it;
      continue;
    }
    if (timer->next_ns_ <= now_ns) {
      timer->callback_();
      // Skip missed periods instead of firing in a burst after a stall.
      const int64_t period = timer->period_.count();
      timer->next_ns_ += period * ((now_ns - timer->next_ns_) / period + 1);
    }
    if (!options_.use_sim_time) {
      next = std::min(next, std::chrono::steady_clock::now() +
                                std::chrono::nanoseconds(timer->next_ns_ - NowNs()));
    }
    ++it;
  }
  return next;
}

}  // namespace saviour::dds
