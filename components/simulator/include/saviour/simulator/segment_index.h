// SegmentIndex: a uniform grid over a world's segments answering the simulator's spatial
// queries — first hit along a ray (laser), walls crossed by a segment (radio), clearance
// around a point (collision) — in time proportional to the cells visited, not the number of
// segments. Immutable after construction; const methods are safe to call concurrently.
#ifndef SAVIOUR_SIMULATOR_SEGMENT_INDEX_H_
#define SAVIOUR_SIMULATOR_SEGMENT_INDEX_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "saviour/simulator/geometry.h"
#include "saviour/simulator/world.h"

namespace saviour::simulator {

class SegmentIndex {
 public:
  // Indexes `segments` in square cells of `cell_size_m` (> 0). Rays and clearances see every
  // segment as a wall `thickness_m` (>= 0) thick around it (WallShape): its ends reach half
  // the thickness beyond an end another segment touches, and stop at a free one. The radio's
  // crossings count the bare segments.
  explicit SegmentIndex(std::vector<WorldSegment> segments, double cell_size_m = 1.0,
                        double thickness_m = 0);

  // Distance from `origin` along the unit vector `direction` to the first segment, or
  // `max_range_m` if none is closer.
  double CastRay(const Vec2& origin, const Vec2& direction, double max_range_m) const;

  // Number of distinct segments the segment a-b touches, counting only kinds for which
  // `counts(kind)` is true.
  template <class Predicate>
  int CountCrossings(const Vec2& a, const Vec2& b, Predicate counts) const;

  struct RayHit {
    double distance_m;
    uint32_t segment;  // index into segments()
  };
  // Every segment the ray meets within max_range_m, nearest first, each segment once.
  void RayHits(const Vec2& origin, const Vec2& direction, double max_range_m,
               std::vector<RayHit>* hits) const;

  // Distance from `point` to the nearest segment's surface (0 inside it), or `search_radius_m`
  // if none is closer.
  double Clearance(const Vec2& point, double search_radius_m) const;

  const std::vector<WorldSegment>& segments() const { return segments_; }
  double thickness_m() const { return 2 * half_thickness_m_; }

 private:
  // Calls visit(cell_index, t_exit) for every grid cell the segment a-b passes through, in
  // order from a, until visit returns false; t_exit is where a + t (b - a) leaves the cell.
  template <class Visit>
  void Traverse(const Vec2& a, const Vec2& b, Visit visit) const;
  int CellX(double x) const;
  int CellY(double y) const;

  std::vector<WorldSegment> segments_;
  std::vector<WallShape> walls_;  // per segment
  double cell_size_m_;
  double half_thickness_m_;
  Vec2 origin_{0, 0};
  int width_ = 1, height_ = 1;
  // Segments per cell, CSR layout: cell c holds cell_items_[cell_start_[c] .. cell_start_[c+1]).
  std::vector<uint32_t> cell_start_;
  std::vector<uint32_t> cell_items_;
};

// Implementation of the template members.

template <class Visit>
void SegmentIndex::Traverse(const Vec2& a, const Vec2& b, Visit visit) const {
  // Amanatides & Woo grid traversal, clamped to the grid: anything outside it holds no
  // segment, so the parts of a-b outside are skipped.
  const Vec2 d = b - a;
  int cx = CellX(a.x()), cy = CellY(a.y());
  const int ex = CellX(b.x()), ey = CellY(b.y());
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  const double inf = 1e300;
  const double next_x = origin_.x() + (cx + (step_x > 0 ? 1 : 0)) * cell_size_m_;
  const double next_y = origin_.y() + (cy + (step_y > 0 ? 1 : 0)) * cell_size_m_;
  double t_max_x = d.x() != 0 ? (next_x - a.x()) / d.x() : inf;
  double t_max_y = d.y() != 0 ? (next_y - a.y()) / d.y() : inf;
  const double t_delta_x = d.x() != 0 ? cell_size_m_ / std::abs(d.x()) : inf;
  const double t_delta_y = d.y() != 0 ? cell_size_m_ / std::abs(d.y()) : inf;
  const int max_steps = std::abs(ex - cx) + std::abs(ey - cy) + 1;
  for (int i = 0; i < max_steps; ++i) {
    if (cx >= 0 && cy >= 0 && cx < width_ && cy < height_) {
      if (!visit(cy * width_ + cx, std::min(t_max_x, t_max_y))) {
        return;
      }
    }
    if (t_max_x < t_max_y) {
      cx += step_x;
      t_max_x += t_delta_x;
    } else {
      cy += step_y;
      t_max_y += t_delta_y;
    }
  }
}

template <class Predicate>
int SegmentIndex::CountCrossings(const Vec2& a, const Vec2& b, Predicate counts) const {
  std::vector<uint32_t> candidates;
  Traverse(a, b, [&](int cell, double) {
    for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      candidates.push_back(cell_items_[k]);
    }
    return true;
  });
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  const Segment query{a, b};
  int crossings = 0;
  for (uint32_t i : candidates) {
    if (counts(segments_[i].kind) && SegmentsIntersect(query, segments_[i].segment)) {
      ++crossings;
    }
  }
  return crossings;
}

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_SEGMENT_INDEX_H_
