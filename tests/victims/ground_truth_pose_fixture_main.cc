// ground_truth_pose_fixture: a TEST FIXTURE standing in for SLAM. It reads the simulator's
// /sim/ground_truth on the station domain and republishes one robot's true pose as
// /<robot>/pose (geometry_msgs/PoseStamped, frame "map", state QoS) on that robot's domain,
// so the victim detector can be tested before the SLAM node exists. The world frame is the
// map frame when SLAM starts from the world's start poses (components/simulator/README.md).
//
//   ground_truth_pose_fixture --robot robot1 --station-domain 85 --robot-domain 86

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"

int main(int argc, char** argv) {
  CLI::App app{"Test fixture: republishes a robot's ground-truth pose as /<robot>/pose"};
  std::string robot = "robot1";
  int station_domain = 0, robot_domain = 1;
  app.add_option("--robot", robot, "Robot id");
  app.add_option("--station-domain", station_domain, "Domain of /sim/ground_truth")->required();
  app.add_option("--robot-domain", robot_domain, "Domain to publish /<robot>/pose on")->required();
  CLI11_PARSE(app, argc, argv);

  saviour::dds::NodeOptions options;
  options.name = "ground_truth_pose_fixture";
  options.domain_id = station_domain;
  auto station = saviour::dds::Node::Create(options);
  options.domain_id = robot_domain;
  auto onboard = saviour::dds::Node::Create(options);
  if (!station.ok() || !onboard.ok()) {
    std::cerr << "error: " << (station.ok() ? onboard.status() : station.status()).message()
              << "\n";
    return 1;
  }
  auto pose = onboard.value()->CreatePublisher<geometry_msgs::msg::PoseStamped>(
      "/" + robot + "/pose", "state");
  if (!pose.ok()) {
    std::cerr << "error: " << pose.status().message() << "\n";
    return 1;
  }
  int published = 0;
  auto truth = station.value()->CreateSubscription<saviour_msgs::msg::GroundTruth>(
      "/sim/ground_truth", "state",
      [&](const saviour_msgs::msg::GroundTruth& g, const saviour::dds::SampleInfo&) {
        for (const auto& r : g.robots()) {
          if (r.robot_id() != robot) continue;
          geometry_msgs::msg::PoseStamped p;
          p.header().stamp(g.header().stamp());
          p.header().frame_id("map");
          p.pose(r.pose());
          if (pose.value()->Publish(p).ok() && ++published == 1) {
            std::printf("publishing /%s/pose\n", robot.c_str());
            std::fflush(stdout);
          }
        }
      });
  if (!truth.ok()) {
    std::cerr << "error: " << truth.status().message() << "\n";
    return 1;
  }
  saviour::dds::Executor& executor = station.value()->executor();
  executor.Add(*onboard.value());
  std::printf("waiting for /sim/ground_truth on domain %d\n", station_domain);
  std::fflush(stdout);
  executor.Spin();
  return 0;
}
