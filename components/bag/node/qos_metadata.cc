#include "qos_metadata.h"

#include <cstdlib>
#include <utility>
#include <vector>

namespace saviour::bag {
namespace {

using dds::QosProfile;

// The mission's topic names (docs/TOPICS.md) and their profiles, by the name's last part(s).
const std::vector<std::pair<std::string, std::string>>& TopicProfiles() {
  static const std::vector<std::pair<std::string, std::string>> kTable = {
      {"/clock", "clock"},
      {"/scan", "sensor_data"},
      {"/odom", "sensor_data"},
      {"/camera/image", "sensor_data"},
      {"/camera/image/compressed", "sensor_data"},
      {"/battery", "sensor_data"},
      {"/navigation/markers", "sensor_data"},
      {"/cmd_vel", "teleop"},
      {"/teleop", "teleop"},
      {"/signal_matrix", "state"},
      {"/ground_truth", "state"},
      {"/pose", "state"},
      {"/map_segments", "segments"},
      {"/segment_map", "state"},
      {"/trajectory", "state"},
      {"/victims", "events"},
      {"/status", "status"},
      {"/repellers", "state"},
      {"/links", "state"},
      {"/routes", "state"},
      {"/command", "command"},
      {"/frames", "radio"},
      {"/map", "state"},
      {"/markers", "state"},
  };
  return kTable;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", s);
  return text;
}

}  // namespace

QosProfile InferProfile(const std::string& ros_topic, bool reliable, bool transient_local,
                        const dds::QosProfileSet& profiles) {
  const auto rel =
      reliable ? QosProfile::Reliability::kReliable : QosProfile::Reliability::kBestEffort;
  const auto dur =
      transient_local ? QosProfile::Durability::kTransientLocal : QosProfile::Durability::kVolatile;
  auto agrees = [&](const QosProfile& p) { return p.reliability == rel && p.durability == dur; };
  // The longest matching suffix wins (/camera/image/compressed over /compressed).
  std::string best_suffix, best_name;
  for (const auto& [suffix, name] : TopicProfiles()) {
    if (EndsWith(ros_topic, suffix) && suffix.size() > best_suffix.size()) {
      best_suffix = suffix;
      best_name = name;
    }
  }
  if (!best_name.empty()) {
    auto named = profiles.Get(best_name);
    if (named.ok() && agrees(named.value())) return named.value();
  }
  for (const char* name : {"default", "sensor_data", "state", "command", "radio"}) {
    auto p = profiles.Get(name);
    if (p.ok() && agrees(p.value())) return p.value();
  }
  for (const auto& [name, p] : profiles.profiles()) {
    if (agrees(p)) return p;
  }
  QosProfile p;
  p.name = "discovered";
  p.reliability = rel;
  p.durability = dur;
  p.depth = transient_local ? 1 : 10;
  return p;
}

void PutQos(const QosProfile& qos, std::map<std::string, std::string>* m) {
  (*m)["qos_profile"] = qos.name;
  (*m)["qos.reliability"] =
      qos.reliability == QosProfile::Reliability::kReliable ? "reliable" : "best_effort";
  (*m)["qos.durability"] =
      qos.durability == QosProfile::Durability::kTransientLocal ? "transient_local" : "volatile";
  (*m)["qos.history"] = qos.history == QosProfile::History::kKeepAll ? "keep_all" : "keep_last";
  (*m)["qos.depth"] = std::to_string(qos.depth);
  if (qos.deadline_s) (*m)["qos.deadline_s"] = Seconds(*qos.deadline_s);
  if (qos.lifespan_s) (*m)["qos.lifespan_s"] = Seconds(*qos.lifespan_s);
  if (qos.liveliness_lease_s) (*m)["qos.liveliness_lease_s"] = Seconds(*qos.liveliness_lease_s);
  (*m)["qos.liveliness"] =
      qos.liveliness == QosProfile::Liveliness::kManualByTopic ? "manual_by_topic" : "automatic";
  if (qos.heartbeat_period_s) (*m)["qos.heartbeat_period_s"] = Seconds(*qos.heartbeat_period_s);
  (*m)["qos.max_blocking_s"] = Seconds(qos.max_blocking_s);
  if (qos.max_samples >= 0) (*m)["qos.max_samples"] = std::to_string(qos.max_samples);
}

QosProfile QosFromMetadata(const std::map<std::string, std::string>& m) {
  QosProfile qos;
  auto get = [&](const std::string& key) -> const std::string* {
    auto it = m.find(key);
    return it == m.end() ? nullptr : &it->second;
  };
  auto seconds = [&](const std::string& key) -> std::optional<double> {
    const std::string* v = get(key);
    if (v == nullptr) return std::nullopt;
    char* end = nullptr;
    const double d = std::strtod(v->c_str(), &end);
    if (end == v->c_str() || !(d >= 0)) return std::nullopt;
    return d;
  };
  qos.name = get("qos_profile") ? *get("qos_profile") : "recorded";
  if (const auto* v = get("qos.reliability")) {
    qos.reliability = *v == "best_effort" ? QosProfile::Reliability::kBestEffort
                                          : QosProfile::Reliability::kReliable;
  }
  if (const auto* v = get("qos.durability")) {
    qos.durability = *v == "transient_local" ? QosProfile::Durability::kTransientLocal
                                             : QosProfile::Durability::kVolatile;
  }
  if (const auto* v = get("qos.history")) {
    qos.history = *v == "keep_all" ? QosProfile::History::kKeepAll : QosProfile::History::kKeepLast;
  }
  if (const auto* v = get("qos.depth")) {
    const long depth = std::strtol(v->c_str(), nullptr, 10);
    if (depth > 0 && depth < 1000000) qos.depth = static_cast<int>(depth);
  }
  qos.deadline_s = seconds("qos.deadline_s");
  qos.lifespan_s = seconds("qos.lifespan_s");
  qos.liveliness_lease_s = seconds("qos.liveliness_lease_s");
  if (const auto* v = get("qos.liveliness"); v && *v == "manual_by_topic") {
    qos.liveliness = QosProfile::Liveliness::kManualByTopic;
  }
  qos.heartbeat_period_s = seconds("qos.heartbeat_period_s");
  if (auto b = seconds("qos.max_blocking_s")) qos.max_blocking_s = *b;
  if (const auto* v = get("qos.max_samples")) qos.max_samples = std::atoi(v->c_str());
  return qos;
}

}  // namespace saviour::bag
