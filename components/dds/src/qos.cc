#include "saviour/dds/qos.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <set>
#include <sstream>

namespace saviour::dds {

// Defined in the generated builtin_qos.cc: the text of launch_configs/qos.yaml.
extern const char* const kBuiltInQosYaml;

namespace {

class ProfileParser {
 public:
  ProfileParser(const std::string& source, const std::string& profile)
      : source_(source), profile_(profile) {}

  std::string Where(const YAML::Node& node, const std::string& key) const {
    std::string where = source_;
    if (node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
    where += ": profile '" + profile_ + "'";
    if (!key.empty()) where += ": key '" + key + "'";
    return where;
  }

  Status Choice(const YAML::Node& node, const std::string& key,
                const std::vector<std::string>& choices, std::string* out) const {
    std::string value = node.IsScalar() ? node.Scalar() : "";
    for (const auto& c : choices) {
      if (value == c) {
        *out = value;
        return Status();
      }
    }
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : " | ") + c;
    return Status::Error(Where(node, key) + ": expected " + list + ", got '" + Dump(node) + "'");
  }

  Status Seconds(const YAML::Node& node, const std::string& key, std::optional<double>* out) const {
    double value = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !(value > 0) ||
        value > 1e6) {
      return Status::Error(Where(node, key) + ": expected a positive number of seconds, got '" +
                           Dump(node) + "'");
    }
    *out = value;
    return Status();
  }

  Status Count(const YAML::Node& node, const std::string& key, int* out) const {
    int value = 0;
    if (!node.IsScalar() || !YAML::convert<int>::decode(node, value) || value <= 0) {
      return Status::Error(Where(node, key) + ": expected a positive integer, got '" + Dump(node) +
                           "'");
    }
    *out = value;
    return Status();
  }

 private:
  static std::string Dump(const YAML::Node& node) {
    return node.IsScalar() ? node.Scalar() : YAML::Dump(node);
  }
  const std::string& source_;
  const std::string& profile_;
};

Result<QosProfile> ParseProfile(const std::string& source, const std::string& name,
                                const YAML::Node& node) {
  ProfileParser p(source, name);
  if (!node.IsMap()) return Status::Error(p.Where(node, "") + ": expected a mapping of keys");
  QosProfile profile;
  profile.name = name;
  bool depth_set = false;
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    const YAML::Node& value = entry.second;
    std::string choice;
    Status s;
    if (key == "reliability") {
      s = p.Choice(value, key, {"reliable", "best_effort"}, &choice);
      profile.reliability = choice == "reliable" ? QosProfile::Reliability::kReliable
                                                 : QosProfile::Reliability::kBestEffort;
    } else if (key == "durability") {
      s = p.Choice(value, key, {"volatile", "transient_local"}, &choice);
      profile.durability = choice == "transient_local" ? QosProfile::Durability::kTransientLocal
                                                       : QosProfile::Durability::kVolatile;
    } else if (key == "history") {
      s = p.Choice(value, key, {"keep_last", "keep_all"}, &choice);
      profile.history =
          choice == "keep_all" ? QosProfile::History::kKeepAll : QosProfile::History::kKeepLast;
    } else if (key == "depth") {
      s = p.Count(value, key, &profile.depth);
      depth_set = true;
    } else if (key == "deadline_s") {
      s = p.Seconds(value, key, &profile.deadline_s);
    } else if (key == "lifespan_s") {
      s = p.Seconds(value, key, &profile.lifespan_s);
    } else if (key == "liveliness_lease_s") {
      s = p.Seconds(value, key, &profile.liveliness_lease_s);
    } else if (key == "heartbeat_period_s") {
      s = p.Seconds(value, key, &profile.heartbeat_period_s);
    } else if (key == "max_blocking_s") {
      std::optional<double> seconds;
      s = p.Seconds(value, key, &seconds);
      if (seconds) profile.max_blocking_s = *seconds;
    } else if (key == "liveliness") {
      s = p.Choice(value, key, {"automatic", "manual_by_topic"}, &choice);
      profile.liveliness = choice == "manual_by_topic" ? QosProfile::Liveliness::kManualByTopic
                                                       : QosProfile::Liveliness::kAutomatic;
    } else if (key == "max_samples") {
      s = p.Count(value, key, &profile.max_samples);
    } else {
      s = Status::Error(p.Where(entry.first, key) +
                        ": unknown key (known: reliability, durability, history, depth, "
                        "deadline_s, lifespan_s, liveliness, liveliness_lease_s, "
                        "heartbeat_period_s, max_blocking_s, max_samples)");
    }
    if (!s.ok()) return s;
  }
  if (depth_set && profile.history == QosProfile::History::kKeepAll) {
    return Status::Error(p.Where(node["depth"], "depth") +
                         ": depth has no meaning with history keep_all; remove it");
  }
  return profile;
}

}  // namespace

Result<QosProfileSet> QosProfileSet::Parse(const std::string& yaml_text,
                                           const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ":" + std::to_string(e.mark.line + 1) +
                         ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap() || !root["profiles"] || !root["profiles"].IsMap()) {
    return Status::Error(source + ": expected a top-level 'profiles:' mapping");
  }
  QosProfileSet set;
  set.source_ = source;
  for (const auto& entry : root["profiles"]) {
    const std::string name = entry.first.Scalar();
    auto profile = ParseProfile(source, name, entry.second);
    if (!profile.ok()) return profile.status();
    set.profiles_[name] = std::move(profile).value();
  }
  return set;
}

Result<QosProfileSet> QosProfileSet::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open QoS profile file");
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

const QosProfileSet& QosProfileSet::BuiltIn() {
  static const QosProfileSet kBuiltIn = [] {
    auto set = Parse(kBuiltInQosYaml, "launch_configs/qos.yaml (built in)");
    if (!set.ok()) {
      // The shipped file is checked by the tests; reaching this is a build defect.
      fprintf(stderr, "FATAL: %s\n", set.status().message().c_str());
      std::abort();
    }
    return std::move(set).value();
  }();
  return kBuiltIn;
}

Result<QosProfile> QosProfileSet::Get(const std::string& name) const {
  auto it = profiles_.find(name);
  if (it != profiles_.end()) return it->second;
  std::string known;
  for (const auto& [n, p] : profiles_) known += (known.empty() ? "" : ", ") + n;
  return Status::Error(source_ + ": unknown QoS profile '" + name + "' (known: " + known + ")");
}

}  // namespace saviour::dds
