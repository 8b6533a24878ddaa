#include "saviour/dds/names.h"

#include <cctype>

namespace saviour::dds {
namespace {

// Checks a fully qualified name: "/" or "/tok/tok" with tokens of [A-Za-z0-9_] not starting
// with a digit.
Status CheckQualified(const std::string& name, const std::string& what) {
  if (name.empty() || name[0] != '/')
    return Status::Error(what + " '" + name + "' is not absolute");
  if (name == "/") return Status();
  if (name.back() == '/') return Status::Error(what + " '" + name + "' must not end with '/'");
  bool token_start = true;
  for (size_t i = 1; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/') {
      if (token_start) return Status::Error(what + " '" + name + "' contains '//'");
      token_start = true;
      continue;
    }
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      return Status::Error(what + " '" + name + "' contains '" + std::string(1, c) +
                           "' (allowed: letters, digits, '_', '/')");
    }
    if (token_start && std::isdigit(static_cast<unsigned char>(c))) {
      return Status::Error(what + " '" + name + "' has a token starting with a digit");
    }
    token_start = false;
  }
  return Status();
}

}  // namespace

Result<std::string> NormalizeNamespace(const std::string& ns) {
  std::string out = ns.empty() || ns[0] != '/' ? "/" + ns : ns;
  if (out.size() > 1 && out.back() == '/') out.pop_back();
  if (Status s = CheckQualified(out, "namespace"); !s.ok()) return s;
  return out;
}

Result<std::string> ResolveTopicName(const std::string& topic, const std::string& node_namespace,
                                     const std::string& node_name) {
  if (topic.empty()) return Status::Error("topic name is empty");
  auto ns = NormalizeNamespace(node_namespace);
  if (!ns.ok()) return ns.status();
  const std::string prefix = ns.value() == "/" ? "" : ns.value();
  std::string full;
  if (topic[0] == '/') {
    full = topic;
  } else if (topic[0] == '~') {
    if (topic.size() > 1 && topic[1] != '/') {
      return Status::Error("topic '" + topic + "': '~' must be followed by '/'");
    }
    full = prefix + "/" + node_name + topic.substr(1);
  } else {
    full = prefix + "/" + topic;
  }
  if (Status s = CheckQualified(full, "topic"); !s.ok()) return s;
  if (full == "/") return Status::Error("topic name '/' is not a topic");
  return full;
}

std::string DdsTopicName(const std::string& ros_topic) { return "rt" + ros_topic; }

std::string RosTopicName(const std::string& dds_topic) {
  if (dds_topic.rfind("rt/", 0) == 0) return dds_topic.substr(2);
  return dds_topic;
}

}  // namespace saviour::dds
