// Splits one laser scan into straight wall segments in a single O(n) pass over the beams
// (section 2.1 of the SBCe_Saviour 2011 TDP): a run of consecutive points grows while a fuzzy
// "same line" decision holds, and is closed with a total-least-squares fit when it breaks.
// LineExtractor is immutable after construction; Extract() is const and thread-safe.
#ifndef SAVIOUR_SLAM_LINE_EXTRACTOR_H_
#define SAVIOUR_SLAM_LINE_EXTRACTOR_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct LineExtractorOptions {
  double min_range_m = 0.05;  // ranges <= this are invalid
  double max_range_m = 40.0;  // ranges >= this (or >= scan.max_range_m) are "no return"
  // Point spacing: a gap is fully acceptable up to max(min_gap_m, gap_factor * expected beam
  // spacing at that range) and unacceptable beyond twice that.
  double min_gap_m = 0.15;
  double gap_factor = 4.0;
  // Range jump between consecutive beams that always breaks a run.
  double max_range_jump_m = 0.5;
  // Point-to-running-line distance: full membership up to line_distance_m, zero at
  // 2 * line_distance_m. Grows with range by line_distance_per_m.
  double line_distance_m = 0.04;
  double line_distance_per_m = 0.004;
  // The fuzzy memberships are combined by product; a point joins the run if >= this.
  double accept_membership = 0.5;
  int min_points = 5;          // segments need at least this many points
  double min_length_m = 0.25;  // and at least this length
  double max_rms_m = 0.05;     // and a fit no worse than this
  // Cluttered scans: if fewer than clutter_fraction of the valid points end up on segments,
  // the scan is segmented again with clutter_min_points (<= 0 disables).
  double clutter_fraction = 0.7;
  int clutter_min_points = 4;
  int min_valid_points = 10;  // scans with fewer valid beams are rejected
  int min_segments = 1;       // scans yielding fewer segments are rejected
};

// Returns options with the defaults above (the single place a parameter file would be read).
LineExtractorOptions CreateLineExtractorOptions();

struct ExtractionResult {
  bool ok = false;
  std::string error;  // why the scan was rejected, when !ok
  // Robot frame, each running counter-clockwise around the sensor: the sensor, and so the
  // face of the wall the beams saw, is on its left (Segment::normal points at it). The two
  // faces of a wall seen from both sides are two segments facing apart.
  std::vector<Segment> segments;
  std::vector<Eigen::Vector2d> points;        // robot-frame points that support a segment
  std::vector<int> point_segment;             // index into segments for each entry of points
  std::vector<Eigen::Vector2d> valid_points;  // every valid beam's point, robot frame
  int valid_beams = 0;
};

class LineExtractor {
 public:
  explicit LineExtractor(const LineExtractorOptions& options) : options_(options) {}

  // Extracts segments from `scan`. Never throws; invalid beams are skipped. The result is
  // !ok with a reason if the scan has too few valid beams or yields too few segments.
  [[nodiscard]] ExtractionResult Extract(const LaserScan& scan) const;

  const LineExtractorOptions& options() const { return options_; }

 private:
  LineExtractorOptions options_;
};

// Total-least-squares line through `points` [begin, end): writes the centroid and unit
// direction, returns the rms orthogonal residual. Needs at least two points.
double FitLine(const std::vector<Eigen::Vector2d>& points, size_t begin, size_t end,
               Eigen::Vector2d* centroid, Eigen::Vector2d* direction);

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_LINE_EXTRACTOR_H_
