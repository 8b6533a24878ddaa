#include "saviour/slam/slam_option_names.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::slam {
namespace {

TEST(SlamOptionNamesTest, SetsNumbersIntegersAndFlagsByName) {
  SegmentSlamOptions o = CreateSegmentSlamOptions();
  EXPECT_TRUE(SetSlamOption("submap_radius_m", 12.5, &o));
  EXPECT_EQ(o.submap_radius_m, 12.5);
  EXPECT_TRUE(SetSlamOption("line.min_points", 4.0, &o));
  EXPECT_EQ(o.line.min_points, 4);
  EXPECT_TRUE(SetSlamOption("loop_closure", 0.0, &o));
  EXPECT_FALSE(o.loop_closure);
  EXPECT_TRUE(SetSlamOption("laser_x_m", 0.1, &o));
  EXPECT_EQ(o.robot_from_laser.x, 0.1);
  OptionKind kind;
  ASSERT_TRUE(SlamOptionKind("loop_closure", &kind));
  EXPECT_EQ(kind, OptionKind::kFlag);
  ASSERT_TRUE(SlamOptionKind("line.min_points", &kind));
  EXPECT_EQ(kind, OptionKind::kInteger);
}

TEST(SlamOptionNamesTest, UnknownNamesAndNonFiniteValuesLeaveTheOptionsAlone) {
  SegmentSlamOptions o = CreateSegmentSlamOptions();
  EXPECT_FALSE(SetSlamOption("submap_radius", 12.0, &o));  // typo
  EXPECT_FALSE(SetSlamOption("submap_radius_m", NAN, &o));
  EXPECT_FALSE(SetSlamOption("line.min_points", 1e12, &o));
  EXPECT_EQ(o.submap_radius_m, CreateSegmentSlamOptions().submap_radius_m);
  EXPECT_EQ(o.line.min_points, CreateSegmentSlamOptions().line.min_points);
  OptionKind kind;
  EXPECT_FALSE(SlamOptionKind("nonsense", &kind));
}

TEST(SlamOptionNamesTest, EveryListedNameIsSettable) {
  const std::vector<std::string> names = SlamOptionNames();
  EXPECT_GT(names.size(), 70u);
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const std::string& name : names) {
    SegmentSlamOptions o;
    EXPECT_TRUE(SetSlamOption(name, 1.0, &o)) << name;
  }
}

}  // namespace
}  // namespace saviour::slam
