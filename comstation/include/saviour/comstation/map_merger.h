// MapMerger: every robot's segment map, as it arrives in MapSegment and SegmentMap messages,
// merged into one map of the mission (paper section 6: the operator's global map).
//
// Per robot it keeps the last SegmentMap (the "base", covering sequence numbers up to its
// last_sequence_number) plus the MapSegments received after it, keyed by sequence number.
// - A MapSegment whose number is already covered is a duplicate and is ignored.
// - A gap in the numbers is remembered; the robot's next SegmentMap that covers it fills it
//   (docs/TOPICS.md, Notes). Until then the segments around the gap are shown anyway.
// - A SegmentMap replaces everything the robot sent up to its last_sequence_number, which is
//   how a loop closure reaches the station: earlier MapSegments keep pre-closure coordinates.
// - A robot may carry a transform `map_from_robot` (its start pose was unknown and it was
//   aligned, map_alignment.h); its segments and views are moved through it.
// Merged() fuses near-collinear, overlapping segments of all robots into one line each and
// remembers which robots saw it. Not thread-safe; the station guards it with its own lock.
#ifndef SAVIOUR_COMSTATION_MAP_MERGER_H_
#define SAVIOUR_COMSTATION_MAP_MERGER_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "saviour/comstation/geometry.h"

namespace saviour::comstation {

struct FusionOptions {
  double max_angle_rad = 0.17;  // ~10 deg: directions closer than this may be one wall
  double max_offset_m = 0.15;   // perpendicular distance of the other's end points
  double max_gap_m = 0.10;      // along the line: overlapping or nearly touching
  double min_length_m = 0.05;   // shorter input segments are dropped as noise
};

// One line of the merged map, with the robots (indices into MapMerger::robots()) that saw it.
struct MergedSegment {
  Segment segment;
  uint32_t robot_mask = 0;  // bit i: robots()[i] contributed
  int first_robot = 0;      // the robot with most length in it (for its colour)
};

// What a view of the world looked like: the robot's pose and the segments it saw from there.
// The triangles between them were seen through, i.e. are free (map_raster.h).
struct View {
  Pose2 robot_pose;
  std::vector<Segment> segments;
};

enum class SegmentUpdate {
  kAppended,   // next in sequence
  kGap,        // appended, but at least one earlier number is missing
  kFilledGap,  // appended, and it was one of the missing numbers
  kDuplicate,  // already covered (re-sent, or older than the last SegmentMap)
  kRejected,   // not finite, or sequence number 0
};

struct RobotMapStats {
  uint32_t base_sequence = 0;  // last_sequence_number of the last SegmentMap
  uint32_t last_sequence = 0;  // highest MapSegment number received
  size_t missing = 0;          // numbers in (base, last] not received
  size_t segment_maps = 0;     // SegmentMaps applied
  size_t duplicates = 0;
  size_t rejected = 0;
  size_t segments = 0;  // segments the robot contributes now
};

class MapMerger {
 public:
  explicit MapMerger(FusionOptions options = {}) : options_(options) {}

  // Registers a robot (index = order of first mention). Returns its index.
  int AddRobot(const std::string& robot_id);
  const std::vector<std::string>& robots() const { return robot_ids_; }

  // A MapSegment: segments (and the pose they were seen from) in the robot's own map frame.
  SegmentUpdate AddSegments(const std::string& robot_id, uint32_t sequence_number,
                            const Pose2& robot_pose, const std::vector<Segment>& segments);
  // A SegmentMap: returns false (and changes nothing) if it is older than the last one
  // applied or has non-finite segments.
  bool SetSegmentMap(const std::string& robot_id, uint32_t last_sequence_number,
                     const std::vector<Segment>& segments);

  // Where the robot's own frame sits in the merged map (identity unless aligned).
  void SetTransform(const std::string& robot_id, const Rigid2& map_from_robot);
  Rigid2 Transform(const std::string& robot_id) const;

  // The robot's current segments in the merged map's frame (base + later MapSegments).
  std::vector<Segment> RobotSegments(const std::string& robot_id) const;
  // Every robot's segments, unfused, with the robot's index.
  std::vector<std::pair<int, Segment>> AllSegments() const;
  // The robot's views (pose + segments, merged map frame), oldest first.
  std::vector<View> Views(const std::string& robot_id) const;
  RobotMapStats Stats(const std::string& robot_id) const;

  // The fused map. Cached: recomputed only when something changed since the last call.
  const std::vector<MergedSegment>& Merged();
  // Increases whenever the input changes.
  uint64_t version() const { return version_; }

 private:
  struct RobotMap {
    uint32_t base_sequence = 0;
    std::vector<Segment> base;                        // from the last SegmentMap (robot frame)
    std::map<uint32_t, std::vector<Segment>> pieces;  // MapSegments after base (robot frame)
    std::vector<View> views;                          // robot frame
    Rigid2 map_from_robot;
    RobotMapStats stats;
  };
  RobotMap& Get(const std::string& robot_id);
  const RobotMap* Find(const std::string& robot_id) const;
  void UpdateStats(RobotMap& map);

  FusionOptions options_;
  std::vector<std::string> robot_ids_;
  std::map<std::string, RobotMap> maps_;
  uint64_t version_ = 0;
  uint64_t merged_version_ = ~uint64_t{0};
  std::vector<MergedSegment> merged_;
};

// Fuses duplicates: segments closer than `options` to each other in direction, offset and
// along-line gap become one line spanning both (weights add). Input pairs are (robot index,
// segment). Deterministic: longest segments first.
std::vector<MergedSegment> FuseSegments(const std::vector<std::pair<int, Segment>>& segments,
                                        const FusionOptions& options);

// Removes segments that lie where a robot drove: a robot is a 0.3 m disc, so no wall stands
// within `radius_m` of its trajectory. What the lasers saw of a teammate passing by (SLAM has
// no notion of moving obstacles) ends up there. A segment goes when more than half of the
// points sampled along it (every 5 cm) are that close to a trajectory point. Returns how many
// went.
size_t DropSegmentsOnTrajectories(std::vector<std::pair<int, Segment>>* segments,
                                  const std::vector<Vec2>& trajectory_points, double radius_m);

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_MAP_MERGER_H_
