// saviour-slam: the segment SLAM offline over a CARMEN log, or live on DDS.
//   saviour-slam run --carmen IN.clf --out OUT.tum [--timing]
//   saviour-slam node --robot robot1 --domain 11 --use-sim-time [--initial-pose X Y YAW]
//       [--stall-timeout 30]
//   saviour-slam consistency --carmen IN.clf --tum A.tum [--tum B.tum ...] [--window N]
// `node` takes the standard node arguments too (--dds, --qos-file, --params-file,
// -p name:=value, --log-level); its parameters are listed in components/slam/README.md.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "saviour/dds/executor.h"
#include "saviour/dds/stall_watchdog.h"
#include "saviour/slam/carmen_reader.h"
#include "saviour/slam/map_consistency.h"
#include "saviour/slam/segment_slam.h"
#include "saviour/slam/slam_option_names.h"
#include "saviour/slam/timing_stats.h"
#include "saviour/slam/trajectory_metrics.h"
#include "slam_node.h"
#include "slam_node_options.h"

namespace {

using namespace saviour::slam;

// Applies a `name=value` override (names: slam_option_names.h; a flag takes true/false as
// well as 1/0, as the node's -p does). Returns what is wrong with it, or "" once applied.
std::string ApplyOverride(const std::string& kv, SegmentSlamOptions* o) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos) return "expected NAME=VALUE";
  const std::string name = kv.substr(0, eq);
  const std::string value = kv.substr(eq + 1);
  OptionKind kind;
  if (!SlamOptionKind(name, &kind)) return "unknown option '" + name + "'";
  const bool flag = kind == OptionKind::kFlag;
  double v = 0.0;
  if (flag && (value == "true" || value == "false")) {
    v = value == "true" ? 1.0 : 0.0;
  } else {
    char* end = nullptr;
    v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0') {
      return "'" + name + "' takes " + (flag ? "true or false" : "a number");
    }
  }
  if (!SetSlamOption(name, v, o)) return "'" + value + "' is out of range for '" + name + "'";
  return "";
}

// Reads a CARMEN log's scans; false (and a message) if the file cannot be opened. Malformed
// lines are reported and skipped.
bool ReadScans(const std::string& path, std::vector<CarmenScan>* scans, CarmenReadStats* stats) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "saviour-slam: cannot open " << path << "\n";
    return false;
  }
  *stats = ReadCarmen(
      in, CarmenReadOptions(), [&](const CarmenScan& s) { scans->push_back(s); },
      [&](int line, const std::string& msg) {
        std::cerr << path << ":" << line << ": skipped: " << msg << "\n";
      });
  return true;
}

// Wall time per scan, as measured and with the loop closure amortised (AmortisedTotals).
void PrintTimePerScan(const std::vector<StageTimings>& timings) {
  std::vector<double> totals;
  for (const StageTimings& t : timings) totals.push_back(t.total_ms);
  const std::vector<double> amortised = AmortisedTotals(timings);
  std::printf(
      "time_per_scan_median_ms %.4f\ntime_per_scan_p99_ms %.4f\n"
      "time_per_scan_amortised_median_ms %.4f\ntime_per_scan_amortised_p99_ms %.4f\n",
      Quantile(totals, 0.5), Quantile(totals, 0.99), Quantile(amortised, 0.5),
      Quantile(amortised, 0.99));
}

int Run(const std::string& carmen_path, const std::string& out_path, bool timing, bool loop_closure,
        bool online_poses, const std::vector<std::string>& overrides) {
  SegmentSlamOptions options = CreateSegmentSlamOptions();
  options.loop_closure = loop_closure;
  for (const std::string& kv : overrides) {
    if (const std::string error = ApplyOverride(kv, &options); !error.empty()) {
      std::cerr << "saviour-slam: --set " << kv << ": " << error << "\n";
      return 2;
    }
  }
  std::vector<CarmenScan> scans;
  CarmenReadStats stats;
  if (!ReadScans(carmen_path, &scans, &stats)) return 2;
  SegmentSlam slam(options);
  std::vector<Pose2> online;
  int unmatched = 0;
  // The map's size at each quarter of the run: it should grow with the explored area, not
  // with the number of scans.
  std::vector<int> growth;
  int inserted = 0;  // keyframe segments handed to the map (before fusion)
  double path_m = 0.0;
  std::vector<double> growth_path_m;
  for (size_t i = 0; i < scans.size(); ++i) {
    const CarmenScan& s = scans[i];
    const ScanResult r = slam.AddScan(s.scan, s.odometry_pose, s.time_s);
    if (!r.matched) ++unmatched;
    inserted += static_cast<int>(r.new_segments.size());
    if (i > 0) path_m += (online.back().translation() - r.pose.translation()).norm();
    online.push_back(r.pose);
    if (4 * (i + 1) / scans.size() != 4 * i / scans.size()) {
      growth.push_back(slam.map().alive_count());
      growth_path_m.push_back(path_m);
    }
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
  std::printf("segments_inserted %d\nmap_segments_by_quarter", inserted);
  for (int n : growth) std::printf(" %d", n);
  std::printf("\npath_m_by_quarter");
  for (double m : growth_path_m) std::printf(" %.1f", m);
  std::printf("\n");
  PrintTimePerScan(slam.timings());
  if (timing) std::printf("%s", FormatTimingTable(slam.timings()).c_str());
  return 0;
}

// `consistency`: the wall thickness (map_consistency.h) of each trajectory over the scans
// every trajectory has a pose for (timestamps to 1 ms), each aligned to the first.
int RunConsistency(const std::string& carmen_path, const std::vector<std::string>& tum_paths,
                   const MapConsistencyOptions& options) {
  std::vector<CarmenScan> scans;
  CarmenReadStats stats;
  if (!ReadScans(carmen_path, &scans, &stats)) return 2;
  std::vector<std::map<int64_t, Pose2>> by_time;
  for (const std::string& path : tum_paths) {
    std::ifstream in(path);
    if (!in) {
      std::cerr << "saviour-slam: cannot open " << path << "\n";
      return 2;
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::map<int64_t, Pose2>& poses = by_time.emplace_back();
    for (const TimedPose& p : ParseTum(text)) poses[std::llround(p.time_s * 1e3)] = p.pose;
  }
  std::vector<LaserScan> used;
  std::vector<std::vector<Pose2>> trajectories(tum_paths.size());
  for (const CarmenScan& s : scans) {
    const int64_t ms = std::llround(s.time_s * 1e3);
    bool everywhere = true;
    for (const auto& poses : by_time) everywhere = everywhere && poses.count(ms) > 0;
    if (!everywhere) continue;
    used.push_back(s.scan);
    for (size_t t = 0; t < by_time.size(); ++t) trajectories[t].push_back(by_time[t].at(ms));
  }
  if (used.empty()) {
    std::cerr << "saviour-slam: no scan of " << carmen_path << " has a pose in every trajectory\n";
    return 1;
  }
  for (size_t t = 1; t < trajectories.size(); ++t) {
    trajectories[t] = AlignTrajectory(trajectories[0], trajectories[t]);
  }
  const std::vector<ConsistencySummary> summary = CompareConsistency(used, trajectories, options);
  std::printf("scans %zu of %zu\n%-40s %6s %10s %8s\n", used.size(), scans.size(), "trajectory",
              "cells", "median_cm", "mean_cm");
  for (size_t t = 0; t < summary.size(); ++t) {
    std::printf("%-40s %6d %10.2f %8.2f\n", tum_paths[t].c_str(), summary[t].cells,
                summary[t].median_m * 100, summary[t].mean_m * 100);
  }
  return 0;
}

// `node`: SlamNode on DDS until SIGINT/SIGTERM; prints the counters on exit. Secured, exits
// with 75 when no scan came within `stall_timeout_s` (dds/stall_watchdog.h).
int RunNode(const std::string& robot, const std::vector<double>& initial_pose, int stall_timeout_s,
            const std::vector<std::string>& extras) {
  for (const auto& e : extras) {
    if (e == "--namespace") {
      std::cerr << "error: --namespace does not apply to the SLAM node: its topics are in "
                << "/<robot>; use --robot\n";
      return 2;
    }
  }
  saviour::dds::NodeOptions defaults;
  defaults.name = "slam";
  auto node_options = saviour::dds::ParseNodeArguments(extras, defaults);
  if (!node_options.ok()) {
    std::cerr << "error: " << node_options.status().message() << "\n";
    return 2;
  }
  SlamNodeOptions defaults_slam;
  defaults_slam.robot_id = robot;
  for (double v : initial_pose) {
    if (!std::isfinite(v)) {
      std::cerr << "error: --initial-pose needs three finite numbers: x y yaw\n";
      return 2;
    }
  }
  if (initial_pose.size() == 3) {
    defaults_slam.map_from_odom = Pose2(initial_pose[0], initial_pose[1], initial_pose[2]);
  }
  auto options = SlamNodeOptionsFromParameters(node_options.value().parameters, defaults_slam);
  if (!options.ok()) {
    std::cerr << "error: " << options.status().message() << "\n";
    return 2;
  }
  options.value().node = std::move(node_options).value();
  auto node = SlamNode::Create(options.value());
  if (!node.ok()) {
    std::cerr << "error: " << node.status().message() << "\n";
    return 1;
  }
  std::printf("slam node for %s on domain %d%s, initial pose (%.3f, %.3f, %.3f)\n", robot.c_str(),
              node.value()->node().domain_id(),
              node.value()->node().use_sim_time() ? " (sim time)" : "",
              options.value().map_from_odom.x, options.value().map_from_odom.y,
              options.value().map_from_odom.theta);
  std::fflush(stdout);
  const bool went_on = saviour::dds::SpinUnlessStalled(
      node.value()->node(), std::chrono::seconds(stall_timeout_s), "scan",
      [&] { return node.value()->counters().scans_received > 0; });
  node.value()->PublishSegmentMap();
  std::printf("%s", node.value()->Summary().c_str());
  PrintTimePerScan(node.value()->slam().timings());
  return went_on ? 0 : saviour::dds::kExitStalled;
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
  run->add_flag("--timing", timing, "also print median/p99/max time per scan for every stage");
  run->add_flag("--no-loop-closure", no_loop, "disable the pose graph loop closure");
  run->add_flag("--online", online, "write the poses as estimated online (no later corrections)");
  std::vector<std::string> overrides;
  run->add_option("--set", overrides, "override an option, e.g. --set submap_radius_m=12");

  CLI::App* node = app.add_subcommand("node", "Run SLAM for one robot on DDS");
  std::string robot;
  std::vector<double> initial_pose;
  node->add_option("--robot", robot, "Robot id: topics /<robot>/scan, /<robot>/odom, ...")
      ->required();
  node->add_option("--initial-pose", initial_pose,
                   "The robot's start pose in the map frame: x y yaw (m, m, rad); default 0 0 0")
      ->expected(3);
  int stall_timeout_s = 30;
  node->add_option("--stall-timeout", stall_timeout_s,
                   "Secured only: wall seconds to wait for the first scan before exiting with "
                   "75, for the launcher to restart it (docs/SECURITY.md); 0 = no limit")
      ->check(CLI::NonNegativeNumber);
  node->allow_extras();
  node->footer(
      "Node arguments: --domain D --use-sim-time --dds VENDOR --qos-file F --params-file F\n"
      "-p name:=value --log-level L. Parameters (-p): expected_beams, max_nan_fraction,\n"
      "segment_map_period_s, trajectory_period_s, ... and every SLAM option of --set\n"
      "(components/slam/README.md).");

  CLI::App* consistency = app.add_subcommand(
      "consistency",
      "How thick each trajectory makes the walls of its own scans: no reference needed");
  std::vector<std::string> tums;
  MapConsistencyOptions consistency_options;
  consistency->add_option("--carmen", carmen, "the CARMEN log the trajectories are of")->required();
  consistency
      ->add_option("--tum", tums, "a TUM trajectory; repeat to compare (the first is the frame)")
      ->required();
  consistency
      ->add_option("--window", consistency_options.window_scans,
                   "compare scans only within windows of this many consecutive scans")
      ->check(CLI::PositiveNumber);
  consistency->add_option("--cell", consistency_options.cell_m, "cell side, m")
      ->check(CLI::PositiveNumber);
  consistency
      ->add_option("--max-range", consistency_options.max_range_m,
                   "returns beyond this are not used, m")
      ->check(CLI::PositiveNumber);

  CLI11_PARSE(app, argc, argv);
  if (*node) return RunNode(robot, initial_pose, stall_timeout_s, node->remaining());
  if (*consistency) return RunConsistency(carmen, tums, consistency_options);
  return Run(carmen, out, timing, !no_loop, online, overrides);
}
