#include "station_node.h"

#include <chrono>
#include <sstream>

#include "conversion.h"
#include "saviour/dds/message_conversions.h"

namespace saviour::comstation {
namespace {

using nlohmann::json;

std::chrono::nanoseconds PeriodOf(double rate_hz) {
  return std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
}

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

StationNode::StationNode(const StationNodeOptions& options)
    : options_(options), state_(options.state) {}

Result<std::unique_ptr<StationNode>> StationNode::Create(const StationNodeOptions& options) {
  if (options.state.robots.empty()) return Status::Error("no robots given (--robots robot1,...)");
  if (options.state.robots.size() > 32) return Status::Error("at most 32 robots");
  for (const auto& [robot, domain] : options.direct) {
    if (std::find(options.state.robots.begin(), options.state.robots.end(), robot) ==
        options.state.robots.end()) {
      return Status::Error("--direct names '" + robot + "', which is not in --robots");
    }
  }
  std::unique_ptr<StationNode> node(new StationNode(options));
  if (Status s = node->Init(); !s.ok()) return s;
  return node;
}

void StationNode::Bad(const std::string& what) {
  const uint64_t n = ++counters_.bad_inputs;
  // Rate-limited: the first few, then every 100th, so a flood cannot fill the log.
  if (n <= 10 || n % 100 == 0) node_->logger().Warn("ignored: {} (bad inputs so far: {})", what, n);
}

Status StationNode::AttachRobot(dds::Node& node, const std::string& robot) {
  const std::string ns = "/" + robot + "/";
  auto keep = [this](auto result) -> Status {
    if (!result.ok()) return result.status();
    subscriptions_.push_back(result.value());
    return Status();
  };
  Status s = keep(node.CreateSubscription<geometry_msgs::msg::PoseStamped>(
      ns + "pose", "state", [this, robot](const geometry_msgs::msg::PoseStamped& msg, auto&) {
        ++counters_.poses;
        auto pose = FromPose(msg.pose());
        if (!pose.ok()) return Bad(robot + " pose: " + pose.status().message());
        state_.OnPose(robot, pose.value(), dds::StampToNs(msg.header().stamp()));
      }));
  if (s.ok()) {
    s = keep(node.CreateSubscription<saviour_msgs::msg::MapSegment>(
        ns + "map_segments", "segments",
        [this, robot](const saviour_msgs::msg::MapSegment& msg, auto&) {
          ++counters_.segments;
          if (msg.robot_id() != robot)
            return Bad("map segment of '" + msg.robot_id() + "' on " + robot);
          size_t dropped = 0;
          const auto segments = FromLineSegments(msg.segments(), &dropped);
          if (dropped)
            Bad(robot + " map segment with " + std::to_string(dropped) + " non-finite lines");
          auto pose = FromPose(msg.robot_pose());
          const SegmentUpdate u = state_.OnSegments(robot, msg.sequence_number(),
                                                    pose.ok() ? pose.value() : Pose2{}, segments);
          if (u == SegmentUpdate::kRejected) Bad(robot + " map segment rejected");
          if (u == SegmentUpdate::kGap) {
            // Reliable delivery resends what is missing, and the next segment_map covers it.
            node_->logger().Info("{}: map segment {} arrived before some earlier ones", robot,
                                 msg.sequence_number());
          }
        }));
  }
  if (s.ok()) {
    s = keep(node.CreateSubscription<saviour_msgs::msg::SegmentMap>(
        ns + "segment_map", "state",
        [this, robot](const saviour_msgs::msg::SegmentMap& msg, auto&) {
          ++counters_.segment_maps;
          if (msg.robot_id() != robot)
            return Bad("segment map of '" + msg.robot_id() + "' on " + robot);
          size_t dropped = 0;
          const auto segments = FromLineSegments(msg.segments(), &dropped);
          if (dropped) Bad(robot + " segment map with non-finite lines");
          state_.OnSegmentMap(robot, msg.last_sequence_number(), segments);
        }));
  }
  if (s.ok()) {
    s = keep(node.CreateSubscription<saviour_msgs::msg::VictimReport>(
        ns + "victims", "events", [this](const saviour_msgs::msg::VictimReport& msg, auto&) {
          ++counters_.victims;
          std::string warning;
          auto update = state_.OnVictim(FromVictimReport(msg), &warning);
          if (!update.ok()) return Bad(update.status().message());
          if (!warning.empty()) node_->logger().Warn("{}", warning);
          if (update.value().created) {
            node_->logger().Info("victim {} reported by {} at ({:.2f}, {:.2f}), confidence {:.2f}",
                                 update.value().victim_id, msg.robot_id(), msg.position().x(),
                                 msg.position().y(), msg.confidence());
          }
        }));
  }
  if (s.ok()) {
    s = keep(node.CreateSubscription<saviour_msgs::msg::RobotStatus>(
        ns + "status", "status", [this, robot](const saviour_msgs::msg::RobotStatus& msg, auto&) {
          ++counters_.statuses;
          if (msg.robot_id() != robot) return Bad("status of '" + msg.robot_id() + "' on " + robot);
          state_.OnStatus(robot, FromRobotStatus(msg), node_->NowNs());
        }));
  }
  if (s.ok()) {
    s = keep(node.CreateSubscription<sensor_msgs::msg::CompressedImage>(
        ns + "camera/image/compressed", "sensor_data",
        [this, robot](const sensor_msgs::msg::CompressedImage& msg, auto&) {
          ++counters_.images;
          state_.OnCamera(robot, msg.data());
        }));
  }
  if (s.ok()) {
    s = keep(node.CreateSubscription<saviour_msgs::msg::LinkReport>(
        ns + "links", "state", [this](const saviour_msgs::msg::LinkReport& msg, auto&) {
          ++counters_.links;
          state_.OnLinks(msg.robot_id(), FromLinkReport(msg));
        }));
  }
  if (s.ok()) {
    // Navigation's force arrows for the robot's panel (routed at 1 Hz, images' priority).
    s = keep(node.CreateSubscription<visualization_msgs::msg::MarkerArray>(
        ns + "navigation/markers", "sensor_data",
        [this, robot](const visualization_msgs::msg::MarkerArray& msg, auto&) {
          state_.OnForces(robot, ForcesFromMarkers(msg));
        }));
  }
  if (!s.ok()) return s;
  RobotLink link;
  auto command =
      node.CreatePublisher<saviour_msgs::msg::OperatorCommand>(ns + "command", "command");
  if (!command.ok()) return command.status();
  link.command = command.value();
  auto teleop = node.CreatePublisher<geometry_msgs::msg::Twist>(ns + "teleop", "teleop");
  if (!teleop.ok()) return teleop.status();
  link.teleop = teleop.value();
  links_[robot] = link;
  return Status();
}

Status StationNode::AttachNetwork(dds::Node& node) {
  auto routes = node.CreateSubscription<saviour_msgs::msg::RouteTable>(
      "/station/routes", "state", [this](const saviour_msgs::msg::RouteTable& msg, auto&) {
        state_.OnRoutes(msg.robot_id(), FromRouteTable(msg));
      });
  if (!routes.ok()) return routes.status();
  subscriptions_.push_back(routes.value());
  auto links = node.CreateSubscription<saviour_msgs::msg::LinkReport>(
      "/station/links", "state", [this](const saviour_msgs::msg::LinkReport& msg, auto&) {
        ++counters_.links;
        state_.OnLinks(msg.robot_id(), FromLinkReport(msg));
      });
  if (!links.ok()) return links.status();
  subscriptions_.push_back(links.value());
  return Status();
}

Status StationNode::Init() {
  dds::NodeOptions station = options_.node;
  if (station.name.empty()) station.name = "station";
  auto node = dds::Node::Create(station);
  if (!node.ok()) return node.status();
  node_ = std::move(node).value();
  for (const std::string& robot : options_.state.robots) {
    auto direct = options_.direct.find(robot);
    if (direct == options_.direct.end()) {
      if (Status s = AttachRobot(*node_, robot); !s.ok()) return s;
      continue;
    }
    // The radio bypass (debugging): this robot's topics on its onboard domain.
    dds::NodeOptions onboard = station;
    onboard.name = "station_direct_" + robot;
    onboard.domain_id = direct->second;
    auto robot_node = dds::Node::Create(onboard);
    if (!robot_node.ok()) return robot_node.status();
    node_->executor().Add(*robot_node.value());
    if (Status s = AttachRobot(*robot_node.value(), robot); !s.ok()) return s;
    auto victims = robot_node.value()->CreatePublisher<saviour_msgs::msg::VictimReport>(
        "/station/victims", "events");
    if (!victims.ok()) return victims.status();
    victim_pubs_.push_back(victims.value());
    direct_nodes_.push_back(std::move(robot_node).value());
  }
  if (Status s = AttachNetwork(*node_); !s.ok()) return s;
  if (!options_.direct.empty()) {
    // The radio bypass has no link reports, so the network view shows the simulator's radio
    // state (what each node's routing would measure) instead.
    auto matrix = node_->CreateSubscription<saviour_msgs::msg::SignalMatrix>(
        "/sim/signal_matrix", "state", [this](const saviour_msgs::msg::SignalMatrix& msg, auto&) {
          ++counters_.links;
          for (auto& [id, links] : LinksFromSignalMatrix(msg)) state_.OnLinks(id, std::move(links));
        });
    if (!matrix.ok()) return matrix.status();
    subscriptions_.push_back(matrix.value());
  }
  auto victims =
      node_->CreatePublisher<saviour_msgs::msg::VictimReport>("/station/victims", "events");
  if (!victims.ok()) return victims.status();
  victim_pubs_.push_back(victims.value());
  auto map = node_->CreatePublisher<nav_msgs::msg::OccupancyGrid>("/station/map", "state");
  if (!map.ok()) return map.status();
  map_pub_ = map.value();
  auto markers =
      node_->CreatePublisher<visualization_msgs::msg::MarkerArray>("/station/markers", "state");
  if (!markers.ok()) return markers.status();
  markers_pub_ = markers.value();

  timers_.push_back(node_->CreateTimer(PeriodOf(options_.map_rate_hz), [this] { PublishMap(); }));
  timers_.push_back(
      node_->CreateTimer(PeriodOf(options_.markers_rate_hz), [this] { PublishMarkers(); }));
  timers_.push_back(node_->CreateTimer(std::chrono::milliseconds(100), [this] {
    state_.SetNow(node_->NowNs());
    CheckTeleop();
  }));
  return Status();
}

void StationNode::PublishMap() {
  const OccupancyGrid grid = state_.RefreshMap();
  if (grid.width == 0) return;
  if (Status s = map_pub_->Publish(ToOccupancyGrid(grid, node_->NowNs())); !s.ok()) {
    node_->logger().Warn("publishing /station/map failed: {}", s.message());
  }
  ++counters_.maps_published;
}

void StationNode::PublishMarkers() {
  const auto robots = state_.RobotPoses();
  const auto victims = state_.VictimPositions();
  if (Status s = markers_pub_->Publish(ToMarkers(state_.Merged(), robots, victims, node_->NowNs()));
      !s.ok()) {
    node_->logger().Warn("publishing /station/markers failed: {}", s.message());
  }
}

void StationNode::CheckTeleop() {
  // The dead-man: a browser that stops sending (key released, tab closed, network gone)
  // stops its robot within teleop_deadman_s.
  std::vector<std::string> expired;
  {
    std::lock_guard<std::mutex> lock(teleop_mutex_);
    const int64_t now = WallNs();
    for (auto it = teleop_last_ns_.begin(); it != teleop_last_ns_.end();) {
      if (now - it->second > options_.teleop_deadman_s * 1e9) {
        expired.push_back(it->first);
        it = teleop_last_ns_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (const std::string& robot : expired) {
    (void)links_.at(robot).teleop->Publish(ToTwist(0.0, 0.0));
    node_->logger().Info("{}: teleop released (dead-man), zero velocity sent", robot);
  }
}

Status StationNode::SendCommand(const Order& order, const std::string& robot) {
  auto it = links_.find(robot);
  if (it == links_.end()) return Status::Error("unknown robot '" + robot + "'");
  const Rigid2 robot_from_map = state_.MapFromRobot(robot).Inverse();
  auto command =
      ToOperatorCommand(order, robot, next_command_id_++, robot_from_map, node_->NowNs());
  if (!command.ok()) return command.status();
  ++counters_.commands;
  return it->second.command->Publish(command.value());
}

Status StationNode::PublishDecision(const std::string& victim) {
  auto report = state_.VictimAsReport(victim);
  if (!report) return Status::Error("unknown victim '" + victim + "'");
  const auto msg = ToVictimReport(*report, node_->NowNs());
  for (auto& pub : victim_pubs_) {
    if (Status s = pub->Publish(msg); !s.ok()) return s;
  }
  return Status();
}

json StationNode::HandleOrder(const json& message) {
  auto order = ParseOrder(message, state_.robots());
  if (!order.ok()) return {{"ok", false}, {"error", order.status().message()}};
  const Order& o = order.value();
  Status result;
  switch (o.kind) {
    case Order::Kind::kConfirm:
      result = state_.ConfirmVictim(o.victim);
      if (result.ok()) result = PublishDecision(o.victim);
      break;
    case Order::Kind::kReject:
      result = state_.RejectVictim(o.victim);
      if (result.ok()) result = PublishDecision(o.victim);
      break;
    case Order::Kind::kTeleop: {
      bool start = false;
      {
        std::lock_guard<std::mutex> lock(teleop_mutex_);
        start = teleop_last_ns_.count(o.robot) == 0;
        teleop_last_ns_[o.robot] = WallNs();
      }
      if (start) result = SendCommand(o, o.robot);  // switches the robot to MODE_TELEOP
      ++counters_.teleop;
      if (result.ok())
        result = links_.at(o.robot).teleop->Publish(ToTwist(o.linear_mps, o.angular_radps));
      break;
    }
    case Order::Kind::kStop:
    case Order::Kind::kResume:
      if (o.robot == "all") {
        for (const std::string& robot : state_.robots()) {
          Status s = SendCommand(o, robot);
          if (!s.ok()) result = s;
        }
        break;
      }
      result = SendCommand(o, o.robot);
      break;
    default:
      result = SendCommand(o, o.robot);
  }
  if (!result.ok()) return {{"ok", false}, {"error", result.message()}};
  if (o.kind != Order::Kind::kTeleop) {
    node_->logger().Info("order {} for {} sent", message.value("op", std::string()),
                         o.robot.empty() ? o.victim : o.robot);
  }
  return {{"ok", true}, {"command_id", next_command_id_.load() - 1}};
}

std::string StationNode::Summary() const {
  std::ostringstream out;
  out << "poses " << counters_.poses << ", map segments " << counters_.segments << ", segment maps "
      << counters_.segment_maps << ", victim reports " << counters_.victims << ", statuses "
      << counters_.statuses << ", images " << counters_.images << ", links " << counters_.links
      << ", commands " << counters_.commands << ", teleop " << counters_.teleop
      << ", maps published " << counters_.maps_published << ", bad inputs " << counters_.bad_inputs
      << "\n";
  return out.str();
}

}  // namespace saviour::comstation
