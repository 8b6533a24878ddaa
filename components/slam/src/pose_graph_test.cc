#include "saviour/slam/pose_graph.h"

#include <gtest/gtest.h>

#include <random>

namespace saviour::slam {
namespace {

Eigen::Matrix3d Info(double sm, double sdeg) {
  Eigen::Matrix3d i = Eigen::Matrix3d::Zero();
  i(0, 0) = i(1, 1) = 1.0 / (sm * sm);
  i(2, 2) = 1.0 / (DegToRad(sdeg) * DegToRad(sdeg));
  return i;
}

TEST(PoseGraphTest, LoopClosureRemovesDrift) {
  // A 4 x 4 m square driven in 16 steps; odometry edges carry a 1 degree per step heading
  // bias, the loop edge says the last pose is the first one.
  PoseGraphOptions o = CreatePoseGraphOptions();
  o.huber_sigma = 0.0;
  PoseGraph graph(o);
  std::vector<Pose2> truth;
  Pose2 p;
  for (int i = 0; i < 16; ++i) {
    truth.push_back(p);
    const bool corner = i % 4 == 3;
    p = p * Pose2(1.0, 0.0, corner ? kPi / 2 : 0.0);
  }
  Pose2 drifted;
  for (int i = 0; i < 16; ++i) {
    graph.AddNode(drifted);
    if (i + 1 < 16) {
      const Pose2 rel = truth[i].inverse() * truth[i + 1];
      const Pose2 biased(rel.x, rel.y, rel.theta + DegToRad(1.0));
      drifted = drifted * biased;
      graph.AddEdge({i, i + 1, biased, Info(0.05, 2.0), false});
    }
  }
  const Pose2 loop_rel = truth[15].inverse() * truth[0];
  graph.AddEdge({15, 0, loop_rel, Info(0.01, 0.1), true});
  const double before = (graph.nodes()[15].translation() - truth[15].translation()).norm();
  graph.Optimize();
  const double after = (graph.nodes()[15].translation() - truth[15].translation()).norm();
  EXPECT_GT(before, 0.3);
  EXPECT_LT(after, 0.1);
  for (const PoseGraphEdge& e : graph.edges()) {
    if (e.loop) {
      EXPECT_LT(graph.Residual(e).head<2>().norm(), 0.02);
    }
  }
  EXPECT_NEAR(graph.nodes()[0].x, 0.0, 1e-6);  // gauge held
}

TEST(PoseGraphTest, ConsistentGraphStaysPut) {
  PoseGraph graph(CreatePoseGraphOptions());
  graph.AddNode(Pose2());
  graph.AddNode(Pose2(1, 0, 0.1));
  graph.AddEdge({0, 1, Pose2(1, 0, 0.1), Info(0.05, 1.0), false});
  EXPECT_NEAR(graph.Optimize(), 0.0, 1e-12);
  EXPECT_NEAR(graph.nodes()[1].x, 1.0, 1e-9);
  EXPECT_NEAR(graph.nodes()[1].theta, 0.1, 1e-9);
}

}  // namespace
}  // namespace saviour::slam
