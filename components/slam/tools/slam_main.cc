// saviour-slam: runs the segment SLAM library over a CARMEN log and writes a TUM trajectory.
//   saviour-slam run --carmen IN.clf --out OUT.tum [--timing]
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "saviour/slam/carmen_reader.h"
#include "saviour/slam/segment_slam.h"
#include "saviour/slam/timing_stats.h"

namespace {

using namespace saviour::slam;

int Run(const std::string& carmen_path, const std::string& out_path, bool timing,
        bool loop_closure, bool online_poses) {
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
  if (const char* v = std::getenv("SLAM_ALLPTS")) options.refine_all_points = std::atoi(v) != 0;
  if (const char* v = std::getenv("SLAM_RECENT")) options.recent_keyframes = std::atoi(v);
  SegmentSlam slam(options);
  std::vector<Pose2> online;
  int unmatched = 0;
  for (const CarmenScan& s : scans) {
    const ScanResult r = slam.AddScan(s.scan, s.odometry_pose, s.time_s);
    if (!r.matched) ++unmatched;
    online.push_back(r.pose);
  }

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

  std::printf("scans %d\nskipped_lines %d\nunmatched_scans %d\nmap_segments %d\n"
              "keyframes %d\nloop_closures %d\n",
              stats.scans, stats.skipped, unmatched, slam.map().alive_count(),
              slam.num_keyframes(), slam.num_loop_closures());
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
  CLI11_PARSE(app, argc, argv);
  return Run(carmen, out, timing, !no_loop, online);
}
