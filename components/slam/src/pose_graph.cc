#include "saviour/slam/pose_graph.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

namespace saviour::slam {

PoseGraphOptions CreatePoseGraphOptions() { return PoseGraphOptions(); }

int PoseGraph::AddNode(const Pose2& p) {
  nodes_.push_back(p);
  return static_cast<int>(nodes_.size()) - 1;
}

void PoseGraph::AddEdge(const PoseGraphEdge& e) { edges_.push_back(e); }

Eigen::Vector3d PoseGraph::Residual(const PoseGraphEdge& e) const {
  // e = z^-1 * (xi^-1 * xj), expressed as (R_z^T (R_i^T (tj - ti) - t_z), thj - thi - thz).
  const Pose2& a = nodes_[e.from];
  const Pose2& b = nodes_[e.to];
  const Eigen::Vector2d d = a.rotation().transpose() * (b.translation() - a.translation());
  const Eigen::Vector2d r = e.from_T_to.rotation().transpose() * (d - e.from_T_to.translation());
  return {r.x(), r.y(), NormalizeAngle(b.theta - a.theta - e.from_T_to.theta)};
}

double PoseGraph::Optimize(int first_free) {
  const int total = static_cast<int>(nodes_.size());
  double chi2 = 0.0;
  first_free = std::max(0, first_free);
  if (total - first_free < 1 || total < 2) return chi2;
  const int n = total - first_free;  // variables: nodes first_free .. total-1
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  for (int iter = 0; iter < options_.max_iterations; ++iter) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(edges_.size() * 36 + 3);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(3 * n);
    chi2 = 0.0;
    for (const PoseGraphEdge& e : edges_) {
      const bool free_i = e.from >= first_free, free_j = e.to >= first_free;
      if (!free_i && !free_j) continue;
      const Pose2& xi = nodes_[e.from];
      const Pose2& xj = nodes_[e.to];
      const Eigen::Vector3d r = Residual(e);
      const Eigen::Matrix2d rzt = e.from_T_to.rotation().transpose();
      const Eigen::Matrix2d rit = xi.rotation().transpose();
      const Eigen::Vector2d dt = xj.translation() - xi.translation();
      Eigen::Matrix2d drit;  // d(R_i^T)/d(theta_i)
      const double c = std::cos(xi.theta), s = std::sin(xi.theta);
      drit << -s, c, -c, -s;
      Eigen::Matrix3d ji = Eigen::Matrix3d::Zero(), jj = Eigen::Matrix3d::Zero();
      ji.block<2, 2>(0, 0) = -rzt * rit;
      ji.block<2, 1>(0, 2) = rzt * drit * dt;
      ji(2, 2) = -1.0;
      jj.block<2, 2>(0, 0) = rzt * rit;
      jj(2, 2) = 1.0;
      const double e2 = r.dot(e.information * r);
      double w = 1.0;
      if (options_.huber_sigma > 0.0) {
        const double en = std::sqrt(e2);
        if (en > options_.huber_sigma) w = options_.huber_sigma / en;
      }
      chi2 += e2;
      const Eigen::Matrix3d om = w * e.information;
      const Eigen::Matrix3d hii = ji.transpose() * om * ji, hij = ji.transpose() * om * jj,
                            hjj = jj.transpose() * om * jj;
      const Eigen::Vector3d bi = ji.transpose() * om * r, bj = jj.transpose() * om * r;
      const int oi = 3 * (e.from - first_free), oj = 3 * (e.to - first_free);
      for (int r0 = 0; r0 < 3; ++r0) {
        for (int c0 = 0; c0 < 3; ++c0) {
          if (free_i) trip.emplace_back(oi + r0, oi + c0, hii(r0, c0));
          if (free_j) trip.emplace_back(oj + r0, oj + c0, hjj(r0, c0));
          if (free_i && free_j) {
            trip.emplace_back(oi + r0, oj + c0, hij(r0, c0));
            trip.emplace_back(oj + c0, oi + r0, hij(r0, c0));
          }
        }
      }
      if (free_i) b.segment<3>(oi) += bi;
      if (free_j) b.segment<3>(oj) += bj;
    }
    // Gauge: pin node 0 with a strong prior (fixed nodes anchor the graph otherwise).
    if (first_free == 0) {
      for (int k = 0; k < 3; ++k) trip.emplace_back(k, k, 1e9);
    }
    Eigen::SparseMatrix<double> h(3 * n, 3 * n);
    h.setFromTriplets(trip.begin(), trip.end());
    // The sparsity pattern is the same every iteration: analyse once, factorise each time.
    if (iter == 0) solver.analyzePattern(h);
    solver.factorize(h);
    if (solver.info() != Eigen::Success) break;
    const Eigen::VectorXd dx = solver.solve(-b);
    if (solver.info() != Eigen::Success) break;
    for (int i = 0; i < n; ++i) {
      Pose2& p = nodes_[first_free + i];
      p.x += dx[3 * i];
      p.y += dx[3 * i + 1];
      p.theta = NormalizeAngle(p.theta + dx[3 * i + 2]);
    }
    if (dx.lpNorm<Eigen::Infinity>() < options_.convergence_step) break;
  }
  return chi2;
}

}  // namespace saviour::slam
