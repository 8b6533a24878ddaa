// The global segment map: segments in the world frame, each anchored to the keyframe that
// first observed it. A new segment that is collinear with, faces the same way as (the side it
// was seen from, LineExtraction::segments) and overlaps (or nearly touches) a
// map segment is fused into it, so the map grows with the explored area rather than with the
// number of scans. Not thread-safe: one writer, no concurrent readers.
#ifndef SAVIOUR_SLAM_SEGMENT_MAP_H_
#define SAVIOUR_SLAM_SEGMENT_MAP_H_

#include <Eigen/Core>
#include <unordered_map>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct SegmentMapOptions {
  double fuse_angle_deg = 3.0;          // max direction difference to fuse
  double fuse_distance_m = 0.06;        // max normal distance of the new endpoints to the map line
  double fuse_gap_m = 0.15;             // segments closer than this along the line are joined
  double max_fused_weight = 400.0;      // cap so a segment can still follow later evidence
  double cell_size_m = 2.0;             // spatial hash for queries
  double reanchor_tolerance_m = 0.005;  // Reanchor leaves segments moving less than this
};

SegmentMapOptions CreateSegmentMapOptions();

struct MapSegment {
  Segment segment;            // world frame
  int anchor_keyframe = -1;   // keyframe whose pose the segment moves with
  double fused_weight = 0.0;  // accumulated point support
  int observations = 0;
  bool alive = true;  // false once fused into another segment
};

class SegmentMap {
 public:
  explicit SegmentMap(const SegmentMapOptions& options) : options_(options) {}

  // Adds `world_segment`, fusing it into a compatible segment if there is one (which may in
  // turn absorb neighbours it now touches). Returns the id of the segment that holds it.
  int Insert(const Segment& world_segment, int anchor_keyframe);

  // True iff an alive map segment compatible with `world_segment` (as for fusing) spans it to
  // within `margin_m` at both ends, i.e. inserting it would add nothing new to the map's extent.
  bool Covers(const Segment& world_segment, double margin_m) const;

  // Alive segments with some part within `radius_m` of `center` (world frame), copied.
  // With min_observations > 1, segments seen fewer times are left out unless their anchor
  // keyframe is >= recent_anchor (new walls get a chance before they are confirmed).
  std::vector<Segment> Query(const Eigen::Vector2d& center, double radius_m,
                             int min_observations = 1, int recent_anchor = 0) const;

  // All segments, dead ones included (check `alive`); ids are indices.
  const std::vector<MapSegment>& segments() const { return segments_; }
  int alive_count() const { return alive_count_; }

  // Moves every segment with its anchor: `correction[k]` maps the old world pose of keyframe k
  // onto its new one (new * old^-1). Moved segments are re-inserted, so segments that now
  // coincide fuse; ones moving less than reanchor_tolerance_m stay put.
  void Reanchor(const std::vector<Pose2>& correction);

  void Clear();

 private:
  bool Compatible(const Segment& map_seg, const Segment& s) const;
  void Fuse(int into, const Segment& s, double weight);
  void Index(int id);
  void Unindex(int id);
  std::vector<long long> CellsOf(const Segment& s) const;
  std::vector<int> Near(const Segment& s) const;
  long long Key(int cx, int cy) const { return static_cast<long long>(cx) * 2000003LL + cy; }

  SegmentMapOptions options_;
  std::vector<MapSegment> segments_;
  std::unordered_map<long long, std::vector<int>> grid_;
  int alive_count_ = 0;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_SEGMENT_MAP_H_
