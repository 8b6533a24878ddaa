// HogDetector: a body-part detector we train ourselves (HOG features, linear SVM from OpenCV's
// ml module) where OpenCV's stock cascades do not fit our victims: the head and shoulders of an
// upright victim, and a victim lying on its side. Training takes positive and negative crops;
// detection scans an image pyramid with OpenCV's HOGDescriptor. Immutable once trained or
// loaded; Detect is thread-safe.
#ifndef SAVIOUR_VICTIM_DETECTION_HOG_DETECTOR_H_
#define SAVIOUR_VICTIM_DETECTION_HOG_DETECTOR_H_

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "saviour/dds/status.h"

namespace saviour::victims {

struct HogTrainOptions {
  cv::Size window{40, 32};  // pixels; (window - 16) must be a multiple of 8
  double svm_c = 0.01;      // soft-margin constant of the linear SVM
};

struct HogDetection {
  cv::Rect box;
  double score = 0;  // SVM margin: > 0 on the positive side
};

class HogDetector {
 public:
  HogDetector() = default;

  // Trains on grey crops (any size; resized to the window). Fails without both classes or if
  // the window is not valid for 16x16 blocks on an 8x8 grid.
  static Result<HogDetector> Train(const std::vector<cv::Mat>& positives,
                                   const std::vector<cv::Mat>& negatives,
                                   const HogTrainOptions& options);
  // Trains again with `more_negatives` (e.g. false positives found by Detect) added.
  Status Retrain(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& negatives);

  bool Trained() const { return !weights_.empty(); }
  // Detected boxes are scaled about their centre by this factor: the median ratio of true to
  // detected box size on the training scenes, measured after training (1 = none).
  void SetSizeCorrection(double factor) { size_correction_ = factor; }
  double size_correction() const { return size_correction_; }
  cv::Size window() const { return window_; }

  // Detections in the grey image (CV_8UC1), inside `roi` if it is not empty, with score above
  // `threshold`, non-overlapping (greedy suppression). `scale` is the pyramid step,
  // `stride_px` the window step (a multiple of 4).
  std::vector<HogDetection> Detect(const cv::Mat& gray, double threshold, cv::Rect roi = {},
                                   double scale = 1.1, int stride_px = 4) const;
  // SVM margin of one crop (resized to the window).
  double Score(const cv::Mat& gray_crop) const;

  Status Save(const std::string& path) const;
  static Result<HogDetector> Load(const std::string& path);

 private:
  Status Fit(const std::vector<cv::Mat>& positives, const std::vector<cv::Mat>& negatives);
  cv::HOGDescriptor Descriptor() const;
  void Arm();

  cv::Size window_{40, 32};
  double svm_c_ = 0.01;
  double size_correction_ = 1.0;
  std::vector<float> weights_;  // HOG feature weights followed by the bias (setSVMDetector form)
  cv::HOGDescriptor hog_;
};

// Greedy non-maximum suppression: keeps the highest-scoring boxes, dropping any box whose
// intersection over the smaller box exceeds `max_overlap`.
std::vector<HogDetection> SuppressOverlaps(std::vector<HogDetection> detections,
                                           double max_overlap);

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_HOG_DETECTOR_H_
