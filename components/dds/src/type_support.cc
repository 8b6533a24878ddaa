#include "saviour/dds/type_support.h"

#include <cstring>
#include <memory>

namespace saviour::dds {

TypeSupport MakeSerializedTypeSupport(const TypeSupport& typed) {
  TypeSupport s = MakeSerializedTypeSupport(typed.dds_name);
  s.ros_name = typed.ros_name;
  s.is_keyed = typed.is_keyed;
  s.max_key_size = typed.max_key_size;
  if (typed.is_keyed) {
    const TypeSupport* source = &typed;
    s.serialize_key = [source](const void* sample, uint8_t* buffer, size_t capacity) -> size_t {
      const auto& bytes = static_cast<const SerializedSample*>(sample)->bytes;
      std::unique_ptr<void, void (*)(void*)> value(source->create(), source->destroy);
      if (!source->deserialize(bytes.data(), bytes.size(), value.get())) return 0;
      return source->serialize_key(value.get(), buffer, capacity);
    };
  }
  return s;
}

TypeSupport MakeSerializedTypeSupport(const std::string& dds_name) {
  TypeSupport s;
  s.dds_name = dds_name;
  s.is_keyed = false;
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
