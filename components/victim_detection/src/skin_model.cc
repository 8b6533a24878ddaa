#include "saviour/victim_detection/skin_model.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace saviour::victims {

namespace {

bool PowerOfTwo(int n) { return n >= 2 && n <= 64 && (n & (n - 1)) == 0; }

}  // namespace

SkinModel::SkinModel(const SkinModelOptions& options) : options_(options) {
  if (!PowerOfTwo(options_.bins_per_channel)) {
    options_.bins_per_channel = 16;
  }
  shift_ = 0;
  while ((256 >> shift_) > options_.bins_per_channel) ++shift_;
  const int bins =
      options_.bins_per_channel * options_.bins_per_channel * options_.bins_per_channel;
  skin_counts_ = cv::Mat::zeros(1, bins, CV_64F);
  non_skin_counts_ = cv::Mat::zeros(1, bins, CV_64F);
}

int SkinModel::Bin(const uint8_t* p) const {
  const int n = options_.bins_per_channel;
  return ((p[0] >> shift_) * n + (p[1] >> shift_)) * n + (p[2] >> shift_);
}

Status SkinModel::Accumulate(const cv::Mat& rgb, const cv::Mat& labels) {
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    return Status::Error("skin model: samples must be 8-bit 3-channel images");
  }
  if (labels.size() != rgb.size() || labels.type() != CV_8UC1) {
    return Status::Error("skin model: labels must be 8-bit 1-channel, the image's size");
  }
  if (skin_counts_.empty()) {
    return Status::Error("skin model: a loaded model cannot learn more samples");
  }
  double* skin = skin_counts_.ptr<double>();
  double* non_skin = non_skin_counts_.ptr<double>();
  for (int y = 0; y < rgb.rows; ++y) {
    const uint8_t* p = rgb.ptr<uint8_t>(y);
    const uint8_t* l = labels.ptr<uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x, p += 3) {
      if (l[x] == 255) {
        skin[Bin(p)] += 1;
        ++skin_samples_;
      } else if (l[x] == 0) {
        non_skin[Bin(p)] += 1;
        ++non_skin_samples_;
      }
    }
  }
  return Status();
}

Status SkinModel::Finish() {
  if (skin_samples_ == 0 || non_skin_samples_ == 0) {
    return Status::Error("skin model: need both skin and non-skin samples (have " +
                         std::to_string(skin_samples_) + " and " +
                         std::to_string(non_skin_samples_) + ")");
  }
  skin_counts_.convertTo(skin_, CV_32F, 1.0 / static_cast<double>(skin_samples_));
  non_skin_counts_.convertTo(non_skin_, CV_32F, 1.0 / static_cast<double>(non_skin_samples_));
  BuildLookup();
  return Status();
}

void SkinModel::SetDecision(double pixel_likelihood_ratio, double min_bhattacharyya) {
  options_.pixel_likelihood_ratio = pixel_likelihood_ratio;
  options_.min_bhattacharyya = min_bhattacharyya;
  if (Learned()) BuildLookup();
}

void SkinModel::BuildLookup() {
  is_candidate_.assign(skin_.cols, 0);
  const float* s = skin_.ptr<float>();
  const float* n = non_skin_.ptr<float>();
  for (int i = 0; i < skin_.cols; ++i) {
    // A colour never seen as skin is never a candidate, however rare it is as background.
    is_candidate_[i] = s[i] > 0 && s[i] > options_.pixel_likelihood_ratio * n[i];
  }
}

cv::Mat SkinModel::Histogram(const cv::Mat& rgb, const cv::Mat& mask) const {
  const int n = options_.bins_per_channel;
  cv::Mat histogram = cv::Mat::zeros(1, n * n * n, CV_32F);
  if (rgb.empty() || rgb.type() != CV_8UC3 || (!mask.empty() && mask.size() != rgb.size())) {
    return histogram;
  }
  float* h = histogram.ptr<float>();
  double total = 0;
  for (int y = 0; y < rgb.rows; ++y) {
    const uint8_t* p = rgb.ptr<uint8_t>(y);
    const uint8_t* m = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x, p += 3) {
      if (m && !m[x]) continue;
      h[Bin(p)] += 1;
      total += 1;
    }
  }
  if (total > 0) histogram *= 1.0 / total;
  return histogram;
}

double SkinModel::Bhattacharyya(const cv::Mat& p, const cv::Mat& q) {
  if (p.empty() || q.empty() || p.total() != q.total() || p.type() != CV_32F ||
      q.type() != CV_32F) {
    return 0;
  }
  const float* a = p.ptr<float>();
  const float* b = q.ptr<float>();
  double sum = 0;
  for (size_t i = 0; i < p.total(); ++i) {
    if (a[i] > 0 && b[i] > 0) sum += std::sqrt(static_cast<double>(a[i]) * b[i]);
  }
  return std::min(1.0, sum);
}

cv::Mat SkinModel::CandidateMask(const cv::Mat& rgb) const {
  cv::Mat mask;
  if (!Learned() || rgb.empty() || rgb.type() != CV_8UC3) return mask;
  mask.create(rgb.size(), CV_8UC1);
  for (int y = 0; y < rgb.rows; ++y) {
    const uint8_t* p = rgb.ptr<uint8_t>(y);
    uint8_t* m = mask.ptr<uint8_t>(y);
    for (int x = 0; x < rgb.cols; ++x, p += 3) m[x] = is_candidate_[Bin(p)] ? 255 : 0;
  }
  if (options_.morphology_px > 0) {
    const int k = 2 * options_.morphology_px + 1;
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  return mask;
}

std::vector<SkinRegion> SkinModel::Regions(const cv::Mat& rgb, cv::Mat* skin_mask) const {
  std::vector<SkinRegion> regions;
  cv::Mat mask = CandidateMask(rgb);
  if (skin_mask) *skin_mask = cv::Mat::zeros(rgb.size(), CV_8UC1);
  if (mask.empty()) return regions;
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  for (int i = 1; i < count; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < options_.min_region_pixels) continue;
    SkinRegion region;
    region.box = {stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                  stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)};
    region.pixels = area;
    const cv::Mat member = labels(region.box) == i;
    const cv::Mat histogram = Histogram(rgb(region.box), member);
    region.bc_skin = BhattacharyyaWithSkin(histogram);
    region.bc_non_skin = BhattacharyyaWithNonSkin(histogram);
    region.is_skin =
        region.bc_skin >= options_.min_bhattacharyya && region.bc_skin > region.bc_non_skin;
    if (region.is_skin && skin_mask) (*skin_mask)(region.box).setTo(255, member);
    regions.push_back(region);
  }
  return regions;
}

Status SkinModel::Save(const std::string& path) const {
  if (!Learned()) return Status::Error("skin model: nothing learned to save");
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    if (!fs.isOpened()) return Status::Error("skin model: cannot write " + path);
    fs << "kind"
       << "saviour_skin_model"
       << "bins_per_channel" << options_.bins_per_channel << "pixel_likelihood_ratio"
       << options_.pixel_likelihood_ratio << "min_bhattacharyya" << options_.min_bhattacharyya
       << "min_region_pixels" << options_.min_region_pixels << "morphology_px"
       << options_.morphology_px << "skin_samples" << static_cast<double>(skin_samples_)
       << "non_skin_samples" << static_cast<double>(non_skin_samples_) << "skin" << skin_
       << "non_skin" << non_skin_;
  } catch (const cv::Exception& e) {
    return Status::Error("skin model: cannot write " + path + ": " + e.what());
  }
  return Status();
}

Result<SkinModel> SkinModel::Load(const std::string& path) {
  try {
    cv::FileStorage fs(path, cv::FileStorage::READ);
    if (!fs.isOpened()) return Status::Error("skin model: cannot read " + path);
    if (static_cast<std::string>(fs["kind"]) != "saviour_skin_model") {
      return Status::Error("skin model: " + path + " is not a saviour_skin_model file");
    }
    SkinModelOptions options;
    options.bins_per_channel = static_cast<int>(fs["bins_per_channel"]);
    options.pixel_likelihood_ratio = static_cast<double>(fs["pixel_likelihood_ratio"]);
    options.min_bhattacharyya = static_cast<double>(fs["min_bhattacharyya"]);
    options.min_region_pixels = static_cast<int>(fs["min_region_pixels"]);
    options.morphology_px = static_cast<int>(fs["morphology_px"]);
    if (!PowerOfTwo(options.bins_per_channel)) {
      return Status::Error("skin model: " + path + ": bins_per_channel must be 2..64, power of 2");
    }
    SkinModel model(options);
    fs["skin"] >> model.skin_;
    fs["non_skin"] >> model.non_skin_;
    const int bins = options.bins_per_channel * options.bins_per_channel * options.bins_per_channel;
    if (model.skin_.type() != CV_32F || model.non_skin_.type() != CV_32F ||
        static_cast<int>(model.skin_.total()) != bins ||
        static_cast<int>(model.non_skin_.total()) != bins) {
      return Status::Error("skin model: " + path + ": histograms missing or of the wrong size");
    }
    for (const cv::Mat* h : {&model.skin_, &model.non_skin_}) {
      if (!cv::checkRange(*h, true, nullptr, 0.0, 1.0 + 1e-6)) {
        return Status::Error("skin model: " + path + ": histogram values outside [0, 1]");
      }
    }
    model.skin_ = model.skin_.reshape(1, 1);
    model.non_skin_ = model.non_skin_.reshape(1, 1);
    model.skin_samples_ = static_cast<int64_t>(static_cast<double>(fs["skin_samples"]));
    model.non_skin_samples_ = static_cast<int64_t>(static_cast<double>(fs["non_skin_samples"]));
    model.skin_counts_.release();  // learned once; no more samples
    model.non_skin_counts_.release();
    model.BuildLookup();
    return model;
  } catch (const cv::Exception& e) {
    return Status::Error("skin model: cannot parse " + path + ": " + e.what());
  }
}

}  // namespace saviour::victims
