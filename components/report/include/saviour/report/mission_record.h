// MissionRecord: what a mission's recording says happened, as plain values (no DDS): the true
// and the estimated path of every robot, the victims the station heard of and the true ones,
// the explored area over time, the station's merged map, and how many samples of each routed
// topic left a robot and reached the station. tools/read_recording.cc fills it from an MCAP
// file; mission_score.h judges it.
#ifndef SAVIOUR_REPORT_MISSION_RECORD_H_
#define SAVIOUR_REPORT_MISSION_RECORD_H_

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace saviour::report {

using Vec2 = Eigen::Vector2d;

struct TimedPose {
  int64_t stamp_ns = 0;  // simulation time
  Vec2 position{0, 0};   // m
  double yaw_rad = 0;
};

struct RobotRecord {
  std::vector<TimedPose> truth;     // world frame (/sim/ground_truth), in time order
  std::vector<TimedPose> estimate;  // map frame (the robot's own /<robot>/pose), in time order
  uint32_t collisions = 0;          // the simulator's count in its last ground truth
};

// A VictimReport as the station received it: the latest report of each victim id.
struct ReportedVictim {
  std::string victim_id;
  std::string robot_id;
  int64_t stamp_ns = 0;
  Vec2 position{0, 0};  // map frame
  float confidence = 0;
  uint32_t evidence = 0;  // VictimReport_Constants EVIDENCE_* bits
  std::string detector;
  std::string jpeg;  // the snapshot, "" if none
};

struct TrueVictim {
  std::string id;
  Vec2 position{0, 0};  // world frame
};

struct ExploredSample {
  double time_s = 0;  // since the first ground truth
  double area_m2 = 0;
};

struct MapLine {
  std::string robot_id;  // whose segment it was first ("" when unknown)
  Vec2 start{0, 0}, end{0, 0};
};

// Samples of one routed topic: published on the robot's onboard domain, and received in the
// station's domain after crossing the emulated radio.
struct TopicFlow {
  std::string topic;
  uint64_t onboard = 0;
  uint64_t at_station = 0;
  uint64_t distinct_onboard = 0;  // distinct keys (victim ids) where that is what counts
  uint64_t distinct_at_station = 0;
};

struct MissionRecord {
  std::map<std::string, RobotRecord> robots;  // by robot id
  std::vector<ReportedVictim> victims;        // heard at the station, by victim id
  std::vector<TrueVictim> true_victims;
  std::vector<ExploredSample> explored;
  // The station's merged map (its last /station/markers); when the mission ran without a
  // station, the union of the robots' own last segment maps (map_from_station false).
  std::vector<MapLine> map;
  bool map_from_station = false;
  std::vector<TopicFlow> flows;
  double duration_s = 0;  // simulated time the ground truth covers
  int station_domain = -1;
  std::map<std::string, int> robot_domains;
};

}  // namespace saviour::report

#endif  // SAVIOUR_REPORT_MISSION_RECORD_H_
