// The seam between Saviour and a DDS implementation (cf. ROS 2's rmw, LevelDB's Env). A
// Backend creates participants; a participant creates writers and readers for a TypeSupport
// and a QosProfile. Component code never sees this interface: it uses Node (node.h).
//
// Thread-safety: all methods may be called from any thread. Listener callbacks run on the
// backend's own threads and must only hand work to an executor; they never block.
#ifndef SAVIOUR_DDS_BACKEND_H_
#define SAVIOUR_DDS_BACKEND_H_

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "saviour/dds/qos.h"
#include "saviour/dds/status.h"
#include "saviour/dds/type_support.h"

namespace saviour::dds {

struct SampleInfo {
  int64_t source_timestamp_ns = 0;  // writer's clock when written (Unix epoch)
  std::array<uint8_t, 16> writer_guid{};
  std::array<uint8_t, 16> instance{};  // key hash; zero for unkeyed types
  uint64_t sequence_number = 0;        // per writer, starting at 1
};

// Status events a reader or writer reports (delivered through the owning executor).
struct EndpointEvent {
  enum class Kind {
    kMatched,            // count = current matched remote endpoints
    kIncompatibleQos,    // policy = name of the last offending policy, count = total
    kDeadlineMissed,     // count = total
    kLivelinessChanged,  // count = alive writers
    kSampleLost,         // count = total (best-effort gaps seen by the reader)
  };
  Kind kind;
  int count = 0;
  std::string policy;
};

using EventCallback = std::function<void(const EndpointEvent&)>;

class Writer {
 public:
  virtual ~Writer() = default;
  // Publishes one sample of the writer's type.
  virtual Status Write(const void* sample) = 0;
  virtual int MatchedReaders() const = 0;
};

class Reader {
 public:
  virtual ~Reader() = default;
  // Takes the next unread valid sample into `sample` (of the reader's type). Returns false
  // when none is left. Malformed payloads are skipped and counted.
  virtual bool TakeNext(void* sample, SampleInfo* info) = 0;
  virtual int MatchedWriters() const = 0;
};

// A remote or local endpoint seen through discovery.
struct DiscoveredEndpoint {
  enum class Kind { kWriter, kReader };
  Kind kind;
  bool alive = true;       // false when it went away
  std::string topic_name;  // DDS name, e.g. "rt/robot1/scan"
  std::string type_name;   // DDS name, e.g. "sensor_msgs::msg::dds_::LaserScan_"
  std::array<uint8_t, 16> guid{};
  bool reliable = false;
  bool transient_local = false;
};

class Participant {
 public:
  virtual ~Participant() = default;
  // `on_data` is called (on a backend thread) whenever samples may be available.
  virtual Result<std::unique_ptr<Reader>> CreateReader(const std::string& topic,
                                                       const TypeSupport& type,
                                                       const QosProfile& qos,
                                                       std::function<void()> on_data,
                                                       EventCallback on_event) = 0;
  virtual Result<std::unique_ptr<Writer>> CreateWriter(const std::string& topic,
                                                       const TypeSupport& type,
                                                       const QosProfile& qos,
                                                       EventCallback on_event) = 0;
  virtual int domain_id() const = 0;
};

// The DDS Security files of one enclave (an identity of a keystore, docs/SECURITY.md), as
// absolute paths. With these a participant authenticates (PKI-DH), applies access control
// (signed governance and permissions) and encrypts (AES-GCM-GMAC) with the standard plugins.
struct SecurityFiles {
  std::string enclave;  // "/robot1/navigation", for messages
  std::string identity_ca, certificate, private_key;
  std::string permissions_ca, governance, permissions;
};

struct ParticipantOptions {
  int domain_id = 0;
  std::string name;
  // Unset: security off (the participant neither authenticates nor encrypts).
  std::optional<SecurityFiles> security;
  // Called for every endpoint discovered (and again when it disappears). Optional.
  std::function<void(const DiscoveredEndpoint&)> on_discovery;
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;  // "fastdds", "cyclonedds", "fake"
  virtual Result<std::unique_ptr<Participant>> CreateParticipant(
      const ParticipantOptions& options) = 0;
};

// The backend named `name` ("fastdds", "fake"; "" means $SAVIOUR_DDS, default "fastdds").
// Backends are process-wide singletons.
Result<Backend*> GetBackend(const std::string& name = "");

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_BACKEND_H_
