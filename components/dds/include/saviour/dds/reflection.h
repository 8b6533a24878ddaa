// Generic conversions of generated IDL types, driven by MessageTraits<T>::Visit: to JSON (for
// `topic echo --json` and tests) and from YAML (for `topic pub`). Pure functions.
#ifndef SAVIOUR_DDS_REFLECTION_H_
#define SAVIOUR_DDS_REFLECTION_H_

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "saviour/dds/message_traits.h"
#include "saviour/dds/status.h"

namespace saviour::dds {

template <class T>
nlohmann::ordered_json ToJson(const T& value);

namespace internal {

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};

struct JsonVisitor {
  nlohmann::ordered_json* out;
  template <class F>
  void operator()(const char* name, const F& field) {
    (*out)[name] = ToJson(field);
  }
};

// Fills `value` from `node`; `path` names the field in errors ("pose.position.x").
template <class T>
Status FromYamlAt(const YAML::Node& node, const std::string& path, T* value);

template <class T>
struct YamlVisitor {
  const YAML::Node& node;
  const std::string& path;
  Status status;
  template <class F>
  void operator()(const char* name, F& field) {
    if (!status.ok() || !node[name]) return;
    status = FromYamlAt(node[name], path.empty() ? name : path + "." + name, &field);
  }
};

template <class T>
Status FromYamlAt(const YAML::Node& node, const std::string& path, T* value) {
  const std::string where = path.empty() ? "message" : "field '" + path + "'";
  if constexpr (std::is_same_v<T, bool>) {
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, *value)) {
      return Status::Error(where + ": expected true or false");
    }
  } else if constexpr (std::is_integral_v<T>) {
    // Through int64/uint64 so that 8-bit fields take numbers, not characters.
    using Wide = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
    Wide wide = 0;
    if (!node.IsScalar() || !YAML::convert<Wide>::decode(node, wide) ||
        wide < static_cast<Wide>(std::numeric_limits<T>::min()) ||
        wide > static_cast<Wide>(std::numeric_limits<T>::max())) {
      return Status::Error(where + ": expected an integer in the range of its type, got '" +
                           (node.IsScalar() ? node.Scalar() : YAML::Dump(node)) + "'");
    }
    *value = static_cast<T>(wide);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!node.IsScalar() || !YAML::convert<T>::decode(node, *value)) {
      return Status::Error(where + ": expected a number, got '" +
                           (node.IsScalar() ? node.Scalar() : YAML::Dump(node)) + "'");
    }
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!node.IsScalar()) return Status::Error(where + ": expected a string");
    *value = node.Scalar();
  } else if constexpr (IsVector<T>::value || IsArray<T>::value) {
    if (!node.IsSequence()) return Status::Error(where + ": expected a list [a, b, ...]");
    if constexpr (IsVector<T>::value) {
      value->resize(node.size());
    } else if (node.size() != value->size()) {
      return Status::Error(where + ": expected exactly " + std::to_string(value->size()) +
                           " elements, got " + std::to_string(node.size()));
    }
    for (size_t i = 0; i < node.size(); ++i) {
      // std::vector<bool> has no addressable elements.
      auto element = (*value)[i];
      if constexpr (std::is_same_v<decltype(element), std::vector<bool>::reference>) {
        bool b = false;
        if (Status s = FromYamlAt(node[i], path + "[" + std::to_string(i) + "]", &b); !s.ok()) {
          return s;
        }
        (*value)[i] = b;
      } else {
        if (Status s = FromYamlAt(node[i], path + "[" + std::to_string(i) + "]", &(*value)[i]);
            !s.ok()) {
          return s;
        }
      }
    }
  } else {
    static_assert(MessageTraits<T>::kDefined, "not a generated IDL type");
    if (!node.IsMap()) return Status::Error(where + ": expected a mapping {field: value, ...}");
    // Reject unknown fields: a typo must not publish a default.
    std::vector<std::string> known;
    MessageTraits<T>::Visit(*value,
                            [&known](const char* name, const auto&) { known.push_back(name); });
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        return Status::Error(where + ": unknown field '" + key + "' (fields: " + list + ")");
      }
    }
    YamlVisitor<T> visitor{node, path, Status()};
    MessageTraits<T>::Visit(*value, visitor);
    return visitor.status;
  }
  return Status();
}

}  // namespace internal

// JSON of a field or message. NaN and infinities, which JSON lacks, become the strings
// "nan", "inf" and "-inf"; 8-bit integers are numbers; floats are their shortest decimal.
template <class T>
nlohmann::ordered_json ToJson(const T& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value;
  } else if constexpr (std::is_integral_v<T>) {
    if constexpr (sizeof(T) == 1) {
      return static_cast<int>(value);
    } else {
      return value;
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    if constexpr (std::is_same_v<T, float>) {
      // The shortest decimal that reads back as this float: 2.6f prints as 2.6, not as
      // 2.5999999046325684.
      char text[32];
      const auto end = std::to_chars(text, text + sizeof(text), value).ptr;
      *end = '\0';
      return std::strtod(text, nullptr);
    }
    return value;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return value;
  } else if constexpr (internal::IsVector<T>::value || internal::IsArray<T>::value) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& element : value) {
      out.push_back(ToJson(static_cast<typename T::value_type>(element)));
    }
    return out;
  } else {
    static_assert(MessageTraits<T>::kDefined, "not a generated IDL type");
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    internal::JsonVisitor visitor{&out};
    MessageTraits<T>::Visit(value, visitor);
    return out;
  }
}

// Sets the fields of `message` named in `node` (YAML flow or block style); other fields keep
// their values. Unknown fields, wrong types and out-of-range numbers are errors naming the field.
template <class T>
Status FromYaml(const YAML::Node& node, T* message) {
  if (node.IsNull()) return Status();
  return internal::FromYamlAt(node, "", message);
}

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_REFLECTION_H_
