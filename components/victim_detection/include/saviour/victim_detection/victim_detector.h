// VictimDetector: the whole per-frame pipeline of paper section 4 on one RGB image — skin
// regions (SkinModel), body-part candidates (our trained HOG detectors, OpenCV's stock
// cascades; with skin gating, the trained detectors too only look near skin), and their
// combination into victim hypotheses; faces are only looked for near skin. Bad images (empty, wrong
// type, too small) are rejected with a Status. Detect is not thread-safe (the cascades keep scratch
// state).
#ifndef SAVIOUR_VICTIM_DETECTION_VICTIM_DETECTOR_H_
#define SAVIOUR_VICTIM_DETECTION_VICTIM_DETECTOR_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "saviour/victim_detection/body_parts.h"
#include "saviour/victim_detection/hog_detector.h"
#include "saviour/victim_detection/skin_model.h"

namespace saviour::victims {

// The defaults are what the node runs in missions and meet the evaluation goals
// (docs/PERFORMANCE.md): the trained detectors over the whole image with an 8 px window step,
// pyramid 1.07 and margin 0.6. Skin gating is 10x cheaper but misses victims that show no
// skin (seen from behind).
struct DetectorOptions {
  bool skin_gating = false;        // the trained detectors only look around skin regions
  bool trained = true;             // our HOG + SVM detectors
  bool stock_faces = true;         // Haar frontal, LBP profile faces: near skin (as the paper
                                   // does) with the trained detectors, else in the whole image;
                                   // in an image without colour, where skin cannot be told,
                                   // in the whole image too
  bool stock_bodies = false;       // Haar upper/full/lower body (slow, weak on our victims)
  double upright_threshold = 0.7;  // SVM margins above which a window is a candidate
  double lying_threshold = 0.7;
  double hog_scale = 1.07;  // pyramid step
  int hog_stride_px = 8;    // window step
  CombinerOptions combiner;
};

// True when every pixel of `rgb` (CV_8UC3) is grey to within `tolerance` levels: a monochrome
// camera, or a grey photo stored as RGB. Skin colour says nothing about such an image.
bool IsColourless(const cv::Mat& rgb, int tolerance = 2);

// The file names under a models folder.
struct ModelFiles {
  static constexpr const char* kSkin = "skin_model.yml.gz";
  static constexpr const char* kUpright = "upright_hog.yml.gz";
  static constexpr const char* kLying = "lying_hog.yml.gz";
};

struct FrameDetections {
  std::vector<VictimHypothesis> victims;
  std::vector<SkinRegion> skin;
  std::vector<PartCandidate> parts;
  // Where the time went, in ms.
  double skin_ms = 0, upright_ms = 0, lying_ms = 0, faces_ms = 0, bodies_ms = 0;
};

class VictimDetector {
 public:
  // Loads what `options` needs: the skin model and trained detectors from `models_dir`, the
  // stock cascades from the opencv-data folders. An error names the file.
  static Result<std::unique_ptr<VictimDetector>> Create(const DetectorOptions& options,
                                                        const std::string& models_dir,
                                                        const std::string& haar_dir,
                                                        const std::string& lbp_dir);
  // From models in memory (tests, training); cascades optional.
  static Result<std::unique_ptr<VictimDetector>> FromModels(const DetectorOptions& options,
                                                            SkinModel skin, HogDetector upright,
                                                            HogDetector lying,
                                                            const std::string& haar_dir = "",
                                                            const std::string& lbp_dir = "");

  // Detects victims in `rgb` (CV_8UC3, R-G-B order, at least 32x32).
  Result<FrameDetections> Detect(const cv::Mat& rgb);

  const DetectorOptions& options() const { return options_; }
  DetectorOptions& mutable_options() { return options_; }
  const SkinModel& skin() const { return skin_; }

 private:
  VictimDetector() = default;
  DetectorOptions options_;
  SkinModel skin_;
  HogDetector upright_, lying_;
  std::optional<StockCascades> cascades_;
};

// The OpenCV ROI around a skin region where a face, head-and-shoulders or lying figure that
// contains it can be, clipped to `image`.
cv::Rect UprightSearchArea(const cv::Rect& skin, const cv::Size& image);
cv::Rect LyingSearchArea(const cv::Rect& skin, const cv::Size& image);

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_VICTIM_DETECTOR_H_
