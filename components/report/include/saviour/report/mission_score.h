// ScoreMission: judges a MissionRecord against the true world — SLAM error per robot, victims
// found and false alarms, explored fraction over time, delivery over the radio. Pure; the
// figures are what the mission report (report_writer.h) and the scenario tests read.
#ifndef SAVIOUR_REPORT_MISSION_SCORE_H_
#define SAVIOUR_REPORT_MISSION_SCORE_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "saviour/report/mission_record.h"
#include "saviour/simulator/world.h"

namespace saviour::report {

struct RobotScore {
  std::string id;
  // Absolute trajectory error: RMS distance between each SLAM pose and the true pose at its
  // stamp (linearly interpolated). No alignment: the mission starts every robot's map at its
  // true start pose, so the map frame is the world frame and drift counts in full.
  double ate_rmse_m = 0;
  double max_error_m = 0;
  double final_error_m = 0;
  size_t matched_poses = 0;
  double distance_m = 0;  // true path length
  uint32_t collisions = 0;
};

struct VictimScore {
  std::string victim_id;  // the report's id
  std::string robot_id;
  Vec2 position{0, 0};
  double time_s = 0;            // the report's stamp: simulated seconds since the mission began
  std::string nearest_true_id;  // "" when the world has no victims
  double error_m = 0;           // to the nearest true victim
  bool true_positive = false;   // within the world's scoring radius of a true victim ...
  bool duplicate = false;       // ... that an earlier report already found
};

// When a true victim was before a robot's camera, within the detector's reach and not hidden
// by a wall: the chances the detector had, so a missed victim says whether it was never seen
// or seen and not recognised.
struct VictimSighting {
  std::string true_id;
  std::string posture;          // simulator::PostureName: "lying", "sitting" or "standing"
  bool found = false;           // some report found it (MissionScore::victims)
  double in_view_s = 0;         // robot-seconds in view, summed over the robots
  double first_in_view_s = -1;  // simulated seconds since the mission began; -1: never
  std::string first_seen_by;
  double nearest_view_m = 0;  // robot to victim, the nearest while in view (0 when never)
  double facing_view_s = 0;   // of in_view_s, upright and facing the lens within 90 degrees
};

struct MissionScore {
  std::vector<RobotScore> robots;
  std::vector<VictimScore> victims;
  int victims_total = 0;     // in the world
  int victims_found = 0;     // true victims some report found
  int true_positives = 0;    // reports, duplicates excluded
  int false_positives = 0;   // reports near no true victim
  double explorable_m2 = 0;  // simulator::ExplorableArea of the world
  double explored_m2 = 0;    // at the end
  double explored_fraction = 0;
  std::vector<std::pair<double, double>> explored_fraction_over_time;  // (s, fraction)
  std::vector<VictimSighting> sightings;                               // per true victim
  double sighting_reach_m = 0;  // ScoreOptions::detector_reach_m they used
  uint32_t collisions = 0;      // all robots
  double duration_s = 0;
};

struct ScoreOptions {
  double coverage_cell_m = 0.5;  // must match the simulator's (SimulationOptions)
  double laser_range_m = 20.0;
  double max_interpolation_gap_s = 0.5;  // truth samples further apart do not judge a pose
  // The robots' camera (simulator::CameraOptions) and how far the detector reports from
  // (victim_detection's localisation.max_range_m).
  double camera_fov_rad = 1.0471975511965976;
  double camera_mount_forward_m = 0.2;
  double detector_reach_m = 2.8;  // from the robot's centre
};

// The recording's true victims if it has them, else the world file's.
std::vector<TrueVictim> TrueVictims(const MissionRecord& record, const simulator::World& world);

MissionScore ScoreMission(const MissionRecord& record, const simulator::World& world,
                          const ScoreOptions& options = {});

nlohmann::json ToJson(const MissionScore& score);
nlohmann::json ToJson(const std::vector<TopicFlow>& flows);

}  // namespace saviour::report

#endif  // SAVIOUR_REPORT_MISSION_SCORE_H_
