#include "saviour/comstation/map_merger.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace saviour::comstation {

int MapMerger::AddRobot(const std::string& robot_id) {
  auto it = std::find(robot_ids_.begin(), robot_ids_.end(), robot_id);
  if (it != robot_ids_.end()) return static_cast<int>(it - robot_ids_.begin());
  robot_ids_.push_back(robot_id);
  maps_[robot_id];
  return static_cast<int>(robot_ids_.size()) - 1;
}

MapMerger::RobotMap& MapMerger::Get(const std::string& robot_id) {
  AddRobot(robot_id);
  return maps_[robot_id];
}

const MapMerger::RobotMap* MapMerger::Find(const std::string& robot_id) const {
  auto it = maps_.find(robot_id);
  return it == maps_.end() ? nullptr : &it->second;
}

void MapMerger::UpdateStats(RobotMap& map) {
  map.stats.base_sequence = map.base_sequence;
  map.stats.last_sequence = map.pieces.empty()
                                ? map.base_sequence
                                : std::max(map.base_sequence, map.pieces.rbegin()->first);
  map.stats.missing = map.stats.last_sequence - map.base_sequence - map.pieces.size();
  size_t count = map.base.size();
  for (const auto& [seq, segments] : map.pieces) count += segments.size();
  map.stats.segments = count;
}

SegmentUpdate MapMerger::AddSegments(const std::string& robot_id, uint32_t sequence_number,
                                     const Pose2& robot_pose,
                                     const std::vector<Segment>& segments) {
  RobotMap& map = Get(robot_id);
  bool finite = IsFinite(robot_pose.position) && std::isfinite(robot_pose.yaw_rad);
  for (const Segment& s : segments) finite = finite && IsFinite(s);
  if (!finite || sequence_number == 0) {
    ++map.stats.rejected;
    return SegmentUpdate::kRejected;
  }
  if (sequence_number <= map.base_sequence || map.pieces.count(sequence_number) != 0) {
    ++map.stats.duplicates;
    return SegmentUpdate::kDuplicate;
  }
  const uint32_t last_before = map.stats.last_sequence;
  const size_t missing_before = map.stats.missing;
  std::vector<Segment> kept;
  for (const Segment& s : segments) {
    if (s.Length() >= options_.min_length_m) kept.push_back(s);
  }
  map.pieces[sequence_number] = kept;
  map.views.push_back(View{robot_pose, kept});
  UpdateStats(map);
  ++version_;
  if (sequence_number < last_before) return SegmentUpdate::kFilledGap;
  if (map.stats.missing > missing_before || sequence_number > last_before + 1) {
    return SegmentUpdate::kGap;
  }
  return SegmentUpdate::kAppended;
}

bool MapMerger::SetSegmentMap(const std::string& robot_id, uint32_t last_sequence_number,
                              const std::vector<Segment>& segments) {
  RobotMap& map = Get(robot_id);
  for (const Segment& s : segments) {
    if (!IsFinite(s)) {
      ++map.stats.rejected;
      return false;
    }
  }
  // Equal numbers are accepted: a loop closure re-publishes the same coverage, moved.
  if (last_sequence_number < map.base_sequence) {
    ++map.stats.duplicates;
    return false;
  }
  map.base.clear();
  for (const Segment& s : segments) {
    if (s.Length() >= options_.min_length_m) map.base.push_back(s);
  }
  map.base_sequence = last_sequence_number;
  map.pieces.erase(map.pieces.begin(), map.pieces.upper_bound(last_sequence_number));
  ++map.stats.segment_maps;
  UpdateStats(map);
  ++version_;
  return true;
}

void MapMerger::SetTransform(const std::string& robot_id, const Rigid2& map_from_robot) {
  Get(robot_id).map_from_robot = map_from_robot;
  ++version_;
}

Rigid2 MapMerger::Transform(const std::string& robot_id) const {
  const RobotMap* map = Find(robot_id);
  return map ? map->map_from_robot : Rigid2{};
}

std::vector<Segment> MapMerger::RobotSegments(const std::string& robot_id) const {
  std::vector<Segment> out;
  const RobotMap* map = Find(robot_id);
  if (!map) return out;
  auto add = [&](const Segment& s) {
    out.push_back(Segment{map->map_from_robot * s.start, map->map_from_robot * s.end, s.weight});
  };
  for (const Segment& s : map->base) add(s);
  for (const auto& [seq, segments] : map->pieces) {
    for (const Segment& s : segments) add(s);
  }
  return out;
}

std::vector<std::pair<int, Segment>> MapMerger::AllSegments() const {
  std::vector<std::pair<int, Segment>> out;
  for (size_t i = 0; i < robot_ids_.size(); ++i) {
    for (const Segment& s : RobotSegments(robot_ids_[i])) out.emplace_back(static_cast<int>(i), s);
  }
  return out;
}

std::vector<View> MapMerger::Views(const std::string& robot_id) const {
  std::vector<View> out;
  const RobotMap* map = Find(robot_id);
  if (!map) return out;
  const Rigid2& t = map->map_from_robot;
  for (const View& v : map->views) {
    View moved{t * v.robot_pose, {}};
    for (const Segment& s : v.segments)
      moved.segments.push_back({t * s.start, t * s.end, s.weight});
    out.push_back(std::move(moved));
  }
  return out;
}

RobotMapStats MapMerger::Stats(const std::string& robot_id) const {
  const RobotMap* map = Find(robot_id);
  return map ? map->stats : RobotMapStats{};
}

const std::vector<MergedSegment>& MapMerger::Merged() {
  if (merged_version_ != version_) {
    merged_ = FuseSegments(AllSegments(), options_);
    merged_version_ = version_;
  }
  return merged_;
}

namespace {

// A fused line being built: a weighted mean direction and point, and its two extreme
// end points along that direction.
struct Line {
  Vec2 direction_sum = Vec2::Zero();  // sum of w * unit direction (signs aligned)
  Vec2 point_sum = Vec2::Zero();      // sum of w * midpoint
  double weight = 0.0;                // sum of w (w = length * segment weight)
  double segment_weight = 0.0;        // sum of the inputs' own weights
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  std::array<double, 32> robot_length{};
  uint32_t robot_mask = 0;

  Vec2 Direction() const { return direction_sum.normalized(); }
  Vec2 Centre() const { return point_sum / weight; }
};

constexpr double kCellM = 2.0;

int64_t CellKey(int64_t cx, int64_t cy) { return (cx << 32) ^ (cy & 0xffffffff); }

}  // namespace

std::vector<MergedSegment> FuseSegments(const std::vector<std::pair<int, Segment>>& segments,
                                        const FusionOptions& options) {
  std::vector<size_t> order(segments.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return segments[a].second.Length() > segments[b].second.Length();
  });
  std::vector<Line> lines;
  std::unordered_map<int64_t, std::vector<int>> grid;
  std::vector<size_t> seen_stamp;
  size_t stamp = 0;
  auto register_line = [&](int index) {
    const Line& l = lines[index];
    const double margin = options.max_offset_m + options.max_gap_m;
    const int64_t x0 = std::floor((std::min(l.lo.x(), l.hi.x()) - margin) / kCellM);
    const int64_t x1 = std::floor((std::max(l.lo.x(), l.hi.x()) + margin) / kCellM);
    const int64_t y0 = std::floor((std::min(l.lo.y(), l.hi.y()) - margin) / kCellM);
    const int64_t y1 = std::floor((std::max(l.lo.y(), l.hi.y()) + margin) / kCellM);
    for (int64_t x = x0; x <= x1; ++x) {
      for (int64_t y = y0; y <= y1; ++y) {
        auto& cell = grid[CellKey(x, y)];
        if (std::find(cell.begin(), cell.end(), index) == cell.end()) cell.push_back(index);
      }
    }
  };
  const double cos_max = std::cos(options.max_angle_rad);
  for (size_t i : order) {
    const auto& [robot, s] = segments[i];
    const double length = s.Length();
    if (length < options.min_length_m || !IsFinite(s)) continue;
    const Vec2 dir = (s.end - s.start) / length;
    const double w = length * std::max(s.weight, 1e-3);
    // Candidate lines: those registered in the cells of this segment's end points and middle.
    ++stamp;
    int match = -1;
    for (const Vec2& probe : {s.start, s.end, Vec2((s.start + s.end) / 2)}) {
      auto it = grid.find(CellKey(std::floor(probe.x() / kCellM), std::floor(probe.y() / kCellM)));
      if (it == grid.end()) continue;
      for (int index : it->second) {
        if (seen_stamp.size() <= static_cast<size_t>(index)) seen_stamp.resize(index + 1, 0);
        if (seen_stamp[index] == stamp) continue;
        seen_stamp[index] = stamp;
        const Line& l = lines[index];
        const Vec2 ldir = l.Direction();
        if (std::abs(ldir.dot(dir)) < cos_max) continue;
        const Vec2 normal(-ldir.y(), ldir.x());
        const Vec2 c = l.Centre();
        if (std::abs(normal.dot(s.start - c)) > options.max_offset_m ||
            std::abs(normal.dot(s.end - c)) > options.max_offset_m) {
          continue;
        }
        const double a0 = ldir.dot(l.lo - c), a1 = ldir.dot(l.hi - c);
        const double b0 = std::min(ldir.dot(s.start - c), ldir.dot(s.end - c));
        const double b1 = std::max(ldir.dot(s.start - c), ldir.dot(s.end - c));
        if (b0 > a1 + options.max_gap_m || b1 < a0 - options.max_gap_m) continue;
        match = index;
        break;
      }
      if (match >= 0) break;
    }
    if (match < 0) {
      Line l;
      l.direction_sum = w * dir;
      l.point_sum = w * (s.start + s.end) / 2;
      l.weight = w;
      l.segment_weight = s.weight;
      l.lo = s.start;
      l.hi = s.end;
      if (robot >= 0 && robot < 32) {
        l.robot_length[robot] += length;
        l.robot_mask |= 1u << robot;
      }
      lines.push_back(l);
      register_line(static_cast<int>(lines.size()) - 1);
      continue;
    }
    Line& l = lines[match];
    const Vec2 aligned = l.direction_sum.dot(dir) < 0 ? Vec2(-dir) : dir;
    l.direction_sum += w * aligned;
    l.point_sum += w * (s.start + s.end) / 2;
    l.weight += w;
    l.segment_weight += s.weight;
    if (robot >= 0 && robot < 32) {
      l.robot_length[robot] += length;
      l.robot_mask |= 1u << robot;
    }
    // New extremes along the new axis, projected onto it.
    const Vec2 ldir = l.Direction();
    const Vec2 c = l.Centre();
    double lo = 0, hi = 0;
    bool first = true;
    for (const Vec2& p : {l.lo, l.hi, s.start, s.end}) {
      const double t = ldir.dot(p - c);
      if (first || t < lo) lo = t;
      if (first || t > hi) hi = t;
      first = false;
    }
    l.lo = c + lo * ldir;
    l.hi = c + hi * ldir;
    register_line(match);
  }
  std::vector<MergedSegment> out;
  out.reserve(lines.size());
  for (const Line& l : lines) {
    MergedSegment m;
    m.segment = Segment{l.lo, l.hi, l.segment_weight};
    m.robot_mask = l.robot_mask;
    m.first_robot = static_cast<int>(
        std::max_element(l.robot_length.begin(), l.robot_length.end()) - l.robot_length.begin());
    out.push_back(m);
  }
  return out;
}

size_t DropSegmentsOnTrajectories(std::vector<std::pair<int, Segment>>* segments,
                                  const std::vector<Vec2>& trajectory_points, double radius_m) {
  if (trajectory_points.empty() || radius_m <= 0) return 0;
  const double cell = std::max(radius_m, 0.1);
  std::unordered_map<int64_t, std::vector<Vec2>> grid;
  auto key = [cell](const Vec2& p) {
    return CellKey(static_cast<int64_t>(std::floor(p.x() / cell)),
                   static_cast<int64_t>(std::floor(p.y() / cell)));
  };
  for (const Vec2& p : trajectory_points) {
    if (IsFinite(p)) grid[key(p)].push_back(p);
  }
  auto near = [&](const Vec2& p) {
    const int64_t cx = static_cast<int64_t>(std::floor(p.x() / cell));
    const int64_t cy = static_cast<int64_t>(std::floor(p.y() / cell));
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = grid.find(CellKey(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (const Vec2& q : it->second) {
          if ((q - p).squaredNorm() <= radius_m * radius_m) return true;
        }
      }
    }
    return false;
  };
  const size_t before = segments->size();
  segments->erase(std::remove_if(segments->begin(), segments->end(),
                                 [&](const std::pair<int, Segment>& item) {
                                   const Segment& s = item.second;
                                   const int n = std::max(1, static_cast<int>(s.Length() / 0.05));
                                   int close = 0;
                                   for (int i = 0; i <= n; ++i) {
                                     close += near(s.start + (s.end - s.start) * (double(i) / n));
                                   }
                                   return 2 * close > n + 1;
                                 }),
                  segments->end());
  return before - segments->size();
}

}  // namespace saviour::comstation
