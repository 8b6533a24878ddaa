// The small subset of OMG IDL 4 that Saviour's message files use, parsed into a model that the
// code generators walk. Not thread-safe; a parse is a pure function of its input text.
#ifndef SAVIOUR_DDS_CODEGEN_IDL_MODEL_H_
#define SAVIOUR_DDS_CODEGEN_IDL_MODEL_H_

#include <optional>
#include <string>
#include <vector>

namespace saviour::idl {

struct TypeRef {
  enum class Kind { kPrimitive, kString, kSequence, kNamed };
  Kind kind = Kind::kPrimitive;
  std::string name;              // primitive keyword or scoped struct name "a::msg::dds_::T_"
  std::vector<TypeRef> element;  // one element for kSequence
  std::optional<int> bound;      // sequence<T, N> or string<N>
};

struct Member {
  TypeRef type;
  std::string name;
  std::vector<int> array_dims;  // double covariance[36] -> {36}
  bool is_key = false;
  std::string doc;  // trailing // comment: unit and frame
};

struct Constant {
  TypeRef type;
  std::string name;
  std::string value;  // literal as written
};

struct Struct {
  std::string scoped_name;  // "sensor_msgs::msg::dds_::LaserScan_"
  std::string doc;
  bool is_final = false;
  std::vector<Member> members;
};

struct ConstantModule {
  std::string scoped_name;  // "sensor_msgs::msg::BatteryState_Constants"
  std::vector<Constant> constants;
};

struct File {
  std::string path;                   // relative to the IDL root: "sensor_msgs/msg/LaserScan.idl"
  std::vector<std::string> includes;  // as written in #include "..."
  std::vector<Struct> structs;
  std::vector<ConstantModule> constant_modules;
};

// Parses `text` (the contents of `path`). On error returns nullopt and sets `error` to
// "path:line: reason".
std::optional<File> ParseIdl(const std::string& path, const std::string& text, std::string* error);

// "sensor_msgs::msg::dds_::LaserScan_" -> "sensor_msgs/msg/LaserScan"; names that do not follow
// the ROS 2 pattern are returned with "::" replaced by "/".
std::string RosNameOf(const std::string& scoped_name);

}  // namespace saviour::idl

#endif  // SAVIOUR_DDS_CODEGEN_IDL_MODEL_H_
