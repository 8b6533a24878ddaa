#include "saviour/simulator/segment_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saviour::simulator {

namespace {

// Liang-Barsky: true iff segment s meets the box [lo, hi].
bool SegmentMeetsBox(const Segment& s, const Vec2& lo, const Vec2& hi) {
  const Vec2 d = s.b - s.a;
  double t0 = 0, t1 = 1;
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0) {
      if (s.a[axis] < lo[axis] || s.a[axis] > hi[axis]) {
        return false;
      }
      continue;
    }
    double ta = (lo[axis] - s.a[axis]) / d[axis];
    double tb = (hi[axis] - s.a[axis]) / d[axis];
    if (ta > tb) {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) {
      return false;
    }
  }
  return true;
}

}  // namespace

SegmentIndex::SegmentIndex(std::vector<WorldSegment> segments, double cell_size_m,
                           double thickness_m)
    : segments_(std::move(segments)),
      cell_size_m_(cell_size_m),
      half_thickness_m_(thickness_m / 2) {
  Vec2 lo(0, 0), hi(1, 1);
  if (!segments_.empty()) {
    lo = hi = segments_[0].segment.a;
    for (const auto& s : segments_) {
      lo = lo.cwiseMin(s.segment.a).cwiseMin(s.segment.b);
      hi = hi.cwiseMax(s.segment.a).cwiseMax(s.segment.b);
    }
  }
  // One spare cell on each side beyond the walls' surfaces, so no wall is on the grid's edge.
  lo -= Vec2(2 * half_thickness_m_, 2 * half_thickness_m_);
  hi += Vec2(2 * half_thickness_m_, 2 * half_thickness_m_);
  origin_ = lo - Vec2(cell_size_m_, cell_size_m_);
  width_ = static_cast<int>(std::ceil((hi.x() - origin_.x()) / cell_size_m_)) + 1;
  height_ = static_cast<int>(std::ceil((hi.y() - origin_.y()) / cell_size_m_)) + 1;

  // Each segment goes into every cell its wall may reach: the cells its centre line meets when
  // they are widened by the wall's half thickness (its rectangle lies within that distance of
  // the line, corners included, only up to sqrt 2 times it: hence the factor), plus a margin so
  // a beam running along a cell border still finds it.
  const double margin = std::sqrt(2.0) * half_thickness_m_ + 1e-6;
  std::vector<std::vector<uint32_t>> cells(static_cast<size_t>(width_) * height_);
  for (uint32_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i].segment;
    const int x0 = CellX(std::min(s.a.x(), s.b.x()) - margin);
    const int x1 = CellX(std::max(s.a.x(), s.b.x()) + margin);
    const int y0 = CellY(std::min(s.a.y(), s.b.y()) - margin);
    const int y1 = CellY(std::max(s.a.y(), s.b.y()) + margin);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec2 cell_lo = origin_ + Vec2(x, y) * cell_size_m_ - Vec2(margin, margin);
        const Vec2 cell_hi = cell_lo + Vec2(cell_size_m_, cell_size_m_) + 2 * Vec2(margin, margin);
        if (SegmentMeetsBox(s, cell_lo, cell_hi)) {
          cells[y * width_ + x].push_back(i);
        }
      }
    }
  }
  cell_start_.reserve(cells.size() + 1);
  cell_start_.push_back(0);
  for (const auto& cell : cells) {
    cell_items_.insert(cell_items_.end(), cell.begin(), cell.end());
    cell_start_.push_back(static_cast<uint32_t>(cell_items_.size()));
  }

  // An end another segment touches (a corner, a T, a closed door) reaches half the thickness
  // further, so the walls close the corner; a free end (a jamb) stops at its point.
  auto joined = [&](uint32_t i, const Vec2& end) {
    const int cell = CellY(end.y()) * width_ + CellX(end.x());
    for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      const uint32_t j = cell_items_[k];
      if (j != i && PointSegmentDistance(end, segments_[j].segment) < 1e-6) return true;
    }
    return false;
  };
  walls_.reserve(segments_.size());
  for (uint32_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i].segment;
    walls_.push_back({s, half_thickness_m_, joined(i, s.a) ? half_thickness_m_ : 0.0,
                      joined(i, s.b) ? half_thickness_m_ : 0.0});
  }
}

int SegmentIndex::CellX(double x) const {
  return static_cast<int>(std::floor((x - origin_.x()) / cell_size_m_));
}
int SegmentIndex::CellY(double y) const {
  return static_cast<int>(std::floor((y - origin_.y()) / cell_size_m_));
}

double SegmentIndex::CastRay(const Vec2& origin, const Vec2& direction, double max_range_m) const {
  double best = max_range_m;
  Traverse(origin, origin + direction * max_range_m, [&](int cell, double t_exit) {
    for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      auto t = RayWallDistance(origin, direction, walls_[cell_items_[k]]);
      if (t && *t < best) {
        best = *t;
      }
    }
    // A hit found in this cell may lie beyond it (the segment spans cells); it is final only
    // once it is no farther than where the ray leaves the cell.
    return best > t_exit * max_range_m;
  });
  return best;
}

void SegmentIndex::RayHits(const Vec2& origin, const Vec2& direction, double max_range_m,
                           std::vector<RayHit>* hits) const {
  hits->clear();
  Traverse(origin, origin + direction * max_range_m, [&](int cell, double) {
    for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      const uint32_t i = cell_items_[k];
      auto t = RayWallDistance(origin, direction, walls_[i]);
      if (t && *t < max_range_m) {
        hits->push_back({*t, i});
      }
    }
    return true;
  });
  // A segment spanning several cells is found in each of them.
  std::sort(hits->begin(), hits->end(), [](const RayHit& a, const RayHit& b) {
    return a.segment != b.segment ? a.segment < b.segment : a.distance_m < b.distance_m;
  });
  hits->erase(std::unique(hits->begin(), hits->end(),
                          [](const RayHit& a, const RayHit& b) { return a.segment == b.segment; }),
              hits->end());
  std::sort(hits->begin(), hits->end(),
            [](const RayHit& a, const RayHit& b) { return a.distance_m < b.distance_m; });
}

double SegmentIndex::Clearance(const Vec2& point, double search_radius_m) const {
  double best = search_radius_m;
  const int x0 = std::max(0, CellX(point.x() - search_radius_m));
  const int x1 = std::min(width_ - 1, CellX(point.x() + search_radius_m));
  const int y0 = std::max(0, CellY(point.y() - search_radius_m));
  const int y1 = std::min(height_ - 1, CellY(point.y() + search_radius_m));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const int cell = y * width_ + x;
      for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
        best = std::min(best, PointWallDistance(point, walls_[cell_items_[k]]));
      }
    }
  }
  return best;
}

}  // namespace saviour::simulator
