#include "saviour/comstation/station_state.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace saviour::comstation {
namespace {

using nlohmann::json;

double Round(double v, double scale = 1000.0) { return std::round(v * scale) / scale; }

// JSON has no NaN: unknown numbers go out as null.
json Number(double v, double scale = 1000.0) {
  return std::isfinite(v) ? json(Round(v, scale)) : json(nullptr);
}

constexpr const char* kModeNames[] = {"idle",   "explore", "goal",           "path",
                                      "teleop", "victim",  "emergency_stop", "stuck"};

}  // namespace

std::optional<int> ModeFromName(const std::string& name) {
  for (int i = 0; i < 8; ++i) {
    if (name == kModeNames[i]) return i;
  }
  return std::nullopt;
}

const char* ModeName(int mode) { return mode >= 0 && mode < 8 ? kModeNames[mode] : "unknown"; }

StationState::StationState(StationStateOptions options)
    : options_(std::move(options)), merger_(options_.fusion), registry_(options_.victims) {
  for (const std::string& id : options_.robots) {
    robots_[id].index = merger_.AddRobot(id);
  }
}

bool StationState::IsRobot(const std::string& id) const { return robots_.count(id) != 0; }

bool StationState::Unknown(const std::string& robot) const {
  return std::find(options_.unknown_start.begin(), options_.unknown_start.end(), robot) !=
         options_.unknown_start.end();
}

bool StationState::OnPose(const std::string& robot, const Pose2& pose, int64_t stamp_ns) {
  if (!IsFinite(pose.position) || !std::isfinite(pose.yaw_rad)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = robots_.find(robot);
  if (it == robots_.end()) return false;
  Robot& r = it->second;
  const Pose2 in_map = merger_.Transform(robot) * pose;
  r.pose = in_map;
  r.pose_stamp_ns = stamp_ns;
  if (r.trajectory.empty() ||
      (r.trajectory.back() - in_map.position).norm() >= options_.trajectory_step_m) {
    if (r.trajectory.size() < options_.max_trajectory_points)
      r.trajectory.push_back(in_map.position);
  }
  return true;
}

bool StationState::OnStatus(const std::string& robot, const RobotStatusInfo& status,
                            int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = robots_.find(robot);
  if (it == robots_.end()) return false;
  it->second.status = status;
  it->second.status_ns = now_ns;
  return true;
}

SegmentUpdate StationState::OnSegments(const std::string& robot, uint32_t sequence,
                                       const Pose2& robot_pose,
                                       const std::vector<Segment>& segments) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = robots_.find(robot);
  if (it == robots_.end()) return SegmentUpdate::kRejected;
  const SegmentUpdate result = merger_.AddSegments(robot, sequence, robot_pose, segments);
  if (result != SegmentUpdate::kRejected && result != SegmentUpdate::kDuplicate) {
    const Rigid2 t = merger_.Transform(robot);
    it->second.latest_view.clear();
    for (const Segment& s : segments)
      it->second.latest_view.push_back({t * s.start, t * s.end, s.weight});
  }
  return result;
}

bool StationState::OnSegmentMap(const std::string& robot, uint32_t last_sequence,
                                const std::vector<Segment>& segments) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!IsRobot(robot)) return false;
  return merger_.SetSegmentMap(robot, last_sequence, segments);
}

Result<VictimUpdate> StationState::OnVictim(VictimObservation observation, std::string* warning) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (IsRobot(observation.robot_id)) {
    observation.position = merger_.Transform(observation.robot_id) * observation.position;
  }
  return registry_.Add(observation, warning);
}

void StationState::OnCamera(const std::string& robot, std::vector<uint8_t> jpeg) {
  if (!LooksLikeJpeg(jpeg)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = robots_.find(robot);
  if (it == robots_.end()) return;
  it->second.camera = std::move(jpeg);
  ++it->second.camera_seq;
}

void StationState::OnForces(const std::string& robot, std::map<std::string, Vec2> forces) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = robots_.find(robot);
  if (it != robots_.end()) it->second.forces = std::move(forces);
}

void StationState::OnLinks(const std::string& node, std::vector<Link> links) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Link& l : links) l.from = node;
  links_[node] = std::move(links);
  ++network_version_;
}

void StationState::OnRoutes(const std::string& owner, std::vector<Route> routes) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Route& r : routes) r.owner = owner;
  routes_[owner] = std::move(routes);
  ++network_version_;
}

void StationState::SetNow(int64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (start_ns_ == 0 && now_ns > 0) start_ns_ = now_ns;
  now_ns_ = std::max(now_ns_, now_ns);
}

Status StationState::ConfirmVictim(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  return registry_.Confirm(id);
}

Status StationState::RejectVictim(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  return registry_.Reject(id);
}

std::optional<VictimObservation> StationState::VictimAsReport(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Victim* v = registry_.Find(id);
  if (!v) return std::nullopt;
  VictimObservation o;
  // The first report's id, so detectors and navigation fuse the mark with their own.
  o.report_id = v->reports.empty() ? v->id : v->reports.begin()->first;
  o.robot_id = "station";
  o.position = v->position;
  o.confidence = v->status == VictimStatus::kConfirmed ? 1.0 : 0.0;
  o.evidence = v->evidence;
  o.detector = std::string("operator ") + VictimStatusName(v->status);
  o.stamp_ns = now_ns_;
  return o;
}

OccupancyGrid StationState::RefreshMap() {
  std::lock_guard<std::mutex> lock(mutex_);
  // Align robots of unknown start that are not aligned yet, against the others' map.
  for (auto& [id, r] : robots_) {
    if (!Unknown(id) || r.aligned) continue;
    std::vector<std::pair<int, Segment>> known;
    std::vector<Vec2> known_trajectories;
    for (const auto& [other, segment] : merger_.AllSegments()) {
      const std::string& other_id = merger_.robots()[other];
      if (other_id == id || (Unknown(other_id) && !robots_[other_id].aligned)) continue;
      known.emplace_back(other, segment);
    }
    for (const auto& [other_id, other] : robots_) {
      if (other_id == id || (Unknown(other_id) && !other.aligned)) continue;
      known_trajectories.insert(known_trajectories.end(), other.trajectory.begin(),
                                other.trajectory.end());
    }
    // Teammates seen by the others' lasers are no walls to align to.
    DropSegmentsOnTrajectories(&known, known_trajectories, options_.ghost_radius_m);
    std::vector<Segment> reference;
    for (const auto& [other, segment] : known) reference.push_back(segment);
    const std::vector<Segment> own = merger_.RobotSegments(id);  // identity transform still
    auto alignment = AlignSegments(own, reference, options_.alignment);
    if (!alignment.ok()) {
      r.alignment_note = alignment.status().message();
      continue;
    }
    merger_.SetTransform(id, alignment.value().reference_from_robot);
    const Rigid2& t = alignment.value().reference_from_robot;
    if (r.pose) *r.pose = t * *r.pose;
    for (Vec2& p : r.trajectory) p = t * p;
    r.aligned = true;
    char note[160];
    std::snprintf(note, sizeof note, "aligned: (%.2f, %.2f, %.3f rad), %.0f %% on walls",
                  t.translation.x(), t.translation.y(), t.yaw_rad,
                  100 * alignment.value().inlier_fraction);
    r.alignment_note = note;
  }
  if (merger_.version() == grid_input_version_) return grid_;
  grid_input_version_ = merger_.version();
  std::vector<std::pair<int, Segment>> segments;
  RasterInput input;
  for (const auto& [id, r] : robots_) {
    if (Unknown(id) && !r.aligned) continue;
    for (const Segment& s : merger_.RobotSegments(id)) segments.emplace_back(r.index, s);
    for (View& v : merger_.Views(id)) input.views.push_back(std::move(v));
    input.trajectory_points.insert(input.trajectory_points.end(), r.trajectory.begin(),
                                   r.trajectory.end());
  }
  ghost_segments_ =
      DropSegmentsOnTrajectories(&segments, input.trajectory_points, options_.ghost_radius_m);
  merged_ = FuseSegments(segments, options_.fusion);
  ++merged_version_;
  input.segments = merged_;
  grid_ = Rasterise(input, options_.raster);
  overlay_png_ = GridToOverlayPng(grid_);
  ++grid_version_;
  free_area_m2_ = static_cast<double>(grid_.Count(0)) * grid_.resolution_m * grid_.resolution_m;
  return grid_;
}

Rigid2 StationState::MapFromRobot(const std::string& robot) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return merger_.Transform(robot);
}

bool StationState::Aligned(const std::string& robot) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = robots_.find(robot);
  return it != robots_.end() && it->second.aligned;
}

double StationState::Score() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ScoreLocked();
}

int64_t StationState::MissionTimeNs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return MissionTimeLocked();
}

double StationState::ScoreLocked() const {
  // 50 per confirmed victim, 1 per 10 m^2 seen free (documented in docs/STATION.md).
  return 50.0 * static_cast<double>(registry_.Count(VictimStatus::kConfirmed)) +
         std::floor(free_area_m2_ / 10.0);
}

int64_t StationState::MissionTimeLocked() const { return start_ns_ == 0 ? 0 : now_ns_ - start_ns_; }

json StationState::RobotJson(const std::string& id, const Robot& r, size_t from) const {
  json j;
  j["index"] = r.index;
  j["colour"] = RobotColour(r.index);
  if (r.pose) {
    j["x"] = Round(r.pose->position.x());
    j["y"] = Round(r.pose->position.y());
    j["yaw"] = Round(WrapAngle(r.pose->yaw_rad));
  }
  if (r.status) {
    j["mode"] = ModeName(r.status->mode);
    j["battery"] = Number(r.status->battery_fraction);
    j["voltage"] = Number(r.status->battery_voltage, 100);
    j["health"] = r.status->health;
    j["health_detail"] = r.status->health_detail;
    j["collisions"] = r.status->collisions;
    j["last_command_id"] = r.status->last_command_id;
  }
  const bool lost = !r.status || (now_ns_ - r.status_ns) > options_.robot_lost_after_s * 1e9;
  j["lost"] = lost;
  j["camera_seq"] = r.camera_seq;
  json traj = json::array();
  for (size_t i = from; i < r.trajectory.size(); ++i) {
    traj.push_back({Round(r.trajectory[i].x(), 100), Round(r.trajectory[i].y(), 100)});
  }
  j["trajectory_from"] = from;
  j["trajectory"] = std::move(traj);
  json view = json::array();
  for (const Segment& s : r.latest_view) {
    view.push_back({Round(s.start.x(), 100), Round(s.start.y(), 100), Round(s.end.x(), 100),
                    Round(s.end.y(), 100)});
  }
  j["latest_view"] = std::move(view);
  if (!r.forces.empty()) {
    json forces = json::object();
    for (const auto& [name, f] : r.forces) forces[name] = {Round(f.x()), Round(f.y())};
    j["forces"] = std::move(forces);
  }
  if (Unknown(id)) {
    j["alignment"] = r.alignment_note.empty() ? "waiting for map" : r.alignment_note;
  }
  const RobotMapStats stats = merger_.Stats(id);
  j["map"] = {{"segments", stats.segments},
              {"last_sequence", stats.last_sequence},
              {"missing", stats.missing},
              {"segment_maps", stats.segment_maps}};
  // Link quality to the station: best measured link from this robot's report, if any.
  auto links = links_.find(id);
  if (links != links_.end()) {
    for (const Link& l : links->second) {
      if (l.to == "station") {
        j["station_link"] = {{"signal_dbm", Number(l.signal_dbm, 10)},
                             {"quality", Number(l.quality)}};
      }
    }
  }
  return j;
}

json StationState::VictimJson(const Victim& v) const {
  json robots = json::array();
  for (const std::string& r : v.robots) robots.push_back(r);
  json reports = json::array();
  for (const auto& [id, r] : v.reports) reports.push_back(id);
  return {{"id", v.id},
          {"x", Round(v.position.x())},
          {"y", Round(v.position.y())},
          {"confidence", Number(v.confidence)},
          {"evidence", v.evidence},
          {"detector", v.detector},
          {"robots", robots},
          {"reports", reports},
          {"photos", v.photos},
          {"status", VictimStatusName(v.status)},
          {"first_seen_s", Round(static_cast<double>(v.first_seen_ns - start_ns_) * 1e-9, 10)},
          {"revision", v.revision}};
}

json StationState::NetworkJson() const {
  json links = json::array();
  for (const auto& [node, list] : links_) {
    for (const Link& l : list) {
      links.push_back({{"from", l.from},
                       {"to", l.to},
                       {"signal_dbm", Number(l.signal_dbm, 10)},
                       {"quality", Number(l.quality)}});
    }
  }
  json routes = json::array();
  for (const auto& [owner, list] : routes_) {
    for (const Route& r : list) {
      routes.push_back({{"owner", r.owner},
                        {"destination", r.destination},
                        {"next_hop", r.next_hop},
                        {"cost", Number(r.cost)},
                        {"path", r.path}});
    }
  }
  return {{"links", links}, {"routes", routes}};
}

json StationState::Hello(bool orders_allowed) const {
  std::lock_guard<std::mutex> lock(mutex_);
  json robots = json::array();
  for (const std::string& id : options_.robots) {
    robots.push_back({{"id", id}, {"colour", RobotColour(robots_.at(id).index)}});
  }
  json modes = json::array();
  for (const char* m : kModeNames) modes.push_back(m);
  json hello = {
      {"type", "hello"}, {"robots", robots}, {"modes", modes}, {"orders_allowed", orders_allowed}};
  if (options_.station_position) {
    hello["station"] = {Round(options_.station_position->x()),
                        Round(options_.station_position->y())};
  }
  return hello;
}

json StationState::Update(Cursor* cursor) const {
  std::lock_guard<std::mutex> lock(mutex_);
  json j;
  j["type"] = "update";
  j["clock_s"] = Round(static_cast<double>(MissionTimeLocked()) * 1e-9, 10);
  j["score"] = ScoreLocked();
  j["explored_m2"] = Round(free_area_m2_, 10);
  j["ghost_segments"] = ghost_segments_;
  json robots = json::object();
  for (const auto& [id, r] : robots_) {
    size_t& sent = cursor->trajectory_sent[id];
    if (sent > r.trajectory.size()) sent = 0;  // trajectory replaced (alignment)
    robots[id] = RobotJson(id, r, sent);
    sent = r.trajectory.size();
  }
  j["robots"] = std::move(robots);
  if (cursor->map_version != merged_version_) {
    json segments = json::array();
    for (const MergedSegment& m : merged_) {
      segments.push_back({Round(m.segment.start.x(), 100), Round(m.segment.start.y(), 100),
                          Round(m.segment.end.x(), 100), Round(m.segment.end.y(), 100),
                          m.first_robot, m.robot_mask});
    }
    j["map"] = {{"version", merged_version_}, {"segments", segments}};
    cursor->map_version = merged_version_;
  }
  if (cursor->grid_version != grid_version_ && grid_.width > 0) {
    j["grid"] = {{"version", grid_version_},
                 {"origin", {Round(grid_.origin.x()), Round(grid_.origin.y())}},
                 {"resolution", grid_.resolution_m},
                 {"width", grid_.width},
                 {"height", grid_.height}};
    cursor->grid_version = grid_version_;
  }
  json victims = json::array();
  uint64_t max_revision = cursor->victim_revision;
  for (const auto& [id, v] : registry_.victims()) {
    if (v.revision > cursor->victim_revision) {
      victims.push_back(VictimJson(v));
      max_revision = std::max(max_revision, v.revision);
    }
  }
  if (!victims.empty()) j["victims"] = std::move(victims);
  cursor->victim_revision = max_revision;
  if (cursor->network_version != network_version_) {
    j["network"] = NetworkJson();
    cursor->network_version = network_version_;
  }
  return j;
}

json StationState::Snapshot() const {
  Cursor fresh;
  json j = Update(&fresh);
  if (!j.contains("victims")) j["victims"] = json::array();
  return j;
}

std::optional<std::vector<uint8_t>> StationState::Camera(const std::string& robot) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = robots_.find(robot);
  if (it == robots_.end() || it->second.camera.empty()) return std::nullopt;
  return it->second.camera;
}

std::vector<uint8_t> StationState::MapPng() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return GridToPng(grid_);
}

std::vector<uint8_t> StationState::OverlayPng() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return overlay_png_;
}

std::string StationState::MapSvg() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<SvgMark> marks;
  for (const auto& [id, r] : robots_) {
    if (r.pose) marks.push_back({r.pose->position, id, RobotColour(r.index)});
  }
  for (const auto& [id, v] : registry_.victims()) {
    if (v.status != VictimStatus::kRejected) marks.push_back({v.position, id, "#ff0000"});
  }
  return MapToSvg(merged_, marks);
}

std::vector<MergedSegment> StationState::Merged() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return merged_;
}

std::vector<std::pair<std::string, Pose2>> StationState::RobotPoses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<std::string, Pose2>> out;
  for (const auto& [id, r] : robots_) {
    if (r.pose) out.emplace_back(id, *r.pose);
  }
  return out;
}

std::vector<std::pair<std::string, Vec2>> StationState::VictimPositions() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<std::string, Vec2>> out;
  for (const auto& [id, v] : registry_.victims()) {
    if (v.status != VictimStatus::kRejected) out.emplace_back(id, v.position);
  }
  return out;
}

OccupancyGrid StationState::Grid() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return grid_;
}

namespace {

Status NumberField(const json& m, const char* key, double* out) {
  auto it = m.find(key);
  if (it == m.end()) return Status::Error(std::string("missing '") + key + "'");
  if (!it->is_number()) return Status::Error(std::string("'") + key + "' is not a number");
  *out = it->get<double>();
  if (!std::isfinite(*out)) return Status::Error(std::string("'") + key + "' is not finite");
  return Status();
}

Status Coordinate(const json& m, const char* key, double limit, double* out) {
  if (Status s = NumberField(m, key, out); !s.ok()) return s;
  if (std::abs(*out) > limit) return Status::Error(std::string("'") + key + "' is out of range");
  return Status();
}

}  // namespace

Result<Order> ParseOrder(const json& m, const std::vector<std::string>& robots,
                         const OrderLimits& limits) {
  if (!m.is_object()) return Status::Error("an order must be a JSON object");
  auto op_it = m.find("op");
  if (op_it == m.end() || !op_it->is_string()) return Status::Error("missing 'op'");
  const std::string op = op_it->get<std::string>();
  Order order;
  auto robot_it = m.find("robot");
  if (robot_it != m.end()) {
    if (!robot_it->is_string()) return Status::Error("'robot' is not a string");
    order.robot = robot_it->get<std::string>();
  }
  const bool known = std::find(robots.begin(), robots.end(), order.robot) != robots.end();
  auto need_robot = [&]() -> Status {
    if (order.robot.empty()) return Status::Error("missing 'robot'");
    if (!known) return Status::Error("unknown robot '" + order.robot + "'");
    return Status();
  };
  if (op == "goal") {
    order.kind = Order::Kind::kGoal;
    if (Status s = need_robot(); !s.ok()) return s;
    double x = 0, y = 0;
    if (Status s = Coordinate(m, "x", limits.max_coordinate_m, &x); !s.ok()) return s;
    if (Status s = Coordinate(m, "y", limits.max_coordinate_m, &y); !s.ok()) return s;
    order.goal = Vec2(x, y);
  } else if (op == "path") {
    order.kind = Order::Kind::kPath;
    if (Status s = need_robot(); !s.ok()) return s;
    auto points = m.find("points");
    if (points == m.end() || !points->is_array()) return Status::Error("missing 'points' array");
    if (points->empty()) return Status::Error("a path needs at least one point");
    if (points->size() > limits.max_path_points) {
      return Status::Error("a path of " + std::to_string(points->size()) +
                           " points is longer than " + std::to_string(limits.max_path_points));
    }
    for (const json& p : *points) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        return Status::Error("path points must be [x, y] pairs of numbers");
      }
      const double x = p[0].get<double>(), y = p[1].get<double>();
      if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > limits.max_coordinate_m ||
          std::abs(y) > limits.max_coordinate_m) {
        return Status::Error("a path point is not finite or out of range");
      }
      order.path.emplace_back(x, y);
    }
  } else if (op == "teleop") {
    order.kind = Order::Kind::kTeleop;
    if (Status s = need_robot(); !s.ok()) return s;
    if (Status s = NumberField(m, "linear", &order.linear_mps); !s.ok()) return s;
    if (Status s = NumberField(m, "angular", &order.angular_radps); !s.ok()) return s;
    if (std::abs(order.linear_mps) > limits.max_linear_mps ||
        std::abs(order.angular_radps) > limits.max_angular_radps) {
      return Status::Error("teleop velocity beyond the limits (" +
                           std::to_string(limits.max_linear_mps) + " m/s, " +
                           std::to_string(limits.max_angular_radps) + " rad/s)");
    }
  } else if (op == "mode") {
    order.kind = Order::Kind::kMode;
    if (Status s = need_robot(); !s.ok()) return s;
    auto mode = m.find("mode");
    if (mode == m.end() || !mode->is_string()) return Status::Error("missing 'mode'");
    auto value = ModeFromName(mode->get<std::string>());
    if (!value) return Status::Error("unknown mode '" + mode->get<std::string>() + "'");
    order.mode = *value;
  } else if (op == "stop" || op == "resume") {
    order.kind = op == "stop" ? Order::Kind::kStop : Order::Kind::kResume;
    if (order.robot != "all") {
      if (Status s = need_robot(); !s.ok()) return s;
    }
  } else if (op == "confirm" || op == "reject") {
    order.kind = op == "confirm" ? Order::Kind::kConfirm : Order::Kind::kReject;
    auto victim = m.find("victim");
    if (victim == m.end() || !victim->is_string()) return Status::Error("missing 'victim'");
    order.victim = victim->get<std::string>();
  } else {
    return Status::Error("unknown op '" + op + "'");
  }
  return order;
}

}  // namespace saviour::comstation
