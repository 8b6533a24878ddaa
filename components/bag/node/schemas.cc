#include "schemas.h"

#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "idl_model.h"
#include "saviour/dds/type_registry.h"

namespace saviour::bag {
namespace {

const dds::TypeEntry* EntryForPath(const std::string& idl_path) {
  for (const auto& entry : dds::GeneratedTypes()) {
    if (entry.idl_path == idl_path) return &entry;
  }
  return nullptr;
}

Result<idl::File> ParseEntry(const dds::TypeEntry& entry) {
  std::string error;
  auto file = idl::ParseIdl(entry.idl_path, entry.idl_text, &error);
  if (!file) return Status::Error("cannot parse idl/" + entry.idl_path + ": " + error);
  return *file;
}

// "sensor_msgs::msg::dds_::LaserScan_" -> "sensor_msgs/LaserScan" (the form .msg files use).
std::string ShortRosName(const std::string& scoped) {
  const std::string ros = idl::RosNameOf(scoped);  // "sensor_msgs/msg/LaserScan"
  const size_t first = ros.find('/');
  const size_t last = ros.rfind('/');
  if (first == std::string::npos || first == last) return ros;
  return ros.substr(0, first) + ros.substr(last);
}

std::string RosPrimitive(const std::string& idl) {
  static const std::map<std::string, std::string> kMap = {
      {"boolean", "bool"},   {"octet", "byte"},   {"char", "char"},     {"int8", "int8"},
      {"uint8", "uint8"},    {"int16", "int16"},  {"uint16", "uint16"}, {"int32", "int32"},
      {"uint32", "uint32"},  {"int64", "int64"},  {"uint64", "uint64"}, {"float", "float32"},
      {"double", "float64"}, {"string", "string"}};
  auto it = kMap.find(idl);
  return it == kMap.end() ? idl : it->second;
}

std::string RosType(const idl::TypeRef& t) {
  switch (t.kind) {
    case idl::TypeRef::Kind::kPrimitive:
      return RosPrimitive(t.name);
    case idl::TypeRef::Kind::kString:
      return t.bound ? "string<=" + std::to_string(*t.bound) : "string";
    case idl::TypeRef::Kind::kNamed:
      return ShortRosName(t.name);
    case idl::TypeRef::Kind::kSequence:
      return RosType(t.element.at(0)) + (t.bound ? "[<=" + std::to_string(*t.bound) + "]" : "[]");
  }
  return t.name;
}

void CollectNamed(const idl::TypeRef& t, std::vector<std::string>* out) {
  if (t.kind == idl::TypeRef::Kind::kNamed) out->push_back(t.name);
  for (const auto& e : t.element) CollectNamed(e, out);
}

// The parsed struct `scoped` and the constants that belong to it.
struct StructDef {
  idl::Struct def;
  std::vector<idl::Constant> constants;
};

Result<StructDef> FindStruct(const std::string& scoped) {
  auto entry = dds::FindType(scoped);
  if (!entry.ok()) return entry.status();
  auto file = ParseEntry(*entry.value());
  if (!file.ok()) return file.status();
  StructDef out;
  bool found = false;
  for (const auto& s : file.value().structs) {
    if (s.scoped_name == scoped) {
      out.def = s;
      found = true;
    }
  }
  if (!found) return Status::Error("idl/" + entry.value()->idl_path + " does not define " + scoped);
  // "sensor_msgs::msg::dds_::BatteryState_" owns "sensor_msgs::msg::BatteryState_Constants".
  const std::string ros = idl::RosNameOf(scoped);
  const std::string base = ros.substr(ros.rfind('/') + 1);
  const std::string pkg = ros.substr(0, ros.find('/'));
  for (const auto& m : file.value().constant_modules) {
    if (m.scoped_name == pkg + "::msg::" + base + "_Constants") {
      out.constants = m.constants;
    }
  }
  return out;
}

std::string MsgBody(const StructDef& s) {
  std::ostringstream out;
  for (const auto& c : s.constants) {
    out << RosType(c.type) << " " << c.name << "=" << c.value << "\n";
  }
  for (const auto& m : s.def.members) {
    std::string type = RosType(m.type);
    for (int dim : m.array_dims) type += "[" + std::to_string(dim) + "]";
    out << type << " " << m.name << "\n";
  }
  return out.str();
}

Result<SchemaText> Ros2Msg(const dds::TypeEntry& entry) {
  const std::string root = entry.support->dds_name;
  auto root_def = FindStruct(root);
  if (!root_def.ok()) return root_def.status();
  SchemaText schema{entry.support->ros_name, "ros2msg", MsgBody(root_def.value())};
  // Dependencies in first-use order, each once.
  std::vector<std::string> queue;
  for (const auto& m : root_def.value().def.members) CollectNamed(m.type, &queue);
  std::set<std::string> done = {root};
  for (size_t i = 0; i < queue.size(); ++i) {
    const std::string dep = queue[i];
    if (!done.insert(dep).second) continue;
    auto def = FindStruct(dep);
    if (!def.ok()) return def.status();
    schema.data +=
        std::string(80, '=') + "\nMSG: " + ShortRosName(dep) + "\n" + MsgBody(def.value());
    for (const auto& m : def.value().def.members) CollectNamed(m.type, &queue);
  }
  return schema;
}

// Appends the IDL of `path` after the files it includes (each file once), without the
// preprocessor lines, which IDL schema readers do not run.
Status AppendIdl(const std::string& path, std::set<std::string>* done, std::string* out) {
  if (!done->insert(path).second) return Status();
  const dds::TypeEntry* entry = EntryForPath(path);
  if (entry == nullptr) return Status::Error("no type in the registry comes from idl/" + path);
  auto file = ParseEntry(*entry);
  if (!file.ok()) return file.status();
  for (const auto& include : file.value().includes) {
    if (Status s = AppendIdl(include, done, out); !s.ok()) return s;
  }
  std::istringstream in(entry->idl_text);
  std::string line;
  *out += "// idl/" + path + "\n";
  while (std::getline(in, line)) {
    const size_t first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '#') continue;
    *out += line + "\n";
  }
  return Status();
}

}  // namespace

Result<SchemaText> SchemaForType(const std::string& type_name) {
  auto entry = dds::FindType(type_name);
  if (!entry.ok()) return entry.status();
  const dds::TypeEntry& e = *entry.value();
  if (e.support->ros_name.rfind("saviour_msgs/", 0) != 0) return Ros2Msg(e);
  SchemaText schema{e.support->dds_name, "omgidl", ""};
  std::set<std::string> done;
  if (Status s = AppendIdl(e.idl_path, &done, &schema.data); !s.ok()) return s;
  return schema;
}

}  // namespace saviour::bag
