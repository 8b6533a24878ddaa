// VictimTracker: fuses repeated detections — across frames, and with the reports of other robots
// or the station — into victims in the map frame. Each victim moves from candidate (seen once)
// to probable and definite as evidence accumulates; a report is due when a victim becomes
// probable, when it becomes definite, and when its fused position moves by more than
// republish_shift_m since the last report. Other reporters' victims keep their ids and are not
// reported again. Not thread-safe.
#ifndef SAVIOUR_VICTIM_DETECTION_VICTIM_TRACKER_H_
#define SAVIOUR_VICTIM_DETECTION_VICTIM_TRACKER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "saviour/victim_detection/localisation.h"

namespace saviour::victims {

struct TrackerOptions {
  double gate_m = 1.0;               // a detection this close to a victim is that victim
  int probable_hits = 3;             // frames with a detection before it is reported
  double probable_confidence = 0.6;  // ... and fused confidence
  int definite_hits = 5;
  double definite_confidence = 0.9;
  double frame_weight = 0.6;        // one frame's detection counts as this fraction of its
                                    // confidence (frames of one victim are not independent)
  double candidate_timeout_s = 10;  // a candidate not seen again for this long is dropped
  double republish_shift_m = 0.5;
};

enum class VictimState : uint8_t { kCandidate, kProbable, kDefinite };

struct Observation {
  Point2 map;
  double confidence = 0;
  uint32_t evidence = 0;
  double range_m = 1;  // from the robot: nearer detections weigh more in the fused position
  std::string summary;
};

struct TrackedVictim {
  std::string id;  // "<robot>/<n>", or the other reporter's id
  Point2 position;
  double variance_m2 = 0;  // spread of the detections around the fused position
  int hits = 0;
  double confidence = 0;
  uint32_t evidence = 0;
  VictimState state = VictimState::kCandidate;
  bool foreign = false;  // first reported by someone else
  int64_t first_ns = 0, last_ns = 0;
  std::string summary;  // of the strongest detection
  // Internal bookkeeping.
  double weight_sum = 0, miss = 1, best_confidence = 0;
  Point2 weighted_sum, weighted_sq;
  bool reported = false;
  VictimState reported_state = VictimState::kCandidate;
  Point2 reported_position;
};

class VictimTracker {
 public:
  VictimTracker(std::string robot_id, const TrackerOptions& options);

  // Adds the detections of one frame taken at `stamp_ns` (each victim takes at most one) and
  // returns the indices into victims() of those due for a report.
  std::vector<size_t> AddFrame(const std::vector<Observation>& observations, int64_t stamp_ns);
  // A victim reported by another robot or the station.
  void AddForeignReport(const std::string& id, const Point2& position, double confidence,
                        int64_t stamp_ns);
  // Marks victims()[index] as reported in its current state and position.
  void MarkReported(size_t index);

  const std::vector<TrackedVictim>& victims() const { return victims_; }

 private:
  std::string robot_id_;
  TrackerOptions options_;
  std::vector<TrackedVictim> victims_;
  int next_id_ = 1;
};

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_VICTIM_TRACKER_H_
