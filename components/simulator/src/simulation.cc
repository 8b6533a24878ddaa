#include "saviour/simulator/simulation.h"

#include <algorithm>
#include <cmath>

namespace saviour::simulator {

namespace {

// Bits of a coverage cell (covered_).
constexpr uint8_t kExplored = 1;
constexpr uint8_t kSearched = 2;

// A generator seeded from (seed, stream, robot), so each robot's noise is independent of how
// many robots there are and of the order they are stepped in.
std::mt19937_64 Stream(uint64_t seed, uint32_t stream, uint32_t robot) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), stream, robot};
  return std::mt19937_64(seq);
}

int EverySteps(double rate_hz, double step_s) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * step_s))));
}

constexpr uint32_t kRobotStream = 1;
constexpr uint32_t kRadioStream = 2;

}  // namespace

Status Validate(const SimulationOptions& o) {
  if (o.robots < 1 || o.robots > 64) {
    return Status::Error("robots must be in 1..64");
  }
  if (!(o.step_s > 0 && o.step_s <= 0.1)) {
    return Status::Error("step_s must be in (0, 0.1]");
  }
  for (auto [name, rate] : {std::pair{"scan_rate_hz", o.scan_rate_hz},
                            {"odometry_rate_hz", o.odometry_rate_hz},
                            {"battery_rate_hz", o.battery_rate_hz},
                            {"radio_rate_hz", o.radio_rate_hz},
                            {"ground_truth_rate_hz", o.ground_truth_rate_hz}}) {
    if (!(rate > 0 && rate <= 1 / o.step_s)) {
      return Status::Error(std::string(name) + " must be > 0 and at most one per step");
    }
  }
  if (!(o.command_timeout_s > 0)) {
    return Status::Error("command_timeout_s must be > 0");
  }
  if (!(o.drive.radius_m > 0 && o.drive.max_linear_mps > 0 && o.drive.max_angular_radps > 0 &&
        o.drive.max_linear_accel_mps2 > 0 && o.drive.max_angular_accel_radps2 > 0)) {
    return Status::Error("drive limits must be > 0");
  }
  if (!(o.coverage_cell_m > 0)) {
    return Status::Error("coverage_cell_m must be > 0");
  }
  if (!(o.search_range_m > 0 && std::isfinite(o.search_range_m))) {
    return Status::Error("search_range_m must be a finite number > 0");
  }
  for (double rate : {o.camera.image_rate_hz, o.camera.compressed_rate_hz}) {
    if (rate > 1 / o.step_s) {
      return Status::Error("camera rates must be at most one per step");
    }
  }
  if (Status s = Validate(o.camera); !s.ok()) {
    return s;
  }
  return Validate(o.laser);
}

Simulation::Simulation(World world, const SimulationOptions& options,
                       std::vector<RgbaTexture> victim_textures)
    : world_(std::move(world)),
      options_(options),
      index_(world_.segments, 1.0, world_.wall_thickness_m),
      laser_(options.laser),
      radio_(world_.radio, index_),
      camera_(options.camera, std::move(victim_textures)),
      radio_rng_(Stream(options.seed, kRadioStream, 0)),
      step_ns_(std::llround(options.step_s * 1e9)),
      scan_every_(EverySteps(options.scan_rate_hz, options.step_s)),
      odometry_every_(EverySteps(options.odometry_rate_hz, options.step_s)),
      battery_every_(EverySteps(options.battery_rate_hz, options.step_s)),
      radio_every_(EverySteps(options.radio_rate_hz, options.step_s)),
      truth_every_(EverySteps(options.ground_truth_rate_hz, options.step_s)),
      image_every_(EverySteps(options.camera.image_rate_hz, options.step_s)),
      compressed_every_(EverySteps(options.camera.compressed_rate_hz, options.step_s)) {
  Vec2 lo, hi;
  world_.Bounds(&lo, &hi);
  coverage_origin_ = lo;
  coverage_width_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / options.coverage_cell_m)) + 1;
  coverage_height_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / options.coverage_cell_m)) + 1;
  covered_.assign(static_cast<size_t>(coverage_width_) * coverage_height_, 0);
  victim_found_.assign(world_.victims.size(), false);
}

Result<std::unique_ptr<Simulation>> Simulation::Create(World world,
                                                       const SimulationOptions& options,
                                                       std::vector<RgbaTexture> victim_textures) {
  if (Status s = Validate(options); !s.ok()) {
    return s;
  }
  std::unique_ptr<Simulation> sim(
      new Simulation(std::move(world), options, std::move(victim_textures)));
  if (Status s = sim->PlaceRobots(); !s.ok()) {
    return s;
  }
  return sim;
}

Status Simulation::PlaceRobots() {
  std::vector<RobotStart> starts(
      world_.robot_starts.begin(),
      world_.robot_starts.begin() + std::min<size_t>(options_.robots, world_.robot_starts.size()));
  // More robots than start poses: free spots on a spiral around the station.
  const double r = options_.drive.radius_m;
  auto free = [&](const Vec2& p) {
    if (index_.Clearance(p, r + 0.3) < r + 0.2) {
      return false;
    }
    for (const auto& s : starts) {
      if ((s.pose.position() - p).norm() < 2 * r + 0.3) {
        return false;
      }
    }
    return true;
  };
  int next_number = 1;
  for (double step = 0; static_cast<int>(starts.size()) < options_.robots && step < 20000; ++step) {
    const double angle = step * 0.5, radius = 0.8 + 0.12 * step;
    const Vec2 p = world_.station_position + radius * Vec2(std::cos(angle), std::sin(angle));
    if (!free(p)) {
      continue;
    }
    std::string id;
    do {
      id = "robot" + std::to_string(next_number++);
    } while (
        std::any_of(starts.begin(), starts.end(), [&](const RobotStart& s) { return s.id == id; }));
    starts.push_back({id, {p.x(), p.y(), 0.0}});
  }
  if (static_cast<int>(starts.size()) < options_.robots) {
    return Status::Error("world '" + world_.name + "': no free place for " +
                         std::to_string(options_.robots) + " robots near the station");
  }
  for (size_t k = 0; k < starts.size(); ++k) {
    std::mt19937_64 rng = Stream(options_.seed, kRobotStream, static_cast<uint32_t>(k));
    Odometry odometry(options_.odometry, &rng);
    DriveState drive;
    drive.pose = starts[k].pose;
    robots_.push_back(Robot{
        starts[k].id, starts[k].pose, drive, rng, odometry, Battery(options_.battery), {}, -1, {}});
    radio_node_ids_.push_back(starts[k].id);
  }
  radio_node_ids_.push_back("station");
  return Status();
}

int Simulation::ReportVictim(const Vec2& position) {
  int nearest = -1;
  double nearest_m = world_.victim_scoring_radius_m;
  for (size_t i = 0; i < world_.victims.size(); ++i) {
    const double d = (world_.victims[i].position - position).norm();
    if (d <= nearest_m) {
      nearest = static_cast<int>(i);
      nearest_m = d;
    }
  }
  if (nearest >= 0) {
    victim_found_[nearest] = true;
  }
  return nearest;
}

void Simulation::SetCommand(int robot, const VelocityCommand& command) {
  robots_[robot].command = command;
  robots_[robot].command_time_ns = time_ns_;
}

std::vector<Circle> Simulation::OtherRobots(int robot) const {
  std::vector<Circle> others;
  others.reserve(robots_.size());
  for (int k = 0; k < robot_count(); ++k) {
    if (k != robot) {
      others.push_back({robots_[k].drive.pose.position(), options_.drive.radius_m});
    }
  }
  return others;
}

void Simulation::Step(SimulationListener* listener) {
  const double dt = options_.step_s;
  const int64_t timeout_ns = std::llround(options_.command_timeout_s * 1e9);
  for (int k = 0; k < robot_count(); ++k) {
    Robot& robot = robots_[k];
    VelocityCommand command;
    if (robot.command_time_ns >= 0 && time_ns_ - robot.command_time_ns < timeout_ns &&
        !robot.battery.empty()) {
      command = robot.command;
    }
    const uint32_t contacts = robot.drive.collisions;
    const WheelMotion wheels =
        StepDiffDrive(options_.drive, command, dt, index_, OtherRobots(k), &robot.drive);
    if (robot.drive.collisions != contacts && listener) listener->OnContact(k, time_ns_ + step_ns_);
    robot.odometry.Update(wheels, dt, &robot.rng);
    robot.battery.Drain(dt, robot.drive.linear_mps, robot.drive.angular_radps);
  }
  time_ns_ += step_ns_;
  ++steps_;
  if (listener) {
    listener->OnClock(time_ns_);
  }

  for (int k = 0; k < robot_count(); ++k) {
    Robot& robot = robots_[k];
    if (options_.laser_enabled && steps_ % scan_every_ == 0) {
      laser_.Scan(index_, robot.drive.pose, OtherRobots(k), &robot.rng, &robot.ranges_m);
      MarkExplored(robot);
      if (listener) {
        listener->OnScan(k, time_ns_, robot.ranges_m);
      }
    }
    if (listener && steps_ % odometry_every_ == 0) {
      listener->OnOdometry(k, time_ns_, robot.odometry);
    }
    if (listener && steps_ % battery_every_ == 0) {
      listener->OnBattery(k, time_ns_, robot.battery);
    }
    const bool raw = steps_ % image_every_ == 0, compressed = steps_ % compressed_every_ == 0;
    // Frames are rendered only for a listener: they are pure output, no state depends on them.
    if (listener && options_.camera_enabled && (raw || compressed)) {
      camera_.Render(world_, index_, robot.drive.pose, &image_, OtherRobots(k));
      listener->OnImage(k, time_ns_, image_, raw, compressed);
    }
  }
  if (options_.radio_enabled && steps_ % radio_every_ == 0) {
    std::vector<Vec2> nodes;
    for (const Robot& robot : robots_) {
      nodes.push_back(robot.drive.pose.position());
    }
    nodes.push_back(world_.station_position);
    radio_.Measure(nodes, &radio_rng_, &signal_dbm_, &delivery_ratio_);
    if (listener) {
      listener->OnRadio(time_ns_, signal_dbm_, delivery_ratio_);
    }
  }
  if (listener && steps_ % truth_every_ == 0) {
    listener->OnGroundTruth(time_ns_);
  }
}

void Simulation::MarkExplored(const Robot& robot) {
  // Every few beams is enough at this resolution; walk each from the sensor to its return.
  const LaserOptions& laser = laser_.options();
  const int stride = std::max(1, laser.beams / 90);
  const double cell = options_.coverage_cell_m;
  const Pose2& pose = robot.drive.pose;
  for (int i = 0; i < laser.beams; i += stride) {
    const double bearing = laser_.angle_min_rad() + i * laser_.angle_increment_rad();
    const double angle = pose.yaw_rad + bearing;
    const Vec2 direction(std::cos(angle), std::sin(angle));
    // The camera looks along the robot's heading (camera.h).
    const bool in_view = std::abs(bearing) <= options_.camera.horizontal_fov_rad / 2;
    // Short of the return by 5 noise deviations: a noisy return lies up to a few cm behind the
    // surface, and a step there would mark the cell on its far side (the other room, outside).
    const double range = robot.ranges_m[i] - 5 * laser.range_noise_stddev_m;
    for (double t = 0; t < range; t += cell / 2) {
      const Vec2 p = pose.position() + t * direction - coverage_origin_;
      const int x = static_cast<int>(std::floor(p.x() / cell));
      const int y = static_cast<int>(std::floor(p.y() / cell));
      if (x < 0 || y < 0 || x >= coverage_width_ || y >= coverage_height_) {
        break;
      }
      uint8_t& c = covered_[static_cast<size_t>(y) * coverage_width_ + x];
      if (!(c & kExplored)) {
        c |= kExplored;
        ++covered_cells_;
      }
      if (in_view && t <= options_.search_range_m && !(c & kSearched)) {
        c |= kSearched;
        ++searched_cells_;
      }
    }
  }
}

double Simulation::explored_area_m2() const {
  return covered_cells_ * options_.coverage_cell_m * options_.coverage_cell_m;
}

double Simulation::searched_area_m2() const {
  return searched_cells_ * options_.coverage_cell_m * options_.coverage_cell_m;
}

}  // namespace saviour::simulator
