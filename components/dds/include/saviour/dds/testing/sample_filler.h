// FillSample(): gives every field of a generated message a distinct, deterministic value —
// numbers from a running counter (exact in float32), strings "s<N>", sequences of length 2 —
// so wire and round-trip tests notice a field that is swapped, dropped or misaligned.
#ifndef SAVIOUR_DDS_TESTING_SAMPLE_FILLER_H_
#define SAVIOUR_DDS_TESTING_SAMPLE_FILLER_H_

#include <string>
#include <type_traits>

#include "saviour/dds/reflection.h"

namespace saviour::dds::testing {

class SampleFiller {
 public:
  explicit SampleFiller(int seed = 1) : counter_(seed) {}

  template <class T>
  void Fill(T* value) {
    if constexpr (std::is_same_v<T, bool>) {
      *value = (counter_++ % 2) == 0;
    } else if constexpr (std::is_integral_v<T>) {
      *value = static_cast<T>(counter_++ % 100);
    } else if constexpr (std::is_floating_point_v<T>) {
      *value = static_cast<T>(counter_++) + static_cast<T>(0.25);
    } else if constexpr (std::is_same_v<T, std::string>) {
      *value = "s" + std::to_string(counter_++);
    } else if constexpr (internal::IsVector<T>::value) {
      value->resize(2);
      for (size_t i = 0; i < value->size(); ++i) {
        typename T::value_type element{};
        Fill(&element);
        (*value)[i] = element;
      }
    } else if constexpr (internal::IsArray<T>::value) {
      for (auto& element : *value) Fill(&element);
    } else {
      MessageTraits<T>::Visit(*value, [this](const char*, auto& field) { Fill(&field); });
    }
  }

 private:
  int counter_;
};

}  // namespace saviour::dds::testing

#endif  // SAVIOUR_DDS_TESTING_SAMPLE_FILLER_H_
