// TypeSupportOf<T>(): the TypeSupport of a generated IDL type, built on Fast CDR, which every
// generated type serialises with. Thread-safe (a function-local static).
#ifndef SAVIOUR_DDS_TYPED_SUPPORT_H_
#define SAVIOUR_DDS_TYPED_SUPPORT_H_

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include "saviour/dds/message_traits.h"
#include "saviour/dds/type_support.h"

namespace saviour::dds {

namespace internal {

template <class T>
size_t SerializedSize(const void* sample) {
  return T::getCdrSerializedSize(*static_cast<const T*>(sample)) + 4;
}

template <class T>
size_t Serialize(const void* sample, uint8_t* buffer, size_t capacity) {
  eprosima::fastcdr::FastBuffer fast_buffer(reinterpret_cast<char*>(buffer), capacity);
  eprosima::fastcdr::Cdr cdr(fast_buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.serialize_encapsulation();
    static_cast<const T*>(sample)->serialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return 0;
  }
  return cdr.getSerializedDataLength();
}

template <class T>
bool Deserialize(const uint8_t* data, size_t size, void* sample) {
  // Fast CDR's buffer type is not const-correct; it only reads here.
  eprosima::fastcdr::FastBuffer fast_buffer(reinterpret_cast<char*>(const_cast<uint8_t*>(data)),
                                            size);
  eprosima::fastcdr::Cdr cdr(fast_buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    static_cast<T*>(sample)->deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  } catch (const std::bad_alloc&) {  // a corrupt length asked for a huge sequence
    return false;
  }
  return true;
}

template <class T>
size_t SerializeKey(const void* sample, uint8_t* buffer, size_t capacity) {
  eprosima::fastcdr::FastBuffer fast_buffer(reinterpret_cast<char*>(buffer), capacity);
  eprosima::fastcdr::Cdr cdr(fast_buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS);
  try {
    static_cast<const T*>(sample)->serializeKey(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return 0;
  }
  return cdr.getSerializedDataLength();
}

}  // namespace internal

template <class T>
const TypeSupport& TypeSupportOf() {
  static_assert(MessageTraits<T>::kDefined, "T is not a type generated from idl/");
  static const TypeSupport kSupport = [] {
    TypeSupport s;
    s.dds_name = MessageTraits<T>::kDdsName;
    s.ros_name = MessageTraits<T>::kRosName;
    s.is_keyed = MessageTraits<T>::kIsKeyed;
    s.typical_max_size = T::getMaxCdrSerializedSize() + 4;
    s.max_key_size = T::getKeyMaxCdrSerializedSize();
    s.create = []() -> void* { return new T(); };
    s.destroy = [](void* sample) { delete static_cast<T*>(sample); };
    s.serialized_size = &internal::SerializedSize<T>;
    s.serialize = &internal::Serialize<T>;
    s.deserialize = &internal::Deserialize<T>;
    s.serialize_key = &internal::SerializeKey<T>;
    return s;
  }();
  return kSupport;
}

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_TYPED_SUPPORT_H_
