#include "saviour/victim_detection/victim_detector.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace saviour::victims {

namespace {

cv::Rect Clip(const cv::Rect& r, const cv::Size& size) { return r & cv::Rect({0, 0}, size); }

// Merges overlapping areas so no pixel is scanned twice.
std::vector<cv::Rect> MergeAreas(std::vector<cv::Rect> areas) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t i = 0; i < areas.size() && !merged; ++i) {
      for (size_t j = i + 1; j < areas.size(); ++j) {
        if ((areas[i] & areas[j]).area() > 0) {
          areas[i] |= areas[j];
          areas.erase(areas.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
    }
  }
  return areas;
}

}  // namespace

bool IsColourless(const cv::Mat& rgb, int tolerance) {
  for (int y = 0; y < rgb.rows; ++y) {
    const cv::Vec3b* row = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < rgb.cols; ++x) {
      const cv::Vec3b& p = row[x];
      if (std::abs(p[0] - p[1]) > tolerance || std::abs(p[1] - p[2]) > tolerance) return false;
    }
  }
  return true;
}

cv::Rect UprightSearchArea(const cv::Rect& s, const cv::Size& image) {
  // A face is about a third of the head-and-shoulders width and sits in its upper half; the
  // HOG window needs a margin around the whole box.
  const int w = std::max(s.width, s.height);
  return Clip({s.x - 3 * w, s.y - 2 * w, 7 * w, 6 * w}, image);
}

cv::Rect LyingSearchArea(const cv::Rect& s, const cv::Size& image) {
  // The face of a victim lying on its side is at one end of a figure about six faces long.
  const int w = std::max(s.width, s.height);
  return Clip({s.x - 8 * w, s.y - 2 * w, 17 * w, 5 * w}, image);
}

Result<std::unique_ptr<VictimDetector>> VictimDetector::Create(const DetectorOptions& options,
                                                               const std::string& models_dir,
                                                               const std::string& haar_dir,
                                                               const std::string& lbp_dir) {
  auto skin = SkinModel::Load(models_dir + "/" + ModelFiles::kSkin);
  if (!skin.ok()) return skin.status();
  HogDetector upright, lying;
  if (options.trained) {
    auto u = HogDetector::Load(models_dir + "/" + ModelFiles::kUpright);
    if (!u.ok()) return u.status();
    auto l = HogDetector::Load(models_dir + "/" + ModelFiles::kLying);
    if (!l.ok()) return l.status();
    upright = std::move(u).value();
    lying = std::move(l).value();
  }
  return FromModels(options, std::move(skin).value(), std::move(upright), std::move(lying),
                    haar_dir, lbp_dir);
}

Result<std::unique_ptr<VictimDetector>> VictimDetector::FromModels(
    const DetectorOptions& options, SkinModel skin, HogDetector upright, HogDetector lying,
    const std::string& haar_dir, const std::string& lbp_dir) {
  std::unique_ptr<VictimDetector> d(new VictimDetector());
  d->options_ = options;
  d->skin_ = std::move(skin);
  d->upright_ = std::move(upright);
  d->lying_ = std::move(lying);
  if (options.stock_faces || options.stock_bodies) {
    StockCascades cascades;
    if (Status s = cascades.Load(haar_dir, lbp_dir); !s.ok()) return s;
    d->cascades_ = std::move(cascades);
  }
  if (options.skin_gating && !d->skin_.Learned()) {
    return Status::Error("detector: skin gating needs a learned skin model");
  }
  if (options.trained && (!d->upright_.Trained() || !d->lying_.Trained())) {
    return Status::Error("detector: trained detectors requested but not loaded");
  }
  return d;
}

Result<FrameDetections> VictimDetector::Detect(const cv::Mat& rgb) {
  if (rgb.empty()) return Status::Error("detector: empty image");
  if (rgb.type() != CV_8UC3) return Status::Error("detector: image must be 8-bit, 3 channels");
  if (rgb.cols < 32 || rgb.rows < 32) return Status::Error("detector: image smaller than 32x32");
  FrameDetections out;
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&clock](double* ms) {
    const auto now = std::chrono::steady_clock::now();
    *ms += std::chrono::duration<double, std::milli>(now - clock).count();
    clock = now;
  };
  if (skin_.Learned()) out.skin = skin_.Regions(rgb);
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);

  std::vector<cv::Rect> upright_areas, lying_areas, face_areas;
  // Faces are looked for only near skin, as the paper does, whenever there is a skin model;
  // skin gating restricts the trained body detectors the same way.
  for (const auto& region : out.skin) {
    if (!region.is_skin) continue;
    const int m = std::max(region.box.width, region.box.height);
    face_areas.push_back(Clip(
        {region.box.x - m, region.box.y - m, region.box.width + 2 * m, region.box.height + 2 * m},
        rgb.size()));
    if (options_.skin_gating) {
      upright_areas.push_back(UprightSearchArea(region.box, rgb.size()));
      lying_areas.push_back(LyingSearchArea(region.box, rgb.size()));
    }
  }
  face_areas = MergeAreas(std::move(face_areas));
  if (options_.skin_gating) {
    upright_areas = MergeAreas(std::move(upright_areas));
    lying_areas = MergeAreas(std::move(lying_areas));
  } else {
    upright_areas = lying_areas = {cv::Rect({0, 0}, rgb.size())};
  }
  lap(&out.skin_ms);
  if (options_.trained) {
    for (const auto& area : upright_areas) {
      for (const auto& d : upright_.Detect(gray, options_.upright_threshold, area,
                                           options_.hog_scale, options_.hog_stride_px)) {
        out.parts.push_back({PartKind::kUprightTrained, d.box, d.score});
      }
    }
    lap(&out.upright_ms);
    for (const auto& area : lying_areas) {
      for (const auto& d : lying_.Detect(gray, options_.lying_threshold, area, options_.hog_scale,
                                         options_.hog_stride_px)) {
        out.parts.push_back({PartKind::kLyingTrained, d.box, d.score});
      }
    }
    lap(&out.lying_ms);
  }
  const bool faces_near_skin = skin_.Learned() && options_.trained && !IsColourless(rgb);
  if (cascades_ && options_.stock_faces && (!faces_near_skin || !face_areas.empty())) {
    const auto faces =
        cascades_->Faces(gray, faces_near_skin ? face_areas : std::vector<cv::Rect>{});
    out.parts.insert(out.parts.end(), faces.begin(), faces.end());
    lap(&out.faces_ms);
  }
  if (cascades_ && options_.stock_bodies) {
    const auto bodies = cascades_->Bodies(gray);
    out.parts.insert(out.parts.end(), bodies.begin(), bodies.end());
    lap(&out.bodies_ms);
  }
  out.victims = CombineParts(out.parts, out.skin, options_.combiner);
  return out;
}

}  // namespace saviour::victims
