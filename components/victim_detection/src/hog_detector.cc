#include "saviour/victim_detection/hog_detector.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

namespace saviour::victims {

namespace {

bool ValidWindow(cv::Size w) {
  return w.width >= 16 && w.height >= 16 && w.width <= 256 && w.height <= 256 &&
         (w.width - 16) % 8 == 0 && (w.height - 16) % 8 == 0;
}

}  // namespace

std::vector<HogDetection> SuppressOverlaps(std::vector<HogDetection> detections,
                                           double max_overlap) {
  std::sort(detections.begin(), detections.end(),
            [](const HogDetection& a, const HogDetection& b) { return a.score > b.score; });
  std::vector<HogDetection> kept;
  for (const auto& d : detections) {
    bool overlaps = false;
    for (const auto& k : kept) {
      const double inter = (d.box & k.box).area();
      const double smaller = std::min(d.box.area(), k.box.area());
      if (smaller > 0 && inter / smaller > max_overlap) {
        overlaps = true;
        break;
      }
    }
    if (!overlaps) kept.push_back(d);
  }
  return kept;
}

cv::HOGDescriptor HogDetector::Descriptor() const {
  return cv::HOGDescriptor(window_, cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
}

void HogDetector::Arm() {
  hog_ = Descriptor();
  hog_.setSVMDetector(weights_);
}

Result<HogDetector> HogDetector::Train(const std::vector<cv::Mat>& positives,
                                       const std::vector<cv::Mat>& negatives,
                                       const HogTrainOptions& options) {
  if (!ValidWindow(options.window)) {
    return Status::Error("hog: window must be 16..256 px with (size - 16) a multiple of 8");
  }
  HogDetector detector;
  detector.window_ = options.window;
  detector.svm_c_ = options.svm_c;
  if (Status s = detector.Fit(positives, negatives); !s.ok()) return s;
  return detector;
}

Status HogDetector::Retrain(const std::vector<cv::Mat>& positives,
                            const std::vector<cv::Mat>& negatives) {
  return Fit(positives, negatives);
}

Status HogDetector::Fit(const std::vector<cv::Mat>& positives,
                        const std::vector<cv::Mat>& negatives) {
  if (positives.empty() || negatives.empty()) {
    return Status::Error("hog: need positive and negative samples (have " +
                         std::to_string(positives.size()) + " and " +
                         std::to_string(negatives.size()) + ")");
  }
  const cv::HOGDescriptor hog = Descriptor();
  const int features = static_cast<int>(hog.getDescriptorSize());
  cv::Mat samples(static_cast<int>(positives.size() + negatives.size()), features, CV_32F);
  cv::Mat responses(samples.rows, 1, CV_32S);
  int row = 0;
  std::vector<float> descriptor;
  cv::Mat resized;
  for (const auto* set : {&positives, &negatives}) {
    for (const cv::Mat& crop : *set) {
      if (crop.empty() || crop.type() != CV_8UC1) {
        return Status::Error("hog: training crops must be non-empty 8-bit grey images");
      }
      cv::resize(crop, resized, window_, 0, 0, cv::INTER_AREA);
      hog.compute(resized, descriptor);
      std::copy(descriptor.begin(), descriptor.end(), samples.ptr<float>(row));
      responses.at<int>(row) = set == &positives ? 1 : -1;
      ++row;
    }
  }
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::LINEAR);
  svm->setC(svm_c_);
  svm->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 20000, 1e-6));
  // Balance the classes: negatives outnumber positives by far.
  cv::Mat weights =
      (cv::Mat_<float>(2, 1) << 1.0f, static_cast<float>(negatives.size()) / positives.size());
  svm->setClassWeights(weights);
  if (!svm->train(samples, cv::ml::ROW_SAMPLE, responses)) {
    return Status::Error("hog: SVM training failed");
  }
  // Collapse the support vectors into one weight vector (linear kernel), as HOGDescriptor wants.
  const cv::Mat sv = svm->getSupportVectors();
  cv::Mat alpha, sv_index;
  const double rho = svm->getDecisionFunction(0, alpha, sv_index);
  cv::Mat w = cv::Mat::zeros(1, features, CV_64F);
  for (int i = 0; i < sv.rows; ++i) {
    const double a = alpha.type() == CV_64F ? alpha.at<double>(i) : alpha.at<float>(i);
    cv::Mat row64;
    sv.row(i).convertTo(row64, CV_64F);
    w += a * row64;
  }
  // OpenCV's decision is sum(a_i sv_i . x) - rho with class order of responses sorted (-1, 1):
  // a positive sum votes for the first class (-1). Flip so that > 0 means "victim".
  std::vector<float> flat(features + 1);
  for (int j = 0; j < features; ++j) flat[j] = static_cast<float>(-w.at<double>(j));
  flat[features] = static_cast<float>(rho);
  weights_ = std::move(flat);
  // Check the sign against the training set and flip if OpenCV ordered the classes otherwise.
  double positive_mean = 0;
  int counted = 0;
  for (int i = 0; i < static_cast<int>(positives.size()) && counted < 50; ++i, ++counted) {
    const float* x = samples.ptr<float>(i);
    double s = weights_[features];
    for (int j = 0; j < features; ++j) s += weights_[j] * x[j];
    positive_mean += s;
  }
  if (positive_mean < 0) {
    for (float& v : weights_) v = -v;
  }
  Arm();
  return Status();
}

double HogDetector::Score(const cv::Mat& gray_crop) const {
  if (!Trained() || gray_crop.empty() || gray_crop.type() != CV_8UC1) return -1e9;
  cv::Mat resized;
  cv::resize(gray_crop, resized, window_, 0, 0, cv::INTER_AREA);
  std::vector<float> descriptor;
  hog_.compute(resized, descriptor);
  double s = weights_.back();
  for (size_t j = 0; j < descriptor.size(); ++j) s += weights_[j] * descriptor[j];
  return s;
}

std::vector<HogDetection> HogDetector::Detect(const cv::Mat& gray, double threshold, cv::Rect roi,
                                              double scale, int stride_px) const {
  std::vector<HogDetection> out;
  if (!Trained() || gray.empty() || gray.type() != CV_8UC1) return out;
  if (roi.area() == 0) roi = cv::Rect(0, 0, gray.cols, gray.rows);
  roi &= cv::Rect(0, 0, gray.cols, gray.rows);
  if (roi.width < window_.width || roi.height < window_.height) return out;
  std::vector<cv::Rect> boxes;
  std::vector<double> weights;
  hog_.detectMultiScale(gray(roi), boxes, weights, threshold,
                        cv::Size(std::max(4, stride_px), std::max(4, stride_px)), cv::Size(0, 0),
                        scale, 0.0, false);
  std::vector<HogDetection> raw;
  for (size_t i = 0; i < boxes.size(); ++i) raw.push_back({boxes[i] + roi.tl(), weights[i]});
  // Box voting: each kept detection becomes the score-weighted mean of the raw windows that
  // overlap it, which undoes most of the pyramid's and the stride's quantisation of its size
  // and place (the size is what the victim's range comes from).
  for (HogDetection kept : SuppressOverlaps(raw, 0.4)) {
    double sum = 0, x = 0, y = 0, w = 0, h = 0;
    for (const auto& d : raw) {
      const double inter = (d.box & kept.box).area();
      const double iou = inter / (d.box.area() + kept.box.area() - inter);
      if (iou < 0.5) continue;
      const double weight = d.score - threshold + 0.1;
      sum += weight;
      x += weight * d.box.x;
      y += weight * d.box.y;
      w += weight * d.box.width;
      h += weight * d.box.height;
    }
    if (sum > 0) {
      const double cw = w / sum * size_correction_, ch = h / sum * size_correction_;
      const double cx = x / sum + w / sum / 2, cy = y / sum + h / sum / 2;
      kept.box = cv::Rect(static_cast<int>(std::lround(cx - cw / 2)),
                          static_cast<int>(std::lround(cy - ch / 2)),
                          static_cast<int>(std::lround(cw)), static_cast<int>(std::lround(ch)));
    }
    out.push_back(kept);
  }
  return out;
}

Status HogDetector::Save(const std::string& path) const {
  if (!Trained()) return Status::Error("hog: nothing trained to save");
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) return Status::Error("hog: cannot write " + path);
    fs << "kind"
       << "saviour_hog_detector"
       << "window" << window_ << "svm_c" << svm_c_ << "weights" << cv::Mat(weights_).reshape(1, 1);
  } catch (const cv::Exception& e) {
    return Status::Error("hog: cannot write " + path + ": " + e.what());
  }
  return Status();
}

Result<HogDetector> HogDetector::Load(const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) return Status::Error("hog: cannot read " + path);
    if (static_cast<std::string>(fs["kind"]) != "saviour_hog_detector") {
      return Status::Error("hog: " + path + " is not a saviour_hog_detector file");
    }
    HogDetector detector;
    fs["window"] >> detector.window_;
    detector.svm_c_ = static_cast<double>(fs["svm_c"]);
    if (!fs["size_correction"].empty()) {
      detector.size_correction_ = static_cast<double>(fs["size_correction"]);
    }
    if (!(detector.size_correction_ > 0.5 && detector.size_correction_ < 2.0)) {
      return Status::Error("hog: " + path + ": size_correction outside (0.5, 2)");
    }
    if (!ValidWindow(detector.window_)) {
      return Status::Error("hog: " + path + ": invalid window size");
    }
    cv::Mat w;
    fs["weights"] >> w;
    const size_t features = detector.Descriptor().getDescriptorSize();
    if (w.type() != CV_32F || w.total() != features + 1 || !cv::checkRange(w)) {
      return Status::Error("hog: " + path + ": weights missing, of the wrong size or not finite");
    }
    detector.weights_.assign(w.ptr<float>(), w.ptr<float>() + w.total());
    detector.Arm();
    return detector;
  } catch (const cv::Exception& e) {
    return Status::Error("hog: cannot parse " + path + ": " + e.what());
  }
}

}  // namespace saviour::victims
