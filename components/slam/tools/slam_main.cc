// saviour-slam: runs the segment SLAM library over a CARMEN log and writes a TUM trajectory.
//   saviour-slam run --carmen IN.clf --out OUT.tum [--timing]
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "saviour/slam/carmen_reader.h"
#include "saviour/slam/segment_slam.h"
#include "saviour/slam/timing_stats.h"

namespace {

using namespace saviour::slam;

// Applies `name=value` overrides to the options; returns false on an unknown name.
bool ApplyOverride(const std::string& kv, SegmentSlamOptions* o) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos) return false;
  const std::string k = kv.substr(0, eq);
  const double v = std::atof(kv.c_str() + eq + 1);
  struct Entry {
    const char* name;
    double* field;
  };
  const Entry doubles[] = {
      {"submap_radius_m", &o->submap_radius_m},
      {"index_cell_m", &o->index_cell_m},
      {"laser_x_m", &o->robot_from_laser.x},
      {"laser_y_m", &o->robot_from_laser.y},
      {"odometry_sigma_along", &o->odometry_sigma_along},
      {"odometry_sigma_side", &o->odometry_sigma_side},
      {"odometry_sigma_turn", &o->odometry_sigma_turn},
      {"odometry_sigma_floor_m", &o->odometry_sigma_floor_m},
      {"odometry_sigma_floor_deg", &o->odometry_sigma_floor_deg},
      {"odometry_sigma_deg_per_m", &o->odometry_sigma_deg_per_m},
      {"refiner.match_sigma_m", &o->refiner.match_sigma_m},
      {"refiner.full_trust_fraction", &o->refiner.full_trust_fraction},
      {"keyframe_distance_m", &o->keyframe_distance_m},
      {"keyframe_angle_deg", &o->keyframe_angle_deg},
      {"min_match_fraction", &o->min_match_fraction},
      {"retry_below_fraction", &o->retry_below_fraction},
      {"edge_sigma_m", &o->edge_sigma_m},
      {"edge_sigma_per_m", &o->edge_sigma_per_m},
      {"edge_sigma_deg", &o->edge_sigma_deg},
      {"edge_sigma_deg_per_m", &o->edge_sigma_deg_per_m},
      {"edge_sigma_turn", &o->edge_sigma_turn},
      {"loop_sigma_m", &o->loop_sigma_m},
      {"loop_sigma_deg", &o->loop_sigma_deg},
      {"loop_max_shift_per_m", &o->loop_max_shift_per_m},
      {"loop_max_turn_deg_per_m", &o->loop_max_turn_deg_per_m},
      {"loop_max_turn_cap_deg", &o->loop_max_turn_cap_deg},
      {"loop_search_radius_m", &o->loop_search_radius_m},
      {"loop_min_path_m", &o->loop_min_path_m},
      {"loop_search_growth", &o->loop_search_growth},
      {"loop_urgent_m", &o->loop_urgent_m},
      {"loop_min_match_fraction", &o->loop_min_match_fraction},
      {"loop_max_rms_m", &o->loop_max_rms_m},
      {"loop_translation_radius_m", &o->loop_translation_radius_m},
      {"loop_rotation_window_deg", &o->loop_rotation_window_deg},
      {"loop_min_correction_m", &o->loop_min_correction_m},
      {"loop_min_correction_deg", &o->loop_min_correction_deg},
      {"line.line_distance_m", &o->line.line_distance_m},
      {"line.min_length_m", &o->line.min_length_m},
      {"line.max_rms_m", &o->line.max_rms_m},
      {"line.gap_factor", &o->line.gap_factor},
      {"line.max_range_m", &o->line.max_range_m},
      {"rotation.search_window_deg", &o->rotation.search_window_deg},
      {"rotation.prior_sigma_deg", &o->rotation.prior_sigma_deg},
      {"rotation.proximity_scale_m", &o->rotation.proximity_scale_m},
      {"translation.search_radius_m", &o->translation.search_radius_m},
      {"refiner.final_distance_m", &o->refiner.final_distance_m},
      {"refiner.initial_distance_m", &o->refiner.initial_distance_m},
      {"refiner.huber_m", &o->refiner.huber_m},
      {"refiner.range_weight_scale_m", &o->refiner.range_weight_scale_m},
      {"refiner.angle_tolerance_deg", &o->refiner.angle_tolerance_deg},
      {"refiner.degenerate_ratio", &o->refiner.degenerate_ratio},
      {"map.fuse_angle_deg", &o->map.fuse_angle_deg},
      {"map.fuse_distance_m", &o->map.fuse_distance_m},
      {"map.fuse_gap_m", &o->map.fuse_gap_m},
      {"map.max_fused_weight", &o->map.max_fused_weight},
  };
  for (const Entry& e : doubles) {
    if (k == e.name) {
      *e.field = v;
      return true;
    }
  }
  const struct {
    const char* name;
    int* field;
  } ints[] = {{"loop_every_keyframes", &o->loop_every_keyframes},
              {"loop_min_keyframe_gap", &o->loop_min_keyframe_gap},
              {"loop_window_keyframes", &o->loop_window_keyframes},
              {"loop_candidates_per_try", &o->loop_candidates_per_try},
              {"loop_local_margin_keyframes", &o->loop_local_margin_keyframes},
              {"loop_optimize_every_keyframes", &o->loop_optimize_every_keyframes},
              {"recent_keyframes", &o->recent_keyframes},
              {"map_min_observations", &o->map_min_observations},
              {"map_confirm_keyframes", &o->map_confirm_keyframes},
              {"refiner.iterations", &o->refiner.iterations},
              {"line.min_points", &o->line.min_points}};
  for (const auto& e : ints) {
    if (k == e.name) {
      *e.field = static_cast<int>(v);
      return true;
    }
  }
  if (k == "refine_all_points") {
    o->refine_all_points = v != 0.0;
    return true;
  }
  if (k == "use_motion_prior") {
    o->use_motion_prior = v != 0.0;
    return true;
  }
  if (k == "loop_local_optimization") {
    o->loop_local_optimization = v != 0.0;
    return true;
  }
  if (k == "calibrate_odometry") {
    o->calibrate_odometry = v != 0.0;
    return true;
  }
  return false;
}

int Run(const std::string& carmen_path, const std::string& out_path, bool timing, bool loop_closure,
        bool online_poses, const std::vector<std::string>& overrides) {
  std::ifstream in(carmen_path);
  if (!in) {
    std::cerr << "saviour-slam: cannot open " << carmen_path << "\n";
    return 2;
  }
  std::vector<CarmenScan> scans;
  CarmenReadOptions read_options;
  const CarmenReadStats stats = ReadCarmen(
      in, read_options, [&](const CarmenScan& s) { scans.push_back(s); },
      [&](int line, const std::string& msg) {
        std::cerr << carmen_path << ":" << line << ": skipped: " << msg << "\n";
      });

  SegmentSlamOptions options = CreateSegmentSlamOptions();
  options.loop_closure = loop_closure;
  for (const std::string& kv : overrides) {
    if (!ApplyOverride(kv, &options)) {
      std::cerr << "saviour-slam: unknown option override '" << kv << "'\n";
      return 2;
    }
  }
  SegmentSlam slam(options);
  std::vector<Pose2> online;
  int unmatched = 0;
  for (const CarmenScan& s : scans) {
    const ScanResult r = slam.AddScan(s.scan, s.odometry_pose, s.time_s);
    if (!r.matched) ++unmatched;
    online.push_back(r.pose);
  }

  if (!online_poses) slam.OptimizeAll();
  std::ofstream out(out_path);
  if (!out) {
    std::cerr << "saviour-slam: cannot write " << out_path << "\n";
    return 2;
  }
  const std::vector<TrajectoryPoint> traj = slam.Trajectory();
  for (size_t i = 0; i < traj.size(); ++i) {
    WriteTumLine(out, traj[i].time_s, online_poses ? online[i] : traj[i].pose);
  }
  out.close();

  std::printf(
      "scans %d\nskipped_lines %d\nunmatched_scans %d\nmap_segments %d\n"
      "keyframes %d\nloop_closures %d\n",
      stats.scans, stats.skipped, unmatched, slam.map().alive_count(), slam.num_keyframes(),
      slam.num_loop_closures());
  std::printf(
      "odometry_distance_scale %.4f\nodometry_turn_scale %.4f\n"
      "odometry_curvature_deg_per_m %.3f\n",
      slam.odometry_calibration().distance_scale(), slam.odometry_calibration().turn_scale(),
      RadToDeg(slam.odometry_calibration().curvature_rad_per_m()));
  if (timing) std::printf("%s", FormatTimingTable(slam.timings()).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Segment-based 2D SLAM over CARMEN logs"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "Estimate the trajectory of a CARMEN log");
  std::string carmen, out;
  bool timing = false, no_loop = false, online = false;
  run->add_option("--carmen", carmen, "input CARMEN log (FLASER lines)")->required();
  run->add_option("--out", out, "output TUM trajectory")->required();
  run->add_flag("--timing", timing, "print median/p99 time per scan per stage");
  run->add_flag("--no-loop-closure", no_loop, "disable the pose graph loop closure");
  run->add_flag("--online", online, "write the poses as estimated online (no later corrections)");
  std::vector<std::string> overrides;
  run->add_option("--set", overrides, "override an option, e.g. --set submap_radius_m=12");
  CLI11_PARSE(app, argc, argv);
  return Run(carmen, out, timing, !no_loop, online, overrides);
}
