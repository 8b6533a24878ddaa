// Aligning a robot whose start pose is unknown (beyond the paper): finds the rigid transform
// that lays its segment map onto the merged map of the others.
//
// 1. Rotation: the length-weighted histograms of segment directions (mod pi) of both maps are
//    circularly cross-correlated; the best peaks (and each + pi) are the candidate rotations.
// 2. Translation, per candidate: points sampled along the rotated segments are scored against
//    a distance transform of the rasterised reference map (mean of the truncated distance), by
//    a coarse-to-fine grid search over the whole reference extent, then refined together
//    with the rotation.
// The result carries the score so callers can refuse weak matches. Pure; thread-compatible.
#ifndef SAVIOUR_COMSTATION_MAP_ALIGNMENT_H_
#define SAVIOUR_COMSTATION_MAP_ALIGNMENT_H_

#include <vector>

#include "saviour/comstation/geometry.h"
#include "saviour/dds/status.h"

namespace saviour::comstation {

struct AlignmentOptions {
  double resolution_m = 0.05;         // distance-transform cell
  double truncate_m = 0.5;            // distances beyond count as this much
  double sample_step_m = 0.1;         // spacing of the points sampled along segments
  int rotation_candidates = 3;        // histogram peaks tried (each also + pi)
  double min_overlap_length_m = 4.0;  // less segment length than this: refuse to align
  // A match is accepted when at least this fraction of the robot's points lies on the
  // reference's walls (within 2 cells) and the mean truncated distance is under the limit.
  // Partial overlap is normal (each robot saw walls the others did not), so the fraction, not
  // the mean, decides.
  double min_inlier_fraction = 0.5;
  double max_mean_distance_m = 0.3;
  // Refused as ambiguous while another placement at least this far away (translation or
  // rotation) scores within this ratio of the best one.
  double distinct_translation_m = 0.5;
  double distinct_rotation_rad = 0.3;
  double ambiguity_ratio = 1.5;
};

struct Alignment {
  Rigid2 reference_from_robot;  // takes the robot's map onto the reference map
  double mean_distance_m = 0;   // mean truncated distance of the robot's points after it
  double inlier_fraction = 0;   // points within 2 cells of a reference wall
};

// Aligns `robot` (segments in its own frame) to `reference` (merged map frame). Fails with a
// reason if either is too small or the best candidate misses the acceptance limits.
Result<Alignment> AlignSegments(const std::vector<Segment>& robot,
                                const std::vector<Segment>& reference,
                                const AlignmentOptions& options = {});

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_MAP_ALIGNMENT_H_
