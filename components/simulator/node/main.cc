// saviour-sim: the Saviour simulator on DDS.
//
//   saviour-sim run --world launch_configs/worlds/office.yaml --robots 2 --domain-base 10
//   saviour-sim check launch_configs/worlds/collapsed_building.yaml
//   saviour-sim render --world launch_configs/worlds/office.yaml --robot robot1 --out view.png
//
// `run` takes the standard node arguments too (--dds, --qos-file, --params-file, -p name:=value,
// --log-level); simulator parameters are listed in components/simulator/README.md.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "saviour/simulator/world_file.h"
#include "sim_node.h"
#include "sim_options.h"
#include "textures.h"

namespace {

using saviour::simulator::World;

void PrintSummary(const World& world) {
  saviour::simulator::Vec2 lo, hi;
  world.Bounds(&lo, &hi);
  std::printf(
      "world '%s' (%s): %.1f x %.1f m, %zu segments, %zu doors, %zu victims, %zu robot "
      "starts, station at (%.2f, %.2f), radio n = %.2f\n",
      world.name.c_str(), world.source.c_str(), hi.x() - lo.x(), hi.y() - lo.y(),
      world.segments.size(), world.doors.size(), world.victims.size(), world.robot_starts.size(),
      world.station_position.x(), world.station_position.y(), world.radio.path_loss_exponent);
}

// Where mission.yaml must deploy `robots` robots in `world` (their SLAM starts there), and
// where its station stands: `saviour launch mission.yaml $(saviour sim check W ...)`.
int PrintMissionArguments(const World& world, int robots) {
  std::string poses;
  for (int k = 1; k <= robots; ++k) {
    const std::string id = "robot" + std::to_string(k);
    const auto start = std::find_if(world.robot_starts.begin(), world.robot_starts.end(),
                                    [&](const auto& s) { return s.id == id; });
    if (start == world.robot_starts.end()) {
      std::fprintf(stderr, "error: world '%s' has no start pose for %s\n", world.name.c_str(),
                   id.c_str());
      return 1;
    }
    char pose[96];
    std::snprintf(pose, sizeof(pose), "%s%.3f %.3f %.4f", k > 1 ? " " : "", start->pose.x_m,
                  start->pose.y_m, start->pose.yaw_rad);
    poses += pose;
  }
  std::printf("start_poses:=%s", poses.c_str());
  std::printf("\nstation_position:=%.3f %.3f\n", world.station_position.x(),
              world.station_position.y());
  return 0;
}

// The victim textures: from `directory`, or by default the world's ../textures.
saviour::Result<std::vector<saviour::simulator::RgbaTexture>> Textures(
    const std::string& world_path, std::string directory) {
  if (directory.empty()) {
    directory =
        (std::filesystem::path(world_path).parent_path() / ".." / "textures").lexically_normal();
  }
  return saviour::simulator::LoadVictimTextures(directory);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "saviour-sim: the Saviour simulator — robots, laser, odometry, battery, radio and clock.\n"
      "Domains: the station's is --domain-base, robot k's (robot1 = 1) is --domain-base + k."};
  app.require_subcommand(1);

  std::string world_path;
  int robots = 1, domain_base = 0;
  uint64_t seed = 1;
  double real_time_factor = 1.0, duration_s = 0;
  int beams = 0, jpeg_quality = 80;
  std::string textures_dir;
  CLI::App* run = app.add_subcommand("run", "Run a world and publish it on DDS");
  run->add_option("--world", world_path, "World file (launch_configs/worlds/*.yaml)")->required();
  run->add_option("--robots", robots, "Number of robots (extra ones start near the station)")
      ->check(CLI::Range(1, 64));
  run->add_option("--domain-base", domain_base, "Station domain; robot k uses base + k")
      ->check(CLI::Range(0, 200));
  run->add_option("--seed", seed, "Random seed: same seed and commands, same run");
  run->add_option("--real-time-factor", real_time_factor,
                  "Simulated seconds per wall second; 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--duration", duration_s, "Simulated seconds to run, then exit; 0 = forever")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--beams", beams, "Laser beams over 180 degrees (2..1081; default 181)");
  run->add_option("--textures", textures_dir,
                  "Folder of victim_*.png appearances; default: the world's ../textures")
      ->check(CLI::ExistingDirectory);
  run->add_option("--jpeg-quality", jpeg_quality, "CompressedImage quality")
      ->check(CLI::Range(1, 100));
  run->allow_extras();
  run->footer(
      "Node arguments: --dds VENDOR --qos-file F --params-file F -p name:=value --log-level L\n"
      "Parameters (-p): seed, step_s, scan_rate_hz, odometry_rate_hz, radio_rate_hz,\n"
      "laser.beams, laser.range_max_m, laser.range_noise_stddev_m, drive.max_linear_mps,\n"
      "odometry.*, battery.* ... (components/simulator/README.md). Flags win over -p.");

  std::string check_path;
  int mission_robots = 0;
  CLI::App* check = app.add_subcommand("check", "Load a world file, report errors or a summary");
  check->add_option("world", check_path, "World file")->required();
  check
      ->add_option("--mission-arguments", mission_robots,
                   "Instead of the summary, print mission.yaml's start_poses:= and "
                   "station_position:= for this many robots, one launch argument per line")
      ->check(CLI::Range(1, 64));

  std::string render_world, render_robot, render_out, render_textures;
  std::vector<double> render_pose;
  CLI::App* render = app.add_subcommand("render", "Write one camera view to an image file");
  render->add_option("--world", render_world, "World file")->required();
  auto* pose_option =
      render->add_option("--pose", render_pose, "Robot pose: x y yaw (m, m, rad)")->expected(3);
  render->add_option("--robot", render_robot, "Use this robot's start pose")->excludes(pose_option);
  render->add_option("--out", render_out, "Image file to write (.png, .jpg)")->required();
  render->add_option("--textures", render_textures, "Folder of victim_*.png appearances")
      ->check(CLI::ExistingDirectory);

  CLI11_PARSE(app, argc, argv);

  if (*render) {
    auto world = saviour::simulator::LoadWorldFile(render_world);
    if (!world.ok()) {
      std::cerr << "error: " << world.status().message() << "\n";
      return 1;
    }
    saviour::simulator::Pose2 pose;
    if (render_pose.size() == 3) {
      pose = {render_pose[0], render_pose[1], render_pose[2]};
    } else {
      const auto& starts = world.value().robot_starts;
      const std::string id = render_robot.empty() ? "robot1" : render_robot;
      auto it =
          std::find_if(starts.begin(), starts.end(), [&](const auto& s) { return s.id == id; });
      if (it == starts.end()) {
        std::cerr << "error: world has no start pose for '" << id << "'; give --pose\n";
        return 1;
      }
      pose = it->pose;
    }
    auto textures = Textures(render_world, render_textures);
    if (!textures.ok()) {
      std::cerr << "error: " << textures.status().message() << " (see --textures)\n";
      return 1;
    }
    const saviour::simulator::SegmentIndex index(world.value().segments, 1.0,
                                                 world.value().wall_thickness_m);
    saviour::simulator::RgbImage image;
    saviour::simulator::Camera(saviour::simulator::CameraOptions{}, std::move(textures).value())
        .Render(world.value(), index, pose, &image);
    if (auto s = saviour::simulator::SaveImage(image, render_out); !s.ok()) {
      std::cerr << "error: " << s.message() << "\n";
      return 1;
    }
    std::printf("wrote %s (%dx%d) from (%.2f, %.2f, %.2f)\n", render_out.c_str(), image.width,
                image.height, pose.x_m, pose.y_m, pose.yaw_rad);
    return 0;
  }

  if (*check) {
    auto world = saviour::simulator::LoadWorldFile(check_path);
    if (!world.ok()) {
      std::cerr << "error: " << world.status().message() << "\n";
      return 1;
    }
    if (mission_robots > 0) return PrintMissionArguments(world.value(), mission_robots);
    PrintSummary(world.value());
    return 0;
  }

  std::vector<std::string> extras = run->remaining();
  for (const auto& e : extras) {
    if (e == "--domain" || e == "--namespace" || e == "--name") {
      std::cerr << "error: " << e << " does not apply to saviour-sim: it joins one domain per "
                << "robot and the station's; use --domain-base\n";
      return 2;
    }
  }
  saviour::dds::NodeOptions defaults;
  defaults.name = "simulator";
  auto node_options = saviour::dds::ParseNodeArguments(extras, defaults);
  if (!node_options.ok()) {
    std::cerr << "error: " << node_options.status().message() << "\n";
    return 2;
  }
  saviour::simulator::SimulationOptions defaults_sim;
  auto options = saviour::simulator::SimulationOptionsFromParameters(
      node_options.value().parameters, defaults_sim);
  if (!options.ok()) {
    std::cerr << "error: " << options.status().message() << "\n";
    return 2;
  }
  if (run->count("--robots")) {
    options.value().robots = robots;
  }
  if (run->count("--seed")) {
    options.value().seed = seed;
  }
  if (beams) {
    options.value().laser.beams = beams;
  }

  auto world = saviour::simulator::LoadWorldFile(world_path);
  if (!world.ok()) {
    std::cerr << "error: " << world.status().message() << "\n";
    return 1;
  }
  std::vector<saviour::simulator::RgbaTexture> textures;
  if (options.value().camera_enabled) {
    auto loaded = Textures(world_path, textures_dir);
    if (!loaded.ok()) {
      std::cerr << "error: " << loaded.status().message() << " (see --textures)\n";
      return 1;
    }
    textures = std::move(loaded).value();
  }
  auto simulation = saviour::simulator::Simulation::Create(std::move(world).value(),
                                                           options.value(), std::move(textures));
  if (!simulation.ok()) {
    std::cerr << "error: " << simulation.status().message() << "\n";
    return 1;
  }
  PrintSummary(simulation.value()->world());

  saviour::simulator::SimNodeOptions sim_node_options;
  sim_node_options.domain_base = domain_base;
  sim_node_options.real_time_factor = real_time_factor;
  sim_node_options.duration_s = duration_s;
  sim_node_options.jpeg_quality = jpeg_quality;
  sim_node_options.node = std::move(node_options).value();
  auto node = saviour::simulator::SimNode::Create(std::move(simulation).value(), sim_node_options);
  if (!node.ok()) {
    std::cerr << "error: " << node.status().message() << "\n";
    return 1;
  }
  const auto& sim = node.value()->simulation();
  std::printf("domains: station %d", domain_base);
  for (int k = 0; k < sim.robot_count(); ++k) {
    std::printf(", %s %d", sim.robot_id(k).c_str(), node.value()->RobotDomain(k));
  }
  std::printf("\nrunning (seed %llu, real-time factor %g)\n",
              static_cast<unsigned long long>(sim.options().seed), real_time_factor);
  std::fflush(stdout);
  const double wall_s = node.value()->Run();
  const double sim_s = sim.time_ns() * 1e-9;
  std::printf("simulated %.2f s in %.2f s wall time (real-time factor %.2f)\n", sim_s, wall_s,
              wall_s > 0 ? sim_s / wall_s : 0.0);
  // The mission's outcome in one line, for people and scripts.
  std::printf("explored %.1f m^2; collisions", sim.explored_area_m2());
  for (int k = 0; k < sim.robot_count(); ++k) {
    std::printf(" %s %u", sim.robot_id(k).c_str(), sim.truth(k).collisions);
  }
  std::printf("\n");
  return 0;
}
