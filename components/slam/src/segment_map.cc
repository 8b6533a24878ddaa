#include "saviour/slam/segment_map.h"

#include <algorithm>
#include <cmath>

namespace saviour::slam {

SegmentMapOptions CreateSegmentMapOptions() { return SegmentMapOptions(); }

std::vector<long long> SegmentMap::CellsOf(const Segment& s) const {
  const double c = options_.cell_size_m;
  std::vector<long long> out;
  const double len = s.length();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * c))));
  long long last = 0;
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = s.start + (s.end - s.start) * (static_cast<double>(i) / steps);
    const long long k =
        Key(static_cast<int>(std::floor(p.x() / c)), static_cast<int>(std::floor(p.y() / c)));
    if (out.empty() || k != last) {
      if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
      last = k;
    }
  }
  return out;
}

void SegmentMap::Index(int id) {
  for (long long k : CellsOf(segments_[id].segment)) grid_[k].push_back(id);
}

void SegmentMap::Unindex(int id) {
  for (long long k : CellsOf(segments_[id].segment)) {
    auto it = grid_.find(k);
    if (it == grid_.end()) continue;
    auto& v = it->second;
    v.erase(std::remove(v.begin(), v.end(), id), v.end());
  }
}

bool SegmentMap::Compatible(const Segment& m, const Segment& s) const {
  const Eigen::Vector2d u = m.direction();
  const Eigen::Vector2d v = s.direction();
  // Facing the same way (LineExtraction::segments): the faces of a thin wall stay apart.
  if (u.dot(v) <= 0 ||
      std::abs(u.x() * v.y() - u.y() * v.x()) > std::sin(DegToRad(options_.fuse_angle_deg))) {
    return false;
  }
  const Eigen::Vector2d n(-u.y(), u.x());
  if (std::abs((s.start - m.start).dot(n)) > options_.fuse_distance_m ||
      std::abs((s.end - m.start).dot(n)) > options_.fuse_distance_m) {
    return false;
  }
  double ta = (s.start - m.start).dot(u), tb = (s.end - m.start).dot(u);
  if (ta > tb) std::swap(ta, tb);
  const double gap = std::max(ta - m.length(), -tb);  // > 0: disjoint by this much
  return gap <= options_.fuse_gap_m;
}

void SegmentMap::Fuse(int into, const Segment& s, double weight) {
  MapSegment& m = segments_[into];
  const double wm = m.fused_weight, ws = weight;
  Eigen::Vector2d um = m.segment.direction();
  Eigen::Vector2d us = s.direction();
  if (um.dot(us) < 0) us = -us;
  // Weight by support and length: a point-dense short piece should not swing a long wall.
  const double am = wm * m.segment.length(), as = ws * s.length();
  Eigen::Vector2d u = (am * um + as * us).normalized();
  const Eigen::Vector2d c = (am * m.segment.midpoint() + as * s.midpoint()) / (am + as);
  double lo = 1e300, hi = -1e300;
  for (const Eigen::Vector2d& p : {m.segment.start, m.segment.end, s.start, s.end}) {
    const double t = (p - c).dot(u);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  Unindex(into);
  m.segment.start = c + lo * u;
  m.segment.end = c + hi * u;
  m.segment.num_points += s.num_points;
  m.segment.rms_m = (wm * m.segment.rms_m + ws * s.rms_m) / (wm + ws);
  m.segment.weight = m.segment.length() / (m.segment.rms_m + 0.01);
  m.fused_weight = std::min(options_.max_fused_weight, wm + ws);
  m.observations += 1;
  Index(into);
}

std::vector<int> SegmentMap::Near(const Segment& s) const {
  // The cells a segment passes and their neighbours: a compatible segment can sit just across
  // a cell border.
  std::vector<int> ids;
  const double c = options_.cell_size_m;
  std::vector<long long> keys;
  const double len = s.length();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / (0.5 * c))));
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Vector2d p = s.start + (s.end - s.start) * (static_cast<double>(i) / steps);
    const int cx = static_cast<int>(std::floor(p.x() / c));
    const int cy = static_cast<int>(std::floor(p.y() / c));
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) keys.push_back(Key(cx + dx, cy + dy));
    }
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  for (long long k : keys) {
    auto it = grid_.find(k);
    if (it == grid_.end()) continue;
    ids.insert(ids.end(), it->second.begin(), it->second.end());
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

int SegmentMap::Insert(const Segment& s, int anchor_keyframe) {
  const double weight = std::max(1, s.num_points);
  int target = -1;
  for (int id : Near(s)) {
    if (segments_[id].alive && Compatible(segments_[id].segment, s)) {
      // Prefer the best-supported candidate.
      if (target < 0 || segments_[id].fused_weight > segments_[target].fused_weight) target = id;
    }
  }
  if (target < 0) {
    MapSegment m;
    m.segment = s;
    m.anchor_keyframe = anchor_keyframe;
    m.fused_weight = weight;
    m.observations = 1;
    segments_.push_back(m);
    ++alive_count_;
    const int id = static_cast<int>(segments_.size()) - 1;
    Index(id);
    return id;
  }
  Fuse(target, s, weight);
  // The grown segment may now bridge to others on the same line: absorb them.
  for (bool merged = true; merged;) {
    merged = false;
    for (int id : Near(segments_[target].segment)) {
      if (id == target || !segments_[id].alive) continue;
      if (!Compatible(segments_[target].segment, segments_[id].segment)) continue;
      const MapSegment other = segments_[id];
      Unindex(id);
      segments_[id].alive = false;
      --alive_count_;
      Fuse(target, other.segment, other.fused_weight);
      merged = true;
      break;
    }
  }
  return target;
}

bool SegmentMap::Covers(const Segment& s, double margin_m) const {
  for (int id : Near(s)) {
    const MapSegment& m = segments_[id];
    if (!m.alive || !Compatible(m.segment, s)) continue;
    const Eigen::Vector2d u = m.segment.direction();
    double ta = (s.start - m.segment.start).dot(u), tb = (s.end - m.segment.start).dot(u);
    if (ta > tb) std::swap(ta, tb);
    if (ta >= -margin_m && tb <= m.segment.length() + margin_m) return true;
  }
  return false;
}

std::vector<Segment> SegmentMap::Query(const Eigen::Vector2d& center, double radius_m,
                                       int min_observations, int recent_anchor) const {
  const double c = options_.cell_size_m;
  const int x0 = static_cast<int>(std::floor((center.x() - radius_m) / c));
  const int x1 = static_cast<int>(std::floor((center.x() + radius_m) / c));
  const int y0 = static_cast<int>(std::floor((center.y() - radius_m) / c));
  const int y1 = static_cast<int>(std::floor((center.y() + radius_m) / c));
  std::vector<int> ids;
  for (int x = x0; x <= x1; ++x) {
    for (int y = y0; y <= y1; ++y) {
      auto it = grid_.find(Key(x, y));
      if (it == grid_.end()) continue;
      ids.insert(ids.end(), it->second.begin(), it->second.end());
    }
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<Segment> out;
  out.reserve(ids.size());
  for (int id : ids) {
    const MapSegment& m = segments_[id];
    if (!m.alive) continue;
    if (m.observations < min_observations && m.anchor_keyframe < recent_anchor) continue;
    if (PointToSegmentDistance(center, m.segment.start, m.segment.end) <= radius_m) {
      out.push_back(m.segment);
    }
  }
  return out;
}

void SegmentMap::Reanchor(const std::vector<Pose2>& correction) {
  // Only segments whose anchor moved noticeably are taken out and re-inserted (re-fusing with
  // what they now overlap); the rest stay where they are, which keeps a closure cheap.
  std::vector<MapSegment> moved;
  for (size_t id = 0; id < segments_.size(); ++id) {
    MapSegment& m = segments_[id];
    if (!m.alive || m.anchor_keyframe < 0 ||
        m.anchor_keyframe >= static_cast<int>(correction.size())) {
      continue;
    }
    const Pose2& c = correction[m.anchor_keyframe];
    const Eigen::Vector2d mid = m.segment.midpoint();
    const double motion = (c * m.segment.start - m.segment.start).norm() +
                          (c * m.segment.end - m.segment.end).norm() + (c * mid - mid).norm();
    if (motion < 3.0 * options_.reanchor_tolerance_m) continue;
    Unindex(static_cast<int>(id));
    m.alive = false;
    --alive_count_;
    MapSegment n = m;
    n.segment = TransformSegment(c, m.segment);
    moved.push_back(n);
  }
  for (const MapSegment& m : moved) {
    const int id = Insert(m.segment, m.anchor_keyframe);
    MapSegment& n = segments_[id];
    if (n.observations == 1) n.fused_weight = m.fused_weight;
  }
}

void SegmentMap::Clear() {
  segments_.clear();
  grid_.clear();
  alive_count_ = 0;
}

}  // namespace saviour::slam
