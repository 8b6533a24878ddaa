#include "saviour/simulator/building_generator.h"

#include <gtest/gtest.h>

#include "saviour/simulator/segment_index.h"

namespace saviour::simulator {
namespace {

bool SameGeometry(const World& a, const World& b) {
  if (a.segments.size() != b.segments.size() || a.victims.size() != b.victims.size()) {
    return false;
  }
  for (size_t i = 0; i < a.segments.size(); ++i) {
    if (a.segments[i].segment.a != b.segments[i].segment.a ||
        a.segments[i].segment.b != b.segments[i].segment.b) {
      return false;
    }
  }
  for (size_t i = 0; i < a.victims.size(); ++i) {
    if (a.victims[i].position != b.victims[i].position) {
      return false;
    }
  }
  return true;
}

TEST(BuildingGeneratorTest, SameSeedSameBuildingOtherSeedOtherBuilding) {
  BuildingOptions options;
  options.seed = 7;
  const World a = GenerateBuilding(options), b = GenerateBuilding(options);
  EXPECT_TRUE(SameGeometry(a, b));
  options.seed = 8;
  EXPECT_FALSE(SameGeometry(a, GenerateBuilding(options)));
}

TEST(BuildingGeneratorTest, LargeBuildingHasRoomsVictimsAndFreeStarts) {
  BuildingOptions options;  // 200 x 200 m
  const World world = GenerateBuilding(options);
  EXPECT_GT(world.segments.size(), 1000u);
  EXPECT_EQ(world.victims.size(), 40u);
  ASSERT_EQ(world.robot_starts.size(), 16u);
  Vec2 lo, hi;
  world.Bounds(&lo, &hi);
  EXPECT_EQ(lo, Vec2(0, 0));
  EXPECT_EQ(hi, Vec2(200, 200));
  const SegmentIndex index(world.segments);
  for (const auto& start : world.robot_starts) {
    EXPECT_GT(index.Clearance(start.pose.position(), 1.0), 0.4) << start.id;
  }
  for (const auto& victim : world.victims) {
    EXPECT_GE(index.Clearance(victim.position, 1.0), 0.8) << victim.id;
  }
}

}  // namespace
}  // namespace saviour::simulator
