// A 2D pose graph (nodes: keyframe poses, edges: measured relative poses with information
// matrices) optimised by Gauss-Newton with a sparse Cholesky solve; node 0 is held fixed.
// Not thread-safe.
#ifndef SAVIOUR_SLAM_POSE_GRAPH_H_
#define SAVIOUR_SLAM_POSE_GRAPH_H_

#include <Eigen/Core>
#include <vector>

#include "saviour/slam/types.h"

namespace saviour::slam {

struct PoseGraphOptions {
  int max_iterations = 3;
  double convergence_step = 1e-3;  // stop when the largest update is below this
  double huber_sigma = 3.0;        // robust kernel on the whitened residual norm (<= 0: off)
};

PoseGraphOptions CreatePoseGraphOptions();

struct PoseGraphEdge {
  int from = 0;
  int to = 0;
  Pose2 from_T_to;  // measured pose of `to` in the frame of `from`
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  bool loop = false;
};

class PoseGraph {
 public:
  explicit PoseGraph(const PoseGraphOptions& options) : options_(options) {}

  // Returns the id of the new node.
  int AddNode(const Pose2& world_from_node);
  void AddEdge(const PoseGraphEdge& edge);

  // Runs Gauss-Newton over nodes [first_free, n); earlier nodes are held fixed (node 0 always
  // is). Returns the final chi2 (sum of whitened squared residuals of the edges involved).
  double Optimize(int first_free = 0);

  const std::vector<Pose2>& nodes() const { return nodes_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  void SetNode(int id, const Pose2& pose) { nodes_[id] = pose; }

  // Residual of an edge at the current estimate: (dx, dy, dtheta) in the frame of `from`.
  Eigen::Vector3d Residual(const PoseGraphEdge& e) const;

 private:
  PoseGraphOptions options_;
  std::vector<Pose2> nodes_;
  std::vector<PoseGraphEdge> edges_;
};

}  // namespace saviour::slam

#endif  // SAVIOUR_SLAM_POSE_GRAPH_H_
