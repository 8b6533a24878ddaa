#include "saviour/slam/segment_index.h"

#include <algorithm>
#include <cmath>

namespace saviour::slam {

SegmentIndex::SegmentIndex(const std::vector<Segment>& segments, double cell_size_m,
                           double margin_m)
    : segments_(segments), cell_size_m_(cell_size_m) {
  if (segments.empty()) return;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Segment& s : segments) {
    lo = lo.cwiseMin(s.start).cwiseMin(s.end);
    hi = hi.cwiseMax(s.start).cwiseMax(s.end);
  }
  lo.array() -= margin_m + cell_size_m;
  hi.array() += margin_m + cell_size_m;
  origin_ = lo;
  width_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_size_m)) + 1;
  height_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_size_m)) + 1;
  cells_.assign(static_cast<size_t>(width_) * height_, {});
  const double reach = margin_m + 0.7072 * cell_size_m;  // cell centre to corner
  for (size_t id = 0; id < segments.size(); ++id) {
    const Segment& s = segments[id];
    const Eigen::Vector2d a = s.start.cwiseMin(s.end).array() - margin_m;
    const Eigen::Vector2d b = s.start.cwiseMax(s.end).array() + margin_m;
    const int x0 = std::max(0, static_cast<int>((a.x() - origin_.x()) / cell_size_m));
    const int y0 = std::max(0, static_cast<int>((a.y() - origin_.y()) / cell_size_m));
    const int x1 = std::min(width_ - 1, static_cast<int>((b.x() - origin_.x()) / cell_size_m));
    const int y1 = std::min(height_ - 1, static_cast<int>((b.y() - origin_.y()) / cell_size_m));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d c = origin_ + Eigen::Vector2d((x + 0.5) * cell_size_m,
                                                            (y + 0.5) * cell_size_m);
        if (PointToSegmentDistance(c, s.start, s.end) <= reach) {
          cells_[static_cast<size_t>(y) * width_ + x].push_back(static_cast<int>(id));
        }
      }
    }
  }
}

const std::vector<int>& SegmentIndex::Near(const Eigen::Vector2d& p) const {
  if (cells_.empty()) return empty_;
  const int x = static_cast<int>(std::floor((p.x() - origin_.x()) / cell_size_m_));
  const int y = static_cast<int>(std::floor((p.y() - origin_.y()) / cell_size_m_));
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return empty_;
  return cells_[static_cast<size_t>(y) * width_ + x];
}

}  // namespace saviour::slam
