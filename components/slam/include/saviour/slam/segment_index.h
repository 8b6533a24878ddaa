// A dense uniform grid over a set of segments for constant-time "which segments pass near this
// point" queries. Built once, then read-only: concurrent const queries are thread-safe.
#ifndef SAVIOUR_SLAM_SEGMENT_INDEX_H_
#define SAVIOUR_SLAM_SEGMENT_INDEX_H_

#include <vector>

#include <Eigen/Core>

#include "saviour/slam/types.h"

namespace saviour::slam {

class SegmentIndex {
 public:
  // Indexes `segments` (kept by reference: they must outlive the index). Each segment is
  // registered in every cell within `margin_m` of it.
  SegmentIndex(const std::vector<Segment>& segments, double cell_size_m, double margin_m);

  // Returns the ids of segments within about margin_m of `p` (a superset; callers test).
  const std::vector<int>& Near(const Eigen::Vector2d& p) const;

  const std::vector<Segment>& segments() const { return segments_; }

 private:
  const std::vector<Segment>& segments_;
  double cell_size_m_;
  Eigen::Vector2d origin_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::vector<int>> cells_;
  std::vector<int> empty_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_SEGMENT_INDEX_H_
