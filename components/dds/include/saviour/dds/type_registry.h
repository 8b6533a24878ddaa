// The registry of every type generated from idl/, for tools that pick a type at run time by
// name (`saviour topic echo/pub`, the recorder): its TypeSupport, JSON/YAML conversion of a
// sample, and the IDL source it came from. Immutable; thread-safe.
#ifndef SAVIOUR_DDS_TYPE_REGISTRY_H_
#define SAVIOUR_DDS_TYPE_REGISTRY_H_

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "saviour/dds/reflection.h"
#include "saviour/dds/status.h"
#include "saviour/dds/typed_support.h"

namespace saviour::dds {

struct TypeEntry {
  const TypeSupport* support;
  std::string idl_path;  // "sensor_msgs/msg/LaserScan.idl", relative to idl/
  const char* idl_text;  // the file's contents
  nlohmann::ordered_json (*to_json)(const void* sample);
  Status (*from_yaml)(const YAML::Node& node, void* sample);
};

template <class T>
TypeEntry MakeTypeEntry(const char* idl_path, const char* idl_text) {
  return TypeEntry{
      &TypeSupportOf<T>(), idl_path, idl_text,
      [](const void* sample) { return ToJson(*static_cast<const T*>(sample)); },
      [](const YAML::Node& node, void* sample) { return FromYaml(node, static_cast<T*>(sample)); }};
}

// Every generated type (defined in the generated registry source).
const std::vector<TypeEntry>& GeneratedTypes();

// Looks a type up by ROS name ("geometry_msgs/msg/Twist") or DDS name
// ("geometry_msgs::msg::dds_::Twist_"); the error suggests close names.
Result<const TypeEntry*> FindType(const std::string& name);

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_TYPE_REGISTRY_H_
