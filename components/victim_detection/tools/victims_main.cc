// saviour-victims: victim detection from camera images (paper section 4).
//
//   saviour-victims dataset --out DIR [--count N --empty M --building-views B --seed S]
//   saviour-victims train --out components/victim_detection/models [--count N --seed S]
//   saviour-victims eval --models DIR [--count N --seed S --max-distance M]
//   saviour-victims detect --models DIR IMAGE...                        one image at a time
//   saviour-victims node --robot robot1 --domain D [--use-sim-time] [node arguments]
//
// Training and evaluation scenes are rendered with the simulator's camera and the victim
// textures in launch_configs/textures; see components/victim_detection/README.md.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "saviour/victim_detection/localisation.h"
#include "saviour/victim_detection/victim_detector.h"
#include "scenes.h"
#include "textures.h"
#include "training.h"
#include "victim_node.h"

#ifndef SAVIOUR_SOURCE_DIR
#define SAVIOUR_SOURCE_DIR "."
#endif
#ifndef SAVIOUR_HAARCASCADES_DIR
#define SAVIOUR_HAARCASCADES_DIR "/usr/share/opencv4/haarcascades"
#endif

namespace {

using namespace saviour::victims;

std::vector<Scene> RenderScenes(const SceneRenderer& renderer, int count, int empty, double min_m,
                                double max_m, uint64_t seed) {
  std::vector<Scene> scenes;
  for (const auto& spec : MakeSceneSpecs(count, empty, min_m, max_m, seed)) {
    scenes.push_back(renderer.Render(spec));
  }
  return scenes;
}

std::string LbpDir(const std::string& haar_dir) {
  return (std::filesystem::path(haar_dir).parent_path() / "lbpcascades").string();
}

// Reads a NumPy .npy file of little-endian float64 (lfw_subset.npy: 200 x 25 x 25 in [0, 1]).
saviour::Result<std::vector<cv::Mat>> ReadNpyImages(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[10];
  if (!in.read(magic, 10) || std::string(magic, 6) != "\x93NUMPY") {
    return saviour::Status::Error(path + ": not a .npy file");
  }
  const int header_len = static_cast<uint8_t>(magic[8]) | (static_cast<uint8_t>(magic[9]) << 8);
  std::string header(header_len, ' ');
  in.read(header.data(), header_len);
  int n = 0, h = 0, w = 0;
  const auto shape = header.find("'shape': (");
  if (header.find("'<f8'") == std::string::npos || shape == std::string::npos ||
      std::sscanf(header.c_str() + shape + 10, "%d, %d, %d", &n, &h, &w) != 3 || n <= 0 || h <= 0 ||
      w <= 0 || n > 100000 || h > 4096 || w > 4096) {
    return saviour::Status::Error(path + ": expected float64 images of shape (n, h, w)");
  }
  std::vector<cv::Mat> images;
  for (int i = 0; i < n; ++i) {
    cv::Mat m(h, w, CV_64F);
    if (!in.read(reinterpret_cast<char*>(m.data), static_cast<std::streamsize>(h) * w * 8)) {
      return saviour::Status::Error(path + ": truncated");
    }
    cv::Mat gray;
    m.convertTo(gray, CV_8U, 255.0);
    images.push_back(gray);
  }
  return images;
}

// Resized to fit in 320x240 (the robots' camera size), R-G-B.
cv::Mat FitCamera(const cv::Mat& bgr) {
  const double k = std::min(320.0 / bgr.cols, 240.0 / bgr.rows);
  cv::Mat resized, rgb;
  cv::resize(bgr, resized, {}, k, k, k < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::cvtColor(resized, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"saviour-victims: victim detection from camera images (skin colour, body parts)"};
  app.require_subcommand(1);
  std::string textures_dir = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/textures";
  std::string haar_dir = SAVIOUR_HAARCASCADES_DIR;
  std::string models_dir = std::string(SAVIOUR_SOURCE_DIR) + "/components/victim_detection/models";
  // Each scene command has its own defaults: training and evaluation never share a seed.
  struct SceneArgs {
    int count, empty, building_views;
    uint64_t seed;
    double min_m = 1.0, max_m = 4.0;
  };
  SceneArgs dataset_args{300, 100, 200, 2}, train_args{900, 300, 800, 1},
      eval_args{300, 100, 200, 2};
  std::string out_dir;

  auto add_scene_options = [&](CLI::App* c, SceneArgs* a) {
    c->add_option("--count", a->count, "Scenes with a victim")->capture_default_str();
    c->add_option("--empty", a->empty, "Scenes without a victim")->capture_default_str();
    c->add_option("--building-views", a->building_views,
                  "Views without a victim from anywhere in generated buildings")
        ->capture_default_str();
    c->add_option("--seed", a->seed, "Random seed of the scenes")->capture_default_str();
    c->add_option("--min-distance", a->min_m, "Nearest victim distance, m")->capture_default_str();
    c->add_option("--max-distance", a->max_m, "Farthest victim distance, m")->capture_default_str();
    c->add_option("--textures", textures_dir, "Folder of victim_*.png")->capture_default_str();
  };
  CLI::App* dataset = app.add_subcommand("dataset", "Write rendered scenes and their truth");
  dataset->add_option("--out", out_dir, "Folder to write")->required();
  CLI::App* train = app.add_subcommand("train", "Learn the skin model and HOG detectors");
  train->add_option("--out", out_dir, "Folder for the models")->required();
  TrainOptions train_options;
  train->add_option("--svm-c", train_options.svm_c, "SVM soft-margin cost")->capture_default_str();
  train
      ->add_option("--hard-negative-rounds", train_options.hard_negative_rounds,
                   "Rounds of retraining with what the model finds away from victims")
      ->capture_default_str();
  CLI::App* eval = app.add_subcommand("eval", "Precision, recall, localisation error, cost");
  eval->add_option("--models", models_dir, "Folder of the models")->capture_default_str();
  int threads = 1;
  eval->add_option("--threads", threads, "OpenCV threads (1: one core)")->capture_default_str();
  std::vector<double> sweep;
  eval->add_option("--sweep", sweep, "Trained-detector margin thresholds to score (one row each)");
  const DetectorOptions defaults;
  double threshold = defaults.upright_threshold, hog_scale = defaults.hog_scale;
  int hog_stride = defaults.hog_stride_px;
  bool no_faces = false, no_baseline = false;
  eval->add_flag("--no-baseline", no_baseline, "Leave out the stock-cascade baseline");
  eval->add_option("--hog-scale", hog_scale, "HOG pyramid step")->capture_default_str();
  eval->add_option("--hog-stride", hog_stride, "HOG window step, px")->capture_default_str();
  eval->add_flag("--no-face-cascade", no_faces, "Our detector without the stock face cascade");
  eval->add_option("--threshold", threshold, "Trained-detector margin threshold")
      ->capture_default_str();
  for (auto [c, a] :
       {std::pair{dataset, &dataset_args}, {train, &train_args}, {eval, &eval_args}}) {
    add_scene_options(c, a);
    c->add_option("--haar-dir", haar_dir, "opencv-data Haar cascades")->capture_default_str();
  }
  std::vector<std::string> images;
  CLI::App* detect = app.add_subcommand("detect", "Detect victims in image files");
  detect->add_option("images", images, "Image files")->required();
  detect->add_option("--models", models_dir, "Folder of the models")->capture_default_str();
  bool skin_gating = defaults.skin_gating;
  detect->add_flag("--skin-gating,!--no-skin-gating", skin_gating,
                   "Trained detectors look only near skin (faster, misses victims showing none)");
  std::string photos_dir;
  CLI::App* photos = app.add_subcommand(
      "photos", "Detector on Debian's photos (python3-skimage data: people, other scenes, LFW)");
  photos->add_option("--dir", photos_dir, "skimage/data folder")->required();
  photos->add_option("--models", models_dir, "Folder of the models")->capture_default_str();
  photos->add_option("--haar-dir", haar_dir, "opencv-data Haar cascades")->capture_default_str();
  CLI::App* node = app.add_subcommand("node", "Run the detector on a robot's camera over DDS");
  add_node_options(node);
  node->allow_extras();

  CLI11_PARSE(app, argc, argv);
  if (*node) return RunVictimNode(node->remaining());

  if (*dataset || *train || *eval) {
    const SceneArgs& a = *train ? train_args : *eval ? eval_args : dataset_args;
    const int count = a.count, empty = a.empty, building_views = a.building_views;
    const uint64_t seed = a.seed;
    const double min_m = a.min_m, max_m = a.max_m;
    if (count < 0 || empty < 0 || building_views < 0 || !(min_m > 0 && max_m >= min_m)) {
      std::cerr << "error: need --count, --empty, --building-views >= 0 and 0 < --min-distance "
                   "<= --max-distance\n";
      return 2;
    }
    auto textures = saviour::simulator::LoadVictimTextures(textures_dir);
    if (!textures.ok()) {
      std::cerr << "error: " << textures.status().message() << "\n";
      return 1;
    }
    SceneRenderer renderer(std::move(textures).value());
    std::vector<Scene> scenes = RenderScenes(renderer, count, empty, min_m, max_m, seed);
    for (Scene& view : renderer.RenderBuildingViews(building_views, seed)) {
      view.spec.index += count + empty;
      scenes.push_back(std::move(view));
    }
    if (*dataset) {
      std::filesystem::create_directories(out_dir);
      std::ofstream csv(out_dir + "/scenes.csv");
      csv << "index,image,skin_labels,victim,posture,distance_m,bearing_rad,yaw_offset_rad,"
             "occluded,ambient,light_range_m,victim_x,victim_y,box_x,box_y,box_w,box_h,"
             "visible_fraction,in_view,building_view\n";
      for (const Scene& s : scenes) {
        char name[32];
        std::snprintf(name, sizeof(name), "%05d", s.spec.index);
        cv::Mat bgr;
        cv::cvtColor(s.rgb, bgr, cv::COLOR_RGB2BGR);
        cv::imwrite(out_dir + "/" + name + ".png", bgr);
        cv::imwrite(out_dir + "/" + name + "_skin.png", s.skin_labels);
        const double vx = s.spec.victim ? s.world.victims[0].position.x() : 0;
        const double vy = s.spec.victim ? s.world.victims[0].position.y() : 0;
        csv << s.spec.index << "," << name << ".png," << name << "_skin.png," << s.spec.victim
            << "," << PostureName(s.spec.posture) << "," << s.spec.distance_m << ","
            << s.spec.bearing_rad << "," << s.spec.yaw_offset_rad << "," << s.spec.occluded << ","
            << s.spec.ambient << "," << s.spec.light_range_m << "," << vx << "," << vy << ","
            << s.anchor.x << "," << s.anchor.y << "," << s.anchor.width << "," << s.anchor.height
            << "," << s.visible_fraction << "," << s.in_view << "," << s.spec.building_view << "\n";
      }
      std::printf("wrote %zu scenes to %s (scenes.csv, NNNNN.png, NNNNN_skin.png)\n", scenes.size(),
                  out_dir.c_str());
      return 0;
    }
    if (*train) {
      cv::setNumThreads(1);
      train_options.seed = seed;
      if (saviour::Status s = TrainModels(scenes, train_options, out_dir); !s.ok()) {
        std::cerr << "error: " << s.message() << "\n";
        return 1;
      }
      std::printf("models written to %s\n", out_dir.c_str());
      return 0;
    }
    cv::setNumThreads(threads);
    struct Config {
      const char* name;
      bool gating, trained, faces, bodies;
    };
    const Config configs[] = {
        {"stock cascades only (face, profile, upper/full/lower body), whole image", false, false,
         true, true},
        {"ours: skin + trained HOG + face cascade, skin gating on", true, true, true, false},
        {"ours: skin + trained HOG + face cascade, skin gating off", false, true, true, false},
    };
    std::vector<EvalRow> rows;
    for (const Config& c : configs) {
      if (no_baseline && !c.trained) continue;
      DetectorOptions options;
      options.skin_gating = c.gating;
      options.trained = c.trained;
      options.stock_faces = c.faces && (!c.trained || !no_faces);
      options.hog_scale = hog_scale;
      options.hog_stride_px = hog_stride;
      options.stock_bodies = c.bodies;
      options.upright_threshold = options.lying_threshold =
          sweep.empty() ? threshold : *std::min_element(sweep.begin(), sweep.end());
      auto detector = VictimDetector::Create(options, models_dir, haar_dir, LbpDir(haar_dir));
      if (!detector.ok()) {
        std::cerr << "error: " << detector.status().message() << "\n";
        return 1;
      }
      const auto result =
          Evaluate(c.name, detector.value().get(), scenes, renderer.camera(), renderer.laser(), 1.0,
                   sweep.empty() ? std::vector<double>{options.upright_threshold} : sweep);
      rows.insert(rows.end(), result.begin(), result.end());
    }
    std::printf("%d scenes with a victim at %.1f-%.1f m, %d empty, %d building views, seed %llu\n",
                count, min_m, max_m, empty, building_views, static_cast<unsigned long long>(seed));
    PrintEvalTable(rows);
    return 0;
  }

  if (*photos) {
    cv::setNumThreads(1);
    const std::vector<std::string> people = {"astronaut.png", "camera.png"};
    const std::vector<std::string> others = {"coffee.png",
                                             "chelsea.png",
                                             "rocket.jpg",
                                             "motorcycle_left.png",
                                             "horse.png",
                                             "brick.png",
                                             "grass.png",
                                             "gravel.png",
                                             "hubble_deep_field.jpg",
                                             "retina.jpg",
                                             "ihc.png",
                                             "coins.png",
                                             "moon.png",
                                             "page.png",
                                             "text.png",
                                             "logo.png",
                                             "color.png",
                                             "cell.png",
                                             "microaneurysms.png"};
    auto load = [&](const std::vector<std::string>& names) {
      std::vector<std::pair<std::string, cv::Mat>> out;
      for (const auto& n : names) {
        cv::Mat bgr = cv::imread(photos_dir + "/" + n, cv::IMREAD_COLOR);
        if (!bgr.empty()) out.push_back({n, FitCamera(bgr)});
      }
      return out;
    };
    const auto people_images = load(people), other_images = load(others);
    std::vector<cv::Mat> faces;
    auto lfw = ReadNpyImages(photos_dir + "/lfw_subset.npy");
    if (!lfw.ok()) {
      std::cerr << "warning: " << lfw.status().message() << "; LFW left out\n";
    } else {
      for (const cv::Mat& g : lfw.value()) {
        cv::Mat big, rgb;
        cv::resize(g, big, {100, 100}, 0, 0, cv::INTER_LINEAR);
        cv::cvtColor(big, rgb, cv::COLOR_GRAY2RGB);
        faces.push_back(rgb);
      }
    }
    if (people_images.empty() && other_images.empty()) {
      std::cerr << "error: no photos found in " << photos_dir << "\n";
      return 1;
    }
    struct Config {
      const char* name;
      bool gating, trained, faces, bodies;
    };
    const Config configs[] = {
        {"stock cascades only", false, false, true, true},
        {"ours, skin gating on", true, true, true, false},
        {"ours, skin gating off", false, true, true, false},
    };
    std::printf(
        "| detector | people photos with a victim | other photos with a victim (false) | "
        "LFW faces with a victim | LFW non-faces with a victim (false) |\n|---|---|---|---|---|\n");
    for (const Config& c : configs) {
      DetectorOptions options;
      options.skin_gating = c.gating;
      options.trained = c.trained;
      options.stock_faces = c.faces;
      options.stock_bodies = c.bodies;
      auto detector = VictimDetector::Create(options, models_dir, haar_dir, LbpDir(haar_dir));
      if (!detector.ok()) {
        std::cerr << "error: " << detector.status().message() << "\n";
        return 1;
      }
      auto hits_in = [&](const std::vector<cv::Mat>& set, std::string* names,
                         const std::vector<std::pair<std::string, cv::Mat>>* named) {
        int hits = 0;
        for (size_t i = 0; i < set.size(); ++i) {
          auto r = detector.value()->Detect(set[i]);
          if (r.ok() && !r.value().victims.empty()) {
            ++hits;
            if (names && named) *names += " " + (*named)[i].first;
          }
        }
        return hits;
      };
      std::vector<cv::Mat> p, o;
      for (const auto& [n, m] : people_images) p.push_back(m);
      for (const auto& [n, m] : other_images) o.push_back(m);
      std::vector<cv::Mat> lfw_faces(faces.begin(),
                                     faces.begin() + std::min<size_t>(100, faces.size()));
      std::vector<cv::Mat> lfw_other;
      if (faces.size() > 100) lfw_other.assign(faces.begin() + 100, faces.end());
      std::string people_found, others_found;
      const int ph = hits_in(p, &people_found, &people_images);
      const int oh = hits_in(o, &others_found, &other_images);
      const int fh = hits_in(lfw_faces, nullptr, nullptr);
      const int nh = hits_in(lfw_other, nullptr, nullptr);
      std::printf("| %s | %d/%zu%s | %d/%zu%s | %d/%zu | %d/%zu |\n", c.name, ph, p.size(),
                  people_found.empty() ? "" : (" (" + people_found.substr(1) + ")").c_str(), oh,
                  o.size(),
                  others_found.empty() ? "" : (" (" + others_found.substr(1) + ")").c_str(), fh,
                  lfw_faces.size(), nh, lfw_other.size());
    }
    return 0;
  }

  // detect
  DetectorOptions options;
  options.skin_gating = skin_gating;
  auto detector = VictimDetector::Create(options, models_dir, haar_dir, LbpDir(haar_dir));
  if (!detector.ok()) {
    std::cerr << "error: " << detector.status().message() << "\n";
    return 1;
  }
  int failures = 0;
  for (const auto& path : images) {
    cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
      std::cerr << path << ": error: cannot read the image\n";
      ++failures;
      continue;
    }
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    auto result = detector.value()->Detect(rgb);
    if (!result.ok()) {
      std::cerr << path << ": error: " << result.status().message() << "\n";
      ++failures;
      continue;
    }
    std::printf("%s: %zu victim(s)\n", path.c_str(), result.value().victims.size());
    // Where a victim would be for the simulator's camera on a robot at the origin.
    const CameraModel camera =
        CameraModel::FromHorizontalFov(rgb.cols, rgb.rows, M_PI / 3, 0.8, 0.2);
    for (const auto& h : result.value().victims) {
      auto fix = Localise(camera, h, {}, nullptr, {});
      std::printf("  box %.0f %.0f %.0f %.0f  robot frame (%.2f, %.2f)  %s\n", h.anchor_box.x,
                  h.anchor_box.y, h.anchor_box.width, h.anchor_box.height,
                  fix.ok() ? fix.value().robot.x : NAN, fix.ok() ? fix.value().robot.y : NAN,
                  h.Summary().c_str());
    }
  }
  return failures ? 1 : 0;
}
