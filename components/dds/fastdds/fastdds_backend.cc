#include "fastdds_backend.h"

#include <fastrtps/utils/md5.h>

#include <cmath>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <map>
#include <mutex>

namespace saviour::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

// Adapts a TypeSupport to Fast DDS's TopicDataType. Serialisation writes straight into Fast
// DDS's payload buffer, exactly like fastddsgen's generated PubSubType.
class TypeAdapter : public fdds::TopicDataType {
 public:
  explicit TypeAdapter(const TypeSupport& type) : type_(type) {
    setName(type.dds_name.c_str());
    m_typeSize = static_cast<uint32_t>(type.typical_max_size);
    m_isGetKeyDefined = type.is_keyed;
  }

  bool serialize(void* data, SerializedPayload_t* payload) override {
    size_t written = type_.serialize(data, payload->data, payload->max_size);
    if (written == 0) return false;
    payload->length = static_cast<uint32_t>(written);
    payload->encapsulation = CDR_LE;
    return true;
  }

  bool deserialize(SerializedPayload_t* payload, void* data) override {
    return type_.deserialize(payload->data, payload->length, data);
  }

  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [this, data]() { return static_cast<uint32_t>(type_.serialized_size(data)); };
  }

  void* createData() override { return type_.create(); }
  void deleteData(void* data) override { type_.destroy(data); }

  // RTPS key hash: the big-endian key, zero-padded to 16 bytes, or its MD5 when the key's
  // maximum size exceeds 16 bytes (DDSI-RTPS 2.3, 9.6.3.8).
  bool getKey(void* data, fdds::InstanceHandle_t* handle, bool force_md5) override {
    if (!type_.is_keyed || !type_.serialize_key) return false;
    std::vector<uint8_t> key(std::max<size_t>(type_.max_key_size, 16), 0);
    const size_t length = type_.serialize_key(data, key.data(), key.size());
    if (length == 0) return false;
    if (force_md5 || type_.max_key_size > 16) {
      ::MD5 md5;
      md5.init();
      md5.update(key.data(), static_cast<unsigned int>(length));
      md5.finalize();
      std::memcpy(handle->value, md5.digest, 16);
    } else {
      std::memcpy(handle->value, key.data(), 16);
    }
    return true;
  }

 private:
  const TypeSupport& type_;
};

eprosima::fastrtps::Duration_t ToDuration(double seconds) {
  double whole = std::floor(seconds);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(whole),
                                        static_cast<uint32_t>((seconds - whole) * 1e9));
}

std::string PolicyName(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case fdds::DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case fdds::DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case fdds::LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case fdds::OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case fdds::LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    case fdds::DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case fdds::DATAREPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    default:
      return "POLICY_" + std::to_string(id);
  }
}

constexpr int32_t kMaxInstances = 4096;

template <class Qos>
void ApplyCommon(const QosProfile& profile, Qos* qos) {
  qos->reliability().kind = profile.reliability == QosProfile::Reliability::kReliable
                                ? fdds::RELIABLE_RELIABILITY_QOS
                                : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos->reliability().max_blocking_time = ToDuration(profile.max_blocking_s);
  qos->durability().kind = profile.durability == QosProfile::Durability::kTransientLocal
                               ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS
                               : fdds::VOLATILE_DURABILITY_QOS;
  if (profile.history == QosProfile::History::kKeepAll) {
    qos->history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  } else {
    qos->history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos->history().depth = profile.depth;
  }
  // Fast DDS defaults to 10 instances and 5000 samples: far too few for a fleet's keyed
  // topics. Unlimited, except keep_all, which is bounded by the profile's max_samples.
  // LENGTH_UNLIMITED instances makes Fast DDS 2.9 refuse every keyed write; a large bound
  // behaves as unlimited for any fleet Saviour runs.
  qos->resource_limits().max_instances = kMaxInstances;
  qos->resource_limits().max_samples_per_instance = fdds::LENGTH_UNLIMITED;
  qos->resource_limits().max_samples =
      profile.max_samples > 0 ? profile.max_samples : fdds::LENGTH_UNLIMITED;
  if (profile.deadline_s) qos->deadline().period = ToDuration(*profile.deadline_s);
  if (profile.liveliness_lease_s) {
    qos->liveliness().lease_duration = ToDuration(*profile.liveliness_lease_s);
    qos->liveliness().announcement_period = ToDuration(*profile.liveliness_lease_s / 3);
  }
  qos->liveliness().kind = profile.liveliness == QosProfile::Liveliness::kManualByTopic
                               ? fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS
                               : fdds::AUTOMATIC_LIVELINESS_QOS;
  if (profile.lifespan_s) qos->lifespan().duration = ToDuration(*profile.lifespan_s);
}

// XCDR1 only: what Cyclone DDS and ROS 2 peers expect for @final types.
void ApplyRepresentation(fdds::DataRepresentationQosPolicy* representation) {
  representation->m_value.clear();
  representation->m_value.push_back(fdds::XCDR_DATA_REPRESENTATION);
}

// The standard DDS Security plugins built into Fast DDS (Debian builds it with security).
void AddSecurityProperties(const SecurityFiles& files, fdds::DomainParticipantQos* qos) {
  auto& properties = qos->properties().properties();
  auto set = [&](const std::string& name, const std::string& value) {
    properties.emplace_back(name, value);
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set(auth + "identity_ca", "file://" + files.identity_ca);
  set(auth + "identity_certificate", "file://" + files.certificate);
  set(auth + "private_key", "file://" + files.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set(access + "permissions_ca", "file://" + files.permissions_ca);
  set(access + "governance", "file://" + files.governance);
  set(access + "permissions", "file://" + files.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

class FastDdsParticipant;

// A Topic is shared by every endpoint of one participant on the same name.
struct TopicEntry {
  fdds::Topic* topic = nullptr;
  int users = 0;
};

class FastDdsWriter : public Writer, public fdds::DataWriterListener {
 public:
  FastDdsWriter(FastDdsParticipant* owner, std::string topic, EventCallback on_event)
      : owner_(owner), topic_(std::move(topic)), on_event_(std::move(on_event)) {}
  ~FastDdsWriter() override;

  Status Write(const void* sample) override {
    if (!writer_->write(const_cast<void*>(sample))) {
      return Status::Error("Fast DDS refused to write on " + topic_);
    }
    return Status();
  }
  int MatchedReaders() const override { return matched_.load(); }

  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    matched_ = status.current_count;
    Emit({EndpointEvent::Kind::kMatched, status.current_count, ""});
  }
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& status) override {
    Emit({EndpointEvent::Kind::kIncompatibleQos, static_cast<int>(status.total_count),
          PolicyName(status.last_policy_id)});
  }
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus& status) override {
    Emit({EndpointEvent::Kind::kDeadlineMissed, static_cast<int>(status.total_count), ""});
  }

  fdds::DataWriter* writer_ = nullptr;

 private:
  void Emit(const EndpointEvent& event) {
    if (on_event_) on_event_(event);
  }
  FastDdsParticipant* owner_;
  std::string topic_;
  EventCallback on_event_;
  std::atomic<int> matched_{0};
};

class FastDdsReader : public Reader, public fdds::DataReaderListener {
 public:
  FastDdsReader(FastDdsParticipant* owner, std::string topic, std::function<void()> on_data,
                EventCallback on_event)
      : owner_(owner),
        topic_(std::move(topic)),
        on_data_(std::move(on_data)),
        on_event_(std::move(on_event)) {}
  ~FastDdsReader() override;

  bool TakeNext(void* sample, SampleInfo* info) override {
    fdds::SampleInfo fast_info;
    while (reader_->take_next_sample(sample, &fast_info) == ReturnCode_t::RETCODE_OK) {
      if (!fast_info.valid_data) continue;  // disposal or unregistration notices
      info->source_timestamp_ns =
          static_cast<int64_t>(fast_info.source_timestamp.seconds()) * 1000000000LL +
          fast_info.source_timestamp.nanosec();
      std::memcpy(info->writer_guid.data(),
                  fast_info.sample_identity.writer_guid().guidPrefix.value, 12);
      std::memcpy(info->writer_guid.data() + 12,
                  fast_info.sample_identity.writer_guid().entityId.value, 4);
      std::memcpy(info->instance.data(), fast_info.instance_handle.value, 16);
      info->sequence_number = fast_info.sample_identity.sequence_number().to64long();
      return true;
    }
    return false;
  }
  int MatchedWriters() const override { return matched_.load(); }

  void on_data_available(fdds::DataReader*) override { on_data_(); }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_ = status.current_count;
    Emit({EndpointEvent::Kind::kMatched, status.current_count, ""});
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& status) override {
    Emit({EndpointEvent::Kind::kIncompatibleQos, static_cast<int>(status.total_count),
          PolicyName(status.last_policy_id)});
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& status) override {
    Emit({EndpointEvent::Kind::kDeadlineMissed, static_cast<int>(status.total_count), ""});
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    Emit({EndpointEvent::Kind::kLivelinessChanged, status.alive_count, ""});
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) override {
    Emit({EndpointEvent::Kind::kSampleLost, static_cast<int>(status.total_count), ""});
  }

  fdds::DataReader* reader_ = nullptr;

 private:
  void Emit(const EndpointEvent& event) {
    if (on_event_) on_event_(event);
  }
  FastDdsParticipant* owner_;
  std::string topic_;
  std::function<void()> on_data_;
  EventCallback on_event_;
  std::atomic<int> matched_{0};
};

class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(std::function<void(const DiscoveredEndpoint&)> callback)
      : callback_(std::move(callback)) {}

  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    DiscoveredEndpoint e{};
    e.kind = DiscoveredEndpoint::Kind::kWriter;
    e.alive = info.status != Status::REMOVED_WRITER;
    e.topic_name = info.info.topicName().to_string();
    e.type_name = info.info.typeName().to_string();
    CopyGuid(info.info.guid(), &e.guid);
    e.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
    e.transient_local = info.info.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
    callback_(e);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
    DiscoveredEndpoint e{};
    e.kind = DiscoveredEndpoint::Kind::kReader;
    e.alive = info.status != Status::REMOVED_READER;
    e.topic_name = info.info.topicName().to_string();
    e.type_name = info.info.typeName().to_string();
    CopyGuid(info.info.guid(), &e.guid);
    e.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
    e.transient_local = info.info.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
    callback_(e);
  }

 private:
  static void CopyGuid(const eprosima::fastrtps::rtps::GUID_t& guid, std::array<uint8_t, 16>* out) {
    std::memcpy(out->data(), guid.guidPrefix.value, 12);
    std::memcpy(out->data() + 12, guid.entityId.value, 4);
  }
  std::function<void(const DiscoveredEndpoint&)> callback_;
};

class FastDdsParticipant : public Participant {
 public:
  FastDdsParticipant(int domain_id, std::unique_ptr<DiscoveryListener> listener)
      : domain_id_(domain_id), listener_(std::move(listener)) {}

  ~FastDdsParticipant() override {
    if (participant_ == nullptr) return;
    participant_->set_listener(nullptr);
    if (publisher_) participant_->delete_publisher(publisher_);
    if (subscriber_) participant_->delete_subscriber(subscriber_);
    for (auto& [name, entry] : topics_) participant_->delete_topic(entry.topic);
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  Status Init(const ParticipantOptions& options) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    // Starts from the default profile, so FASTRTPS_DEFAULT_PROFILES_FILE (transports,
    // discovery servers, static peers) applies to every Saviour process. The factory reads
    // that file lazily, inside create_participant: without loading it first, the first
    // participant of a process got the built-in defaults (simple discovery).
    factory->load_profiles();
    factory->get_default_participant_qos(qos);
    qos.name(options.name.empty() ? "saviour" : options.name);
    if (options.security) AddSecurityProperties(*options.security, &qos);
    participant_ =
        factory->create_participant(options.domain_id, qos, listener_.get(),
                                    fdds::StatusMask::none());  // discovery callbacks only
    if (participant_ == nullptr) {
      return Status::Error("Fast DDS could not create a participant in domain " +
                           std::to_string(options.domain_id) +
                           (options.security ? " with DDS Security"
                                             : " (domain ids must be 0..232; see the log above)"));
    }
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      return Status::Error("Fast DDS could not create a publisher/subscriber");
    }
    return Status();
  }

  Result<std::unique_ptr<Writer>> CreateWriter(const std::string& topic, const TypeSupport& type,
                                               const QosProfile& profile,
                                               EventCallback on_event) override {
    fdds::Topic* fast_topic = nullptr;
    if (Status s = AcquireTopic(topic, type, &fast_topic); !s.ok()) return s;
    fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
    ApplyCommon(profile, &qos);
    ApplyRepresentation(&qos.representation());
    if (profile.heartbeat_period_s) {
      qos.reliable_writer_qos().times.heartbeatPeriod = ToDuration(*profile.heartbeat_period_s);
    }
    // Fast DDS only preallocates up to the type's typical size; grow beyond it as needed.
    qos.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    auto writer = std::make_unique<FastDdsWriter>(this, topic, std::move(on_event));
    writer->writer_ =
        publisher_->create_datawriter(fast_topic, qos, writer.get(), fdds::StatusMask::all());
    if (writer->writer_ == nullptr) {
      ReleaseTopic(topic);
      return Status::Error("Fast DDS could not create a writer on " + topic + " with profile '" +
                           profile.name + "'");
    }
    return std::unique_ptr<Writer>(std::move(writer));
  }

  Result<std::unique_ptr<Reader>> CreateReader(const std::string& topic, const TypeSupport& type,
                                               const QosProfile& profile,
                                               std::function<void()> on_data,
                                               EventCallback on_event) override {
    fdds::Topic* fast_topic = nullptr;
    if (Status s = AcquireTopic(topic, type, &fast_topic); !s.ok()) return s;
    fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
    ApplyCommon(profile, &qos);
    ApplyRepresentation(&qos.type_consistency().representation);
    qos.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
    auto reader =
        std::make_unique<FastDdsReader>(this, topic, std::move(on_data), std::move(on_event));
    reader->reader_ =
        subscriber_->create_datareader(fast_topic, qos, reader.get(), fdds::StatusMask::all());
    if (reader->reader_ == nullptr) {
      ReleaseTopic(topic);
      return Status::Error("Fast DDS could not create a reader on " + topic + " with profile '" +
                           profile.name + "'");
    }
    return std::unique_ptr<Reader>(std::move(reader));
  }

  int domain_id() const override { return domain_id_; }

  void DeleteWriter(fdds::DataWriter* writer, const std::string& topic) {
    writer->set_listener(nullptr);
    publisher_->delete_datawriter(writer);
    ReleaseTopic(topic);
  }
  void DeleteReader(fdds::DataReader* reader, const std::string& topic) {
    reader->set_listener(nullptr);
    subscriber_->delete_datareader(reader);
    ReleaseTopic(topic);
  }

 private:
  Status AcquireTopic(const std::string& name, const TypeSupport& type, fdds::Topic** out) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.topic->get_type_name() != type.dds_name) {
        return Status::Error("topic " + name + " already has type " +
                             it->second.topic->get_type_name() + ", not " + type.dds_name);
      }
      ++it->second.users;
      *out = it->second.topic;
      return Status();
    }
    if (participant_->find_type(type.dds_name).empty()) {
      fdds::TypeSupport support(new TypeAdapter(type));
      if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        return Status::Error("Fast DDS could not register type " + type.dds_name);
      }
    }
    fdds::Topic* topic = participant_->create_topic(name, type.dds_name, fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) return Status::Error("Fast DDS could not create topic " + name);
    topics_[name] = {topic, 1};
    *out = topic;
    return Status();
  }

  void ReleaseTopic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it == topics_.end() || --it->second.users > 0) return;
    participant_->delete_topic(it->second.topic);
    topics_.erase(it);
  }

  int domain_id_;
  std::unique_ptr<DiscoveryListener> listener_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;
};

FastDdsWriter::~FastDdsWriter() {
  if (writer_) owner_->DeleteWriter(writer_, topic_);
}
FastDdsReader::~FastDdsReader() {
  if (reader_) owner_->DeleteReader(reader_, topic_);
}

class FastDds : public Backend {
 public:
  std::string name() const override { return "fastdds"; }
  Result<std::unique_ptr<Participant>> CreateParticipant(
      const ParticipantOptions& options) override {
    std::unique_ptr<DiscoveryListener> listener;
    if (options.on_discovery) listener = std::make_unique<DiscoveryListener>(options.on_discovery);
    auto participant = std::make_unique<FastDdsParticipant>(options.domain_id, std::move(listener));
    if (Status s = participant->Init(options); !s.ok()) return s;
    return std::unique_ptr<Participant>(std::move(participant));
  }
};

}  // namespace

Backend& FastDdsBackend() {
  static FastDds backend;
  return backend;
}

}  // namespace saviour::dds
