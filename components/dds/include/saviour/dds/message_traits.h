// MessageTraits<T>: compile-time facts about a generated IDL type — its DDS and ROS 2 names,
// whether it has @key fields, and Visit(), which calls v(name, field) for each member in
// declaration order. Specialisations are generated from idl/ by saviour-idl-reflect.
#ifndef SAVIOUR_DDS_MESSAGE_TRAITS_H_
#define SAVIOUR_DDS_MESSAGE_TRAITS_H_

namespace saviour::dds {

template <class T>
struct MessageTraits {
  static constexpr bool kDefined = false;
};

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_MESSAGE_TRAITS_H_
