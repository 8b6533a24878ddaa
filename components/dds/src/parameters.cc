#include "saviour/dds/parameters.h"

namespace saviour::dds {

void Parameters::Flatten(const std::string& prefix, const YAML::Node& node) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      Flatten(prefix.empty() ? key : prefix + "." + key, entry.second);
    }
  } else {
    values_[prefix] = node;
  }
}

Status Parameters::LoadFile(const std::string& path, const std::string& node_name) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return Status::Error(path + ": cannot open parameter file");
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ":" + std::to_string(e.mark.line + 1) +
                         ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) return Status::Error(path + ": expected a mapping of parameters");
  // ROS 2 layout: {node: {ros__parameters: {...}}}, "/**" for every node.
  bool ros_layout = false;
  for (const std::string& section : {std::string("/**"), node_name, "/" + node_name}) {
    if (root[section] && root[section]["ros__parameters"]) {
      Flatten("", root[section]["ros__parameters"]);
      ros_layout = true;
    }
  }
  if (!ros_layout) {
    for (const auto& entry : root) {
      if (entry.second.IsMap() && entry.second["ros__parameters"]) ros_layout = true;
    }
    if (!ros_layout) Flatten("", root);
  }
  return Status();
}

Status Parameters::SetFromArgument(const std::string& assignment) {
  const size_t at = assignment.find(":=");
  if (at == std::string::npos || at == 0) {
    return Status::Error("parameter '" + assignment + "': expected name:=value");
  }
  try {
    values_[assignment.substr(0, at)] = YAML::Load(assignment.substr(at + 2));
  } catch (const YAML::Exception& e) {
    return Status::Error("parameter '" + assignment + "': value is not valid YAML: " + e.msg);
  }
  return Status();
}

Status ParameterBindings::Apply(const Parameters& parameters, const std::string& component) const {
  for (const auto& [name, value] : parameters.values()) {
    auto it = bindings_.find(name);
    if (it == bindings_.end()) {
      return Status::Error("unknown " + component + " parameter '" + name + "'");
    }
    if (Status s = it->second(parameters, name); !s.ok()) return s;
  }
  return Status();
}

}  // namespace saviour::dds
