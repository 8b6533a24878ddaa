#include "saviour/simulator/world_file.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace saviour::simulator {
namespace {

constexpr const char* kRoom = R"(name: room
wall_thickness_m: 0.2
radio: {path_loss_exponent: 2.0, noise_stddev_db: 1.5}
station: [1, 1]
robots:
  - {id: robot1, pose: [2, 2, 1.5]}
walls:
  - {polyline: [[0, 0], [6, 0], [6, 4], [0, 4]], closed: true}
  - {from: [3, 0], to: [3, 1.5]}
obstacles:
  - {box: {center: [4.5, 2], size: [1, 0.5]}}
debris:
  - {polygon: [[1, 3], [1.5, 3], [1.2, 3.4]]}
doors:
  - {id: door1, from: [3, 1.5], to: [3, 2.5], open: false}
  - {id: door2, from: [3, 2.5], to: [3, 4]}
victims:
  - {id: v1, position: [5, 3], yaw_rad: 0.5, posture: sitting, appearance: 2}
)";

TEST(WorldFileTest, ParsesEveryKindOfElement) {
  auto world = ParseWorld(kRoom, "room.yaml");
  ASSERT_TRUE(world.ok()) << world.status().message();
  EXPECT_EQ(world->name, "room");
  EXPECT_EQ(world->wall_thickness_m, 0.2);
  EXPECT_EQ(world->radio.path_loss_exponent, 2.0);
  EXPECT_EQ(world->radio.noise_stddev_db, 1.5);
  EXPECT_EQ(world->radio.p0_dbm, -49.67);  // default kept
  EXPECT_EQ(world->station_position, Vec2(1, 1));
  ASSERT_EQ(world->robot_starts.size(), 1u);
  EXPECT_EQ(world->robot_starts[0].pose.yaw_rad, 1.5);
  // 4 room walls + 1 wall + 4 box sides + 3 debris sides + 1 closed door.
  ASSERT_EQ(world->segments.size(), 13u);
  int debris = 0, doors = 0;
  for (const auto& s : world->segments) {
    debris += s.kind == SurfaceKind::kDebris;
    doors += s.kind == SurfaceKind::kDoor;
  }
  EXPECT_EQ(debris, 3);
  EXPECT_EQ(doors, 1);
  ASSERT_EQ(world->doors.size(), 2u);
  EXPECT_FALSE(world->doors[0].open);
  EXPECT_TRUE(world->doors[1].open);
  ASSERT_EQ(world->victims.size(), 1u);
  EXPECT_EQ(world->victims[0].posture, Posture::kSitting);
  EXPECT_EQ(world->victims[0].appearance_id, 2);
}

// Each case: the file text, then the start of the expected error.
struct BadCase {
  const char* text;
  const char* error;
};

class WorldFileErrorTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(WorldFileErrorTest, NamesFileLineAndReason) {
  auto world = ParseWorld(GetParam().text, "bad.yaml");
  ASSERT_FALSE(world.ok());
  EXPECT_EQ(world.status().message().rfind(GetParam().error, 0), 0u)
      << "got: " << world.status().message();
}

INSTANTIATE_TEST_SUITE_P(
    Cases, WorldFileErrorTest,
    ::testing::Values(
        BadCase{"name: x\nwalls:\n  - {from: [0, 0], to: [1]}\n",
                "bad.yaml:3: walls[0].to: expected [x, y]"},
        BadCase{"name: x\nwals: []\n", "bad.yaml:2: world: unknown key 'wals'"},
        BadCase{"walls:\n  - {from: [0, 0], to: [1, zero]}\n",
                "bad.yaml:2: walls[0].to[1]: expected a number, got 'zero'"},
        BadCase{"walls:\n  - {from: [0, 0]}\n", "bad.yaml:2: walls[0]: missing 'to'"},
        BadCase{"walls:\n  - {from: [0, 0], to: [1, 1], polygon: [[0, 0]]}\n",
                "bad.yaml:2: walls[0]: give exactly one of"},
        BadCase{"victims:\n  - id: v1\n    position: [1, 1]\n    posture: floating\n",
                "bad.yaml:4: victims[0].posture: expected lying, sitting or standing"},
        BadCase{"robots:\n  - {id: r, pose: [0, 0]}\n  - {id: r, pose: [1, 0]}\n",
                "bad.yaml:3: robots[1].id: duplicate id 'r'"},
        BadCase{"radio:\n  path_loss_exponent: -1\n",
                "bad.yaml:2: radio.path_loss_exponent: must be > 0"},
        BadCase{"wall_thickness_m: -0.1\n", "bad.yaml:1: world.wall_thickness_m: must be >= 0"},
        BadCase{"radio: {max_walls: 2.5}\n", "bad.yaml:1: radio.max_walls: expected a whole"},
        BadCase{"name: x\nwalls: [\n  {from: [0, 0]\n", "bad.yaml:4: "},  // YAML syntax
        BadCase{"- just\n- a list\n", "bad.yaml:1: expected a map at the top level"},
        BadCase{"generator: {kind: maze}\n", "bad.yaml:1: generator.kind: unknown generator"}));

TEST(WorldFileTest, MissingFileIsAnError) {
  auto world = LoadWorldFile("/nonexistent/world.yaml");
  ASSERT_FALSE(world.ok());
  EXPECT_EQ(world.status().message(), "/nonexistent/world.yaml: cannot open world file");
}

TEST(WorldFileTest, GeneratorSectionBuildsARandomBuilding) {
  auto world = ParseWorld(
      "name: big\ngenerator: {kind: random_building, width_m: 60, "
      "height_m: 50, seed: 3, victims: 5, robot_starts: 2}\n",
      "big.yaml");
  ASSERT_TRUE(world.ok()) << world.status().message();
  EXPECT_EQ(world->name, "big");
  EXPECT_EQ(world->victims.size(), 5u);
  EXPECT_EQ(world->robot_starts.size(), 2u);
  EXPECT_GT(world->segments.size(), 20u);
}

TEST(WorldFileTest, ShippedWorldsLoad) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(SAVIOUR_SOURCE_DIR "/launch_configs/worlds")) {
    if (entry.path().extension() != ".yaml") {
      continue;
    }
    auto world = LoadWorldFile(entry.path().string());
    ASSERT_TRUE(world.ok()) << world.status().message();
    EXPECT_FALSE(world->segments.empty()) << entry.path();
    EXPECT_FALSE(world->robot_starts.empty()) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 4);
}

}  // namespace
}  // namespace saviour::simulator
