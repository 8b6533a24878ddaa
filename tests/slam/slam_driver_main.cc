// slam_driver: a scripted robot driver for the SLAM process test. Navigation does not exist
// yet, so it steers one robot along a list of waypoints with a line-following controller on
// the simulator's ground truth (station domain), publishes cmd_vel (robot domain), and scores
// what the SLAM node publishes meanwhile: every /<robot>/pose against the ground truth of the
// same stamp, the /<robot>/map_segments sequence, and finally the /<robot>/segment_map.
// Prints one JSON line on stdout; exit code 0 if the route was driven, 1 if not, 2 on bad
// arguments.
//
//   slam_driver --station-domain 65 --robot-domain 66 --robot robot1
//               --route "5,15 12,15 12,9" [--speed 0.5] [--timeout 150]

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/message_conversions.h"
#include "saviour/dds/node.h"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Pose {
  double x = 0, y = 0, yaw = 0;
};

double Wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

// Yaw of a ground-truth or SLAM orientation (both are unit quaternions about z).
double Yaw(const geometry_msgs::msg::Quaternion& q) {
  double yaw = 0.0;
  saviour::dds::YawFromQuaternion(q, &yaw);
  return yaw;
}

int64_t Ns(const builtin_interfaces::msg::Time& t) { return saviour::dds::StampToNs(t); }

bool ParseRoute(const std::string& text, std::vector<std::pair<double, double>>* route) {
  std::stringstream in(text);
  for (std::string item; in >> item;) {
    const size_t comma = item.find(',');
    if (comma == std::string::npos) return false;
    try {
      route->emplace_back(std::stod(item.substr(0, comma)), std::stod(item.substr(comma + 1)));
    } catch (const std::exception&) {
      return false;
    }
  }
  return !route->empty();
}

std::unique_ptr<saviour::dds::Node> MakeNode(const char* name, int domain) {
  saviour::dds::NodeOptions options;
  options.name = name;
  options.domain_id = domain;
  auto node = saviour::dds::Node::Create(options);
  if (!node.ok()) {
    std::cerr << "slam_driver: " << node.status().message() << "\n";
    return nullptr;
  }
  return std::move(node).value();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"slam_driver: drives a simulated robot along waypoints and scores its SLAM"};
  int station_domain = 0, robot_domain = 1;
  std::string robot = "robot1", route_text;
  double speed = 0.5, timeout_s = 150, lookahead_m = 0.5, reach_m = 0.15;
  app.add_option("--station-domain", station_domain)->required();
  app.add_option("--robot-domain", robot_domain)->required();
  app.add_option("--robot", robot);
  app.add_option("--route", route_text, "waypoints \"x,y x,y ...\" in the world frame")->required();
  app.add_option("--speed", speed, "m/s on straight stretches");
  app.add_option("--timeout", timeout_s, "wall seconds for the whole run");
  CLI11_PARSE(app, argc, argv);
  std::vector<std::pair<double, double>> route;
  if (!ParseRoute(route_text, &route)) {
    std::cerr << "slam_driver: --route: expected \"x,y x,y ...\"\n";
    return 2;
  }

  auto station = MakeNode("slam_driver", station_domain);
  auto onboard = MakeNode("slam_driver", robot_domain);
  if (!station || !onboard) return 2;
  saviour::dds::Executor executor;
  executor.Add(*station);
  executor.Add(*onboard);
  const std::string prefix = "/" + robot;

  std::map<int64_t, Pose> truth;  // by stamp
  Pose current;
  bool have_truth = false;
  uint32_t collisions = 0;
  int64_t truth_ns = 0;
  struct Error {
    double t_m, r_deg;
  };
  std::vector<Error> errors;
  int poses = 0;
  int64_t last_pose_ns = -1;
  std::map<int64_t, Pose> unmatched_poses;  // poses whose truth has not arrived yet
  auto score = [&](int64_t stamp, const Pose& p) {
    auto it = truth.find(stamp);
    if (it == truth.end()) return false;
    errors.push_back({std::hypot(p.x - it->second.x, p.y - it->second.y),
                      std::abs(Wrap(p.yaw - it->second.yaw)) * 180.0 / M_PI});
    return true;
  };

  auto gt = station->CreateSubscription<saviour_msgs::msg::GroundTruth>(
      "/sim/ground_truth", "state",
      [&](const saviour_msgs::msg::GroundTruth& msg, const saviour::dds::SampleInfo&) {
        for (const auto& r : msg.robots()) {
          if (r.robot_id() != robot) continue;
          current = {r.pose().position().x(), r.pose().position().y(), Yaw(r.pose().orientation())};
          truth_ns = Ns(msg.header().stamp());
          truth[truth_ns] = current;
          collisions = r.collisions();
          have_truth = true;
        }
        for (auto it = unmatched_poses.begin(); it != unmatched_poses.end();) {
          it = score(it->first, it->second) ? unmatched_poses.erase(it) : std::next(it);
        }
      });
  auto pose_sub = onboard->CreateSubscription<geometry_msgs::msg::PoseStamped>(
      prefix + "/pose", "state",
      [&](const geometry_msgs::msg::PoseStamped& msg, const saviour::dds::SampleInfo&) {
        const Pose p{msg.pose().position().x(), msg.pose().position().y(),
                     Yaw(msg.pose().orientation())};
        ++poses;
        last_pose_ns = Ns(msg.header().stamp());
        if (!score(last_pose_ns, p)) unmatched_poses[last_pose_ns] = p;
      });
  std::vector<uint32_t> sequence;
  int increments = 0;
  auto segments_sub = onboard->CreateSubscription<saviour_msgs::msg::MapSegment>(
      prefix + "/map_segments", "segments",
      [&](const saviour_msgs::msg::MapSegment& msg, const saviour::dds::SampleInfo&) {
        sequence.push_back(msg.sequence_number());
        increments += static_cast<int>(msg.segments().size());
      });
  saviour_msgs::msg::SegmentMap map;
  bool have_map = false;
  auto map_sub = onboard->CreateSubscription<saviour_msgs::msg::SegmentMap>(
      prefix + "/segment_map", "state",
      [&](const saviour_msgs::msg::SegmentMap& msg, const saviour::dds::SampleInfo&) {
        map = msg;
        have_map = true;
      });
  auto cmd = onboard->CreatePublisher<geometry_msgs::msg::Twist>(prefix + "/cmd_vel", "teleop");
  if (!gt.ok() || !pose_sub.ok() || !segments_sub.ok() || !map_sub.ok() || !cmd.ok()) {
    std::cerr << "slam_driver: cannot create endpoints\n";
    return 2;
  }
  auto drive = [&](double v, double w) {
    geometry_msgs::msg::Twist t;
    t.linear().x(v);
    t.angular().z(w);
    (void)cmd.value()->Publish(t);
  };

  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  nlohmann::json result;
  auto finish = [&](bool ok, const std::string& why) {
    drive(0, 0);
    result["route_completed"] = ok;
    if (!why.empty()) result["error"] = why;
    result["truth_samples"] = truth.size();
    result["pose_samples"] = poses;
    result["scored_poses"] = errors.size();
    double max_t = 0, max_r = 0, sum_t2 = 0;
    for (const Error& e : errors) {
      max_t = std::max(max_t, e.t_m);
      max_r = std::max(max_r, e.r_deg);
      sum_t2 += e.t_m * e.t_m;
    }
    result["pose_error_max_m"] = max_t;
    result["pose_error_rms_m"] = errors.empty() ? 0.0 : std::sqrt(sum_t2 / errors.size());
    result["pose_error_final_m"] = errors.empty() ? 0.0 : errors.back().t_m;
    result["heading_error_max_deg"] = max_r;
    result["collisions"] = collisions;
    result["sim_time_s"] = truth_ns * 1e-9;
    int gaps = 0;
    for (size_t i = 0; i < sequence.size(); ++i) gaps += sequence[i] != i + 1 ? 1 : 0;
    result["map_segment_messages"] = sequence.size();
    result["map_segment_increments"] = increments;
    result["sequence_errors"] = gaps;
    result["segment_map_last_sequence_number"] = have_map ? map.last_sequence_number() : 0;
    nlohmann::json segments = nlohmann::json::array();
    for (const auto& s : map.segments()) {
      segments.push_back({s.start().x(), s.start().y(), s.end().x(), s.end().y()});
    }
    result["segments"] = segments;
    std::cout << result.dump() << std::endl;
    return ok ? 0 : 1;
  };

  // Wait for the simulator and for SLAM to be running before moving.
  if (!executor.SpinUntil(
          [&] { return have_truth && poses > 0; },
          std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()))) {
    return finish(false, "no ground truth or no SLAM pose before the timeout");
  }
  const uint32_t start_collisions = collisions;
  std::pair<double, double> from{current.x, current.y};
  size_t leg = 0;
  int64_t last_command_ns = -1;
  while (leg < route.size()) {
    if (Clock::now() > deadline) return finish(false, "timeout on leg " + std::to_string(leg));
    if (saviour::dds::Executor::ShutdownRequested()) return finish(false, "interrupted");
    executor.SpinOnce(20ms);
    if (truth_ns == last_command_ns) continue;  // one command per ground-truth sample
    last_command_ns = truth_ns;
    if (collisions != start_collisions) {
      return finish(false, "collision on leg " + std::to_string(leg));
    }
    const auto [tx, ty] = route[leg];
    const double dx = tx - from.first, dy = ty - from.second;
    const double len = std::hypot(dx, dy);
    if (std::hypot(tx - current.x, ty - current.y) < reach_m) {
      from = route[leg++];
      continue;
    }
    // Pure pursuit on the leg: aim at a point `lookahead` beyond the projection.
    const double along =
        len > 1e-9 ? ((current.x - from.first) * dx + (current.y - from.second) * dy) / len : 0.0;
    const double s = std::min(len, std::max(0.0, along) + lookahead_m);
    const double ax = len > 1e-9 ? from.first + dx / len * s : tx;
    const double ay = len > 1e-9 ? from.second + dy / len * s : ty;
    const double heading = std::atan2(ay - current.y, ax - current.x);
    const double err = Wrap(heading - current.yaw);
    const double remaining = std::hypot(tx - current.x, ty - current.y);
    double v = 0, w = std::clamp(2.0 * err, -1.2, 1.2);
    if (std::abs(err) < 0.35) {
      v = std::min(speed, 0.3 + remaining) * std::cos(err);
    }
    drive(v, w);
  }
  drive(0, 0);
  // Let SLAM catch up with the last ground truth, then take its segment map: the snapshot
  // that covers every MapSegment sent (the node publishes one after its last keyframe).
  const int64_t end_ns = truth_ns;
  auto caught_up = [&] {
    const uint32_t last = sequence.empty() ? 0 : sequence.back();
    return last_pose_ns >= end_ns && have_map && map.last_sequence_number() == last;
  };
  executor.SpinUntil(caught_up, std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    deadline - Clock::now() + 20s));
  executor.SpinUntil([] { return false; }, 1s);  // a later snapshot, if one is on its way
  if (!have_map) return finish(false, "no segment map");
  return finish(true, "");
}
