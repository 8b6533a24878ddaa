// saviour report: the mission report of a run's folder (see report_writer.h), from its
// recording, the launcher's components.json and the routing nodes' counters. The mission
// launch file runs it when the mission ends; it also works on any earlier run.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "read_recording.h"
#include "saviour/report/mission_score.h"
#include "saviour/report/report_writer.h"
#include "saviour/simulator/simulation.h"
#include "saviour/simulator/world_file.h"

namespace {

namespace fs = std::filesystem;
using namespace saviour;

// A JSON file that is missing gives null; one that does not parse gives null and a warning.
nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    std::cerr << "warning: " << path.string() << " is not valid JSON (" << e.what()
              << "); left out of the report\n";
    return nullptr;
  }
}

int Run(const std::string& run_dir, const std::string& world_path, std::string recording,
        std::string output, double detector_reach_m) {
  if (recording.empty()) recording = (fs::path(run_dir) / "mission.mcap").string();
  if (output.empty()) output = (fs::path(run_dir) / "report").string();
  auto world = simulator::LoadWorldFile(world_path);
  if (!world.ok()) {
    std::cerr << "error: " << world.status().message() << "\n";
    return 1;
  }
  std::vector<std::string> problems;
  auto record = report::ReadRecording(recording, &problems);
  for (const std::string& problem : problems) std::cerr << "warning: " << problem << "\n";
  if (!record.ok()) {
    std::cerr << "error: " << record.status().message() << "\n";
    return 1;
  }
  const simulator::SimulationOptions simulation;  // the simulator's coverage grid and laser
  report::ScoreOptions options;
  options.coverage_cell_m = simulation.coverage_cell_m;
  options.laser_range_m = simulation.laser.range_max_m;
  options.camera_fov_rad = simulation.camera.horizontal_fov_rad;
  options.camera_mount_forward_m = simulation.camera.mount_forward_m;
  options.detector_reach_m = detector_reach_m;
  const report::MissionScore score = report::ScoreMission(record.value(), world.value(), options);

  report::ReportInputs inputs;
  inputs.world = &world.value();
  inputs.record = &record.value();
  inputs.score = &score;
  inputs.recording = recording;
  inputs.components = ReadJson(fs::path(run_dir) / "components.json");
  std::error_code error;
  std::vector<fs::path> stats;
  for (const auto& entry : fs::directory_iterator(fs::path(run_dir) / "routing", error)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 11 && name.compare(name.size() - 11, 11, ".stats.json") == 0) {
      stats.push_back(entry.path());
    }
  }
  std::sort(stats.begin(), stats.end());
  for (const fs::path& file : stats) {
    nlohmann::json node = ReadJson(file);
    if (node.is_object()) inputs.radio.push_back(std::move(node));
  }
  if (Status s = report::WriteReport(output, inputs); !s.ok()) {
    std::cerr << "error: " << s.message() << "\n";
    return 1;
  }
  std::cout << report::SummaryText(inputs) << "\n"
            << "report: " << (fs::path(output) / "index.html").string() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The mission report of a run: maps, trajectories, victims, exploration, SLAM "
      "error, radio and component figures"};
  std::string run_dir, world, recording, output;
  double detector_reach_m = report::ScoreOptions{}.detector_reach_m;
  app.add_option("run_dir", run_dir, "the run's folder (saviour launch --run-dir)")->required();
  app.add_option("--world", world, "the world file the mission ran in")->required();
  app.add_option("--recording", recording, "the MCAP recording (default RUN_DIR/mission.mcap)");
  app.add_option("-o,--output", output, "where the report goes (default RUN_DIR/report)");
  app.add_option("--detector-reach", detector_reach_m,
                 "how far from the camera a victim counts as seen, m (the victim nodes' "
                 "localisation.max_range_m)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  return Run(run_dir, world, recording, output, detector_reach_m);
}
