// Parameters: a node's named settings, from YAML files and from the command line
// (`-p name:=value`, values in YAML syntax). Later sources override earlier ones.
// Not thread-safe; a node reads its parameters while it starts.
#ifndef SAVIOUR_DDS_PARAMETERS_H_
#define SAVIOUR_DDS_PARAMETERS_H_

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>

#include "saviour/dds/status.h"

namespace saviour::dds {

class Parameters {
 public:
  // Reads a file of the ROS 2 form `node_name: {ros__parameters: {...}}` (the section for
  // `node_name` or "/**") or a plain mapping of names to values. Nested maps become dotted
  // names ("laser.max_range_m").
  Status LoadFile(const std::string& path, const std::string& node_name);
  // "name:=value".
  Status SetFromArgument(const std::string& assignment);
  void Set(const std::string& name, const YAML::Node& value) { values_[name] = value; }

  bool Has(const std::string& name) const { return values_.count(name) > 0; }

  // The parameter converted to T, `fallback` if unset, or an error naming the parameter and
  // the expected type if it is set to something that does not convert.
  template <class T>
  Result<T> Get(const std::string& name, const T& fallback) const {
    auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    try {
      return it->second.as<T>();
    } catch (const YAML::Exception&) {
      return Status::Error("parameter '" + name + "': cannot convert '" + YAML::Dump(it->second) +
                           "' to the expected type");
    }
  }

  const std::map<std::string, YAML::Node>& values() const { return values_; }

 private:
  void Flatten(const std::string& prefix, const YAML::Node& node);
  std::map<std::string, YAML::Node> values_;
};

// Binds parameter names to the fields of an options struct (Cartographer's
// Create*Options, as a table): Apply reads every parameter that is set into its field and
// rejects names nobody bound, so a typo in a parameter file is an error, not a silent default.
class ParameterBindings {
 public:
  template <class T>
  void Bind(const std::string& name, T* field) {
    bindings_[name] = [field](const Parameters& parameters, const std::string& n) -> Status {
      auto value = parameters.Get<T>(n, *field);
      if (!value.ok()) return value.status();
      *field = value.value();
      return Status();
    };
  }
  // `component` names the owner in the error, e.g. "unknown navigation parameter 'gian'".
  Status Apply(const Parameters& parameters, const std::string& component) const;

 private:
  std::map<std::string, std::function<Status(const Parameters&, const std::string&)>> bindings_;
};

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_PARAMETERS_H_
