#include "saviour/victim_detection/body_parts.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

namespace saviour::victims {

namespace {

// Head-and-shoulders box height over width, from the victim figures (0.6 x 0.47 m sitting,
// 0.55 x 0.5 m standing).
constexpr double kAnchorAspect = 0.82;

double Iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0;
}

double Logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

uint32_t EvidenceOf(PartKind kind) {
  switch (kind) {
    case PartKind::kFrontalFace:
    case PartKind::kProfileFace:
      return kEvidenceFace;
    case PartKind::kUpperBody:
    case PartKind::kUprightTrained:
      return kEvidenceUpperBody;
    case PartKind::kFullBody:
    case PartKind::kLyingTrained:
      return kEvidenceFullBody;
    case PartKind::kLowerBody:
      return kEvidenceLeg;
  }
  return 0;
}

}  // namespace

const char* PartName(PartKind kind) {
  switch (kind) {
    case PartKind::kFrontalFace:
      return "face";
    case PartKind::kProfileFace:
      return "profile_face";
    case PartKind::kUpperBody:
      return "upper_body";
    case PartKind::kFullBody:
      return "full_body";
    case PartKind::kLowerBody:
      return "lower_body";
    case PartKind::kUprightTrained:
      return "upright_hog";
    case PartKind::kLyingTrained:
      return "lying_hog";
  }
  return "?";
}

std::string VictimHypothesis::Summary() const {
  std::string s =
      fmt::format("{} {:.2f}:", pose == BodyPose::kLying ? "lying" : "upright", confidence);
  for (size_t i = 0; i < parts.size(); ++i) {
    s += fmt::format("{} {} {:.2f}", i ? "," : "", PartName(parts[i].kind), parts[i].score);
  }
  if (skin_regions > 0) s += fmt::format(", skin {}", skin_regions);
  return s;
}

cv::Rect2d AnchorFromPart(const PartCandidate& part, BodyPose* pose) {
  const cv::Rect2d b(part.box);
  *pose = BodyPose::kUpright;
  switch (part.kind) {
    case PartKind::kFrontalFace:
    case PartKind::kProfileFace: {
      // A face box is about 0.3 of the head-and-shoulders width (measured on rendered
      // victims); its centre a little right of the figure's middle in our victims' photo, at
      // 0.36 of the box height from its top.
      const double w = b.width / 0.3, h = w * kAnchorAspect;
      const double cx = b.x + b.width / 2 - 0.07 * w, cy = b.y + b.height / 2;
      return {cx - w / 2, cy - 0.36 * h, w, h};
    }
    case PartKind::kUpperBody:
    case PartKind::kUprightTrained:
      return b;
    case PartKind::kFullBody:
      return {b.x, b.y, b.width, b.width * kAnchorAspect};
    case PartKind::kLowerBody:
      return {b.x, b.y - 1.2 * b.width * kAnchorAspect, b.width, b.width * kAnchorAspect};
    case PartKind::kLyingTrained:
      *pose = BodyPose::kLying;
      return b;
  }
  return b;
}

double PartProbability(const PartCandidate& part, const CombinerOptions& o) {
  switch (part.kind) {
    case PartKind::kFrontalFace:
      return o.face_reliability;
    case PartKind::kProfileFace:
      return o.profile_reliability;
    case PartKind::kUpperBody:
      return o.upper_body_reliability;
    case PartKind::kFullBody:
      return o.full_body_reliability;
    case PartKind::kLowerBody:
      return o.lower_body_reliability;
    case PartKind::kUprightTrained:
    case PartKind::kLyingTrained:
      return Logistic(o.trained_margin_scale * (part.score + o.trained_margin_offset));
  }
  return 0;
}

std::vector<VictimHypothesis> CombineParts(const std::vector<PartCandidate>& parts,
                                           const std::vector<SkinRegion>& skin,
                                           const CombinerOptions& options) {
  // Strongest parts first, so each hypothesis is anchored on its best part.
  std::vector<std::pair<double, const PartCandidate*>> order;
  for (const auto& p : parts) {
    if (p.box.area() > 0) order.push_back({PartProbability(p, options), &p});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  struct Group {
    VictimHypothesis hypothesis;
    double miss = 1;  // product of (1 - p) over the supporting evidence
  };
  std::vector<Group> groups;
  for (const auto& [probability, part] : order) {
    BodyPose pose;
    const cv::Rect2d anchor = AnchorFromPart(*part, &pose);
    Group* home = nullptr;
    for (auto& g : groups) {
      const auto& a = g.hypothesis.anchor_box;
      const double dx = (a.x + a.width / 2) - (anchor.x + anchor.width / 2);
      const double dy = (a.y + a.height / 2) - (anchor.y + anchor.height / 2);
      const bool near = std::hypot(dx, dy) < 0.5 * std::max(a.width, anchor.width);
      if (g.hypothesis.pose == pose && (Iou(a, anchor) > 0.3 || near)) {
        home = &g;
        break;
      }
    }
    if (!home) {
      groups.push_back({});
      home = &groups.back();
      home->hypothesis.pose = pose;
      home->hypothesis.anchor_box = anchor;
    }
    auto& h = home->hypothesis;
    const bool kind_seen = std::any_of(h.parts.begin(), h.parts.end(), [&](const PartCandidate& q) {
      return q.kind == part->kind;
    });
    if (kind_seen) continue;  // one vote per part kind
    h.parts.push_back(*part);
    h.evidence |= EvidenceOf(part->kind);
    home->miss *= 1 - probability;
  }
  std::vector<VictimHypothesis> out;
  for (auto& g : groups) {
    auto& h = g.hypothesis;
    // Skin inside the head area: the upper 60 % of an upright anchor, any of a lying one.
    const cv::Rect2d head = h.pose == BodyPose::kUpright
                                ? cv::Rect2d(h.anchor_box.x, h.anchor_box.y, h.anchor_box.width,
                                             0.6 * h.anchor_box.height)
                                : h.anchor_box;
    for (const auto& region : skin) {
      const cv::Point2d c(region.box.x + region.box.width / 2.0,
                          region.box.y + region.box.height / 2.0);
      if (region.is_skin && head.contains(c)) ++h.skin_regions;
    }
    if (h.skin_regions > 0) {
      h.evidence |= kEvidenceSkin;
      g.miss *= 1 - options.skin_reliability;
    }
    std::set<PartKind> kinds;
    for (const auto& p : h.parts) kinds.insert(p.kind);
    if (kinds.size() >= 2) h.evidence |= kEvidenceFullBody;  // a configuration of parts
    h.confidence = 1 - g.miss;
    if (h.confidence >= options.min_confidence) out.push_back(h);
  }
  std::sort(out.begin(), out.end(), [](const VictimHypothesis& a, const VictimHypothesis& b) {
    return a.confidence > b.confidence;
  });
  // At most one hypothesis per image area: a weaker one overlapping a stronger one goes, and
  // so does one on the body below an upright victim's head and shoulders (the same person).
  std::vector<VictimHypothesis> kept;
  for (auto& h : out) {
    bool overlaps = false;
    for (const auto& k : kept) {
      const double inter = (h.anchor_box & k.anchor_box).area();
      if (inter > 0.5 * std::min(h.anchor_box.area(), k.anchor_box.area())) overlaps = true;
      if (k.pose == BodyPose::kUpright) {
        const cv::Rect2d body(k.anchor_box.x, k.anchor_box.y, k.anchor_box.width,
                              4 * k.anchor_box.height);
        if ((h.anchor_box & body).area() > 0.3 * h.anchor_box.area()) overlaps = true;
      }
    }
    if (!overlaps) kept.push_back(std::move(h));
  }
  return kept;
}

Status StockCascades::Load(const std::string& haar_dir, const std::string& lbp_dir) {
  const std::pair<cv::CascadeClassifier*, std::string> files[] = {
      {&frontal_, haar_dir + "/haarcascade_frontalface_default.xml"},
      {&profile_, lbp_dir + "/lbpcascade_profileface.xml"},
      {&upper_, haar_dir + "/haarcascade_upperbody.xml"},
      {&full_, haar_dir + "/haarcascade_fullbody.xml"},
      {&lower_, haar_dir + "/haarcascade_lowerbody.xml"},
  };
  for (const auto& [cascade, path] : files) {
    try {
      if (!cascade->load(path)) {
        return Status::Error("cascade: cannot load " + path + " (install opencv-data)");
      }
    } catch (const cv::Exception& e) {
      return Status::Error("cascade: cannot load " + path + ": " + e.what());
    }
  }
  return Status();
}

std::vector<PartCandidate> StockCascades::Faces(const cv::Mat& gray,
                                                const std::vector<cv::Rect>& rois) {
  std::vector<PartCandidate> out;
  if (gray.empty() || frontal_.empty()) return out;
  std::vector<cv::Rect> areas = rois;
  if (areas.empty()) areas.push_back({0, 0, gray.cols, gray.rows});
  std::vector<cv::Rect> found;
  std::vector<int> neighbours;
  for (cv::Rect roi : areas) {
    roi &= cv::Rect(0, 0, gray.cols, gray.rows);
    if (roi.width < 24 || roi.height < 24) continue;
    const cv::Mat view = gray(roi);
    frontal_.detectMultiScale(view, found, neighbours, 1.1, 3, 0, cv::Size(24, 24));
    for (size_t i = 0; i < found.size(); ++i) {
      out.push_back({PartKind::kFrontalFace, found[i] + roi.tl(), double(neighbours[i])});
    }
    profile_.detectMultiScale(view, found, neighbours, 1.1, 3, 0, cv::Size(24, 24));
    for (size_t i = 0; i < found.size(); ++i) {
      out.push_back({PartKind::kProfileFace, found[i] + roi.tl(), double(neighbours[i])});
    }
    cv::Mat flipped;
    cv::flip(view, flipped, 1);  // the LBP profile cascade looks one way only
    profile_.detectMultiScale(flipped, found, neighbours, 1.1, 3, 0, cv::Size(24, 24));
    for (size_t i = 0; i < found.size(); ++i) {
      cv::Rect r = found[i];
      r.x = view.cols - r.x - r.width;
      out.push_back({PartKind::kProfileFace, r + roi.tl(), double(neighbours[i])});
    }
  }
  return out;
}

std::vector<PartCandidate> StockCascades::Bodies(const cv::Mat& gray) {
  std::vector<PartCandidate> out;
  if (gray.empty() || upper_.empty()) return out;
  std::vector<cv::Rect> found;
  std::vector<int> neighbours;
  const std::pair<cv::CascadeClassifier*, PartKind> cascades[] = {
      {&upper_, PartKind::kUpperBody},
      {&full_, PartKind::kFullBody},
      {&lower_, PartKind::kLowerBody},
  };
  for (const auto& [cascade, kind] : cascades) {
    cascade->detectMultiScale(gray, found, neighbours, 1.1, 3, 0, cv::Size());
    for (size_t i = 0; i < found.size(); ++i)
      out.push_back({kind, found[i], double(neighbours[i])});
  }
  return out;
}

}  // namespace saviour::victims
