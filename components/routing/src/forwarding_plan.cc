#include "saviour/routing/forwarding_plan.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace saviour::routing {
namespace {

// A rule as written, before {self}/{robot} are expanded.
struct RuleTemplate {
  ForwardRule rule;
  std::vector<std::string> to;
  std::string where;  // file:line for errors found while expanding
};

std::string Where(const std::string& file, const YAML::Node& node) {
  return file + ":" + std::to_string(node.Mark().line + 1);
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

Result<std::vector<RuleTemplate>> ParseRules(const YAML::Node& list, const std::string& file) {
  std::vector<RuleTemplate> rules;
  if (!list) return rules;
  if (!list.IsSequence()) return Status::Error(Where(file, list) + ": expected a list of rules");
  static const std::vector<std::string> kKeys = {"topic",    "type",      "qos",
                                                 "class",    "to",        "priority",
                                                 "period_s", "max_age_s", "resend_on_reconnect"};
  for (const YAML::Node& item : list) {
    const std::string where = Where(file, item);
    if (!item.IsMap()) return Status::Error(where + ": a rule is a map (topic, type, qos, ...)");
    for (const auto& entry : item) {
      const std::string key = entry.first.Scalar();
      if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
        return Status::Error(Where(file, entry.first) + ": unknown key '" + key +
                             "' (known: topic, type, qos, class, to, priority, period_s, "
                             "max_age_s, resend_on_reconnect)");
      }
    }
    RuleTemplate t;
    t.where = where;
    try {
      for (const char* required : {"topic", "type", "qos", "class", "to"}) {
        if (!item[required]) return Status::Error(where + ": missing '" + required + "'");
      }
      t.rule.topic = item["topic"].as<std::string>();
      t.rule.type = item["type"].as<std::string>();
      t.rule.qos = item["qos"].as<std::string>();
      const std::string c = item["class"].as<std::string>();
      if (c == "latest_only") {
        t.rule.delivery_class = DeliveryClass::kLatestOnly;
      } else if (c == "reliable") {
        t.rule.delivery_class = DeliveryClass::kReliable;
      } else if (c == "must_deliver") {
        t.rule.delivery_class = DeliveryClass::kMustDeliver;
      } else {
        return Status::Error(Where(file, item["class"]) + ": class '" + c +
                             "' is not latest_only, reliable or must_deliver");
      }
      const YAML::Node to = item["to"];
      if (!to.IsSequence() || to.size() == 0) {
        return Status::Error(Where(file, to) + ": 'to' is a non-empty list of destinations");
      }
      for (const auto& d : to) t.to.push_back(d.as<std::string>());
      if (item["priority"]) t.rule.priority = item["priority"].as<int>();
      if (item["period_s"]) t.rule.min_interval_s = item["period_s"].as<double>();
      if (item["max_age_s"]) t.rule.max_age_s = item["max_age_s"].as<double>();
      if (item["resend_on_reconnect"]) {
        t.rule.resend_on_reconnect = item["resend_on_reconnect"].as<bool>();
      }
    } catch (const YAML::Exception& e) {
      return Status::Error(where + ": " + e.msg);
    }
    if (t.rule.topic.empty() || t.rule.topic[0] != '/') {
      return Status::Error(where + ": topic '" + t.rule.topic + "' must be absolute");
    }
    if (!std::isfinite(t.rule.min_interval_s) || t.rule.min_interval_s < 0 ||
        !std::isfinite(t.rule.max_age_s) || t.rule.max_age_s < 0) {
      return Status::Error(where + ": period_s and max_age_s must be >= 0");
    }
    rules.push_back(std::move(t));
  }
  return rules;
}

// The rule of `sender` (with `robot` for {robot}) in concrete ids.
ForwardRule Expand(const RuleTemplate& t, const std::string& sender, const std::string& robot,
                   const std::vector<std::string>& team) {
  auto expand = [&](std::string s) {
    return Replace(Replace(s, "{self}", sender), "{robot}", robot);
  };
  ForwardRule rule = t.rule;
  rule.topic = expand(rule.topic);
  for (const auto& d : t.to) {
    if (d == "team") {
      for (const auto& r : team) {
        if (r != sender) rule.destinations.push_back(r);
      }
    } else {
      rule.destinations.push_back(expand(d));
    }
  }
  return rule;
}

}  // namespace

Result<ForwardingPlan> ParseForwardingPlan(const std::string& yaml_text,
                                           const std::string& file_name, const std::string& self,
                                           const std::vector<std::string>& team) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    return Status::Error(file_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) return Status::Error(file_name + ": expected 'robots:' and 'station:' lists");
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (key != "robots" && key != "station") {
      return Status::Error(Where(file_name, entry.first) + ": unknown key '" + key +
                           "' (known: robots, station)");
    }
  }
  auto robot_rules = ParseRules(root["robots"], file_name);
  if (!robot_rules.ok()) return robot_rules.status();
  auto station_rules = ParseRules(root["station"], file_name);
  if (!station_rules.ok()) return station_rules.status();
  if (self != kStationId && std::find(team.begin(), team.end(), self) == team.end()) {
    return Status::Error("node '" + self + "' is neither 'station' nor one of the team");
  }

  // Every rule of every node, concrete.
  std::vector<std::pair<std::string, ForwardRule>> all;  // sender, rule
  for (const auto& robot : team) {
    for (const auto& t : robot_rules.value())
      all.emplace_back(robot, Expand(t, robot, robot, team));
  }
  for (const auto& t : station_rules.value()) {
    const bool per_robot = t.rule.topic.find("{robot}") != std::string::npos ||
                           std::find(t.to.begin(), t.to.end(), "{robot}") != t.to.end();
    if (per_robot) {
      for (const auto& robot : team)
        all.emplace_back(kStationId, Expand(t, kStationId, robot, team));
    } else {
      all.emplace_back(kStationId, Expand(t, kStationId, "", team));
    }
  }

  ForwardingPlan plan;
  for (auto& [sender, rule] : all) {
    for (const auto& d : rule.destinations) {
      if (d != kStationId && std::find(team.begin(), team.end(), d) == team.end()) {
        return Status::Error(file_name + ": rule for " + rule.topic + " sends to '" + d +
                             "', which is neither 'station' nor one of the team");
      }
    }
    if (sender == self) {
      plan.outbound.push_back(rule);
    } else if (std::find(rule.destinations.begin(), rule.destinations.end(), self) !=
               rule.destinations.end()) {
      auto [it, fresh] = plan.inbound.emplace(rule.topic, rule);
      if (!fresh && it->second.type != rule.type) {
        return Status::Error(file_name + ": " + rule.topic + " arrives as two types (" +
                             it->second.type + ", " + rule.type + ")");
      }
    }
  }
  return plan;
}

Result<ForwardingPlan> LoadForwardingPlan(const std::string& path, const std::string& self,
                                          const std::vector<std::string>& team) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot read the forwarding rules");
  std::stringstream text;
  text << in.rdbuf();
  return ParseForwardingPlan(text.str(), path, self, team);
}

}  // namespace saviour::routing
