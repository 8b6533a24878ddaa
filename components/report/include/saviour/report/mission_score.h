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
  uint32_t collisions = 0;                                             // all robots
  double duration_s = 0;
};

struct ScoreOptions {
  double coverage_cell_m = 0.5;  // must match the simulator's (SimulationOptions)
  double laser_range_m = 20.0;
  double max_interpolation_gap_s = 0.5;  // truth samples further apart do not judge a pose
};

MissionScore ScoreMission(const MissionRecord& record, const simulator::World& world,
                          const ScoreOptions& options = {});

nlohmann::json ToJson(const MissionScore& score);
nlohmann::json ToJson(const std::vector<TopicFlow>& flows);

}  // namespace saviour::report

#endif  // SAVIOUR_REPORT_MISSION_SCORE_H_
