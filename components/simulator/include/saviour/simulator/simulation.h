// Simulation: the world in motion. Fixed time steps advance every robot (commands with a
// watchdog, kinematics, collisions, odometry, battery) and, when due, produce laser scans,
// odometry, battery states, radio measurements and ground truth through a listener. Time is
// simulated (starts at 0) and only moves in Step(), so a run is a pure function of the world,
// the options, the seed and the commands given at each step.
// Not thread-safe: call everything from one thread.
#ifndef SAVIOUR_SIMULATOR_SIMULATION_H_
#define SAVIOUR_SIMULATOR_SIMULATION_H_

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/simulator/battery.h"
#include "saviour/simulator/camera.h"
#include "saviour/simulator/diff_drive.h"
#include "saviour/simulator/laser.h"
#include "saviour/simulator/odometry.h"
#include "saviour/simulator/radio.h"
#include "saviour/simulator/segment_index.h"
#include "saviour/simulator/world.h"

namespace saviour::simulator {

struct SimulationOptions {
  int robots = 1;  // the world's first start poses; more are placed near the station
  uint64_t seed = 1;
  double step_s = 0.01;  // /clock ticks once per step
  DriveLimits drive;
  LaserOptions laser;
  OdometryNoise odometry;
  BatteryOptions battery;
  CameraOptions camera;
  double scan_rate_hz = 10;
  double odometry_rate_hz = 20;
  double battery_rate_hz = 1;
  double radio_rate_hz = 1;
  double ground_truth_rate_hz = 10;
  double command_timeout_s = 0.5;  // no command for this long: the robot stops
  bool laser_enabled = true;
  bool radio_enabled = true;
  bool camera_enabled = true;
  double coverage_cell_m = 0.5;  // resolution of the explored-area estimate
  // Searched area: explored cells that were also inside the camera's horizontal view within
  // this range (the victim node's reach, its localisation.max_range_m), i.e. where a victim
  // would have been seen.
  double search_range_m = 2.8;
};

// Receives what a step produces. Callbacks run inside Simulation::Step(); references are valid
// only during the call. Robots are numbered 0..robot_count()-1.
class SimulationListener {
 public:
  virtual ~SimulationListener() = default;
  virtual void OnClock(int64_t /*time_ns*/) {}
  virtual void OnScan(int /*robot*/, int64_t /*stamp_ns*/, const std::vector<float>& /*ranges_m*/) {
  }
  virtual void OnOdometry(int /*robot*/, int64_t /*stamp_ns*/, const Odometry& /*odometry*/) {}
  virtual void OnBattery(int /*robot*/, int64_t /*stamp_ns*/, const Battery& /*battery*/) {}
  // A camera frame; `raw` / `compressed` say which of the two image topics is due.
  virtual void OnImage(int /*robot*/, int64_t /*stamp_ns*/, const RgbImage& /*image*/, bool /*raw*/,
                       bool /*compressed*/) {}
  // signal_dbm and delivery_ratio: n x n row-major over radio_node_ids().
  virtual void OnRadio(int64_t /*stamp_ns*/, const std::vector<float>& /*signal_dbm*/,
                       const std::vector<float>& /*delivery_ratio*/) {}
  // Read the truth from the simulation (truth(), world(), explored_area_m2()).
  virtual void OnGroundTruth(int64_t /*stamp_ns*/) {}
  // A robot touched a wall or another robot in this step (one call per contact event, as
  // DriveState::collisions counts them); truth(), command() and command_time_ns() say how.
  virtual void OnContact(int /*robot*/, int64_t /*stamp_ns*/) {}
};

// Checks rates, step, limits and laser options; an error names the bad field.
Status Validate(const SimulationOptions& options);

class Simulation {
 public:
  // Fails on invalid options or when robots cannot be placed. `victim_textures` are the
  // camera's victim appearances (Camera).
  static Result<std::unique_ptr<Simulation>> Create(World world, const SimulationOptions& options,
                                                    std::vector<RgbaTexture> victim_textures = {});

  // Sets robot's velocity command; it holds for command_timeout_s of simulated time.
  void SetCommand(int robot, const VelocityCommand& command);

  // Scores a victim report at `position` (world frame, which is the mission's map frame): the
  // nearest victim within the world's scoring radius counts as found from now on. Returns its
  // index in world().victims, or -1 if no victim is that close.
  int ReportVictim(const Vec2& position);
  bool victim_found(int victim) const { return victim_found_[victim]; }

  // Advances one step and reports what is due to `listener` (may be null).
  void Step(SimulationListener* listener);

  int64_t time_ns() const { return time_ns_; }
  int64_t step_count() const { return steps_; }
  int robot_count() const { return static_cast<int>(robots_.size()); }
  const std::string& robot_id(int robot) const { return robots_[robot].id; }
  const Pose2& start_pose(int robot) const { return robots_[robot].start; }
  const DriveState& truth(int robot) const { return robots_[robot].drive; }
  // The velocity command in force and when it was given (-1: none yet).
  const VelocityCommand& command(int robot) const { return robots_[robot].command; }
  int64_t command_time_ns(int robot) const { return robots_[robot].command_time_ns; }
  const Odometry& odometry(int robot) const { return robots_[robot].odometry; }
  const Battery& battery(int robot) const { return robots_[robot].battery; }
  // Robot ids, then "station": the order of radio matrices.
  const std::vector<std::string>& radio_node_ids() const { return radio_node_ids_; }
  const World& world() const { return world_; }
  const SegmentIndex& index() const { return index_; }
  const Laser& laser() const { return laser_; }
  const RadioModel& radio() const { return radio_; }
  const Camera& camera() const { return camera_; }
  const SimulationOptions& options() const { return options_; }
  // Floor area (m^2) some robot's laser has swept so far.
  double explored_area_m2() const;
  double searched_area_m2() const;  // see SimulationOptions::search_range_m

 private:
  struct Robot {
    std::string id;
    Pose2 start;
    DriveState drive;
    std::mt19937_64 rng;  // this robot's own stream: noise does not depend on other robots
    Odometry odometry;
    Battery battery;
    VelocityCommand command;
    int64_t command_time_ns = -1;  // sim time of the last command; -1: none yet
    std::vector<float> ranges_m;
  };

  Simulation(World world, const SimulationOptions& options,
             std::vector<RgbaTexture> victim_textures);
  Status PlaceRobots();
  std::vector<Circle> OtherRobots(int robot) const;
  void MarkExplored(const Robot& robot);

  World world_;
  SimulationOptions options_;
  SegmentIndex index_;
  Laser laser_;
  RadioModel radio_;
  Camera camera_;
  RgbImage image_;
  std::mt19937_64 radio_rng_;
  std::vector<Robot> robots_;
  std::vector<std::string> radio_node_ids_;
  int64_t time_ns_ = 0;
  int64_t step_ns_;
  int64_t steps_ = 0;
  int scan_every_, odometry_every_, battery_every_, radio_every_, truth_every_;
  int image_every_, compressed_every_;
  std::vector<float> signal_dbm_, delivery_ratio_;
  std::vector<bool> victim_found_;
  // Explored-area grid over the world's bounds.
  Vec2 coverage_origin_{0, 0};
  int coverage_width_ = 0, coverage_height_ = 0;
  std::vector<uint8_t> covered_;
  int64_t covered_cells_ = 0;
  int64_t searched_cells_ = 0;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_SIMULATION_H_
