#include "training.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <random>

#include "saviour/victim_detection/localisation.h"

namespace saviour::victims {

namespace {

bool Upright(const Scene& s) { return s.spec.posture != simulator::Posture::kLying; }

// A training crop of `box` (clipped) from the grey image.
cv::Mat Crop(const cv::Mat& gray, const cv::Rect2d& box) {
  const cv::Rect r = cv::Rect(box) & cv::Rect(0, 0, gray.cols, gray.rows);
  if (r.width < 8 || r.height < 4) return {};
  return gray(r).clone();
}

double Overlap(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  return inter / std::max(1e-9, std::min(a.area(), b.area()));
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5))];
}

struct Samples {
  std::vector<cv::Mat> positives, negatives;
};

// Positives (with jitter and mirror images) and negatives (random windows away from the
// victim, and windows shifted off it) for one detector.
void CollectSamples(const std::vector<Scene>& scenes, const std::vector<cv::Mat>& grays,
                    bool upright, cv::Size window, const TrainOptions& options, Samples* out) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  const double aspect = static_cast<double>(window.height) / window.width;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const Scene& s = scenes[i];
    const cv::Mat& gray = grays[i];
    const bool mine = s.spec.victim && Upright(s) == upright;
    if (mine && s.in_view && s.visible_fraction >= 0.7) {
      for (int k = 0; k < (upright ? 3 : 6); ++k) {
        cv::Rect2d b = s.anchor;
        if (k > 0) {
          b.x += (u01(rng) - 0.5) * 0.1 * b.width;
          b.y += (u01(rng) - 0.5) * 0.1 * b.height;
          const double scale = 1 + (u01(rng) - 0.5) * 0.1;
          b.width *= scale;
          b.height *= scale;
        }
        cv::Mat crop = Crop(gray, b);
        if (crop.empty()) continue;
        out->positives.push_back(crop);
        cv::Mat mirrored;
        cv::flip(crop, mirrored, 1);
        out->positives.push_back(mirrored);
      }
      // Off-target windows of the same size teach the detector where the box ends.
      for (int k = 0; k < 4; ++k) {
        cv::Rect2d b = s.anchor;
        const double angle = u01(rng) * 2 * M_PI;
        b.x += std::cos(angle) * 0.7 * b.width;
        b.y += std::sin(angle) * 0.7 * b.height;
        cv::Mat crop = Crop(gray, b);
        if (!crop.empty() && crop.cols > 0.8 * b.width) out->negatives.push_back(crop);
      }
    }
    // A lying detector must not fire on the body of an upright victim: windows of its shape
    // across the figure below the head and shoulders.
    if (!upright && s.spec.victim && Upright(s) && s.in_view) {
      for (int k = 0; k < 4; ++k) {
        const double w = s.anchor.width * (1.5 + 2 * u01(rng));
        const double y = s.anchor.y + s.anchor.height * (0.5 + 4 * u01(rng));
        const cv::Rect2d b(s.anchor.x + s.anchor.width / 2 - w / 2, y, w, w * aspect);
        cv::Mat crop = Crop(gray, b);
        if (!crop.empty() && crop.cols > 0.6 * b.width) out->negatives.push_back(crop);
      }
    }
    for (int k = 0; k < options.negatives_per_scene; ++k) {
      const double w = window.width * std::exp(u01(rng) * std::log(6.0));
      const double h = w * aspect;
      if (w >= gray.cols || h >= gray.rows) continue;
      const cv::Rect2d b(u01(rng) * (gray.cols - w), u01(rng) * (gray.rows - h), w, h);
      if (s.spec.victim && Overlap(b, s.anchor) > 0.2) continue;
      out->negatives.push_back(Crop(gray, b));
    }
  }
}

Status TrainOne(const char* name, const std::vector<Scene>& scenes,
                const std::vector<cv::Mat>& grays, bool upright, cv::Size window,
                const TrainOptions& options, const std::string& path) {
  Samples samples;
  CollectSamples(scenes, grays, upright, window, options, &samples);
  HogTrainOptions hog;
  hog.window = window;
  hog.svm_c = options.svm_c;
  std::printf("%s: %zu positives, %zu negatives; training\n", name, samples.positives.size(),
              samples.negatives.size());
  std::fflush(stdout);
  auto detector = HogDetector::Train(samples.positives, samples.negatives, hog);
  if (!detector.ok()) return detector.status();
  // Rounds of hard negatives: what the model finds away from a matching victim.
  for (int round = 0; round < options.hard_negative_rounds; ++round) {
    std::vector<cv::Mat> hard;
    for (size_t i = 0;
         i < scenes.size() && static_cast<int>(hard.size()) < options.hard_negative_cap; ++i) {
      const Scene& s = scenes[i];
      for (const auto& d : detector.value().Detect(grays[i], 0.0)) {
        const bool on_victim =
            s.spec.victim && Upright(s) == upright && Overlap(cv::Rect2d(d.box), s.anchor) > 0.5 &&
            d.box.width < 1.5 * s.anchor.width && d.box.width > 0.67 * s.anchor.width;
        if (!on_victim) hard.push_back(grays[i](d.box).clone());
      }
    }
    std::printf("%s: %zu hard negatives; training again\n", name, hard.size());
    std::fflush(stdout);
    samples.negatives.insert(samples.negatives.end(), hard.begin(), hard.end());
    if (Status st = detector.value().Retrain(samples.positives, samples.negatives); !st.ok()) {
      return st;
    }
  }
  // Calibrate the box size: median of true over detected width where the detector hits.
  std::vector<double> ratios;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const Scene& s = scenes[i];
    if (!s.spec.victim || Upright(s) != upright || !s.in_view || s.visible_fraction < 0.7) continue;
    for (const auto& d : detector.value().Detect(grays[i], 1.0)) {
      if (Overlap(cv::Rect2d(d.box), s.anchor) > 0.5) {
        ratios.push_back(s.anchor.width / d.box.width);
        break;
      }
    }
  }
  if (!ratios.empty()) {
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
    detector.value().SetSizeCorrection(ratios[ratios.size() / 2]);
  }
  std::printf("%s: box size correction %.3f from %zu detections\n", name,
              detector.value().size_correction(), ratios.size());
  return detector.value().Save(path);
}

}  // namespace

ScanView ToScanView(const std::vector<float>& ranges, const simulator::LaserOptions& laser) {
  ScanView scan;
  scan.angle_min_rad = -laser.fov_rad / 2;
  scan.angle_increment_rad = laser.fov_rad / (laser.beams - 1);
  scan.range_min_m = laser.range_min_m;
  scan.range_max_m = laser.range_max_m;
  scan.mount_forward_m = laser.mount_forward_m;
  scan.ranges_m = ranges;
  return scan;
}

Status TrainModels(const std::vector<Scene>& scenes, const TrainOptions& options,
                   const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) return Status::Error("cannot create " + out_dir + ": " + ec.message());
  SkinModel skin;
  std::vector<cv::Mat> grays;
  for (const Scene& s : scenes) {
    if (Status st = skin.Accumulate(s.rgb, s.skin_labels); !st.ok()) return st;
    cv::Mat gray;
    cv::cvtColor(s.rgb, gray, cv::COLOR_RGB2GRAY);
    grays.push_back(gray);
  }
  if (Status st = skin.Finish(); !st.ok()) return st;
  std::printf("skin model: %lld skin and %lld non-skin pixels\n",
              static_cast<long long>(skin.skin_samples()),
              static_cast<long long>(skin.non_skin_samples()));
  if (Status st = skin.Save(out_dir + "/" + ModelFiles::kSkin); !st.ok()) return st;
  if (Status st = TrainOne("upright", scenes, grays, true, {40, 32}, options,
                           out_dir + "/" + ModelFiles::kUpright);
      !st.ok()) {
    return st;
  }
  return TrainOne("lying", scenes, grays, false, {96, 24}, options,
                  out_dir + "/" + ModelFiles::kLying);
}

std::vector<EvalRow> Evaluate(const std::string& name, VictimDetector* detector,
                              const std::vector<Scene>& scenes,
                              const simulator::CameraOptions& camera,
                              const simulator::LaserOptions& laser, double match_m,
                              const std::vector<double>& thresholds) {
  std::vector<EvalRow> rows(thresholds.size());
  for (size_t t = 0; t < thresholds.size(); ++t) {
    rows[t].name = thresholds.size() > 1 ? fmt::format("{} @{:.2f}", name, thresholds[t]) : name;
  }
  const CameraModel model =
      CameraModel::FromHorizontalFov(camera.width, camera.height, camera.horizontal_fov_rad,
                                     camera.height_m, camera.mount_forward_m);
  LocalisationOptions localisation;
  for (const Scene& s : scenes) {
    const auto start = std::chrono::steady_clock::now();
    auto result = detector->Detect(s.rgb);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (!result.ok()) continue;
    const ScanView scan = ToScanView(s.scan, laser);
    const Pose2D pose{s.robot.x_m, s.robot.y_m, s.robot.yaw_rad};
    const bool detectable = s.spec.victim && s.in_view && s.visible_fraction >= 0.5;
    const int posture = static_cast<int>(s.spec.posture);
    for (size_t t = 0; t < thresholds.size(); ++t) {
      EvalRow& row = rows[t];
      row.frame_ms.push_back(ms);
      row.skin_ms += result.value().skin_ms;
      row.upright_ms += result.value().upright_ms;
      row.lying_ms += result.value().lying_ms;
      row.faces_ms += result.value().faces_ms;
      row.bodies_ms += result.value().bodies_ms;
      std::vector<PartCandidate> parts;
      for (const auto& p : result.value().parts) {
        const bool trained =
            p.kind == PartKind::kUprightTrained || p.kind == PartKind::kLyingTrained;
        if (!trained || p.score >= thresholds[t]) parts.push_back(p);
      }
      const auto victims = CombineParts(parts, result.value().skin, detector->options().combiner);
      if (detectable) {
        ++row.detectable;
        ++row.detectable_by_posture[posture];
      }
      if (s.spec.building_view) {
        ++row.building_views;
      } else if (!s.spec.victim) {
        ++row.empty_scenes;
      }
      bool matched = false;
      int detections = 0;
      for (const auto& h : victims) {
        auto fix = Localise(model, h, pose, &scan, localisation);
        if (!fix.ok()) continue;
        double error = 1e9;
        if (s.spec.victim) {
          const auto& truth = s.world.victims[0].position;
          error = std::hypot(fix.value().map.x - truth.x(), fix.value().map.y - truth.y());
        }
        if (!matched && error <= match_m) {
          matched = true;
          // A victim found that is out of view or mostly hidden is neither a false positive
          // nor counted towards recall.
          if (detectable) {
            ++detections;
            ++row.true_positives;
            row.errors_m.push_back(error);
            const auto& truth = s.world.victims[0].position;
            row.range_errors_m[posture].push_back(fix.value().range_m - truth.norm());
          }
          continue;
        }
        ++detections;
        ++row.false_by_anchor[static_cast<int>(h.parts.front().kind)];
      }
      row.detections += detections;
      if (matched && detectable) {
        ++row.found;
        ++row.found_by_posture[posture];
      }
      if (detections > 0 && s.spec.building_view) {
        ++row.building_views_with_detection;
      } else if (detections > 0 && !s.spec.victim) {
        ++row.empty_with_detection;
      }
    }
  }
  return rows;
}

void PrintEvalTable(const std::vector<EvalRow>& rows) {
  std::printf(
      "| detector | precision | recall | sitting | standing | lying | empty scenes with a "
      "detection | building views with a detection | loc. error mean / p90 (m) | ms per frame "
      "median / p90 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows) {
    auto ratio = [](int a, int b) { return b > 0 ? static_cast<double>(a) / b : 0.0; };
    const double mean_error =
        r.errors_m.empty()
            ? 0
            : std::accumulate(r.errors_m.begin(), r.errors_m.end(), 0.0) / r.errors_m.size();

    std::printf(
        "| %s | %.3f (%d/%d) | %.3f (%d/%d) | %.2f | %.2f | %.2f | %d/%d | %d/%d | %.2f / %.2f | "
        "%.1f / %.1f |\n",
        r.name.c_str(), ratio(r.true_positives, r.detections), r.true_positives, r.detections,
        ratio(r.found, r.detectable), r.found, r.detectable,
        ratio(r.found_by_posture[1], r.detectable_by_posture[1]),
        ratio(r.found_by_posture[2], r.detectable_by_posture[2]),
        ratio(r.found_by_posture[0], r.detectable_by_posture[0]), r.empty_with_detection,
        r.empty_scenes, r.building_views_with_detection, r.building_views, mean_error,
        Percentile(r.errors_m, 0.9), Percentile(r.frame_ms, 0.5), Percentile(r.frame_ms, 0.9));
    if (std::getenv("SAVIOUR_EVAL_DEBUG")) {
      const double n = std::max<size_t>(1, r.frame_ms.size());
      std::printf(
          "    ms per frame: skin %.1f, upright %.1f, lying %.1f, faces %.1f, bodies %.1f\n",
          r.skin_ms / n, r.upright_ms / n, r.lying_ms / n, r.faces_ms / n, r.bodies_ms / n);
      for (int p = 0; p < 3; ++p) {
        const auto& e = r.range_errors_m[p];
        std::printf("    %s: range error mean %+.3f m, median %+.3f m (%zu)\n",
                    PostureName(static_cast<simulator::Posture>(p)),
                    e.empty() ? 0.0 : std::accumulate(e.begin(), e.end(), 0.0) / e.size(),
                    Percentile(e, 0.5), e.size());
      }
      std::printf("    false positives by strongest part:");
      for (int k = 0; k < 7; ++k) {
        if (r.false_by_anchor[k]) {
          std::printf(" %s %d", PartName(static_cast<PartKind>(k)), r.false_by_anchor[k]);
        }
      }
      std::printf("\n");
    }
  }
  std::fflush(stdout);
}

}  // namespace saviour::victims
