// OccupancyGrid: occupancy counts on a fixed grid from a robot's own scans, inflated by the
// robot's size, and PlanToNearest, Dijkstra's wavefront over it to the cheapest cell a caller
// wants (navfn, move_base's default global planner, is that same Dijkstra). Used by the
// field's exploration force (navigator.h) and by the frontier baseline (bench/). Not
// thread-safe.
#ifndef SAVIOUR_NAVIGATION_OCCUPANCY_GRID_H_
#define SAVIOUR_NAVIGATION_OCCUPANCY_GRID_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "saviour/navigation/types.h"

namespace saviour::navigation {

struct OccupancyGridOptions {
  double cell_m = 0.1;
  Vec2 origin = Vec2::Zero();  // lower-left corner of the grid
  int width = 0, height = 0;   // cells; scan parts outside are ignored
  double inflation_m = 0.35;   // cells this close to an occupied one cannot be planned through
  double near_m = 0.7;  // cells this close cost near_cost more per step (keeps to the middle)
};

// Occupancy counts per cell: a return adds hit_weight, a beam crossing subtracts 1, clamped to
// [-limit, limit]; unknown until a beam has crossed or ended in the cell.
class OccupancyGrid {
 public:
  explicit OccupancyGrid(OccupancyGridOptions options);

  // One scan in the robot frame (x forward) from `pose` (map frame); non-finite or
  // non-positive ranges are skipped, ranges >= range_max mean no return (free up to it).
  void AddScan(const Pose2& pose, double angle_min, double angle_increment,
               const std::vector<float>& ranges, double range_max);

  // Extends the grid by whole cells (every cell keeps its centre and state) so that it covers
  // the box [lo, hi]. Returns whether it grew; not beyond 4000 cells a side. Indices change;
  // a PlannerScratch resets itself.
  bool GrowToCover(const Vec2& lo, const Vec2& hi);

  bool Inside(int x, int y) const { return x >= 0 && y >= 0 && x < opt_.width && y < opt_.height; }
  int Index(int x, int y) const { return y * opt_.width + x; }
  bool CellOf(const Vec2& point, int* x, int* y) const;
  Vec2 Centre(int index) const;
  bool Known(int index) const { return known_[index] != 0; }
  bool Occupied(int index) const { return known_[index] && value_[index] > 0; }
  bool Free(int index) const { return known_[index] && value_[index] <= 0; }
  bool Blocked(int index) const { return blocked_[index] > 0; }  // within inflation of occupied
  int BlockedBy(int index) const { return blocked_[index]; }     // occupied cells that near
  bool Near(int index) const { return near_[index] > 0; }
  // Appends to `points` (the live scan, in the frame of `pose`: x forward), in that frame, the
  // point nearest to the pose of every occupied cell within radius_m of it in x and y (a
  // square) that no given point falls in or next to: the remembered obstacles a safety check
  // should see beside the live scan (something thin seen edge-on gives the laser few returns or
  // none). Where the scan sees the wall, its returns stand alone: a cell's nearest point lies up
  // to a cell nearer than the wall, and so closed doors the robot fits through.
  void AppendOccupiedNear(const Pose2& pose, double radius_m, std::vector<Vec2>* points) const;
  // Whether `point` (map frame) lies in or next to a cell occupied since at least `scans`
  // scans before the newest: a return there is a wall the grid knew. One anywhere else (on
  // floor seen clear, never seen, or where something has only just stood: what closes in
  // marks the cells it leaves behind) may be something that moves.
  bool OccupiedNear(const Vec2& point, int scans) const;
  // Whether at least `fraction` of the cells within radius_m of cell `index` in x and y (a
  // square) are unknown; cells outside the grid count as unknown. Stops counting once they are.
  bool UnknownNear(int index, double radius_m, double fraction) const;
  // The fraction of the cells within radius_m of cell `index` in x and y (a square) that are
  // unknown, counting cells outside the grid as unknown. O(1): a summed-area table of the known
  // cells, rebuilt on the first call after the grid learnt a cell.
  double UnknownFraction(int index, double radius_m) const;
  const OccupancyGridOptions& options() const { return opt_; }
  int width() const { return opt_.width; }
  int height() const { return opt_.height; }

 private:
  void Observe(int index, int delta);
  void Inflate(int index, int sign);

  OccupancyGridOptions opt_;
  std::vector<int8_t> value_;
  std::vector<uint8_t> known_;
  std::vector<uint16_t> blocked_, near_;
  std::vector<uint32_t> occupied_since_;               // the scan a cell last became occupied in
  uint32_t scans_ = 0;                                 // AddScan calls so far
  std::vector<int> inflation_offsets_, near_offsets_;  // (dx, dy) pairs within the radii
  mutable std::vector<int32_t> known_sums_;  // (width + 1) x (height + 1), for UnknownFraction
  mutable bool known_sums_stale_ = true;
};

// What a search keeps between calls on one grid, so a replan only resets what the last wrote.
struct PlannerScratch {
  std::vector<float> cost;
  std::vector<int> parent;
  std::vector<int> touched;
};

// Dijkstra from `start` over free cells (diagonal steps cost sqrt 2, cells near obstacles
// `near_cost` more, inflated cells 50 more and entered only on the way out of them, each step
// within inflation of fewer occupied cells: a start inside gets out, no path crosses them) to
// the cheapest cell other than the start for which `is_target(index)` holds. Fills `path`
// (cell centres, start first) and `path_length_m`; returns the target's index, -1 if none is
// reachable.
int PlanToNearest(const OccupancyGrid& grid, const Vec2& start,
                  const std::function<bool(int index)>& is_target, double near_cost,
                  PlannerScratch* scratch, std::vector<Vec2>* path, double* path_length_m);

// The same search for the cell with the least path length plus `extra_cost_m(index)` (m, >= 0;
// infinite: not a target), e.g. a cost for turning to a target behind. It stops as soon as no
// farther cell can do better. `path_length_m` is the path's alone, without the extra. With
// `through_unknown` unknown cells are planned on as if free (navfn's allow_unknown): the way to
// a goal the robot has not seen yet.
int PlanToCheapest(const OccupancyGrid& grid, const Vec2& start,
                   const std::function<double(int index)>& extra_cost_m, double near_cost,
                   PlannerScratch* scratch, std::vector<Vec2>* path, double* path_length_m,
                   bool through_unknown = false);

// Pure pursuit's target: the first path point at least `lookahead_m` from `position`, after
// the path point nearest to it; the path's end if none is that far.
Vec2 LookaheadPoint(const std::vector<Vec2>& path, const Vec2& position, double lookahead_m);

}  // namespace saviour::navigation

#endif  // SAVIOUR_NAVIGATION_OCCUPANCY_GRID_H_
