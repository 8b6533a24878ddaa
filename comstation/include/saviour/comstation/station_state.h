// StationState: everything the operator sees, in one place — each robot's pose, trajectory,
// status, camera, links and routes, the merged map (map_merger.h) and its raster, the victim
// registry — and the JSON the web page gets from it. The DDS side writes into it, the web
// server reads from it; every public method locks, so it is thread-safe.
//
// Updates to the browser are deltas against a per-client Cursor: trajectory points the
// client has not seen, victims changed since its revision, the merged map and the raster only
// when their versions moved. The WebSocket message format is in docs/STATION.md.
#ifndef SAVIOUR_COMSTATION_STATION_STATE_H_
#define SAVIOUR_COMSTATION_STATION_STATE_H_

#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "saviour/comstation/map_alignment.h"
#include "saviour/comstation/map_merger.h"
#include "saviour/comstation/map_raster.h"
#include "saviour/comstation/victim_registry.h"

namespace saviour::comstation {

struct RobotStatusInfo {
  int mode = 0;
  double battery_fraction = NAN;
  double battery_voltage = NAN;
  int health = 0;
  std::string health_detail;
  uint32_t collisions = 0;
  uint32_t last_command_id = 0;
};

struct Link {
  std::string from, to;
  double signal_dbm = 0;
  double quality = 0;
};

struct Route {
  std::string owner, destination, next_hop;
  double cost = 0;
  std::vector<std::string> path;
};

struct StationStateOptions {
  std::vector<std::string> robots;
  VictimRegistryOptions victims;
  FusionOptions fusion;
  RasterOptions raster;
  double trajectory_step_m = 0.1;  // a pose this far from the last kept one is appended
  size_t max_trajectory_points = 20000;
  double robot_lost_after_s = 3.0;         // no status for this long (station clock): lost
  std::vector<std::string> unknown_start;  // robots to align to the others' map
  // Segments this close to any robot's trajectory are teammates seen by a laser, not walls
  // (DropSegmentsOnTrajectories); 0 keeps them.
  double ghost_radius_m = 0.33;
  std::optional<Vec2> station_position;  // map frame, for drawing its links; unknown if unset
  AlignmentOptions alignment;
};

// What one browser has already received.
struct Cursor {
  std::map<std::string, size_t> trajectory_sent;
  uint64_t map_version = ~uint64_t{0};
  uint64_t grid_version = 0;
  uint64_t victim_revision = 0;
  uint64_t network_version = ~uint64_t{0};
  std::map<std::string, uint64_t> camera_sent;
};

class StationState {
 public:
  explicit StationState(StationStateOptions options);

  const std::vector<std::string>& robots() const { return options_.robots; }
  bool IsRobot(const std::string& id) const;

  // Inputs (any thread). Each returns false if the input was rejected as malformed.
  bool OnPose(const std::string& robot, const Pose2& pose, int64_t stamp_ns);
  bool OnStatus(const std::string& robot, const RobotStatusInfo& status, int64_t now_ns);
  SegmentUpdate OnSegments(const std::string& robot, uint32_t sequence, const Pose2& robot_pose,
                           const std::vector<Segment>& segments);
  bool OnSegmentMap(const std::string& robot, uint32_t last_sequence,
                    const std::vector<Segment>& segments);
  Result<VictimUpdate> OnVictim(VictimObservation observation, std::string* warning = nullptr);
  void OnCamera(const std::string& robot, std::vector<uint8_t> jpeg);
  // Navigation force components (name -> vector, N), when the station can see them.
  void OnForces(const std::string& robot, std::map<std::string, Vec2> forces);
  void OnLinks(const std::string& node, std::vector<Link> links);
  void OnRoutes(const std::string& owner, std::vector<Route> routes);
  void SetNow(int64_t now_ns);

  // Operator decisions on victims.
  Status ConfirmVictim(const std::string& id);
  Status RejectVictim(const std::string& id);
  // The victim as a report to publish on /station/victims after a decision.
  std::optional<VictimObservation> VictimAsReport(const std::string& id) const;

  // Periodic work (the node's map timer): fuses the map, tries pending alignments,
  // rasterises. Returns the grid it made.
  OccupancyGrid RefreshMap();

  // The transform of a robot's own frame into the merged map (identity unless aligned).
  Rigid2 MapFromRobot(const std::string& robot) const;
  bool Aligned(const std::string& robot) const;

  // JSON for the browser: `hello` once, then `Update` deltas (null if nothing changed).
  nlohmann::json Hello(bool orders_allowed) const;
  nlohmann::json Update(Cursor* cursor) const;
  // The whole state, for /state.json and tests.
  nlohmann::json Snapshot() const;

  std::optional<std::vector<uint8_t>> Camera(const std::string& robot) const;
  std::vector<uint8_t> MapPng() const;
  std::vector<uint8_t> OverlayPng() const;
  std::string MapSvg() const;
  std::vector<MergedSegment> Merged() const;
  // Current robot poses (known ones) and non-rejected victims, for markers.
  std::vector<std::pair<std::string, Pose2>> RobotPoses() const;
  std::vector<std::pair<std::string, Vec2>> VictimPositions() const;
  OccupancyGrid Grid() const;

  // The score and the mission clock (sim time since the first input).
  double Score() const;
  int64_t MissionTimeNs() const;

 private:
  double ScoreLocked() const;
  int64_t MissionTimeLocked() const;
  struct Robot {
    int index = 0;
    std::optional<Pose2> pose;  // merged map frame
    int64_t pose_stamp_ns = 0;
    std::vector<Vec2> trajectory;
    std::optional<RobotStatusInfo> status;
    int64_t status_ns = 0;
    std::vector<uint8_t> camera;
    uint64_t camera_seq = 0;
    std::map<std::string, Vec2> forces;
    std::vector<Segment> latest_view;  // last MapSegment's segments, merged map frame
    bool aligned = false;              // for unknown-start robots: transform found
    std::string alignment_note;
  };
  nlohmann::json RobotJson(const std::string& id, const Robot& r, size_t from) const;
  nlohmann::json VictimJson(const Victim& v) const;
  nlohmann::json NetworkJson() const;
  bool Unknown(const std::string& robot) const;

  StationStateOptions options_;
  mutable std::mutex mutex_;
  std::map<std::string, Robot> robots_;
  MapMerger merger_;
  VictimRegistry registry_;
  std::map<std::string, std::vector<Link>> links_;
  std::map<std::string, std::vector<Route>> routes_;
  uint64_t network_version_ = 0;
  std::vector<MergedSegment> merged_;
  uint64_t merged_version_ = 0;
  OccupancyGrid grid_;
  std::vector<uint8_t> overlay_png_;
  uint64_t grid_version_ = 0;
  uint64_t grid_input_version_ = ~uint64_t{0};
  int64_t now_ns_ = 0;
  int64_t start_ns_ = 0;
  double free_area_m2_ = 0;
  size_t ghost_segments_ = 0;  // dropped by the last refresh
};

// An order from the browser, validated.
struct Order {
  enum class Kind { kGoal, kPath, kTeleop, kMode, kStop, kResume, kConfirm, kReject };
  Kind kind = Kind::kStop;
  std::string robot;  // "all" for kStop; empty for victim decisions
  Vec2 goal = Vec2::Zero();
  std::vector<Vec2> path;
  double linear_mps = 0, angular_radps = 0;
  int mode = 0;
  std::string victim;
};

struct OrderLimits {
  double max_coordinate_m = 10000;
  size_t max_path_points = 500;
  double max_linear_mps = 2.0;
  double max_angular_radps = 3.0;
};

// Parses one browser message {"op": ..., ...}. Errors name the problem: unknown op, unknown
// robot, missing or non-finite numbers, too long a path, unknown mode.
Result<Order> ParseOrder(const nlohmann::json& message, const std::vector<std::string>& robots,
                         const OrderLimits& limits = {});
// RobotStatus modes by name ("explore", "idle", ...), and back.
std::optional<int> ModeFromName(const std::string& name);
const char* ModeName(int mode);

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_STATION_STATE_H_
