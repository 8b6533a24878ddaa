#include "idl_model.h"

#include <gtest/gtest.h>

namespace saviour::idl {
namespace {

TEST(IdlModelTest, ParsesStructsConstantsKeysArraysAndDocs) {
  const std::string text = R"(// A thing.
#ifndef A__MSG__THING__IDL_
#define A__MSG__THING__IDL_
#include "b/msg/Other.idl"
module a { module msg {
module Thing_Constants {
  const uint8 KIND_A = 0;
  const double SCALE = 1.5e-3;
};
module dds_ {
// The struct.
@final
struct Thing_ {
  @key string robot_id;  // robot name
  b::msg::dds_::Other_ other;  // nested
  sequence<float> ranges;  // m
  sequence<int32, 8> bounded;  // count
  double covariance[36];  // m^2
};
}; }; };
#endif
)";
  std::string error;
  auto file = ParseIdl("a/msg/Thing.idl", text, &error);
  ASSERT_TRUE(file) << error;
  ASSERT_EQ(file->includes.size(), 1u);
  EXPECT_EQ(file->includes[0], "b/msg/Other.idl");
  ASSERT_EQ(file->structs.size(), 1u);
  const Struct& s = file->structs[0];
  EXPECT_EQ(s.scoped_name, "a::msg::dds_::Thing_");
  EXPECT_TRUE(s.is_final);
  ASSERT_EQ(s.members.size(), 5u);
  EXPECT_TRUE(s.members[0].is_key);
  EXPECT_EQ(s.members[0].doc, "robot name");
  EXPECT_EQ(s.members[1].type.kind, TypeRef::Kind::kNamed);
  EXPECT_EQ(s.members[1].type.name, "b::msg::dds_::Other_");
  EXPECT_EQ(s.members[2].type.kind, TypeRef::Kind::kSequence);
  EXPECT_EQ(s.members[2].type.element[0].name, "float");
  EXPECT_EQ(s.members[3].type.bound, 8);
  EXPECT_EQ(s.members[4].array_dims, std::vector<int>{36});
  ASSERT_EQ(file->constant_modules.size(), 1u);
  EXPECT_EQ(file->constant_modules[0].scoped_name, "a::msg::Thing_Constants");
  EXPECT_EQ(file->constant_modules[0].constants[1].value, "1.5e-3");
}

TEST(IdlModelTest, ErrorsNameFileAndLine) {
  std::string error;
  EXPECT_FALSE(ParseIdl("x.idl", "module a {\n  struct S_ { long x; };\n};\n", &error));
  EXPECT_EQ(error, "x.idl:2: use IDL 4 fixed-width types (int32, uint64, ...), not 'long'");
  EXPECT_FALSE(ParseIdl("x.idl", "module a {\n\n struct S_ { int32 x; };\n};\n", &error));
  EXPECT_EQ(error, "x.idl:3: struct S_ must be @final for Fast DDS/Cyclone interop");
  EXPECT_FALSE(ParseIdl("x.idl", "module a {\n @final struct S_ { int32 x; }\n", &error));
  EXPECT_NE(error.find("x.idl:3: expected ';'"), std::string::npos) << error;
  EXPECT_FALSE(ParseIdl("x.idl", "#pragma once\n", &error));
  EXPECT_NE(error.find("unsupported directive #pragma"), std::string::npos) << error;
  EXPECT_FALSE(ParseIdl("x.idl", "module a { @final struct S_ { @optional int32 x; }; };", &error));
  EXPECT_NE(error.find("unsupported member annotation @optional"), std::string::npos) << error;
}

TEST(IdlModelTest, RosNames) {
  EXPECT_EQ(RosNameOf("sensor_msgs::msg::dds_::LaserScan_"), "sensor_msgs/msg/LaserScan");
  EXPECT_EQ(RosNameOf("plain::Type"), "plain/Type");
}

}  // namespace
}  // namespace saviour::idl
