// A dense uniform grid over a set of segments for constant-time "which segments pass near this
// point" queries. Built once, then read-only: concurrent const queries are thread-safe.
#ifndef SAVIOUR_SLAM_SEGMENT_INDEX_H_
#define SAVIOUR_SLAM_SEGMENT_INDEX_H_

#include <Eigen/Core>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

class SegmentIndex {
 public:
  // Indexes `segments` (kept by reference: they must outlive the index). Each segment is
  // registered in every cell within `margin_m` of it.
  SegmentIndex(const std::vector<Segment>& segments, double cell_size_m, double margin_m);

  // A range of segment ids.
  struct Span {
    const int* first = nullptr;
    const int* last = nullptr;
    const int* begin() const { return first; }
    const int* end() const { return last; }
    bool empty() const { return first == last; }
    size_t size() const { return static_cast<size_t>(last - first); }
  };

  // Returns the ids of segments within about margin_m of `p` (a superset; callers test).
  Span Near(const Eigen::Vector2d& p) const;

  const std::vector<Segment>& segments() const { return segments_; }
  // Precomputed per segment: unit direction (start to end) and length.
  const Eigen::Vector2d& direction(int id) const { return directions_[id]; }
  double length(int id) const { return lengths_[id]; }

 private:
  const std::vector<Segment>& segments_;
  double cell_size_m_;
  Eigen::Vector2d origin_;
  int width_ = 0;
  int height_ = 0;
  // Compressed rows: the ids of cell c are ids_[offsets_[c] .. offsets_[c + 1]).
  std::vector<int> offsets_;
  std::vector<int> ids_;
  std::vector<Eigen::Vector2d> directions_;
  std::vector<double> lengths_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_SEGMENT_INDEX_H_
