// Training and evaluation of the victim detector on rendered scenes (scenes.h): the skin model
// from per-pixel labels, the two HOG + SVM detectors from truth boxes with one round of hard
// negatives, and the evaluation that prints precision, recall and localisation error.
#ifndef SAVIOUR_VICTIM_DETECTION_TOOLS_TRAINING_H_
#define SAVIOUR_VICTIM_DETECTION_TOOLS_TRAINING_H_

#include <string>
#include <vector>

#include "saviour/victim_detection/localisation.h"
#include "saviour/victim_detection/victim_detector.h"
#include "scenes.h"

namespace saviour::victims {

struct TrainOptions {
  int negatives_per_scene = 12;
  int hard_negative_cap = 12000;  // per round
  int hard_negative_rounds = 8;
  double svm_c = 0.1;
  uint64_t seed = 1;
};

// A scene's laser ranges as the localisation reads them.
ScanView ToScanView(const std::vector<float>& ranges, const simulator::LaserOptions& laser);

// Learns the models and writes them to `out_dir` (ModelFiles names); prints progress.
Status TrainModels(const std::vector<Scene>& scenes, const TrainOptions& options,
                   const std::string& out_dir);

struct EvalRow {
  std::string name;
  int detectable = 0, found = 0;  // victims in view within range, and those found
  int detections = 0, true_positives = 0;
  int found_by_posture[3] = {0, 0, 0}, detectable_by_posture[3] = {0, 0, 0};
  int empty_scenes = 0, empty_with_detection = 0;
  int building_views = 0, building_views_with_detection = 0;
  std::vector<double> errors_m;           // of true positives
  std::vector<double> range_errors_m[3];  // signed: estimated minus true range, by posture
  std::vector<double> frame_ms;
  double skin_ms = 0, upright_ms = 0, lying_ms = 0, faces_ms = 0, bodies_ms = 0;  // sums
  int false_by_anchor[7] = {0, 0, 0, 0, 0, 0, 0};  // false positives by their strongest part
};

// Runs `detector` over `scenes` once and scores its part candidates combined with each of
// `thresholds` as the trained detectors' margin threshold (one row each, named name@t); a
// detection within `match_m` of the victim is a true positive.
std::vector<EvalRow> Evaluate(const std::string& name, VictimDetector* detector,
                              const std::vector<Scene>& scenes,
                              const simulator::CameraOptions& camera,
                              const simulator::LaserOptions& laser, double match_m,
                              const std::vector<double>& thresholds);

void PrintEvalTable(const std::vector<EvalRow>& rows);

}  // namespace saviour::victims

#endif  // SAVIOUR_VICTIM_DETECTION_TOOLS_TRAINING_H_
