#include "slam_node_options.h"

#include <gtest/gtest.h>

namespace saviour::slam {
namespace {

dds::Parameters Params(std::initializer_list<const char*> assignments) {
  dds::Parameters p;
  for (const char* a : assignments) EXPECT_TRUE(p.SetFromArgument(a).ok()) << a;
  return p;
}

TEST(SlamNodeOptionsTest, NodeAndSlamParametersAreApplied) {
  auto o = SlamNodeOptionsFromParameters(
      Params({"expected_beams:=181", "segment_map_period_s:=2.5", "submap_radius_m:=12",
              "line.min_points:=4", "loop_closure:=false", "use_sim_time:=true"}),
      SlamNodeOptions());
  ASSERT_TRUE(o.ok()) << o.status().message();
  EXPECT_EQ(o.value().scan_check.expected_beams, 181);
  EXPECT_EQ(o.value().segment_map_period_s, 2.5);
  EXPECT_EQ(o.value().slam.submap_radius_m, 12.0);
  EXPECT_EQ(o.value().slam.line.min_points, 4);
  EXPECT_FALSE(o.value().slam.loop_closure);
}

TEST(SlamNodeOptionsTest, DefaultsSurviveAnEmptyParameterSet) {
  SlamNodeOptions defaults;
  defaults.robot_id = "robot3";
  auto o = SlamNodeOptionsFromParameters(dds::Parameters(), defaults);
  ASSERT_TRUE(o.ok());
  EXPECT_EQ(o.value().robot_id, "robot3");
  EXPECT_EQ(o.value().slam.submap_radius_m, CreateSegmentSlamOptions().submap_radius_m);
}

TEST(SlamNodeOptionsTest, UnknownWrongTypeAndOutOfRangeAreErrorsNamingTheParameter) {
  auto unknown = SlamNodeOptionsFromParameters(Params({"submap_radius:=12"}), SlamNodeOptions());
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("'submap_radius'"), std::string::npos);
  auto type = SlamNodeOptionsFromParameters(Params({"line.min_points:=many"}), SlamNodeOptions());
  ASSERT_FALSE(type.ok());
  EXPECT_NE(type.status().message().find("line.min_points"), std::string::npos);
  auto fraction =
      SlamNodeOptionsFromParameters(Params({"line.min_points:=4.5"}), SlamNodeOptions());
  EXPECT_FALSE(fraction.ok());
  auto range = SlamNodeOptionsFromParameters(Params({"trajectory_period_s:=0"}), SlamNodeOptions());
  ASSERT_FALSE(range.ok());
  EXPECT_NE(range.status().message().find("trajectory_period_s"), std::string::npos);
  auto nan = SlamNodeOptionsFromParameters(Params({"submap_radius_m:=.nan"}), SlamNodeOptions());
  EXPECT_FALSE(nan.ok());
  auto flag = SlamNodeOptionsFromParameters(Params({"loop_closure:=perhaps"}), SlamNodeOptions());
  EXPECT_FALSE(flag.ok());
}

}  // namespace
}  // namespace saviour::slam
