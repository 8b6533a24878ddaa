#!/usr/bin/env bash
# Runs segment SLAM, odometry alone and the PCL ICP chains (scan-to-scan, scan-to-submap) on
# the benchmark logs in one session and prints one markdown table row per (case, method):
# rpe1 t/r, rpe10 t/r, ATE (score_traj.py), median / p99 wall ms per scan and, for segment
# SLAM, the final map's segment count. The ICP chains run with PCL's default OpenMP threads;
# set OMP_NUM_THREADS=1 for one core.
#
#   components/slam/benchmark/run_benchmark.sh DATA_DIR OUT_DIR [BUILD_DIR]
#
# DATA_DIR holds CASE.clf, CASE.gt.tum and score_traj.py (../shared/data/slam). Needs
# slam_icp_baseline (built when PCL is installed: scripts/setup --with-pcl).
set -euo pipefail
data=${1:?usage: run_benchmark.sh DATA_DIR OUT_DIR [BUILD_DIR]}
out=${2:?usage: run_benchmark.sh DATA_DIR OUT_DIR [BUILD_DIR]}
build=${3:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)/build}
mkdir -p "$out"
for tool in "$build/bin/saviour-slam" "$build/bin/slam_icp_baseline"; do
  [ -x "$tool" ] || { echo "missing $tool (build it first)" >&2; exit 2; }
done
cases=${CASES:-"aces freiburg-079 csail edmonton fhw freiburg-101"}
echo "| case | method | rpe1 t m | rpe1 r deg | rpe10 t m | rpe10 r deg | ATE m | median ms | p99 ms | map segments |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for c in $cases; do
  for method in segment_slam odometry icp_scan icp_submap; do
    log="$out/$c.$method.log"
    tum="$out/$c.$method.tum"
    case $method in
      segment_slam) "$build/bin/saviour-slam" run --carmen "$data/$c.clf" --out "$tum" >"$log" 2>&1 ;;
      odometry) "$build/bin/slam_icp_baseline" --mode odometry --carmen "$data/$c.clf" --out "$tum" >"$log" 2>&1 ;;
      icp_scan) "$build/bin/slam_icp_baseline" --mode scan --carmen "$data/$c.clf" --out "$tum" >"$log" 2>&1 ;;
      icp_submap) "$build/bin/slam_icp_baseline" --mode submap --carmen "$data/$c.clf" --out "$tum" >"$log" 2>&1 ;;
    esac
    python3 "$data/score_traj.py" "$data/$c.gt.tum" "$tum" >"$out/$c.$method.score"
    g() { awk -v k="$1" '$1==k{printf "%.4f", $2}' "$out/$c.$method.score"; }
    t() { awk -v k="$1" '$1==k{printf "%.2f", $2}' "$log"; }
    if [ $method = odometry ]; then med=-; p99=-; else med=$(t time_per_scan_median_ms); p99=$(t time_per_scan_p99_ms); fi
    segs=$(awk '$1=="map_segments"{print $2}' "$log"); segs=${segs:--}
    echo "| $c | $method | $(g rpe1_t_mean) | $(g rpe1_r_mean) | $(g rpe10_t_mean) | $(g rpe10_r_mean) | $(g ate_rmse) | $med | $p99 | $segs |"
  done
done
