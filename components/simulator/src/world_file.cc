#include "saviour/simulator/world_file.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "saviour/simulator/building_generator.h"

namespace saviour::simulator {

namespace {

// Thrown inside this file only, caught by ParseWorld: one message with file and line.
struct ParseError {
  std::string message;
};

class Parser {
 public:
  explicit Parser(std::string file_name) : file_(std::move(file_name)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& what) const {
    std::ostringstream out;
    out << file_;
    if (node.Mark().line >= 0) {
      out << ":" << node.Mark().line + 1;
    }
    out << ": " << what;
    throw ParseError{out.str()};
  }

  void CheckKeys(const YAML::Node& map, const std::string& where,
                 const std::set<std::string>& allowed) const {
    if (!map.IsMap()) {
      Fail(map, where + ": expected a map");
    }
    for (const auto& item : map) {
      const std::string key = item.first.as<std::string>();
      if (!allowed.count(key)) {
        Fail(item.first, where + ": unknown key '" + key + "'");
      }
    }
  }

  double Number(const YAML::Node& node, const std::string& where) const {
    if (!node.IsScalar()) {
      Fail(node, where + ": expected a number");
    }
    double value = 0;
    if (!YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
      Fail(node, where + ": expected a number, got '" + node.Scalar() + "'");
    }
    return value;
  }

  double Number(const YAML::Node& map, const char* key, const std::string& where,
                double fallback) const {
    const YAML::Node node = map[key];
    return node ? Number(node, where + "." + key) : fallback;
  }

  double Positive(const YAML::Node& map, const char* key, const std::string& where,
                  double fallback) const {
    const double value = Number(map, key, where, fallback);
    if (value <= 0) {
      Fail(map[key], where + "." + key + ": must be > 0");
    }
    return value;
  }

  double NonNegative(const YAML::Node& map, const char* key, const std::string& where,
                     double fallback) const {
    const double value = Number(map, key, where, fallback);
    if (value < 0) {
      Fail(map[key], where + "." + key + ": must be >= 0");
    }
    return value;
  }

  std::string String(const YAML::Node& node, const std::string& where) const {
    if (!node || !node.IsScalar()) {
      Fail(node, where + ": expected a string");
    }
    return node.Scalar();
  }

  bool Bool(const YAML::Node& node, const std::string& where) const {
    bool value = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
      Fail(node, where + ": expected true or false");
    }
    return value;
  }

  Vec2 Point(const YAML::Node& node, const std::string& where) const {
    if (!node.IsSequence() || node.size() != 2) {
      Fail(node, where + ": expected [x, y]");
    }
    return {Number(node[0], where + "[0]"), Number(node[1], where + "[1]")};
  }

  Pose2 Pose(const YAML::Node& node, const std::string& where) const {
    if (!node.IsSequence() || (node.size() != 2 && node.size() != 3)) {
      Fail(node, where + ": expected [x, y] or [x, y, yaw_rad]");
    }
    Pose2 pose;
    pose.x_m = Number(node[0], where + "[0]");
    pose.y_m = Number(node[1], where + "[1]");
    if (node.size() == 3) {
      pose.yaw_rad = Number(node[2], where + "[2]");
    }
    return pose;
  }

  YAML::Node Required(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node node = map[key];
    if (!node) {
      Fail(map, where + ": missing '" + key + "'");
    }
    return node;
  }

  // A closed or open chain of points as segments.
  void Chain(const YAML::Node& points, bool closed, SurfaceKind kind, const std::string& where,
             std::vector<WorldSegment>* out) const {
    if (!points.IsSequence() || points.size() < 2) {
      Fail(points, where + ": expected a list of at least 2 points");
    }
    std::vector<Vec2> p;
    for (size_t i = 0; i < points.size(); ++i) {
      p.push_back(Point(points[i], where + "[" + std::to_string(i) + "]"));
    }
    for (size_t i = 0; i + 1 < p.size(); ++i) {
      out->push_back({{p[i], p[i + 1]}, kind});
    }
    if (closed && p.size() > 2) {
      out->push_back({{p.back(), p.front()}, kind});
    }
  }

  // An item of walls/obstacles/debris: {from, to}, {polyline, closed}, {polygon} or
  // {box: {center, size, yaw_rad}}.
  void Shape(const YAML::Node& item, SurfaceKind kind, const std::string& where,
             std::vector<WorldSegment>* out) const {
    CheckKeys(item, where, {"from", "to", "polyline", "closed", "polygon", "box"});
    const int forms = (item["from"] ? 1 : 0) + (item["polyline"] ? 1 : 0) +
                      (item["polygon"] ? 1 : 0) + (item["box"] ? 1 : 0);
    if (forms != 1) {
      Fail(item, where + ": give exactly one of from/to, polyline, polygon, box");
    }
    if (item["from"]) {
      out->push_back({{Point(item["from"], where + ".from"),
                       Point(Required(item, "to", where), where + ".to")},
                      kind});
    } else if (item["polyline"]) {
      const bool closed = item["closed"] ? Bool(item["closed"], where + ".closed") : false;
      Chain(item["polyline"], closed, kind, where + ".polyline", out);
    } else if (item["polygon"]) {
      if (item["polygon"].size() < 3) {
        Fail(item["polygon"], where + ".polygon: needs 3 points");
      }
      Chain(item["polygon"], true, kind, where + ".polygon", out);
    } else {
      const YAML::Node box = item["box"];
      const std::string w = where + ".box";
      CheckKeys(box, w, {"center", "size", "yaw_rad"});
      const Vec2 center = Point(Required(box, "center", w), w + ".center");
      const Vec2 size = Point(Required(box, "size", w), w + ".size");
      if (size.x() <= 0 || size.y() <= 0) {
        Fail(box["size"], w + ".size: must be > 0");
      }
      const double yaw = Number(box, "yaw_rad", w, 0.0);
      const Eigen::Rotation2Dd rotation(yaw);
      std::vector<Vec2> corners;
      for (const Vec2& c : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}) {
        corners.push_back(center + rotation * c.cwiseProduct(size / 2));
      }
      for (size_t i = 0; i < 4; ++i) {
        out->push_back({{corners[i], corners[(i + 1) % 4]}, kind});
      }
    }
  }

  void Radio(const YAML::Node& node, RadioParameters* radio) const {
    const std::string w = "radio";
    CheckKeys(node, w,
              {"p0_dbm", "d0_m", "path_loss_exponent", "wall_attenuation_db", "max_walls",
               "cutoff_dbm", "noise_stddev_db", "lossy_margin_db"});
    radio->p0_dbm = Number(node, "p0_dbm", w, radio->p0_dbm);
    radio->d0_m = Positive(node, "d0_m", w, radio->d0_m);
    radio->path_loss_exponent = Positive(node, "path_loss_exponent", w, radio->path_loss_exponent);
    radio->wall_attenuation_db = Number(node, "wall_attenuation_db", w, radio->wall_attenuation_db);
    const double max_walls = Number(node, "max_walls", w, radio->max_walls);
    if (max_walls < 0 || max_walls != std::floor(max_walls)) {
      Fail(node["max_walls"], "radio.max_walls: expected a whole number >= 0");
    }
    radio->max_walls = static_cast<int>(max_walls);
    radio->cutoff_dbm = Number(node, "cutoff_dbm", w, radio->cutoff_dbm);
    radio->noise_stddev_db = Number(node, "noise_stddev_db", w, radio->noise_stddev_db);
    if (radio->noise_stddev_db < 0) {
      Fail(node["noise_stddev_db"], "radio.noise_stddev_db: < 0");
    }
    radio->lossy_margin_db = Positive(node, "lossy_margin_db", w, radio->lossy_margin_db);
  }

  BuildingOptions Generator(const YAML::Node& node) const {
    const std::string w = "generator";
    CheckKeys(node, w,
              {"kind", "width_m", "height_m", "seed", "corridor_spacing_m", "corridor_width_m",
               "min_room_m", "max_room_m", "door_width_m", "victims", "robot_starts"});
    const std::string kind = String(Required(node, "kind", w), w + ".kind");
    if (kind != "random_building") {
      Fail(node["kind"],
           "generator.kind: unknown generator '" + kind + "' (known: random_building)");
    }
    BuildingOptions o;
    o.width_m = Positive(node, "width_m", w, o.width_m);
    o.height_m = Positive(node, "height_m", w, o.height_m);
    o.seed = static_cast<uint64_t>(Number(node, "seed", w, static_cast<double>(o.seed)));
    o.corridor_spacing_m = Positive(node, "corridor_spacing_m", w, o.corridor_spacing_m);
    o.corridor_width_m = Positive(node, "corridor_width_m", w, o.corridor_width_m);
    o.min_room_m = Positive(node, "min_room_m", w, o.min_room_m);
    o.max_room_m = Positive(node, "max_room_m", w, o.max_room_m);
    o.door_width_m = Positive(node, "door_width_m", w, o.door_width_m);
    o.victims = static_cast<int>(Number(node, "victims", w, o.victims));
    o.robot_starts = static_cast<int>(Number(node, "robot_starts", w, o.robot_starts));
    if (o.max_room_m < 2 * o.min_room_m) {
      Fail(node, "generator: max_room_m must be at least 2 * min_room_m");
    }
    if (o.corridor_spacing_m <= o.corridor_width_m + 2 * o.min_room_m) {
      Fail(node, "generator: corridor_spacing_m leaves no room for rooms");
    }
    return o;
  }

  World Parse(const YAML::Node& root) const {
    if (!root.IsMap()) {
      Fail(root, "expected a map at the top level");
    }
    CheckKeys(
        root, "world",
        {"name", "wall_height_m", "wall_thickness_m", "victim_scoring_radius_m", "radio", "station",
         "robots", "walls", "obstacles", "debris", "doors", "victims", "generator"});
    World world;
    if (root["generator"]) {
      world = GenerateBuilding(Generator(root["generator"]));
    }
    world.source = file_;
    world.name = root["name"] ? String(root["name"], "name") : file_;
    world.wall_height_m = Positive(root, "wall_height_m", "world", world.wall_height_m);
    world.wall_thickness_m = NonNegative(root, "wall_thickness_m", "world", world.wall_thickness_m);
    world.victim_scoring_radius_m =
        Positive(root, "victim_scoring_radius_m", "world", world.victim_scoring_radius_m);
    if (root["radio"]) {
      Radio(root["radio"], &world.radio);
    }
    if (root["station"]) {
      world.station_position = Point(root["station"], "station");
    }

    const std::pair<const char*, SurfaceKind> shapes[] = {{"walls", SurfaceKind::kWall},
                                                          {"obstacles", SurfaceKind::kObstacle},
                                                          {"debris", SurfaceKind::kDebris}};
    for (const auto& [key, kind] : shapes) {
      const YAML::Node list = root[key];
      if (!list) {
        continue;
      }
      if (!list.IsSequence()) {
        Fail(list, std::string(key) + ": expected a list");
      }
      for (size_t i = 0; i < list.size(); ++i) {
        Shape(list[i], kind, std::string(key) + "[" + std::to_string(i) + "]", &world.segments);
      }
    }

    std::set<std::string> ids;
    auto unique_id = [&](const YAML::Node& node, const std::string& where) {
      std::string id = String(node, where);
      if (id.empty()) {
        Fail(node, where + ": must not be empty");
      }
      if (!ids.insert(id).second) {
        Fail(node, where + ": duplicate id '" + id + "'");
      }
      return id;
    };
    for (const auto& r : world.robot_starts) {
      ids.insert(r.id);
    }
    for (const auto& v : world.victims) {
      ids.insert(v.id);
    }

    if (const YAML::Node doors = root["doors"]) {
      if (!doors.IsSequence()) {
        Fail(doors, "doors: expected a list");
      }
      for (size_t i = 0; i < doors.size(); ++i) {
        const std::string w = "doors[" + std::to_string(i) + "]";
        CheckKeys(doors[i], w, {"id", "from", "to", "open"});
        Door door;
        door.id = unique_id(Required(doors[i], "id", w), w + ".id");
        door.segment = {Point(Required(doors[i], "from", w), w + ".from"),
                        Point(Required(doors[i], "to", w), w + ".to")};
        door.open = doors[i]["open"] ? Bool(doors[i]["open"], w + ".open") : true;
        if (!door.open) {
          world.segments.push_back({door.segment, SurfaceKind::kDoor});
        }
        world.doors.push_back(door);
      }
    }

    if (const YAML::Node robots = root["robots"]) {
      if (!robots.IsSequence()) {
        Fail(robots, "robots: expected a list");
      }
      for (size_t i = 0; i < robots.size(); ++i) {
        const std::string w = "robots[" + std::to_string(i) + "]";
        CheckKeys(robots[i], w, {"id", "pose"});
        RobotStart start;
        start.id = unique_id(Required(robots[i], "id", w), w + ".id");
        start.pose = Pose(Required(robots[i], "pose", w), w + ".pose");
        world.robot_starts.push_back(start);
      }
    }

    if (const YAML::Node victims = root["victims"]) {
      if (!victims.IsSequence()) {
        Fail(victims, "victims: expected a list");
      }
      for (size_t i = 0; i < victims.size(); ++i) {
        const std::string w = "victims[" + std::to_string(i) + "]";
        CheckKeys(victims[i], w, {"id", "position", "yaw_rad", "posture", "appearance"});
        Victim victim;
        victim.id = unique_id(Required(victims[i], "id", w), w + ".id");
        victim.position = Point(Required(victims[i], "position", w), w + ".position");
        victim.yaw_rad = Number(victims[i], "yaw_rad", w, 0.0);
        if (const YAML::Node posture = victims[i]["posture"]) {
          const std::string p = String(posture, w + ".posture");
          if (p == "lying") {
            victim.posture = Posture::kLying;
          } else if (p == "sitting") {
            victim.posture = Posture::kSitting;
          } else if (p == "standing") {
            victim.posture = Posture::kStanding;
          } else {
            Fail(posture, w + ".posture: expected lying, sitting or standing, got '" + p + "'");
          }
        }
        const double appearance = Number(victims[i], "appearance", w, 0.0);
        if (appearance < 0 || appearance != std::floor(appearance)) {
          Fail(victims[i]["appearance"], w + ".appearance: expected a whole number >= 0");
        }
        victim.appearance_id = static_cast<int>(appearance);
        world.victims.push_back(victim);
      }
    }
    return world;
  }

 private:
  std::string file_;
};

}  // namespace

Result<World> ParseWorld(const std::string& yaml_text, const std::string& file_name) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    return Parser(file_name).Parse(root);
  } catch (const ParseError& e) {
    return Status::Error(e.message);
  } catch (const YAML::Exception& e) {
    return Status::Error(file_name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Result<World> LoadWorldFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return Status::Error(path + ": cannot open world file");
  }
  std::stringstream text;
  text << in.rdbuf();
  return ParseWorld(text.str(), path);
}

}  // namespace saviour::simulator
