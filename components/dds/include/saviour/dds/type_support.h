// TypeSupport: what a DDS backend needs to carry one IDL type, independent of vendor: its
// names, whether it is keyed, and functions that create, (de)serialise and key a sample.
// Serialised form is XCDR1 little-endian with the 4-byte encapsulation header, i.e. the exact
// RTPS payload. Instances are immutable and shared; all functions are thread-safe.
#ifndef SAVIOUR_DDS_TYPE_SUPPORT_H_
#define SAVIOUR_DDS_TYPE_SUPPORT_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace saviour::dds {

struct TypeSupport {
  std::string dds_name;  // "sensor_msgs::msg::dds_::LaserScan_"
  std::string ros_name;  // "sensor_msgs/msg/LaserScan"
  bool is_keyed = false;
  // Serialised size bound used to preallocate buffers (not a hard limit: samples may be larger).
  size_t typical_max_size = 0;
  // Upper bound of the big-endian key serialisation (RTPS key hash rule: > 16 means MD5).
  size_t max_key_size = 0;

  void* (*create)() = nullptr;
  void (*destroy)(void* sample) = nullptr;
  // Exact size of the serialised sample including the encapsulation header.
  size_t (*serialized_size)(const void* sample) = nullptr;
  // Writes the sample into buffer; returns the bytes written, or 0 if capacity is too small.
  size_t (*serialize)(const void* sample, uint8_t* buffer, size_t capacity) = nullptr;
  // Reads a serialised payload into sample; false if it is malformed or truncated.
  bool (*deserialize)(const uint8_t* data, size_t size, void* sample) = nullptr;
  // Writes the big-endian CDR of the @key fields; returns bytes written, 0 on failure (keyed
  // types only). A std::function so serialised samples can key through their typed support.
  std::function<size_t(const void* sample, uint8_t* buffer, size_t capacity)> serialize_key;
};

// A sample whose payload is kept serialised: what recorders and generic tools read.
struct SerializedSample {
  std::vector<uint8_t> bytes;  // the RTPS payload, encapsulation header included
};

// Support for SerializedSample under the wire name of `typed`; keys are computed by
// deserialising through `typed`, which must outlive the result.
TypeSupport MakeSerializedTypeSupport(const TypeSupport& typed);
// Support for SerializedSample of a type this process does not know: unkeyed only.
TypeSupport MakeSerializedTypeSupport(const std::string& dds_name);

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_TYPE_SUPPORT_H_
