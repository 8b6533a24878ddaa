#include "saviour/simulator/explorable_area.h"

#include <gtest/gtest.h>

#include <string>

#include "saviour/simulator/world_file.h"

namespace saviour::simulator {
namespace {

World TestRoom() {
  auto world =
      LoadWorldFile(std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds/test_room.yaml");
  EXPECT_TRUE(world.ok()) << world.status().message();
  return world.value();
}

TEST(ExplorableAreaTest, CountsTheReachableFloorOfTheTestRoom) {
  // 10 x 8 m inside the outer walls, both rooms reachable through the open door.
  const double area = ExplorableArea(TestRoom(), 0.5);
  EXPECT_GT(area, 70.0);
  EXPECT_LE(area, 84.0);
}

TEST(ExplorableAreaTest, AClosedDoorKeepsTheRoomBehindItOut) {
  auto world = ParseWorld(
      "name: two_rooms\nrobots:\n  - {id: robot1, pose: [1, 1, 0]}\nwalls:\n"
      "  - {polyline: [[0, 0], [8, 0], [8, 4], [0, 4]], closed: true}\n"
      "  - {from: [4, 0], to: [4, 1.5]}\n  - {from: [4, 2.5], to: [4, 4]}\n"
      "doors:\n  - {id: d, from: [4, 1.5], to: [4, 2.5], open: false}\n",
      "two_rooms.yaml");
  ASSERT_TRUE(world.ok()) << world.status().message();
  EXPECT_NEAR(ExplorableArea(world.value(), 0.5), 16.0, 0.01);
}

}  // namespace
}  // namespace saviour::simulator
