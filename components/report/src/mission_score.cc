#include "saviour/report/mission_score.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "saviour/simulator/camera.h"
#include "saviour/simulator/explorable_area.h"
#include "saviour/simulator/segment_index.h"

namespace saviour::report {
namespace {

// The true position at `stamp_ns`, between the two truth samples around it; false outside the
// truth's span or across a gap wider than `max_gap_ns`.
bool TruthAt(const std::vector<TimedPose>& truth, int64_t stamp_ns, int64_t max_gap_ns,
             Vec2* position) {
  const auto after =
      std::lower_bound(truth.begin(), truth.end(), stamp_ns,
                       [](const TimedPose& pose, int64_t stamp) { return pose.stamp_ns < stamp; });
  if (after == truth.end()) return false;
  if (after->stamp_ns == stamp_ns) {
    *position = after->position;
    return true;
  }
  if (after == truth.begin()) return false;
  const TimedPose& before = *(after - 1);
  const int64_t span = after->stamp_ns - before.stamp_ns;
  if (span <= 0 || span > max_gap_ns) return false;
  const double t = static_cast<double>(stamp_ns - before.stamp_ns) / static_cast<double>(span);
  *position = (1 - t) * before.position + t * after->position;
  return true;
}

RobotScore ScoreRobot(const std::string& id, const RobotRecord& robot, int64_t max_gap_ns) {
  RobotScore score;
  score.id = id;
  score.collisions = robot.collisions;
  for (size_t i = 1; i < robot.truth.size(); ++i) {
    score.distance_m += (robot.truth[i].position - robot.truth[i - 1].position).norm();
  }
  double sum_squared = 0;
  for (const TimedPose& estimate : robot.estimate) {
    Vec2 truth;
    if (!estimate.position.allFinite() ||
        !TruthAt(robot.truth, estimate.stamp_ns, max_gap_ns, &truth)) {
      continue;
    }
    const double error = (estimate.position - truth).norm();
    sum_squared += error * error;
    score.max_error_m = std::max(score.max_error_m, error);
    score.final_error_m = error;
    ++score.matched_poses;
  }
  if (score.matched_poses > 0) {
    score.ate_rmse_m = std::sqrt(sum_squared / static_cast<double>(score.matched_poses));
  }
  return score;
}

// Whether a robot at `pose` has `victim` whole in its camera's view and within the detector's
// reach (from the robot's centre, as the victim node's localisation.max_range_m). The figure
// is drawn turned to the lens, its full width across the view. Walls and closed doors hide
// any victim; obstacles (0.75 m, just under the lens) a lying one. Debris (0.45 m) hides
// none: the lens, 0.8 m up, looks over it.
bool InView(const TimedPose& pose, const simulator::Victim& victim,
            const simulator::SegmentIndex& index, const ScoreOptions& options,
            std::vector<simulator::SegmentIndex::RayHit>* hits) {
  if ((victim.position - pose.position).norm() > options.detector_reach_m) return false;
  const Vec2 heading(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
  const Vec2 lens = pose.position + options.camera_mount_forward_m * heading;
  const Vec2 to_victim = victim.position - lens;
  const double distance = to_victim.norm();
  const double half_width = simulator::FigureSizeOf(victim.posture).width_m / 2;
  if (distance <= half_width) return false;
  const double bearing =
      std::remainder(std::atan2(to_victim.y(), to_victim.x()) - pose.yaw_rad, 2 * M_PI);
  if (std::abs(bearing) + std::atan(half_width / distance) > options.camera_fov_rad / 2) {
    return false;
  }
  // Up to its near side: a segment it lies against does not hide it.
  index.RayHits(lens, to_victim / distance, distance - 0.3, hits);
  const bool lying = victim.posture == simulator::Posture::kLying;
  for (const simulator::SegmentIndex::RayHit& hit : *hits) {
    const simulator::SurfaceKind kind = index.segments()[hit.segment].kind;
    if (kind == simulator::SurfaceKind::kWall || kind == simulator::SurfaceKind::kDoor ||
        (lying && kind == simulator::SurfaceKind::kObstacle)) {
      return false;
    }
  }
  return true;
}

std::vector<VictimSighting> Sightings(const MissionRecord& record, const simulator::World& world,
                                      const std::set<std::string>& found,
                                      const ScoreOptions& options) {
  const simulator::SegmentIndex index(world.segments, 1.0, world.wall_thickness_m);
  std::vector<VictimSighting> sightings;
  std::vector<simulator::SegmentIndex::RayHit> hits;
  int64_t start_ns = std::numeric_limits<int64_t>::max();
  for (const auto& [id, robot] : record.robots) {
    if (!robot.truth.empty()) start_ns = std::min(start_ns, robot.truth.front().stamp_ns);
  }
  const double max_gap_s = options.max_interpolation_gap_s;
  for (const simulator::Victim& victim : world.victims) {
    VictimSighting sighting;
    sighting.true_id = victim.id;
    sighting.posture = simulator::PostureName(victim.posture);
    sighting.found = found.count(victim.id) > 0;
    const Vec2 facing(std::cos(victim.yaw_rad), std::sin(victim.yaw_rad));
    for (const auto& [id, robot] : record.robots) {
      for (size_t i = 0; i + 1 < robot.truth.size(); ++i) {
        const TimedPose& pose = robot.truth[i];
        if (!InView(pose, victim, index, options, &hits)) continue;
        // Each sample stands for the time to the next one, up to the interpolation gap.
        const double dt = std::min(
            static_cast<double>(robot.truth[i + 1].stamp_ns - pose.stamp_ns) * 1e-9, max_gap_s);
        const double time_s = static_cast<double>(pose.stamp_ns - start_ns) * 1e-9;
        const double distance = (victim.position - pose.position).norm();
        sighting.in_view_s += dt;
        if (victim.posture != simulator::Posture::kLying &&
            facing.dot(pose.position - victim.position) > 0) {
          sighting.facing_view_s += dt;
        }
        if (sighting.first_in_view_s < 0 || time_s < sighting.first_in_view_s) {
          sighting.first_in_view_s = time_s;
          sighting.first_seen_by = id;
        }
        if (sighting.nearest_view_m == 0 || distance < sighting.nearest_view_m) {
          sighting.nearest_view_m = distance;
        }
      }
    }
    sightings.push_back(sighting);
  }
  return sightings;
}

}  // namespace

std::vector<TrueVictim> TrueVictims(const MissionRecord& record, const simulator::World& world) {
  if (!record.true_victims.empty()) return record.true_victims;
  std::vector<TrueVictim> truth;
  for (const simulator::Victim& victim : world.victims) {
    truth.push_back({victim.id, Vec2(victim.position.x(), victim.position.y())});
  }
  return truth;
}

MissionScore ScoreMission(const MissionRecord& record, const simulator::World& world,
                          const ScoreOptions& options) {
  MissionScore score;
  score.duration_s = record.duration_s;
  const auto max_gap_ns = static_cast<int64_t>(options.max_interpolation_gap_s * 1e9);
  for (const auto& [id, robot] : record.robots) {
    score.robots.push_back(ScoreRobot(id, robot, max_gap_ns));
    score.collisions += robot.collisions;
  }

  const std::vector<TrueVictim> truth = TrueVictims(record, world);
  score.victims_total = static_cast<int>(truth.size());
  std::vector<const ReportedVictim*> reports;
  for (const ReportedVictim& report : record.victims) reports.push_back(&report);
  // The earliest report of a true victim finds it; later ones are duplicates.
  std::stable_sort(
      reports.begin(), reports.end(),
      [](const ReportedVictim* a, const ReportedVictim* b) { return a->stamp_ns < b->stamp_ns; });
  std::set<std::string> found;
  for (const ReportedVictim* report : reports) {
    VictimScore victim;
    victim.victim_id = report->victim_id;
    victim.robot_id = report->robot_id;
    victim.position = report->position;
    victim.time_s = static_cast<double>(report->stamp_ns) * 1e-9;
    victim.error_m = std::numeric_limits<double>::infinity();
    for (const TrueVictim& candidate : truth) {
      const double d = (candidate.position - report->position).norm();
      if (d < victim.error_m) {
        victim.error_m = d;
        victim.nearest_true_id = candidate.id;
      }
    }
    if (victim.error_m <= world.victim_scoring_radius_m) {
      victim.duplicate = !found.insert(victim.nearest_true_id).second;
      victim.true_positive = !victim.duplicate;
      score.true_positives += victim.true_positive ? 1 : 0;
    } else {
      ++score.false_positives;
    }
    score.victims.push_back(victim);
  }
  score.victims_found = static_cast<int>(found.size());
  score.sightings = Sightings(record, world, found, options);
  score.sighting_reach_m = options.detector_reach_m;

  score.explorable_m2 =
      simulator::ExplorableArea(world, options.coverage_cell_m, options.laser_range_m);
  if (!record.explored.empty()) score.explored_m2 = record.explored.back().area_m2;
  if (score.explorable_m2 > 0) {
    score.explored_fraction = score.explored_m2 / score.explorable_m2;
    for (const ExploredSample& sample : record.explored) {
      score.explored_fraction_over_time.emplace_back(sample.time_s,
                                                     sample.area_m2 / score.explorable_m2);
    }
  }
  return score;
}

nlohmann::json ToJson(const MissionScore& score) {
  // JSON has no infinity: an error with nothing to compare against is null.
  auto finite = [](double value) -> nlohmann::json {
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  };
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotScore& r : score.robots) {
    robots.push_back({{"id", r.id},
                      {"ate_rmse_m", r.ate_rmse_m},
                      {"max_error_m", r.max_error_m},
                      {"final_error_m", r.final_error_m},
                      {"matched_poses", r.matched_poses},
                      {"distance_m", r.distance_m},
                      {"collisions", r.collisions}});
  }
  nlohmann::json victims = nlohmann::json::array();
  for (const VictimScore& v : score.victims) {
    victims.push_back({{"victim_id", v.victim_id},
                       {"robot_id", v.robot_id},
                       {"x", v.position.x()},
                       {"y", v.position.y()},
                       {"time_s", v.time_s},
                       {"nearest_true_id", v.nearest_true_id},
                       {"error_m", finite(v.error_m)},
                       {"true_positive", v.true_positive},
                       {"duplicate", v.duplicate}});
  }
  nlohmann::json sightings = nlohmann::json::array();
  for (const VictimSighting& v : score.sightings) {
    sightings.push_back({{"true_id", v.true_id},
                         {"posture", v.posture},
                         {"found", v.found},
                         {"in_view_s", v.in_view_s},
                         {"facing_view_s", v.facing_view_s},
                         {"first_in_view_s", v.first_in_view_s},
                         {"first_seen_by", v.first_seen_by},
                         {"nearest_view_m", v.nearest_view_m}});
  }
  nlohmann::json explored = nlohmann::json::array();
  for (const auto& [time_s, fraction] : score.explored_fraction_over_time) {
    explored.push_back({time_s, fraction});
  }
  return {{"duration_s", score.duration_s},
          {"robots", robots},
          {"collisions", score.collisions},
          {"victims",
           {{"total", score.victims_total},
            {"found", score.victims_found},
            {"true_positives", score.true_positives},
            {"false_positives", score.false_positives},
            {"reports", victims},
            {"sightings", sightings}}},
          {"explored",
           {{"explorable_m2", score.explorable_m2},
            {"explored_m2", score.explored_m2},
            {"fraction", score.explored_fraction},
            {"over_time", explored}}}};
}

nlohmann::json ToJson(const std::vector<TopicFlow>& flows) {
  nlohmann::json out = nlohmann::json::array();
  for (const TopicFlow& flow : flows) {
    nlohmann::json entry = {
        {"topic", flow.topic}, {"onboard", flow.onboard}, {"at_station", flow.at_station}};
    if (flow.distinct_onboard > 0) {
      entry["distinct_onboard"] = flow.distinct_onboard;
      entry["distinct_at_station"] = flow.distinct_at_station;
    }
    out.push_back(entry);
  }
  return out;
}

}  // namespace saviour::report
