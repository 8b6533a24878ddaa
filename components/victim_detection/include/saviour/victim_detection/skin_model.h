// SkinModel: the paper's skin-colour test. Two 3-channel (R, G, B) colour histograms learned from
// labelled skin and non-skin pixels; a pixel is a skin candidate where the skin likelihood beats
// the non-skin one, and a candidate region is skin iff the Bhattacharyya coefficient between its
// own colour histogram and the skin histogram is high enough and higher than with the non-skin
// histogram. Immutable once learned or loaded; const methods are thread-safe.
#ifndef SAVIOUR_VICTIM_DETECTION_SKIN_MODEL_H_
#define SAVIOUR_VICTIM_DETECTION_SKIN_MODEL_H_

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "saviour/dds/status.h"

namespace saviour::victims {

struct SkinModelOptions {
  int bins_per_channel = 16;            // 2..64, a power of two
  double pixel_likelihood_ratio = 1.0;  // skin candidate iff p(c|skin) > ratio * p(c|non-skin)
  double min_bhattacharyya = 0.55;      // a region is skin iff BC(region, skin) >= this ...
  int min_region_pixels = 10;           // ... and it has at least this many candidate pixels
  int morphology_px = 1;                // closing radius applied to the candidate mask (0: none)
};

// A connected region of skin-candidate pixels and its Bhattacharyya scores.
struct SkinRegion {
  cv::Rect box;
  int pixels = 0;
  double bc_skin = 0;      // Bhattacharyya coefficient with the skin histogram, [0, 1]
  double bc_non_skin = 0;  // ... with the non-skin histogram
  bool is_skin = false;
};

class SkinModel {
 public:
  // Empty: Learned() is false until Accumulate + Finish, or Load.
  explicit SkinModel(const SkinModelOptions& options = {});

  // Adds labelled pixels: `rgb` CV_8UC3 (R, G, B order); `labels` CV_8UC1 of the same size,
  // 255 = skin, 0 = non-skin, anything else = unlabelled. Fails on mismatched inputs.
  Status Accumulate(const cv::Mat& rgb, const cv::Mat& labels);
  // Normalises the histograms; fails if either class has no pixels.
  Status Finish();
  // Changes the decision thresholds (not the bins) of a learned model.
  void SetDecision(double pixel_likelihood_ratio, double min_bhattacharyya);

  bool Learned() const { return !skin_.empty(); }
  const SkinModelOptions& options() const { return options_; }
  int64_t skin_samples() const { return skin_samples_; }
  int64_t non_skin_samples() const { return non_skin_samples_; }

  // Normalised (sum 1) histogram of the pixels of `rgb` where `mask` is non-zero (all if empty),
  // as a flat CV_32F row of bins^3.
  cv::Mat Histogram(const cv::Mat& rgb, const cv::Mat& mask = cv::Mat()) const;
  // Bhattacharyya coefficient sum_i sqrt(p_i q_i) of two normalised histograms, in [0, 1].
  static double Bhattacharyya(const cv::Mat& p, const cv::Mat& q);
  double BhattacharyyaWithSkin(const cv::Mat& histogram) const {
    return Bhattacharyya(histogram, skin_);
  }
  double BhattacharyyaWithNonSkin(const cv::Mat& histogram) const {
    return Bhattacharyya(histogram, non_skin_);
  }

  // CV_8UC1 mask (255 = skin candidate) of `rgb` (CV_8UC3), after the closing.
  cv::Mat CandidateMask(const cv::Mat& rgb) const;
  // Connected regions of the candidate mask with their scores; `skin_mask`, if given, receives
  // the pixels of the regions decided to be skin.
  std::vector<SkinRegion> Regions(const cv::Mat& rgb, cv::Mat* skin_mask = nullptr) const;

  // Stores and reads the model (OpenCV FileStorage, YAML or .yml.gz); Load names the problem.
  Status Save(const std::string& path) const;
  static Result<SkinModel> Load(const std::string& path);

 private:
  int Bin(const uint8_t* rgb) const;
  void BuildLookup();

  SkinModelOptions options_;
  cv::Mat skin_counts_, non_skin_counts_;  // CV_64F while accumulating
  cv::Mat skin_, non_skin_;                // CV_32F normalised
  std::vector<uint8_t> is_candidate_;      // per bin: skin likelihood wins
  int64_t skin_samples_ = 0, non_skin_samples_ = 0;
  int shift_ = 4;
};

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_SKIN_MODEL_H_
