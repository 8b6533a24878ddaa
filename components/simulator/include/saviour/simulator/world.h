// World: the static scene a simulation runs in — walls, obstacles, debris and closed doors as
// line segments, victims, robot start poses, the operator station and the radio parameters.
// Loaded from launch_configs/worlds/*.yaml (world_file.h) or generated (building_generator.h).
// A plain value; thread-compatible.
#ifndef SAVIOUR_SIMULATOR_WORLD_H_
#define SAVIOUR_SIMULATOR_WORLD_H_

#include <cstdint>
#include <string>
#include <vector>

#include "saviour/simulator/geometry.h"

namespace saviour::simulator {

// What a segment belongs to. Every kind stops robots and laser beams; debris does not count as
// a wall for the radio model (rubble is small and low next to a wall).
enum class SurfaceKind : uint8_t { kWall, kObstacle, kDebris, kDoor };

struct WorldSegment {
  Segment segment;
  SurfaceKind kind = SurfaceKind::kWall;
};

// Values match saviour_msgs VictimTruth_Constants POSTURE_*.
enum class Posture : uint8_t { kLying = 0, kSitting = 1, kStanding = 2 };

// "lying", "sitting" or "standing" (the world file's words); "?" for any other value.
const char* PostureName(Posture posture);

struct Victim {
  std::string id;
  Vec2 position{0, 0};  // m, world frame
  double yaw_rad = 0;   // the way the head points (lying) or the body faces
  Posture posture = Posture::kLying;
  int appearance_id = 0;  // which texture the camera draws the victim with
};

// A door. Closed doors are also in World::segments (kind kDoor); open ones are only a gap.
struct Door {
  std::string id;
  Segment segment;
  bool open = true;
};

struct RobotStart {
  std::string id;  // "robot1", ...
  Pose2 pose;      // world frame
};

// USARSim's WSS propagation model (radio.h); the defaults are USARSim's.
struct RadioParameters {
  double p0_dbm = -49.67;              // signal at the reference distance
  double d0_m = 2.0;                   // reference distance
  double path_loss_exponent = 1.0;     // n, set per world
  double wall_attenuation_db = 6.325;  // WAF, per wall crossed
  int max_walls = 5;                   // Wmax: walls beyond this add nothing
  double cutoff_dbm = -93.0;           // a link exists only while signal >= this
  double noise_stddev_db = 2.0;        // Gaussian noise of one measurement
  double lossy_margin_db = 6.0;        // delivery ratio ramps 0 -> 1 from cutoff to cutoff + this
};

struct World {
  std::string name;
  std::string source;  // file it was read from, or "generated:..."
  std::vector<WorldSegment> segments;
  std::vector<Door> doors;
  std::vector<Victim> victims;
  std::vector<RobotStart> robot_starts;
  Vec2 station_position{0, 0};
  RadioParameters radio;
  double wall_height_m = 2.5;
  // Every segment (wall, obstacle, debris, closed door) is a solid this thick around its line,
  // for the laser, the camera and collisions: a wall seen end-on still returns beams, as
  // USARSim's do. The radio counts the lines.
  double wall_thickness_m = 0.1;
  double victim_scoring_radius_m = 1.0;  // a report this close finds a victim

  // Axis-aligned box around every segment, victim, start pose and the station.
  void Bounds(Vec2* min, Vec2* max) const;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_WORLD_H_
