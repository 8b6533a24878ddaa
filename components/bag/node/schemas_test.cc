#include "schemas.h"

#include <gtest/gtest.h>

#include "saviour/dds/type_registry.h"

namespace saviour::bag {
namespace {

TEST(Schemas, LaserScanIsRos2MsgWithItsDependencies) {
  auto schema = SchemaForType("sensor_msgs/msg/LaserScan");
  ASSERT_TRUE(schema.ok()) << schema.status().message();
  EXPECT_EQ(schema.value().name, "sensor_msgs/msg/LaserScan");
  EXPECT_EQ(schema.value().encoding, "ros2msg");
  const std::string& text = schema.value().data;
  EXPECT_EQ(text.rfind("std_msgs/Header header\nfloat32 angle_min\n", 0), 0u) << text;
  EXPECT_NE(text.find("float32[] ranges\n"), std::string::npos);
  const std::string separator(80, '=');
  EXPECT_NE(text.find(separator + "\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring "
                                  "frame_id\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(separator + "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"),
            std::string::npos);
}

TEST(Schemas, ConstantsFixedArraysAndEachDependencyOnce) {
  auto battery = SchemaForType("sensor_msgs::msg::dds_::BatteryState_");
  ASSERT_TRUE(battery.ok());
  EXPECT_NE(battery.value().data.find("uint8 POWER_SUPPLY_STATUS_CHARGING=1\n"), std::string::npos);
  auto odom = SchemaForType("nav_msgs/msg/Odometry");
  ASSERT_TRUE(odom.ok());
  const std::string& text = odom.value().data;
  EXPECT_NE(text.find("float64[36] covariance\n"), std::string::npos) << text;
  const auto first = text.find("MSG: geometry_msgs/Vector3\n");
  ASSERT_NE(first, std::string::npos);
  EXPECT_EQ(text.find("MSG: geometry_msgs/Vector3\n", first + 1), std::string::npos);
}

TEST(Schemas, SaviourTypesAreOmgIdlWithIncludesInlined) {
  auto schema = SchemaForType("saviour_msgs/msg/MapSegment");
  ASSERT_TRUE(schema.ok()) << schema.status().message();
  EXPECT_EQ(schema.value().encoding, "omgidl");
  EXPECT_EQ(schema.value().name, "saviour_msgs::msg::dds_::MapSegment_");
  const std::string& text = schema.value().data;
  EXPECT_EQ(text.find('#'), std::string::npos) << "preprocessor lines must go";
  const auto time = text.find("struct Time_");
  const auto header = text.find("struct Header_");
  const auto segment = text.find("struct MapSegment_");
  ASSERT_NE(time, std::string::npos);
  ASSERT_NE(segment, std::string::npos);
  EXPECT_LT(time, header);
  EXPECT_LT(header, segment);
  EXPECT_EQ(text.find("struct Header_", header + 1), std::string::npos);
}

TEST(Schemas, EveryRegistryTypeHasOne) {
  for (const auto& entry : dds::GeneratedTypes()) {
    auto schema = SchemaForType(entry.support->ros_name);
    EXPECT_TRUE(schema.ok()) << entry.support->ros_name << ": " << schema.status().message();
  }
  EXPECT_FALSE(SchemaForType("no_msgs/msg/Nothing").ok());
}

}  // namespace
}  // namespace saviour::bag
