#include "saviour/victim_detection/victim_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saviour::victims {

namespace {

double Distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

VictimTracker::VictimTracker(std::string robot_id, const TrackerOptions& options)
    : robot_id_(std::move(robot_id)), options_(options) {}

std::vector<size_t> VictimTracker::AddFrame(const std::vector<Observation>& observations,
                                            int64_t stamp_ns) {
  // Forget candidates that were never confirmed.
  victims_.erase(std::remove_if(victims_.begin(), victims_.end(),
                                [&](const TrackedVictim& v) {
                                  return v.state == VictimState::kCandidate && !v.foreign &&
                                         (stamp_ns - v.last_ns) * 1e-9 >
                                             options_.candidate_timeout_s;
                                }),
                 victims_.end());
  std::vector<bool> taken(victims_.size(), false);
  std::vector<size_t> touched;
  // Strongest detections choose first.
  std::vector<const Observation*> order;
  for (const auto& o : observations) {
    if (std::isfinite(o.map.x) && std::isfinite(o.map.y) && std::isfinite(o.confidence) &&
        o.confidence > 0) {
      order.push_back(&o);
    }
  }
  std::sort(order.begin(), order.end(), [](const Observation* a, const Observation* b) {
    return a->confidence > b->confidence;
  });
  for (const Observation* o : order) {
    size_t best = victims_.size();
    double best_d = options_.gate_m;
    for (size_t i = 0; i < victims_.size(); ++i) {
      const double d = Distance(victims_[i].position, o->map);
      if (i < taken.size() && taken[i]) continue;
      if (d <= best_d) {
        best_d = d;
        best = i;
      }
    }
    if (best == victims_.size()) {
      TrackedVictim v;
      v.id = robot_id_ + "/" + std::to_string(next_id_++);
      v.first_ns = stamp_ns;
      v.position = o->map;
      victims_.push_back(v);
      taken.push_back(false);
    }
    taken[best] = true;
    TrackedVictim& v = victims_[best];
    const double c = std::clamp(o->confidence, 0.0, 1.0);
    const double w = c / std::pow(std::max(0.5, o->range_m), 2);
    v.weight_sum += w;
    v.weighted_sum.x += w * o->map.x;
    v.weighted_sum.y += w * o->map.y;
    v.weighted_sq.x += w * o->map.x * o->map.x;
    v.weighted_sq.y += w * o->map.y * o->map.y;
    if (!v.foreign) {
      v.position = {v.weighted_sum.x / v.weight_sum, v.weighted_sum.y / v.weight_sum};
      v.variance_m2 = std::max(0.0, v.weighted_sq.x / v.weight_sum - v.position.x * v.position.x) +
                      std::max(0.0, v.weighted_sq.y / v.weight_sum - v.position.y * v.position.y);
    }
    ++v.hits;
    v.miss *= 1 - options_.frame_weight * c;
    v.confidence = std::max(v.confidence, 1 - v.miss);
    v.evidence |= o->evidence;
    v.last_ns = stamp_ns;
    if (c >= v.best_confidence) {
      v.best_confidence = c;
      v.summary = o->summary;
    }
    if (v.hits >= options_.definite_hits && v.confidence >= options_.definite_confidence) {
      v.state = VictimState::kDefinite;
    } else if (v.state == VictimState::kCandidate && v.hits >= options_.probable_hits &&
               v.confidence >= options_.probable_confidence) {
      v.state = VictimState::kProbable;
    }
    touched.push_back(best);
  }
  std::vector<size_t> due;
  for (size_t i : touched) {
    const TrackedVictim& v = victims_[i];
    if (v.foreign || v.state == VictimState::kCandidate) continue;
    if (!v.reported || v.state != v.reported_state ||
        Distance(v.position, v.reported_position) > options_.republish_shift_m) {
      due.push_back(i);
    }
  }
  return due;
}

void VictimTracker::AddForeignReport(const std::string& id, const Point2& position,
                                     double confidence, int64_t stamp_ns) {
  for (auto& v : victims_) {
    if (v.id == id) {
      v.position = position;
      v.confidence = std::max(v.confidence, confidence);
      v.last_ns = stamp_ns;
      return;
    }
  }
  // Our own track of the same victim yields to the first reporter's id, unless we reported it.
  for (auto& v : victims_) {
    if (!v.foreign && !v.reported && Distance(v.position, position) <= options_.gate_m) {
      v.id = id;
      v.foreign = true;
      v.position = position;
      v.last_ns = stamp_ns;
      return;
    }
  }
  TrackedVictim v;
  v.id = id;
  v.foreign = true;
  v.position = position;
  v.confidence = confidence;
  v.state =
      confidence >= options_.definite_confidence ? VictimState::kDefinite : VictimState::kProbable;
  v.first_ns = v.last_ns = stamp_ns;
  victims_.push_back(v);
}

void VictimTracker::MarkReported(size_t index) {
  if (index >= victims_.size()) return;
  TrackedVictim& v = victims_[index];
  v.reported = true;
  v.reported_state = v.state;
  v.reported_position = v.position;
}

}  // namespace saviour::victims
