#include "saviour/slam/slam_option_names.h"

#include <algorithm>
#include <cmath>

namespace saviour::slam {
namespace {

struct Field {
  const char* name;
  OptionKind kind;
  double* number = nullptr;
  int* integer = nullptr;
  bool* flag = nullptr;
};

// The table points into `o`; built per call so it never outlives the options it names.
std::vector<Field> Fields(SegmentSlamOptions* o) {
  using K = OptionKind;
  auto n = [](const char* name, double* f) { return Field{name, K::kNumber, f, nullptr, nullptr}; };
  auto i = [](const char* name, int* f) { return Field{name, K::kInteger, nullptr, f, nullptr}; };
  auto b = [](const char* name, bool* f) { return Field{name, K::kFlag, nullptr, nullptr, f}; };
  return {
      n("submap_radius_m", &o->submap_radius_m),
      n("index_cell_m", &o->index_cell_m),
      n("laser_x_m", &o->robot_from_laser.x),
      n("laser_y_m", &o->robot_from_laser.y),
      n("laser_yaw_rad", &o->robot_from_laser.theta),
      n("odometry.forgetting", &o->odometry.forgetting),
      n("odometry_sigma_along", &o->odometry_sigma_along),
      n("odometry_sigma_side", &o->odometry_sigma_side),
      n("odometry_sigma_turn", &o->odometry_sigma_turn),
      n("odometry_sigma_floor_m", &o->odometry_sigma_floor_m),
      n("odometry_sigma_floor_deg", &o->odometry_sigma_floor_deg),
      n("odometry_sigma_deg_per_m", &o->odometry_sigma_deg_per_m),
      n("keyframe_distance_m", &o->keyframe_distance_m),
      n("keyframe_angle_deg", &o->keyframe_angle_deg),
      n("min_match_fraction", &o->min_match_fraction),
      n("retry_below_fraction", &o->retry_below_fraction),
      n("max_correction_m", &o->max_correction_m),
      n("max_correction_deg", &o->max_correction_deg),
      n("edge_sigma_m", &o->edge_sigma_m),
      n("edge_sigma_per_m", &o->edge_sigma_per_m),
      n("edge_sigma_deg", &o->edge_sigma_deg),
      n("edge_sigma_deg_per_m", &o->edge_sigma_deg_per_m),
      n("edge_sigma_turn", &o->edge_sigma_turn),
      n("loop_sigma_m", &o->loop_sigma_m),
      n("loop_sigma_deg", &o->loop_sigma_deg),
      n("loop_max_shift_m", &o->loop_max_shift_m),
      n("loop_max_shift_per_m", &o->loop_max_shift_per_m),
      n("loop_max_turn_deg", &o->loop_max_turn_deg),
      n("loop_max_turn_deg_per_m", &o->loop_max_turn_deg_per_m),
      n("loop_max_turn_cap_deg", &o->loop_max_turn_cap_deg),
      n("loop_search_radius_m", &o->loop_search_radius_m),
      n("loop_min_path_m", &o->loop_min_path_m),
      n("loop_search_growth", &o->loop_search_growth),
      n("loop_urgent_m", &o->loop_urgent_m),
      n("loop_min_match_fraction", &o->loop_min_match_fraction),
      n("loop_min_match_fraction_per_m", &o->loop_min_match_fraction_per_m),
      n("loop_min_match_fraction_cap", &o->loop_min_match_fraction_cap),
      n("loop_max_rms_m", &o->loop_max_rms_m),
      n("loop_translation_radius_m", &o->loop_translation_radius_m),
      n("loop_rotation_window_deg", &o->loop_rotation_window_deg),
      n("loop_min_correction_m", &o->loop_min_correction_m),
      n("loop_min_correction_deg", &o->loop_min_correction_deg),
      n("line.min_range_m", &o->line.min_range_m),
      n("line.max_range_m", &o->line.max_range_m),
      n("line.line_distance_m", &o->line.line_distance_m),
      n("line.min_length_m", &o->line.min_length_m),
      n("line.max_rms_m", &o->line.max_rms_m),
      n("line.gap_factor", &o->line.gap_factor),
      n("line.clutter_fraction", &o->line.clutter_fraction),
      n("rotation.search_window_deg", &o->rotation.search_window_deg),
      n("rotation.prior_sigma_deg", &o->rotation.prior_sigma_deg),
      n("rotation.proximity_scale_m", &o->rotation.proximity_scale_m),
      n("translation.search_radius_m", &o->translation.search_radius_m),
      n("refiner.match_sigma_m", &o->refiner.match_sigma_m),
      n("refiner.full_trust_fraction", &o->refiner.full_trust_fraction),
      n("refiner.final_distance_m", &o->refiner.final_distance_m),
      n("refiner.initial_distance_m", &o->refiner.initial_distance_m),
      n("refiner.huber_m", &o->refiner.huber_m),
      n("refiner.behind_face_m", &o->refiner.behind_face_m),
      n("refiner.off_segment_weight", &o->refiner.off_segment_weight),
      n("refiner.range_weight_scale_m", &o->refiner.range_weight_scale_m),
      n("refiner.angle_tolerance_deg", &o->refiner.angle_tolerance_deg),
      n("refiner.degenerate_ratio", &o->refiner.degenerate_ratio),
      n("map.fuse_angle_deg", &o->map.fuse_angle_deg),
      n("map.fuse_distance_m", &o->map.fuse_distance_m),
      n("map.fuse_gap_m", &o->map.fuse_gap_m),
      n("map.max_fused_weight", &o->map.max_fused_weight),
      i("loop_every_keyframes", &o->loop_every_keyframes),
      i("loop_min_keyframe_gap", &o->loop_min_keyframe_gap),
      i("loop_window_keyframes", &o->loop_window_keyframes),
      i("loop_candidates_per_try", &o->loop_candidates_per_try),
      i("loop_max_candidates", &o->loop_max_candidates),
      i("loop_local_margin_keyframes", &o->loop_local_margin_keyframes),
      i("loop_optimize_every_keyframes", &o->loop_optimize_every_keyframes),
      i("recent_keyframes", &o->recent_keyframes),
      i("odometry.scale_window_steps", &o->odometry.scale_window_steps),
      i("map_min_observations", &o->map_min_observations),
      i("map_confirm_keyframes", &o->map_confirm_keyframes),
      i("refiner.iterations", &o->refiner.iterations),
      i("graph.max_iterations", &o->graph.max_iterations),
      i("line.min_points", &o->line.min_points),
      i("line.clutter_min_points", &o->line.clutter_min_points),
      i("line.min_valid_points", &o->line.min_valid_points),
      i("line.min_segments", &o->line.min_segments),
      b("refine_all_points", &o->refine_all_points),
      b("use_motion_prior", &o->use_motion_prior),
      b("loop_closure", &o->loop_closure),
      b("loop_local_optimization", &o->loop_local_optimization),
      b("calibrate_odometry", &o->calibrate_odometry),
  };
}

const Field* Find(const std::vector<Field>& fields, const std::string& name) {
  for (const Field& f : fields) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

}  // namespace

bool SetSlamOption(const std::string& name, double value, SegmentSlamOptions* options) {
  if (!std::isfinite(value)) return false;
  const std::vector<Field> fields = Fields(options);
  const Field* f = Find(fields, name);
  if (f == nullptr) return false;
  switch (f->kind) {
    case OptionKind::kNumber:
      *f->number = value;
      break;
    case OptionKind::kInteger:
      if (std::abs(value) > 1e9) return false;
      *f->integer = static_cast<int>(std::lround(value));
      break;
    case OptionKind::kFlag:
      *f->flag = value != 0.0;
      break;
  }
  return true;
}

bool SlamOptionKind(const std::string& name, OptionKind* kind) {
  SegmentSlamOptions scratch;
  const std::vector<Field> fields = Fields(&scratch);
  const Field* f = Find(fields, name);
  if (f == nullptr) return false;
  *kind = f->kind;
  return true;
}

std::vector<std::string> SlamOptionNames() {
  SegmentSlamOptions scratch;
  std::vector<std::string> names;
  for (const Field& f : Fields(&scratch)) names.push_back(f.name);
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace saviour::slam
