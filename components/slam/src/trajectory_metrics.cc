#include "saviour/slam/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace saviour::slam {

RelativeError RelativePoseError(const std::vector<Pose2>& ref, const std::vector<Pose2>& est,
                                int step) {
  RelativeError out;
  double st = 0.0, sr = 0.0;
  for (size_t i = 0; i + step < ref.size() && i + step < est.size(); ++i) {
    const Pose2 dg = ref[i].inverse() * ref[i + step];
    const Pose2 de = est[i].inverse() * est[i + step];
    const Pose2 e = dg.inverse() * de;
    st += std::hypot(e.x, e.y);
    sr += std::abs(RadToDeg(e.theta));
    ++out.relations;
  }
  if (out.relations > 0) {
    out.translation_mean_m = st / out.relations;
    out.rotation_mean_deg = sr / out.relations;
  }
  return out;
}

std::vector<Pose2> AlignTrajectory(const std::vector<Pose2>& ref, const std::vector<Pose2>& est) {
  const size_t n = std::min(ref.size(), est.size());
  if (n == 0) return est;
  Eigen::Vector2d gm = Eigen::Vector2d::Zero(), em = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    gm += ref[i].translation();
    em += est[i].translation();
  }
  gm /= n;
  em /= n;
  double sxx = 0.0, sxy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = est[i].translation() - em, b = ref[i].translation() - gm;
    sxx += a.dot(b);
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  const Pose2 turn(0, 0, std::atan2(sxy, sxx));
  const Eigen::Vector2d t = gm - turn * em;
  const Pose2 align(t.x(), t.y(), turn.theta);
  std::vector<Pose2> out;
  out.reserve(est.size());
  for (const Pose2& p : est) out.push_back(align * p);
  return out;
}

double AbsoluteTrajectoryError(const std::vector<Pose2>& ref, const std::vector<Pose2>& est) {
  const size_t n = std::min(ref.size(), est.size());
  if (n == 0) return 0.0;
  const std::vector<Pose2> aligned = AlignTrajectory(ref, est);
  double err = 0.0;
  for (size_t i = 0; i < n; ++i) {
    err += (aligned[i].translation() - ref[i].translation()).squaredNorm();
  }
  return std::sqrt(err / n);
}

std::vector<TimedPose> ParseTum(const std::string& text) {
  std::vector<TimedPose> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double v[8];
    int k = 0;
    while (k < 8 && ls >> v[k]) ++k;
    if (k < 8) continue;
    out.push_back({v[0], Pose2(v[1], v[2], 2.0 * std::atan2(v[6], v[7]))});
  }
  return out;
}

}  // namespace saviour::slam
