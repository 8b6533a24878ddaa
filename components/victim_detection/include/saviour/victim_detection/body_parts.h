// Body parts and their combination (paper section 4): rectangular part candidates from OpenCV's
// stock cascades (frontal and profile face, upper, full and lower body) and from our trained HOG
// detectors, assembled into victim hypotheses — one plausible body configuration per victim with
// a confidence. Skin regions only support a hypothesis; they never make one alone.
// StockCascades::Detect is not thread-safe (OpenCV cascades keep scratch state); the combination
// functions are pure.
#ifndef SAVIOUR_VICTIM_DETECTION_BODY_PARTS_H_
#define SAVIOUR_VICTIM_DETECTION_BODY_PARTS_H_

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/victim_detection/skin_model.h"

namespace saviour::victims {

enum class PartKind : uint8_t {
  kFrontalFace,     // stock Haar cascade
  kProfileFace,     // stock LBP cascade (both directions)
  kUpperBody,       // stock Haar cascade: head and shoulders
  kFullBody,        // stock Haar cascade
  kLowerBody,       // stock Haar cascade: legs
  kUprightTrained,  // our HOG + SVM: head and shoulders of a sitting or standing victim
  kLyingTrained,    // our HOG + SVM: the head half of a victim lying on its side
};
const char* PartName(PartKind kind);

// Bits of saviour_msgs VictimReport_Constants EVIDENCE_* (same values).
enum Evidence : uint32_t {
  kEvidenceSkin = 1,
  kEvidenceFace = 2,
  kEvidenceUpperBody = 4,
  kEvidenceFullBody = 8,
  kEvidenceArm = 16,
  kEvidenceLeg = 32,
};

struct PartCandidate {
  PartKind kind;
  cv::Rect box;
  double score = 0;  // detector's own: cascade neighbour count, or SVM margin
};

enum class BodyPose : uint8_t { kUpright, kLying };

// One victim hypothesis in one image.
struct VictimHypothesis {
  BodyPose pose = BodyPose::kUpright;
  // Upright: the head-and-shoulders box (the figure's full width). Lying: the head half of the
  // figure, its bottom on the floor.
  cv::Rect2d anchor_box;
  double confidence = 0;  // [0, 1]
  uint32_t evidence = 0;  // Evidence bits
  std::vector<PartCandidate> parts;
  int skin_regions = 0;
  std::string Summary() const;  // "upright 0.93: upright_hog 1.20, face 12, skin 1"
};

struct CombinerOptions {
  double min_confidence = 0.5;
  // Probability that a part candidate is a real victim, per part kind at a typical score; the
  // trained detectors' margin moves theirs (logistic).
  double face_reliability = 0.55;
  double profile_reliability = 0.35;
  double upper_body_reliability = 0.3;
  double full_body_reliability = 0.3;
  double lower_body_reliability = 0.15;
  double skin_reliability = 0.35;
  double trained_margin_scale = 3.0;  // p = 1 / (1 + exp(-scale * (margin + offset)))
  double trained_margin_offset = 0.5;
};

// Maps a part to the anchor box it implies (the geometry of a person: a face is about a third
// of the head-and-shoulders width, near its top; an upper-body box is about that box; ...).
cv::Rect2d AnchorFromPart(const PartCandidate& part, BodyPose* pose);

// Probability that `part` alone means a victim.
double PartProbability(const PartCandidate& part, const CombinerOptions& options);

// Groups parts whose anchors agree (same pose, overlapping), adds the support of skin regions
// inside the head area, and returns hypotheses with confidence >= min_confidence, strongest
// first, at most one per image area.
std::vector<VictimHypothesis> CombineParts(const std::vector<PartCandidate>& parts,
                                           const std::vector<SkinRegion>& skin,
                                           const CombinerOptions& options);

// OpenCV's stock cascades from Debian's opencv-data.
class StockCascades {
 public:
  // Loads the cascades from `haar_dir` and `lbp_dir`; an error names the missing file.
  Status Load(const std::string& haar_dir, const std::string& lbp_dir);
  // Faces (frontal, profile) in `gray`, inside each `roi` (whole image if none).
  std::vector<PartCandidate> Faces(const cv::Mat& gray, const std::vector<cv::Rect>& rois);
  // Upper, full and lower bodies in the whole image.
  std::vector<PartCandidate> Bodies(const cv::Mat& gray);

 private:
  cv::CascadeClassifier frontal_, profile_, upper_, full_, lower_;
};

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_BODY_PARTS_H_
