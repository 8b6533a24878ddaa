// CoverageGrid: what the robot knows of the floor, for force 4 ("traversable but uncleared
// areas attract"). A cell is traversable once a laser beam has crossed it, and cleared once
// it was inside the camera's view within `clear_range_m` (close enough for the victim
// detector) with nothing in between. Attraction() leads towards the nearest uncleared
// traversable cell *along traversable cells* (breadth-first), so it points at the door of an
// unseen room rather than at the wall in front of it: the paper's force measured as a path,
// which keeps the field out of the local minimum every closed wall would otherwise be.
// Not thread-safe.
#ifndef SAVIOUR_NAVIGATION_COVERAGE_GRID_H_
#define SAVIOUR_NAVIGATION_COVERAGE_GRID_H_

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "saviour/navigation/types.h"

namespace saviour::navigation {

struct CoverageOptions {
  double cell_m = 0.5;
  double camera_fov_rad = 1.0471975511965976;  // the simulator's camera: 60 degrees
  // The victim node's reach (its localisation.max_range_m): it places no victim farther off,
  // so a cell seen only from farther is not cleared (docs/PERFORMANCE.md, "The camera clears
  // only within the detector's reach").
  double clear_range_m = 2.8;
  double wall_margin_m = 0.35;         // cells this close to a hit are not traversable
  double min_target_distance_m = 1.0;  // nearer uncleared cells are left to the camera's sweep
  double lookahead_m = 1.5;            // the force points at the path this far ahead
  double search_radius_m = 40.0;       // path length beyond which nothing attracts
};

// One laser beam in the map frame: from the sensor, in `direction`, free up to `range_m`
// (`hit` false: nothing within range).
struct Beam {
  double angle_rad;  // map frame
  double range_m;
  bool hit;
};

class CoverageGrid {
 public:
  explicit CoverageGrid(CoverageOptions options) : options_(options) {}

  // Marks free cells along every beam; the beams that reach within the camera's field of
  // view, up to clear_range_m, also clear what they cross (line of sight).
  void AddScan(const Pose2& pose, const std::vector<Beam>& beams);

  // Unit vector towards the path to the nearest uncleared traversable cell (path length at
  // least min_target_distance_m); zero if none is reachable.
  Vec2 Attraction(const Vec2& position) const;

  // A laser crossed it and the camera has not seen it.
  bool Uncleared(const Vec2& point) const;

  size_t traversable_cells() const;
  size_t cleared_cells() const;
  double cleared_fraction() const;  // of the traversable cells

 private:
  enum : uint8_t { kTraversable = 1, kCleared = 2 };
  int64_t Key(const Vec2& point) const;
  Vec2 Centre(int64_t key) const;

  CoverageOptions options_;
  std::unordered_map<int64_t, uint8_t> cells_;
};

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_COVERAGE_GRID_H_
