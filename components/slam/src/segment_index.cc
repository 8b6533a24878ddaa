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
  const size_t ncells = static_cast<size_t>(width_) * height_;
  directions_.reserve(segments.size());
  lengths_.reserve(segments.size());
  for (const Segment& s : segments) {
    directions_.push_back(s.direction());
    lengths_.push_back(s.length());
  }
  // Two passes over the same cell walk (count, then fill) into compressed rows. Each segment
  // is sampled every cell and registers the block of cells within the margin of each sample;
  // `stamp` dedupes a segment's cells.
  std::vector<int> stamp(ncells, -1);
  std::vector<int> count(ncells + 1, 0);
  // A point within margin_m of a segment is within sqrt((step/2)^2 + margin^2) of a sample.
  const double half_step = 0.5 * cell_size_m;
  const int r = static_cast<int>(
      std::ceil(std::sqrt(half_step * half_step + margin_m * margin_m) / cell_size_m));
  auto walk = [&](auto&& visit) {
    std::fill(stamp.begin(), stamp.end(), -1);
    for (size_t id = 0; id < segments.size(); ++id) {
      const Segment& s = segments[id];
      const int steps = std::max(1, static_cast<int>(std::ceil(lengths_[id] / cell_size_m)));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d p = s.start + (s.end - s.start) * (static_cast<double>(k) / steps);
        const int cx = static_cast<int>((p.x() - origin_.x()) / cell_size_m);
        const int cy = static_cast<int>((p.y() - origin_.y()) / cell_size_m);
        for (int y = std::max(0, cy - r); y <= std::min(height_ - 1, cy + r); ++y) {
          for (int x = std::max(0, cx - r); x <= std::min(width_ - 1, cx + r); ++x) {
            const size_t c = static_cast<size_t>(y) * width_ + x;
            if (stamp[c] == static_cast<int>(id)) continue;
            stamp[c] = static_cast<int>(id);
            visit(c, static_cast<int>(id));
          }
        }
      }
    }
  };
  walk([&](size_t c, int) { ++count[c + 1]; });
  for (size_t c = 0; c < ncells; ++c) count[c + 1] += count[c];
  offsets_ = count;
  ids_.resize(static_cast<size_t>(offsets_[ncells]));
  walk([&](size_t c, int id) { ids_[static_cast<size_t>(count[c]++)] = id; });
}

SegmentIndex::Span SegmentIndex::Near(const Eigen::Vector2d& p) const {
  if (offsets_.empty()) return {};
  const int x = static_cast<int>(std::floor((p.x() - origin_.x()) / cell_size_m_));
  const int y = static_cast<int>(std::floor((p.y() - origin_.y()) / cell_size_m_));
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
  const size_t c = static_cast<size_t>(y) * width_ + x;
  return {ids_.data() + offsets_[c], ids_.data() + offsets_[c + 1]};
}

}  // namespace saviour::slam
