#include "sim_node.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "conversion.h"
#include "saviour/dds/message_conversions.h"

namespace saviour::simulator {

Result<std::unique_ptr<SimNode>> SimNode::Create(std::unique_ptr<Simulation> simulation,
                                                 const SimNodeOptions& options) {
  std::unique_ptr<SimNode> node(new SimNode(std::move(simulation), options));
  if (Status s = node->Init(); !s.ok()) {
    return s;
  }
  return node;
}

Status SimNode::Init() {
  const int robots = simulation_->robot_count();
  for (int d = 0; d <= robots; ++d) {
    dds::NodeOptions options = options_.node;
    options.name = "simulator";
    options.namespace_.clear();
    options.domain_id = options_.domain_base + d;
    options.use_sim_time = false;  // this node makes the clock
    auto node = dds::Node::Create(options);
    if (!node.ok()) {
      return node.status();
    }
    Domain domain;
    domain.node = std::move(node).value();
    auto clock = domain.node->CreatePublisher<rosgraph_msgs::msg::Clock>("/clock", "clock");
    if (!clock.ok()) {
      return clock.status();
    }
    domain.clock = clock.value();
    auto matrix = domain.node->CreatePublisher<saviour_msgs::msg::SignalMatrix>(
        "/sim/signal_matrix", "state");
    if (!matrix.ok()) {
      return matrix.status();
    }
    domain.signal_matrix = matrix.value();
    executor_.Add(*domain.node);
    domains_.push_back(std::move(domain));
  }
  auto truth = domains_[0].node->CreatePublisher<saviour_msgs::msg::GroundTruth>(
      "/sim/ground_truth", "state");
  if (!truth.ok()) {
    return truth.status();
  }
  ground_truth_ = truth.value();

  robots_.resize(robots);
  for (int k = 0; k < robots; ++k) {
    dds::Node& node = *domains_[k + 1].node;
    const std::string prefix = "/" + simulation_->robot_id(k);
    RobotIo& io = robots_[k];
    auto scan = node.CreatePublisher<sensor_msgs::msg::LaserScan>(prefix + "/scan", "sensor_data");
    if (!scan.ok()) {
      return scan.status();
    }
    io.scan = scan.value();
    auto odom = node.CreatePublisher<nav_msgs::msg::Odometry>(prefix + "/odom", "sensor_data");
    if (!odom.ok()) {
      return odom.status();
    }
    io.odom = odom.value();
    auto battery =
        node.CreatePublisher<sensor_msgs::msg::BatteryState>(prefix + "/battery", "sensor_data");
    if (!battery.ok()) {
      return battery.status();
    }
    io.battery = battery.value();
    if (simulation_->options().camera_enabled) {
      auto image =
          node.CreatePublisher<sensor_msgs::msg::Image>(prefix + "/camera/image", "sensor_data");
      if (!image.ok()) {
        return image.status();
      }
      io.image = image.value();
      auto compressed = node.CreatePublisher<sensor_msgs::msg::CompressedImage>(
          prefix + "/camera/image/compressed", "sensor_data");
      if (!compressed.ok()) {
        return compressed.status();
      }
      io.compressed = compressed.value();
    }
    // Runs on the executor, i.e. between steps on the thread that steps the simulation.
    auto cmd_vel = node.CreateSubscription<geometry_msgs::msg::Twist>(
        prefix + "/cmd_vel", "teleop",
        [this, k](const geometry_msgs::msg::Twist& twist, const dds::SampleInfo&) {
          simulation_->SetCommand(k, FromTwist(twist));
        });
    if (!cmd_vel.ok()) {
      return cmd_vel.status();
    }
    io.cmd_vel = cmd_vel.value();
    // Victims count as found when a report reaches the station (as in RoboCup scoring).
    auto victims = domains_[0].node->CreateSubscription<saviour_msgs::msg::VictimReport>(
        prefix + "/victims", "events",
        [this](const saviour_msgs::msg::VictimReport& report, const dds::SampleInfo&) {
          simulation_->ReportVictim({report.position().x(), report.position().y()});
        });
    if (!victims.ok()) {
      return victims.status();
    }
    io.victims = victims.value();
  }
  return Status();
}

void SimNode::Report(const Status& status, const char* what) const {
  // A failed publish is logged and the simulation goes on; the next sample will try again.
  if (!status.ok()) {
    domains_[0].node->logger().Warn("{}: {}", what, status.message());
  }
}

double SimNode::Run() {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const int64_t end_ns = static_cast<int64_t>(options_.duration_s * 1e9);
  while (!dds::Executor::ShutdownRequested() && (end_ns <= 0 || simulation_->time_ns() < end_ns)) {
    executor_.SpinOnce(std::chrono::nanoseconds(0));
    simulation_->Step(this);
    if (options_.real_time_factor > 0) {
      const auto due = start + std::chrono::nanoseconds(static_cast<int64_t>(
                                   simulation_->time_ns() / options_.real_time_factor));
      // Wait for the step's wall time, serving cmd_vel samples meanwhile.
      for (auto now = Clock::now(); now < due && !dds::Executor::ShutdownRequested();
           now = Clock::now()) {
        executor_.SpinOnce(due - now);
      }
    }
  }
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void SimNode::OnClock(int64_t time_ns) {
  rosgraph_msgs::msg::Clock clock;
  clock.clock(dds::StampFromNs(time_ns));
  for (Domain& domain : domains_) {
    Report(domain.clock->Publish(clock), "/clock");
  }
}

void SimNode::OnScan(int robot, int64_t stamp_ns, const std::vector<float>& ranges_m) {
  RobotIo& io = robots_[robot];
  FillLaserScan(simulation_->laser(), ranges_m, stamp_ns, simulation_->robot_id(robot),
                1.0 / simulation_->options().scan_rate_hz, &io.scan_message);
  Report(io.scan->Publish(io.scan_message), "scan");
}

void SimNode::OnOdometry(int robot, int64_t stamp_ns, const Odometry& odometry) {
  Report(robots_[robot].odom->Publish(ToOdometry(odometry, stamp_ns, simulation_->robot_id(robot))),
         "odom");
}

void SimNode::OnBattery(int robot, int64_t stamp_ns, const Battery& battery) {
  Report(robots_[robot].battery->Publish(
             ToBatteryState(battery, stamp_ns, simulation_->robot_id(robot))),
         "battery");
}

void SimNode::OnImage(int robot, int64_t stamp_ns, const RgbImage& image, bool raw,
                      bool compressed) {
  RobotIo& io = robots_[robot];
  const std::string& id = simulation_->robot_id(robot);
  if (raw) {
    Report(io.image->Publish(ToImage(image, stamp_ns, id)), "camera/image");
  }
  if (compressed) {
    Report(io.compressed->Publish(ToCompressedImage(image, stamp_ns, id, options_.jpeg_quality)),
           "camera/image/compressed");
  }
}

void SimNode::OnRadio(int64_t stamp_ns, const std::vector<float>& signal_dbm,
                      const std::vector<float>& delivery_ratio) {
  const auto matrix = ToSignalMatrix(simulation_->radio_node_ids(), signal_dbm, delivery_ratio,
                                     simulation_->radio().parameters().cutoff_dbm, stamp_ns);
  for (Domain& domain : domains_) {
    Report(domain.signal_matrix->Publish(matrix), "signal_matrix");
  }
}

void SimNode::OnGroundTruth(int64_t stamp_ns) {
  Report(ground_truth_->Publish(ToGroundTruth(*simulation_, stamp_ns)), "ground_truth");
}

void SimNode::OnContact(int robot, int64_t stamp_ns) {
  // What a user chasing a collision needs: where, how fast, and how stale the command was
  // (the watchdog holds a command for command_timeout_s).
  const DriveState& truth = simulation_->truth(robot);
  const VelocityCommand& command = simulation_->command(robot);
  domains_[0].node->logger().Warn(
      "contact {}: {} at t={:.2f} s, ({:.2f}, {:.2f}) heading {:.0f} deg, commanded {:.2f} m/s "
      "{:.2f} rad/s {:.2f} s ago",
      truth.collisions, simulation_->robot_id(robot), stamp_ns * 1e-9, truth.pose.x_m,
      truth.pose.y_m, truth.pose.yaw_rad * 180 / M_PI, command.linear_mps, command.angular_radps,
      (stamp_ns - simulation_->command_time_ns(robot)) * 1e-9);
}

}  // namespace saviour::simulator
