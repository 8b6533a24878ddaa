// slam_icp_baseline: the scan matcher users would pick instead of segment SLAM, for the
// benchmark table in docs/PERFORMANCE.md. A chain of PCL IterativeClosestPoint (point-to-
// point, odometry as the initial guess, 0.25 m correspondence distance, odometry when the fit
// is poor: under half the points within 0.25 m after the fit) matching each scan to the previous
// scan or to a submap of the last 10 scans, as described in ../shared/data/slam/README.md. Also
// writes odometry alone (--mode odometry). Optional target: built only when PCL is found
// (libpcl-dev).
//
//   slam_icp_baseline --carmen IN.clf --out OUT.tum --mode scan|submap|odometry
//
// Prints scans, fallbacks and the median / p99 / max wall time per scan (ms) of the matching.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>

#include "saviour/slam/carmen_reader.h"
#include "saviour/slam/timing_stats.h"

namespace {

using saviour::slam::CarmenScan;
using saviour::slam::Pose2;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr ToCloud(const saviour::slam::LaserScan& scan, const Pose2& pose) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(scan.ranges_m.size());
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= 0.05f || r >= scan.max_range_m) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    const Eigen::Vector2d p = pose * Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

Eigen::Matrix4f ToMatrix(const Pose2& p) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = static_cast<float>(std::cos(p.theta));
  m(0, 1) = static_cast<float>(-std::sin(p.theta));
  m(1, 0) = static_cast<float>(std::sin(p.theta));
  m(1, 1) = static_cast<float>(std::cos(p.theta));
  m(0, 3) = static_cast<float>(p.x);
  m(1, 3) = static_cast<float>(p.y);
  return m;
}

Pose2 FromMatrix(const Eigen::Matrix4f& m) {
  return Pose2(m(0, 3), m(1, 3), std::atan2(m(1, 0), m(0, 0)));
}

// Fraction of `aligned` points with a reference point within `max_distance_m` (the target's
// k-d tree, already built by the ICP run).
double InlierFraction(const Cloud& aligned, pcl::search::KdTree<pcl::PointXYZ>& target,
                      double max_distance_m) {
  if (aligned.empty()) return 0.0;
  std::vector<int> index(1);
  std::vector<float> squared(1);
  int inliers = 0;
  const double max_squared = max_distance_m * max_distance_m;
  for (const pcl::PointXYZ& p : aligned) {
    if (target.nearestKSearch(p, 1, index, squared) == 1 && squared[0] <= max_squared) ++inliers;
  }
  return static_cast<double>(inliers) / static_cast<double>(aligned.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"PCL ICP chain baseline over CARMEN logs"};
  std::string carmen, out, mode = "submap";
  int submap_scans = 10, max_iterations = 50;
  double max_distance_m = 0.25, min_inlier_fraction = 0.5;
  app.add_option("--carmen", carmen, "input CARMEN log (FLASER lines)")->required();
  app.add_option("--out", out, "output TUM trajectory")->required();
  app.add_option("--mode", mode, "scan: to the previous scan; submap: to the last N scans")
      ->check(CLI::IsMember({"scan", "submap", "odometry"}));
  app.add_option("--submap-scans", submap_scans, "scans in the submap")->check(CLI::Range(1, 1000));
  app.add_option("--max-distance", max_distance_m, "ICP max correspondence distance (m)");
  app.add_option("--max-iterations", max_iterations, "ICP iterations");
  app.add_option("--min-inliers", min_inlier_fraction,
                 "fraction of scan points within --max-distance of the reference after the fit, "
                 "below which the fit counts as poor and odometry is used");
  CLI11_PARSE(app, argc, argv);

  std::ifstream in(carmen);
  if (!in) {
    std::cerr << "slam_icp_baseline: cannot open " << carmen << "\n";
    return 2;
  }
  std::vector<CarmenScan> scans;
  saviour::slam::ReadCarmen(
      in, {}, [&](const CarmenScan& s) { scans.push_back(s); },
      [&](int line, const std::string& msg) {
        std::cerr << carmen << ":" << line << ": skipped: " << msg << "\n";
      });
  std::ofstream tum(out);
  if (!tum) {
    std::cerr << "slam_icp_baseline: cannot write " << out << "\n";
    return 2;
  }

  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setMaxCorrespondenceDistance(max_distance_m);
  icp.setMaximumIterations(max_iterations);
  icp.setTransformationEpsilon(1e-8);
  icp.setEuclideanFitnessEpsilon(1e-8);

  std::deque<Cloud::Ptr> recent;  // world-frame clouds of the last scans
  std::vector<double> times_ms;
  int fallbacks = 0;
  Pose2 pose, last_odometry;
  Cloud aligned;
  for (size_t i = 0; i < scans.size(); ++i) {
    const CarmenScan& s = scans[i];
    if (i == 0) {
      pose = s.odometry_pose;
    } else {
      const Pose2 guess = pose * (last_odometry.inverse() * s.odometry_pose);
      pose = guess;
      if (mode != "odometry") {
        const auto t0 = std::chrono::steady_clock::now();
        // The source is the scan in its own frame; the target the reference in the world.
        Cloud::Ptr source = ToCloud(s.scan, Pose2());
        Cloud::Ptr target(new Cloud);
        for (const Cloud::Ptr& c : recent) *target += *c;
        if (source->size() >= 10 && target->size() >= 10) {
          icp.setInputSource(source);
          icp.setInputTarget(target);
          icp.align(aligned, ToMatrix(guess));
          if (icp.hasConverged() && InlierFraction(aligned, *icp.getSearchMethodTarget(),
                                                   max_distance_m) >= min_inlier_fraction) {
            pose = FromMatrix(icp.getFinalTransformation());
          } else {
            ++fallbacks;
          }
        } else {
          ++fallbacks;
        }
        times_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
    }
    last_odometry = s.odometry_pose;
    if (mode != "odometry") {
      recent.push_back(ToCloud(s.scan, pose));
      const size_t keep = mode == "scan" ? 1 : static_cast<size_t>(submap_scans);
      while (recent.size() > keep) recent.pop_front();
    }
    saviour::slam::WriteTumLine(tum, s.time_s, pose);
  }
  std::printf("scans %zu\nfallbacks %d\n", scans.size(), fallbacks);
  std::printf(
      "time_per_scan_median_ms %.4f\ntime_per_scan_p99_ms %.4f\ntime_per_scan_max_ms %.4f\n",
      saviour::slam::Quantile(times_ms, 0.5), saviour::slam::Quantile(times_ms, 0.99),
      saviour::slam::Quantile(times_ms, 1.0));
  return 0;
}
