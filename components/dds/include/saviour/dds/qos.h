// Named QoS profiles, read from one vendor-neutral YAML file (launch_configs/qos.yaml) and
// mapped by each backend onto its vendor's policies (docs/QOS.md has the table).
// QosProfileSet is immutable after loading and safe to share between threads.
#ifndef SAVIOUR_DDS_QOS_H_
#define SAVIOUR_DDS_QOS_H_

#include <map>
#include <optional>
#include <string>

#include "saviour/dds/status.h"

namespace saviour::dds {

struct QosProfile {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal };
  enum class History { kKeepLast, kKeepAll };
  enum class Liveliness { kAutomatic, kManualByTopic };

  std::string name;
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  int depth = 10;                    // samples per instance kept (keep_last)
  std::optional<double> deadline_s;  // max period between samples of an instance
  std::optional<double> lifespan_s;  // samples older than this are dropped
  Liveliness liveliness = Liveliness::kAutomatic;
  std::optional<double> liveliness_lease_s;  // a writer not heard from for this long is dead
  // Reliable-protocol tuning for lossy links (vendor-mapped; see docs/QOS.md).
  std::optional<double> heartbeat_period_s;
  // How long a reliable writer's Publish may block while its history is full of unacknowledged
  // samples before it fails (DDS max_blocking_time).
  double max_blocking_s = 0.1;
  int max_samples = -1;  // resource limit for keep_all; -1 = unlimited
};

class QosProfileSet {
 public:
  // Parses profiles from YAML text; `source` names the file in error messages, which read
  // "FILE:LINE: profile 'P': key 'K': reason".
  static Result<QosProfileSet> Parse(const std::string& yaml_text, const std::string& source);
  static Result<QosProfileSet> LoadFile(const std::string& path);
  // The profiles shipped in launch_configs/qos.yaml, compiled in.
  static const QosProfileSet& BuiltIn();

  // The named profile, or an error listing the known names.
  Result<QosProfile> Get(const std::string& name) const;
  const std::map<std::string, QosProfile>& profiles() const { return profiles_; }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
  std::map<std::string, QosProfile> profiles_;
};

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_QOS_H_
