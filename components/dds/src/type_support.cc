#include "saviour/dds/type_support.h"

#include <cstring>

namespace saviour::dds {

TypeSupport MakeSerializedTypeSupport(const std::string& dds_name, const std::string& ros_name,
                                      bool is_keyed) {
  TypeSupport s;
  s.dds_name = dds_name;
  s.ros_name = ros_name;
  s.is_keyed = is_keyed;
  s.typical_max_size = 64 * 1024;
  s.max_key_size = 0;
  s.create = []() -> void* { return new SerializedSample(); };
  s.destroy = [](void* sample) { delete static_cast<SerializedSample*>(sample); };
  s.serialized_size = [](const void* sample) {
    return static_cast<const SerializedSample*>(sample)->bytes.size();
  };
  s.serialize = [](const void* sample, uint8_t* buffer, size_t capacity) -> size_t {
    const auto& bytes = static_cast<const SerializedSample*>(sample)->bytes;
    if (bytes.size() > capacity || bytes.empty()) return 0;
    std::memcpy(buffer, bytes.data(), bytes.size());
    return bytes.size();
  };
  s.deserialize = [](const uint8_t* data, size_t size, void* sample) {
    static_cast<SerializedSample*>(sample)->bytes.assign(data, data + size);
    return true;
  };
  return s;
}

}  // namespace saviour::dds
