#include "read_recording.h"

#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <utility>

#include "saviour/bag/mcap.h"
#include "saviour/dds/message_conversions.h"
#include "saviour/dds/typed_support.h"

namespace saviour::report {
namespace {

using TopicInDomain = std::pair<std::string, int>;

template <class T>
bool Decode(const bag::MessageView& view, T* message) {
  return dds::TypeSupportOf<T>().deserialize(view.data, view.size, message);
}

Vec2 Planar(const geometry_msgs::msg::Point& p) { return Vec2(p.x(), p.y()); }

TimedPose ToTimedPose(int64_t stamp_ns, const geometry_msgs::msg::Pose& pose) {
  TimedPose out;
  out.stamp_ns = stamp_ns;
  out.position = Planar(pose.position());
  if (!dds::YawFromQuaternion(pose.orientation(), &out.yaw_rad)) out.yaw_rad = 0;
  return out;
}

void SortByStamp(std::vector<TimedPose>* poses) {
  std::stable_sort(poses->begin(), poses->end(),
                   [](const TimedPose& a, const TimedPose& b) { return a.stamp_ns < b.stamp_ns; });
}

// Everything gathered per (topic, domain) during the scan, resolved once the domains are known.
struct Gathered {
  std::map<TopicInDomain, uint64_t> counts;
  std::map<TopicInDomain, std::set<std::string>> victim_ids;
  std::map<TopicInDomain, std::map<std::string, ReportedVictim>> victims;  // latest per id
  std::map<TopicInDomain, std::vector<TimedPose>> poses;
  std::map<TopicInDomain, saviour_msgs::msg::SegmentMap> segment_maps;  // the last one
  std::vector<std::string> truth_order;                                 // robot ids, sim order
  std::vector<MapLine> station_map;  // the last /station/markers' merged map (robot = index)
  std::vector<int> station_map_robot_index;
  bool has_station_map = false;
  int station_domain = -1;
  std::map<std::string, int> scan_domains;  // robot -> its onboard domain
  int64_t first_truth_ns = -1, last_truth_ns = -1;
  std::map<std::string, uint64_t> undecodable;  // per topic
};

const std::regex& RobotTopic() {
  static const std::regex kPattern("^/([A-Za-z0-9_]+)/([a-z_]+)$");
  return kPattern;
}

}  // namespace

Result<MissionRecord> ReadRecording(const std::string& path, std::vector<std::string>* problems) {
  auto opened = bag::McapReader::Open(path);
  if (!opened.ok()) return opened.status();
  const bag::McapReader& reader = *opened.value();
  MissionRecord record;
  Gathered g;

  auto on_message = [&](const bag::MessageView& view, const bag::ScanResult& scan) {
    const auto channel = scan.channels.find(view.channel_id);
    if (channel == scan.channels.end()) return true;
    const std::string& topic = channel->second.topic;
    const auto& metadata = channel->second.metadata;
    const auto domain_entry = metadata.find("domain_id");
    const int domain =
        domain_entry != metadata.end() ? std::atoi(domain_entry->second.c_str()) : -1;
    const auto type_entry = metadata.find("topic_type");
    const std::string type = type_entry != metadata.end() ? type_entry->second : "";
    const TopicInDomain key{topic, domain};
    ++g.counts[key];
    std::smatch parts;
    const bool per_robot = std::regex_match(topic, parts, RobotTopic());
    const std::string robot = per_robot ? parts[1].str() : "";
    const std::string leaf = per_robot ? parts[2].str() : "";
    bool decoded = true;

    if (topic == "/sim/ground_truth" && type == "saviour_msgs/msg/GroundTruth") {
      saviour_msgs::msg::GroundTruth truth;
      if ((decoded = Decode(view, &truth))) {
        const int64_t stamp = dds::StampToNs(truth.header().stamp());
        g.station_domain = domain;
        if (g.first_truth_ns < 0) g.first_truth_ns = stamp;
        g.last_truth_ns = std::max(g.last_truth_ns, stamp);
        for (const auto& robot_truth : truth.robots()) {
          RobotRecord& r = record.robots[robot_truth.robot_id()];
          if (r.truth.empty()) g.truth_order.push_back(robot_truth.robot_id());
          r.truth.push_back(ToTimedPose(stamp, robot_truth.pose()));
          r.collisions = robot_truth.collisions();
        }
        record.true_victims.clear();
        for (const auto& victim : truth.victims()) {
          record.true_victims.push_back({victim.victim_id(), Planar(victim.position())});
        }
        record.explored.push_back(
            {static_cast<double>(stamp - g.first_truth_ns) * 1e-9, truth.explored_area_m2()});
      }
    } else if (leaf == "scan" && type == "sensor_msgs/msg/LaserScan") {
      g.scan_domains.emplace(robot, domain);
    } else if (leaf == "pose" && type == "geometry_msgs/msg/PoseStamped") {
      geometry_msgs::msg::PoseStamped pose;
      if ((decoded = Decode(view, &pose))) {
        g.poses[key].push_back(ToTimedPose(dds::StampToNs(pose.header().stamp()), pose.pose()));
      }
    } else if (leaf == "victims" && type == "saviour_msgs/msg/VictimReport") {
      saviour_msgs::msg::VictimReport report;
      if ((decoded = Decode(view, &report))) {
        g.victim_ids[key].insert(report.victim_id());
        ReportedVictim& v = g.victims[key][report.victim_id()];
        v.victim_id = report.victim_id();
        v.robot_id = report.robot_id();
        v.stamp_ns = dds::StampToNs(report.header().stamp());
        v.position = Planar(report.position());
        v.confidence = report.confidence();
        v.evidence = report.evidence();
        v.detector = report.detector();
        const auto& jpeg = report.snapshot().data();
        if (!jpeg.empty()) v.jpeg.assign(jpeg.begin(), jpeg.end());
      }
    } else if (leaf == "segment_map" && type == "saviour_msgs/msg/SegmentMap") {
      saviour_msgs::msg::SegmentMap map;
      if ((decoded = Decode(view, &map))) g.segment_maps[key] = std::move(map);
    } else if (topic == "/station/markers" && type == "visualization_msgs/msg/MarkerArray") {
      visualization_msgs::msg::MarkerArray markers;
      if ((decoded = Decode(view, &markers))) {
        g.station_map.clear();
        g.station_map_robot_index.clear();
        g.has_station_map = true;
        for (const auto& marker : markers.markers()) {
          if (marker.ns() != "station/map") continue;
          const auto& points = marker.points();
          for (size_t i = 0; i + 1 < points.size(); i += 2) {
            g.station_map.push_back({"", Planar(points[i]), Planar(points[i + 1])});
            g.station_map_robot_index.push_back(marker.id());
          }
        }
      }
    }
    if (!decoded) ++g.undecodable[topic];
    return true;
  };
  auto on_problem = [&](const bag::Problem& problem) {
    problems->push_back("offset " + std::to_string(problem.offset) + ": " + problem.message);
  };
  const bag::ScanResult scan = reader.Scan(on_message, on_problem);
  if (!scan.complete) {
    problems->push_back("the recording has no proper end (cut short?); read what is intact");
  }
  for (const auto& [topic, count] : g.undecodable) {
    problems->push_back(std::to_string(count) + " samples on " + topic + " did not decode");
  }
  if (g.station_domain < 0 || record.robots.empty()) {
    return Status::Error(path +
                         ": no /sim/ground_truth in the recording (was the station's "
                         "domain recorded?)");
  }

  record.station_domain = g.station_domain;
  record.duration_s = static_cast<double>(g.last_truth_ns - g.first_truth_ns) * 1e-9;
  for (auto& [id, robot] : record.robots) {
    SortByStamp(&robot.truth);
    const auto onboard = g.scan_domains.find(id);
    if (onboard == g.scan_domains.end()) {
      problems->push_back(id + ": no /" + id + "/scan recorded, so no onboard domain");
      continue;
    }
    record.robot_domains[id] = onboard->second;
    robot.estimate = g.poses[{"/" + id + "/pose", onboard->second}];
    SortByStamp(&robot.estimate);
  }

  // What reached the station: robots' reports on the station's domain.
  for (const std::string& id : g.truth_order) {
    for (auto& [victim_id, victim] : g.victims[{"/" + id + "/victims", g.station_domain}]) {
      record.victims.push_back(std::move(victim));
    }
  }
  if (g.has_station_map) {
    record.map_from_station = true;
    record.map = std::move(g.station_map);
    for (size_t i = 0; i < record.map.size(); ++i) {
      const int index = g.station_map_robot_index[i];
      if (index >= 0 && index < static_cast<int>(g.truth_order.size())) {
        record.map[i].robot_id = g.truth_order[static_cast<size_t>(index)];
      }
    }
  } else {
    for (const auto& [id, domain] : record.robot_domains) {
      const auto map = g.segment_maps.find({"/" + id + "/segment_map", domain});
      if (map == g.segment_maps.end()) continue;
      for (const auto& s : map->second.segments()) {
        record.map.push_back({id, Planar(s.start()), Planar(s.end())});
      }
    }
  }

  for (const std::string& id : g.truth_order) {
    const auto onboard = record.robot_domains.find(id);
    if (onboard == record.robot_domains.end()) continue;
    for (const char* leaf : {"map_segments", "victims", "status", "pose"}) {
      const std::string topic = "/" + id + "/" + leaf;
      TopicFlow flow;
      flow.topic = topic;
      flow.onboard = g.counts[{topic, onboard->second}];
      flow.at_station = g.counts[{topic, g.station_domain}];
      if (std::string(leaf) == "victims") {
        flow.distinct_onboard = g.victim_ids[{topic, onboard->second}].size();
        flow.distinct_at_station = g.victim_ids[{topic, g.station_domain}].size();
      }
      if (flow.onboard > 0 || flow.at_station > 0) record.flows.push_back(flow);
    }
  }
  return record;
}

}  // namespace saviour::report
