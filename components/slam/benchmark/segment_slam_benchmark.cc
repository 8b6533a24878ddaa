// Per-scan cost of each SLAM stage on synthetic 181- and 361-beam scans of a ring-corridor
// building (see src/synthetic_world.h). BM_AddScan reports the median and p99 per stage of the
// full pipeline as counters (ms); the stage benchmarks time one stage in isolation.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "../src/synthetic_world.h"
#include "saviour/slam/line_extractor.h"
#include "saviour/slam/pose_refiner.h"
#include "saviour/slam/rotation_estimator.h"
#include "saviour/slam/segment_slam.h"
#include "saviour/slam/timing_stats.h"
#include "saviour/slam/translation_estimator.h"

namespace saviour::slam {
namespace {

std::vector<testing::Wall> Building() {
  std::vector<testing::Wall> walls = testing::Room(-1, -1, 21, 13);
  for (const auto& w : testing::Room(2, 2, 18, 10)) walls.push_back(w);
  for (int i = 0; i < 6; ++i) {
    for (const auto& w : testing::Room(3.0 * i, -0.9, 3.0 * i + 0.4, -0.5)) walls.push_back(w);
    for (const auto& w : testing::Room(3.0 * i + 1, 12.5, 3.0 * i + 1.4, 12.9)) walls.push_back(w);
  }
  walls.push_back({{19.5, 3}, {20.8, 5}});
  walls.push_back({{-0.8, 8}, {0.5, 9.5}});
  return walls;
}

struct Sequence {
  std::vector<LaserScan> scans;
  std::vector<Pose2> odometry;
  std::vector<Pose2> truth;
};

Sequence MakeSequence(int beams) {
  Sequence seq;
  const auto walls = Building();
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  const double side[4] = {20.0, 12.0, 20.0, 12.0};
  Pose2 p(0, 0, 0), odom(0, 0, 0);
  for (int lap = 0; lap < 2; ++lap) {
    for (int s = 0; s < 4; ++s) {
      const int steps = static_cast<int>(side[s] / 0.4);
      for (int i = 0; i < steps; ++i) {
        seq.truth.push_back(p);
        seq.odometry.push_back(odom);
        seq.scans.push_back(testing::Cast(walls, p, beams, 0.01, &rng));
        const Pose2 rel(0.4, 0.0, i == steps - 1 ? kPi / 2 : 0.0);
        p = p * rel;
        odom = odom * Pose2(rel.x * 1.015 + 0.01 * n(rng), 0.004 * n(rng),
                            rel.theta * 0.99 + 0.005 * n(rng));
      }
    }
  }
  return seq;
}

const Sequence& SequenceFor(int beams) {
  static const Sequence s181 = MakeSequence(181);
  static const Sequence s361 = MakeSequence(361);
  return beams == 181 ? s181 : s361;
}

void BM_LineExtractor(benchmark::State& state) {
  const Sequence& seq = SequenceFor(static_cast<int>(state.range(0)));
  const LineExtractor extractor(CreateLineExtractorOptions());
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(extractor.Extract(seq.scans[i++ % seq.scans.size()]));
  }
}
BENCHMARK(BM_LineExtractor)->Arg(181)->Arg(361)->Unit(benchmark::kMicrosecond);

// Stage inputs: scan i against the segments of scan i-1 (both at their true poses, current
// one perturbed by a typical odometry error).
struct Pair {
  std::vector<Segment> current, reference;
  std::vector<ScanPoint> points;
  Pose2 guess;
};

std::vector<Pair> MakePairs(int beams) {
  const Sequence& seq = SequenceFor(beams);
  const LineExtractor extractor(CreateLineExtractorOptions());
  std::vector<Pair> pairs;
  for (size_t i = 1; i < seq.scans.size(); ++i) {
    const ExtractionResult a = extractor.Extract(seq.scans[i - 1]);
    const ExtractionResult b = extractor.Extract(seq.scans[i]);
    if (!a.ok || !b.ok) continue;
    Pair p;
    p.guess = seq.truth[i] * Pose2(0.03, -0.02, DegToRad(1.0));
    for (const Segment& s : a.segments)
      p.reference.push_back(TransformSegment(seq.truth[i - 1], s));
    for (const Segment& s : b.segments) p.current.push_back(TransformSegment(p.guess, s));
    for (const Eigen::Vector2d& q : b.valid_points)
      p.points.push_back({q, Eigen::Vector2d::Zero()});
    pairs.push_back(std::move(p));
  }
  return pairs;
}

void BM_RotationEstimator(benchmark::State& state) {
  const auto pairs = MakePairs(static_cast<int>(state.range(0)));
  const RotationEstimator est(CreateRotationEstimatorOptions());
  size_t i = 0;
  for (auto _ : state) {
    const Pair& p = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(est.Estimate(p.current, p.reference));
  }
}
BENCHMARK(BM_RotationEstimator)->Arg(181)->Arg(361)->Unit(benchmark::kMicrosecond);

void BM_TranslationEstimator(benchmark::State& state) {
  const auto pairs = MakePairs(static_cast<int>(state.range(0)));
  const TranslationEstimator est(CreateTranslationEstimatorOptions());
  size_t i = 0;
  for (auto _ : state) {
    const Pair& p = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(est.Estimate(p.current, p.reference));
  }
}
BENCHMARK(BM_TranslationEstimator)->Arg(181)->Arg(361)->Unit(benchmark::kMicrosecond);

void BM_PoseRefiner(benchmark::State& state) {
  const auto pairs = MakePairs(static_cast<int>(state.range(0)));
  const PoseRefiner refiner(CreatePoseRefinerOptions());
  size_t i = 0;
  for (auto _ : state) {
    const Pair& p = pairs[i++ % pairs.size()];
    const SegmentIndex index(p.reference, 0.5, 0.3);
    benchmark::DoNotOptimize(refiner.Refine(p.points, index, p.guess));
  }
}
BENCHMARK(BM_PoseRefiner)->Arg(181)->Arg(361)->Unit(benchmark::kMicrosecond);

// The whole pipeline, one scan per iteration; restarts the sequence when it runs out.
void BM_AddScan(benchmark::State& state) {
  const Sequence& seq = SequenceFor(static_cast<int>(state.range(0)));
  auto slam = std::make_unique<SegmentSlam>(CreateSegmentSlamOptions());
  std::vector<StageTimings> all;
  size_t i = 0;
  for (auto _ : state) {
    if (i == seq.scans.size()) {
      state.PauseTiming();
      all.insert(all.end(), slam->timings().begin(), slam->timings().end());
      slam = std::make_unique<SegmentSlam>(CreateSegmentSlamOptions());
      i = 0;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(slam->AddScan(seq.scans[i], seq.odometry[i], 0.2 * i));
    ++i;
  }
  all.insert(all.end(), slam->timings().begin(), slam->timings().end());
  auto q = [&](double StageTimings::*f, double p) {
    std::vector<double> v;
    for (const StageTimings& t : all) v.push_back(t.*f);
    return Quantile(v, p);
  };
  state.counters["total_med_ms"] = q(&StageTimings::total_ms, 0.5);
  state.counters["total_p99_ms"] = q(&StageTimings::total_ms, 0.99);
  state.counters["extract_med_ms"] = q(&StageTimings::extract_ms, 0.5);
  state.counters["rotation_med_ms"] = q(&StageTimings::rotation_ms, 0.5);
  state.counters["translation_med_ms"] = q(&StageTimings::translation_ms, 0.5);
  state.counters["refine_med_ms"] = q(&StageTimings::refine_ms, 0.5);
  state.counters["loop_p99_ms"] = q(&StageTimings::loop_ms, 0.99);
}
BENCHMARK(BM_AddScan)->Arg(181)->Arg(361)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace saviour::slam

BENCHMARK_MAIN();
