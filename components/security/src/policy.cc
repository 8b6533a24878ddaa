#include "saviour/security/policy.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace saviour::security {

extern const char* const kBuiltInPolicyYaml;

namespace {

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

Result<Protection> ParseProtection(const YAML::Node& node, const std::string& key,
                                   Protection fallback, const std::string& origin) {
  if (!node[key]) return fallback;
  const std::string value = node[key].as<std::string>();
  if (value == "NONE") return Protection::kNone;
  if (value == "SIGN") return Protection::kSign;
  if (value == "ENCRYPT") return Protection::kEncrypt;
  return Status::Error(origin + ": governance." + key + " '" + value +
                       "': expected NONE, SIGN or ENCRYPT");
}

// Matches `name` against `pattern`, where "<robot>" matches one name component; sets `robot`.
bool MatchTemplate(const std::string& pattern, const std::string& name, std::string* robot) {
  const std::string kRobot = "<robot>";
  const size_t at = pattern.find(kRobot);
  if (at == std::string::npos) return pattern == name;
  const std::string prefix = pattern.substr(0, at), suffix = pattern.substr(at + kRobot.size());
  if (name.size() <= prefix.size() + suffix.size()) return false;
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
  const std::string middle =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  for (char c : middle) {
    if (!IsNameChar(c)) return false;
  }
  *robot = middle;
  return true;
}

std::string Substitute(std::string text, const std::string& robot) {
  const std::string kRobot = "<robot>";
  for (size_t at = text.find(kRobot); at != std::string::npos; at = text.find(kRobot, at)) {
    text.replace(at, kRobot.size(), robot);
    at += robot.size();
  }
  return text;
}

Result<std::vector<std::string>> TopicList(const YAML::Node& rule, const std::string& key,
                                           const std::string& where) {
  std::vector<std::string> topics;
  if (!rule[key]) return topics;
  if (!rule[key].IsSequence()) return Status::Error(where + "." + key + ": expected a list");
  for (const auto& item : rule[key]) {
    const std::string topic = item.as<std::string>();
    if (topic.empty() || (topic[0] != '/' && topic != "*")) {
      return Status::Error(where + "." + key + ": topic '" + topic +
                           "' must be an absolute ROS name (/robot1/cmd_vel) or *");
    }
    topics.push_back(topic);
  }
  return topics;
}

}  // namespace

const char* ProtectionName(Protection protection) {
  switch (protection) {
    case Protection::kNone:
      return "NONE";
    case Protection::kSign:
      return "SIGN";
    case Protection::kEncrypt:
      return "ENCRYPT";
  }
  return "NONE";
}

bool IsValidEnclaveName(const std::string& name) {
  if (name.size() < 2 || name[0] != '/' || name.back() == '/') return false;
  for (size_t i = 1; i < name.size(); ++i) {
    if (name[i] == '/') {
      if (name[i - 1] == '/') return false;
    } else if (!IsNameChar(name[i])) {
      return false;
    }
  }
  return true;
}

std::string DdsTopicName(const std::string& ros_name) {
  if (ros_name.empty() || ros_name[0] != '/') return ros_name;
  return "rt" + ros_name;
}

const std::string& SecurityPolicy::BuiltInYaml() {
  static const std::string yaml = kBuiltInPolicyYaml;
  return yaml;
}

Result<SecurityPolicy> SecurityPolicy::LoadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::Error("cannot read security policy " + path);
  std::stringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

Result<SecurityPolicy> SecurityPolicy::Parse(const std::string& yaml, const std::string& origin) {
  SecurityPolicy policy;
  try {
    const YAML::Node root = YAML::Load(yaml);
    if (!root.IsMap()) return Status::Error(origin + ": expected a map with 'enclaves'");
    if (root["version"] && root["version"].as<int>() != 1) {
      return Status::Error(origin + ": unknown policy version " +
                           root["version"].as<std::string>() + " (this build reads version 1)");
    }
    GovernanceOptions& g = policy.governance_;
    if (const YAML::Node domains = root["domains"]) {
      g.domain_min = domains["min"].as<int>(g.domain_min);
      g.domain_max = domains["max"].as<int>(g.domain_max);
      if (g.domain_min < 0 || g.domain_max > 230 || g.domain_min > g.domain_max) {
        return Status::Error(
            origin + ": domains must satisfy 0 <= min <= max <= 230 (Cyclone refuses larger ids)");
      }
    }
    if (const YAML::Node gov = root["governance"]) {
      g.allow_unauthenticated_participants =
          gov["allow_unauthenticated_participants"].as<bool>(g.allow_unauthenticated_participants);
      g.enable_join_access_control =
          gov["enable_join_access_control"].as<bool>(g.enable_join_access_control);
      struct Field {
        const char* key;
        Protection* out;
      };
      for (const Field& f :
           {Field{"rtps_protection", &g.rtps}, Field{"discovery_protection", &g.discovery},
            Field{"liveliness_protection", &g.liveliness},
            Field{"metadata_protection", &g.metadata}, Field{"data_protection", &g.data}}) {
        auto p = ParseProtection(gov, f.key, *f.out, origin);
        if (!p.ok()) return p.status();
        *f.out = p.value();
      }
    }
    const YAML::Node enclaves = root["enclaves"];
    if (!enclaves || !enclaves.IsMap() || enclaves.size() == 0) {
      return Status::Error(origin + ": 'enclaves' must map enclave names to their rights");
    }
    for (const auto& entry : enclaves) {
      Rule rule;
      rule.pattern = entry.first.as<std::string>();
      std::string robot;
      if (!IsValidEnclaveName(Substitute(rule.pattern, "r"))) {
        return Status::Error(origin + ": enclave name '" + rule.pattern +
                             "' is not /name/name (letters, digits, _; <robot> for a robot id)");
      }
      const std::string where = origin + ": enclaves." + rule.pattern;
      if (!entry.second.IsMap() && !entry.second.IsNull()) {
        return Status::Error(where + ": expected {publish: [...], subscribe: [...]}");
      }
      auto publish = TopicList(entry.second, "publish", where);
      if (!publish.ok()) return publish.status();
      auto subscribe = TopicList(entry.second, "subscribe", where);
      if (!subscribe.ok()) return subscribe.status();
      rule.publish = std::move(publish).value();
      rule.subscribe = std::move(subscribe).value();
      policy.rules_.push_back(std::move(rule));
    }
  } catch (const YAML::Exception& e) {
    return Status::Error(origin + ": " + e.what());
  }
  return policy;
}

Result<Grant> SecurityPolicy::GrantFor(const std::string& enclave) const {
  if (!IsValidEnclaveName(enclave)) {
    return Status::Error("enclave name '" + enclave +
                         "' is not valid: '/'-separated names of letters, digits and _, such as "
                         "/robot1/navigation");
  }
  const Rule* found = nullptr;
  std::string robot;
  for (const Rule& rule : rules_) {
    if (rule.pattern == enclave) {
      found = &rule;
      break;
    }
  }
  if (found == nullptr) {
    for (const Rule& rule : rules_) {
      if (MatchTemplate(rule.pattern, enclave, &robot)) {
        found = &rule;
        break;
      }
    }
  }
  if (found == nullptr) {
    std::string known;
    for (const Rule& rule : rules_) known += (known.empty() ? "" : ", ") + rule.pattern;
    return Status::Error("the security policy has no rule for enclave '" + enclave +
                         "' (it knows " + known + ")");
  }
  Grant grant;
  grant.enclave = enclave;
  for (const auto& topic : found->publish)
    grant.publish.push_back(DdsTopicName(Substitute(topic, robot)));
  for (const auto& topic : found->subscribe) {
    grant.subscribe.push_back(DdsTopicName(Substitute(topic, robot)));
  }
  return grant;
}

}  // namespace saviour::security
