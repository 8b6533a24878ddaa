#include "cyclonedds_backend.h"

#include <dds/dds.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

#include "cyclone_serdata.h"

namespace saviour::dds {
namespace {

std::string Error(const std::string& what, dds_return_t rc) {
  return what + ": " + dds_strretcode(rc);
}

dds_duration_t ToDuration(double seconds) { return static_cast<dds_duration_t>(seconds * 1e9); }

std::string PolicyName(uint32_t id) {
  switch (id) {
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return "POLICY_" + std::to_string(id);
  }
}

// What we change in Cyclone's defaults; a CYCLONEDDS_URI given by the user comes after it and
// may change it back. Cyclone 0.10 on Linux gives each socket a thread blocked in recvmsg()
// and, on shutdown, wakes it with a datagram sent to itself; when incoming packets are dropped
// (a firewall, a lossy radio) deleting the last participant waits for that thread forever.
// One receive thread polls every socket and stops without the network (upstream made this its
// default later for the same reason, eclipse-cyclonedds/cyclonedds#1920).
constexpr char kDefaultConfig[] =
    "<Internal><MultipleReceiveThreads>false</MultipleReceiveThreads></Internal>";

// The Cyclone domains this process created, shared by its participants in each and deleted
// with the last of them (an explicitly created domain outlives its participants).
class Domains {
 public:
  Status Acquire(int domain_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it != domains_.end()) {
      ++it->second.participants;
      return Status();
    }
    std::string config = kDefaultConfig;
    const char* user_config = std::getenv("CYCLONEDDS_URI");
    if (user_config != nullptr && *user_config != '\0') config += std::string(",") + user_config;
    dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(domain_id), config.c_str());
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      domain = 0;  // created by someone else in this process, with the configuration they chose
    } else if (domain < 0) {
      return Status::Error(
          Error("Cyclone DDS could not create domain " + std::to_string(domain_id) +
                    " (a port in use or a bad configuration; Cyclone's log line says which" +
                    (user_config != nullptr ? std::string("; CYCLONEDDS_URI=") + user_config
                                            : std::string()) +
                    ")",
                domain));
    }
    domains_[domain_id] = {domain, 1};
    return Status();
  }

  void Release(int domain_id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(domain_id);
    if (it == domains_.end() || --it->second.participants > 0) return;
    if (it->second.handle > 0) dds_delete(it->second.handle);
    domains_.erase(it);
  }

 private:
  struct Domain {
    dds_entity_t handle;  // 0: not ours to delete
    int participants;
  };
  std::mutex mutex_;
  std::map<int, Domain> domains_;
};

Domains& ProcessDomains() {
  static Domains* domains = new Domains;  // never destroyed: participants may outlive statics
  return *domains;
}

// The profile as Cyclone QoS (docs/QOS.md has the mapping and what Cyclone cannot express).
dds_qos_t* MakeQos(const QosProfile& profile) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos,
                       profile.reliability == QosProfile::Reliability::kReliable
                           ? DDS_RELIABILITY_RELIABLE
                           : DDS_RELIABILITY_BEST_EFFORT,
                       ToDuration(profile.max_blocking_s));
  dds_qset_durability(qos, profile.durability == QosProfile::Durability::kTransientLocal
                               ? DDS_DURABILITY_TRANSIENT_LOCAL
                               : DDS_DURABILITY_VOLATILE);
  const bool keep_all = profile.history == QosProfile::History::kKeepAll;
  const dds_history_kind_t history = keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST;
  const int32_t depth = keep_all ? 0 : profile.depth;
  dds_qset_history(qos, history, depth);
  const int32_t max_samples = profile.max_samples > 0 ? profile.max_samples : DDS_LENGTH_UNLIMITED;
  dds_qset_resource_limits(qos, max_samples, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  // What a transient-local writer keeps for late joiners is the durability service's history,
  // which Cyclone defaults to keep-last 1: a keep-all or deeper writer would replay only the
  // last sample of each instance. Keep what the writer's own history keeps (as Fast DDS does).
  dds_qset_durability_service(qos, 0, history, depth, max_samples, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
  if (profile.deadline_s) dds_qset_deadline(qos, ToDuration(*profile.deadline_s));
  if (profile.lifespan_s) dds_qset_lifespan(qos, ToDuration(*profile.lifespan_s));
  dds_qset_liveliness(
      qos,
      profile.liveliness == QosProfile::Liveliness::kManualByTopic ? DDS_LIVELINESS_MANUAL_BY_TOPIC
                                                                   : DDS_LIVELINESS_AUTOMATIC,
      profile.liveliness_lease_s ? ToDuration(*profile.liveliness_lease_s) : DDS_INFINITY);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

// The standard DDS Security plugins Cyclone ships as libdds_security_{auth,ac,crypto}.
void AddSecurityProperties(const SecurityFiles& files, dds_qos_t* qos) {
  const std::string dir = SAVIOUR_CYCLONEDDS_SECURITY_DIR;
  auto library = [&](const char* plugin, const char* file, const char* init, const char* fini) {
    const std::string prefix = std::string("dds.sec.") + plugin + ".library.";
    const std::string path = dir.empty() ? file : dir + "/lib" + file + ".so";
    dds_qset_prop(qos, (prefix + "path").c_str(), path.c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), init);
    dds_qset_prop(qos, (prefix + "finalize").c_str(), fini);
  };
  auto file = [&](const char* name, const std::string& path) {
    dds_qset_prop(qos, name, ("file:" + path).c_str());
  };
  library("auth", "dds_security_auth", "init_authentication", "finalize_authentication");
  library("crypto", "dds_security_crypto", "init_crypto", "finalize_crypto");
  library("access", "dds_security_ac", "init_access_control", "finalize_access_control");
  file("dds.sec.auth.identity_ca", files.identity_ca);
  file("dds.sec.auth.identity_certificate", files.certificate);
  file("dds.sec.auth.private_key", files.private_key);
  file("dds.sec.access.permissions_ca", files.permissions_ca);
  file("dds.sec.access.governance", files.governance);
  file("dds.sec.access.permissions", files.permissions);
}

void CopyGuid(const dds_guid_t& guid, std::array<uint8_t, 16>* out) {
  std::memcpy(out->data(), guid.v, 16);
}

class CycloneParticipant;

class CycloneWriter : public Writer {
 public:
  CycloneWriter(const cyclone::Sertype* sertype, std::string topic, EventCallback on_event)
      : sertype_(sertype), topic_(std::move(topic)), on_event_(std::move(on_event)) {}
  ~CycloneWriter() override {
    if (writer_ > 0) dds_delete(writer_);
  }

  Status Write(const void* sample) override {
    cyclone::Serdata* d = cyclone::SerdataFromSample(sertype_, sample);
    if (d == nullptr) return Status::Error("cannot serialise a sample for " + topic_);
    const dds_return_t rc = dds_writecdr(writer_, &d->c);  // takes the reference
    if (rc < 0) return Status::Error(Error("Cyclone refused to write on " + topic_, rc));
    return Status();
  }
  int MatchedReaders() const override { return matched_.load(); }

  static void OnMatched(dds_entity_t, const dds_publication_matched_status_t status, void* arg) {
    auto* self = static_cast<CycloneWriter*>(arg);
    self->matched_ = static_cast<int>(status.current_count);
    self->Emit({EndpointEvent::Kind::kMatched, static_cast<int>(status.current_count), ""});
  }
  static void OnIncompatible(dds_entity_t, const dds_offered_incompatible_qos_status_t status,
                             void* arg) {
    static_cast<CycloneWriter*>(arg)->Emit({EndpointEvent::Kind::kIncompatibleQos,
                                            static_cast<int>(status.total_count),
                                            PolicyName(status.last_policy_id)});
  }
  static void OnDeadline(dds_entity_t, const dds_offered_deadline_missed_status_t status,
                         void* arg) {
    static_cast<CycloneWriter*>(arg)->Emit(
        {EndpointEvent::Kind::kDeadlineMissed, static_cast<int>(status.total_count), ""});
  }

  dds_entity_t writer_ = 0;

 private:
  void Emit(const EndpointEvent& e) {
    if (on_event_) on_event_(e);
  }
  const cyclone::Sertype* sertype_;
  std::string topic_;
  EventCallback on_event_;
  std::atomic<int> matched_{0};
};

class CycloneReader : public Reader {
 public:
  CycloneReader(const TypeSupport& type, std::function<void()> on_data, EventCallback on_event)
      : type_(type), on_data_(std::move(on_data)), on_event_(std::move(on_event)) {}
  ~CycloneReader() override {
    if (reader_ > 0) dds_delete(reader_);
  }

  bool TakeNext(void* sample, SampleInfo* info) override {
    while (true) {
      ddsi_serdata* serdata = nullptr;
      dds_sample_info_t si;
      if (dds_takecdr(reader_, &serdata, 1, &si, DDS_ANY_STATE) != 1) return false;
      auto* d = reinterpret_cast<cyclone::Serdata*>(serdata);
      const bool ok = si.valid_data && type_.deserialize(d->bytes.data(), d->size, sample);
      if (ok) {
        info->source_timestamp_ns = si.source_timestamp;
        info->writer_guid.fill(0);
        std::memcpy(info->writer_guid.data() + 8, &si.publication_handle, 8);
        std::memcpy(info->instance.data(), d->keyhash.value, 16);
        info->sequence_number = 0;  // Cyclone does not expose it
      }
      ddsi_serdata_unref(serdata);
      if (ok) return true;
    }
  }
  int MatchedWriters() const override { return matched_.load(); }

  static void OnData(dds_entity_t, void* arg) { static_cast<CycloneReader*>(arg)->on_data_(); }
  static void OnMatched(dds_entity_t, const dds_subscription_matched_status_t status, void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    self->matched_ = static_cast<int>(status.current_count);
    self->Emit({EndpointEvent::Kind::kMatched, static_cast<int>(status.current_count), ""});
  }
  static void OnIncompatible(dds_entity_t, const dds_requested_incompatible_qos_status_t status,
                             void* arg) {
    static_cast<CycloneReader*>(arg)->Emit({EndpointEvent::Kind::kIncompatibleQos,
                                            static_cast<int>(status.total_count),
                                            PolicyName(status.last_policy_id)});
  }
  static void OnDeadline(dds_entity_t, const dds_requested_deadline_missed_status_t status,
                         void* arg) {
    static_cast<CycloneReader*>(arg)->Emit(
        {EndpointEvent::Kind::kDeadlineMissed, static_cast<int>(status.total_count), ""});
  }
  static void OnLiveliness(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
    static_cast<CycloneReader*>(arg)->Emit(
        {EndpointEvent::Kind::kLivelinessChanged, static_cast<int>(status.alive_count), ""});
  }
  static void OnLost(dds_entity_t, const dds_sample_lost_status_t status, void* arg) {
    static_cast<CycloneReader*>(arg)->Emit(
        {EndpointEvent::Kind::kSampleLost, static_cast<int>(status.total_count), ""});
  }

  dds_entity_t reader_ = 0;

 private:
  void Emit(const EndpointEvent& e) {
    if (on_event_) on_event_(e);
  }
  const TypeSupport& type_;
  std::function<void()> on_data_;
  EventCallback on_event_;
  std::atomic<int> matched_{0};
};

class CycloneParticipant : public Participant {
 public:
  CycloneParticipant(int domain_id, std::function<void(const DiscoveredEndpoint&)> on_discovery)
      : domain_id_(domain_id), on_discovery_(std::move(on_discovery)) {}
  ~CycloneParticipant() override {
    if (participant_ > 0) dds_delete(participant_);  // deletes every contained entity
    if (domain_acquired_) ProcessDomains().Release(domain_id_);
  }

  Status Init(const ParticipantOptions& options) {
    if (Status s = ProcessDomains().Acquire(options.domain_id); !s.ok()) return s;
    domain_acquired_ = true;
    dds_qos_t* qos = dds_create_qos();
    dds_qset_entity_name(qos, options.name.empty() ? "saviour" : options.name.c_str());
    if (options.security) AddSecurityProperties(*options.security, qos);
    participant_ =
        dds_create_participant(static_cast<dds_domainid_t>(options.domain_id), qos, nullptr);
    dds_delete_qos(qos);
    if (participant_ < 0) {
      return Status::Error(Error("Cyclone DDS could not create a participant in domain " +
                                     std::to_string(options.domain_id) +
                                     (options.security ? " with DDS Security" : ""),
                                 participant_));
    }
    if (on_discovery_) {
      for (dds_entity_t builtin :
           {DDS_BUILTIN_TOPIC_DCPSPUBLICATION, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION}) {
        dds_listener_t* listener = dds_create_listener(this);
        dds_lset_data_available(listener, builtin == DDS_BUILTIN_TOPIC_DCPSPUBLICATION
                                              ? &OnPublicationDiscovered
                                              : &OnSubscriptionDiscovered);
        const dds_entity_t reader = dds_create_reader(participant_, builtin, nullptr, listener);
        dds_delete_listener(listener);
        if (reader < 0) return Status::Error(Error("Cyclone builtin-topic reader", reader));
      }
    }
    return Status();
  }

  Result<std::unique_ptr<Writer>> CreateWriter(const std::string& topic, const TypeSupport& type,
                                               const QosProfile& profile,
                                               EventCallback on_event) override {
    const cyclone::Sertype* sertype = nullptr;
    dds_entity_t dds_topic = 0;
    if (Status s = AcquireTopic(topic, type, &dds_topic, &sertype); !s.ok()) return s;
    auto writer = std::make_unique<CycloneWriter>(sertype, topic, std::move(on_event));
    dds_listener_t* listener = dds_create_listener(writer.get());
    dds_lset_publication_matched(listener, &CycloneWriter::OnMatched);
    dds_lset_offered_incompatible_qos(listener, &CycloneWriter::OnIncompatible);
    dds_lset_offered_deadline_missed(listener, &CycloneWriter::OnDeadline);
    dds_qos_t* qos = MakeQos(profile);
    writer->writer_ = dds_create_writer(participant_, dds_topic, qos, listener);
    dds_delete_qos(qos);
    dds_delete_listener(listener);
    if (writer->writer_ < 0) {
      const dds_return_t rc = writer->writer_;
      writer->writer_ = 0;
      return Status::Error(Error(
          "Cyclone could not create a writer on " + topic + " with profile '" + profile.name + "'",
          rc));
    }
    return std::unique_ptr<Writer>(std::move(writer));
  }

  Result<std::unique_ptr<Reader>> CreateReader(const std::string& topic, const TypeSupport& type,
                                               const QosProfile& profile,
                                               std::function<void()> on_data,
                                               EventCallback on_event) override {
    const cyclone::Sertype* sertype = nullptr;
    dds_entity_t dds_topic = 0;
    if (Status s = AcquireTopic(topic, type, &dds_topic, &sertype); !s.ok()) return s;
    auto reader = std::make_unique<CycloneReader>(type, std::move(on_data), std::move(on_event));
    dds_listener_t* listener = dds_create_listener(reader.get());
    dds_lset_data_available(listener, &CycloneReader::OnData);
    dds_lset_subscription_matched(listener, &CycloneReader::OnMatched);
    dds_lset_requested_incompatible_qos(listener, &CycloneReader::OnIncompatible);
    dds_lset_requested_deadline_missed(listener, &CycloneReader::OnDeadline);
    dds_lset_liveliness_changed(listener, &CycloneReader::OnLiveliness);
    dds_lset_sample_lost(listener, &CycloneReader::OnLost);
    dds_qos_t* qos = MakeQos(profile);
    reader->reader_ = dds_create_reader(participant_, dds_topic, qos, listener);
    dds_delete_qos(qos);
    dds_delete_listener(listener);
    if (reader->reader_ < 0) {
      const dds_return_t rc = reader->reader_;
      reader->reader_ = 0;
      return Status::Error(Error(
          "Cyclone could not create a reader on " + topic + " with profile '" + profile.name + "'",
          rc));
    }
    return std::unique_ptr<Reader>(std::move(reader));
  }

  int domain_id() const override { return domain_id_; }

 private:
  struct TopicEntry {
    dds_entity_t topic;
    const cyclone::Sertype* sertype;
    const TypeSupport* type;
  };

  // One Cyclone topic per name and participant, kept until the participant goes (Cyclone
  // deletes it with the participant).
  Status AcquireTopic(const std::string& name, const TypeSupport& type, dds_entity_t* topic,
                      const cyclone::Sertype** sertype) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.type->dds_name != type.dds_name) {
        return Status::Error("topic " + name + " already has type " + it->second.type->dds_name +
                             ", not " + type.dds_name);
      }
      if (it->second.type != &type) {
        return Status::Error("topic " + name + " is already used with another support for " +
                             type.dds_name + " in this participant (use a separate node)");
      }
      *topic = it->second.topic;
      *sertype = it->second.sertype;
      return Status();
    }
    ddsi_sertype* st = &cyclone::NewSertype(type)->c;
    const dds_entity_t t =
        dds_create_topic_sertype(participant_, name.c_str(), &st, nullptr, nullptr, nullptr);
    if (t < 0) {
      return Status::Error(
          Error("Cyclone could not create topic " + name + " of type " + type.dds_name, t));
    }
    // Cyclone may hand back an equal sertype it already had.
    topics_[name] = {t, reinterpret_cast<const cyclone::Sertype*>(st), &type};
    *topic = t;
    *sertype = topics_[name].sertype;
    return Status();
  }

  static void OnPublicationDiscovered(dds_entity_t reader, void* arg) {
    static_cast<CycloneParticipant*>(arg)->Discovered(reader, DiscoveredEndpoint::Kind::kWriter);
  }
  static void OnSubscriptionDiscovered(dds_entity_t reader, void* arg) {
    static_cast<CycloneParticipant*>(arg)->Discovered(reader, DiscoveredEndpoint::Kind::kReader);
  }
  void Discovered(dds_entity_t reader, DiscoveredEndpoint::Kind kind) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    while (true) {
      const int n = dds_take(reader, samples, infos, 16, 16);
      if (n <= 0) break;
      for (int i = 0; i < n; ++i) {
        const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
        DiscoveredEndpoint e{};
        e.kind = kind;
        e.alive = infos[i].instance_state == DDS_ALIVE_INSTANCE_STATE;
        CopyGuid(ep->key, &e.guid);
        if (infos[i].valid_data) {
          e.topic_name = ep->topic_name ? ep->topic_name : "";
          e.type_name = ep->type_name ? ep->type_name : "";
          dds_reliability_kind_t reliability;
          dds_duration_t blocking;
          e.reliable = dds_qget_reliability(ep->qos, &reliability, &blocking) &&
                       reliability == DDS_RELIABILITY_RELIABLE;
          dds_durability_kind_t durability;
          e.transient_local =
              dds_qget_durability(ep->qos, &durability) && durability != DDS_DURABILITY_VOLATILE;
        }
        on_discovery_(e);
      }
      dds_return_loan(reader, samples, n);
    }
  }

  int domain_id_;
  bool domain_acquired_ = false;
  std::function<void(const DiscoveredEndpoint&)> on_discovery_;
  dds_entity_t participant_ = 0;
  std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;
};

class CycloneDds : public Backend {
 public:
  std::string name() const override { return "cyclonedds"; }
  Result<std::unique_ptr<Participant>> CreateParticipant(
      const ParticipantOptions& options) override {
    auto participant =
        std::make_unique<CycloneParticipant>(options.domain_id, options.on_discovery);
    if (Status s = participant->Init(options); !s.ok()) return s;
    return std::unique_ptr<Participant>(std::move(participant));
  }
};

}  // namespace

Backend& CycloneDdsBackend() {
  static CycloneDds backend;
  return backend;
}

}  // namespace saviour::dds
