// saviour-navigation-bench (run as `saviour navigation-bench`): explored area over simulated
// time for the potential field and the frontier baseline, in-process (exploration_run.h).
//
//   saviour navigation-bench [--worlds office,collapsed_building] [--robots 1,2,4]
//       [--explorers field,frontier] [--pose slam|truth] [--minutes 10] [--seed 1]
//       [--csv out.csv] [--world-dir launch_configs/worlds] [-p field.walls.gain:=0.02 ...]
//       [-p slam.loop_max_shift_per_m:=0.02 ...]
//
// Prints one table row per (world, robots, explorer) and, with --csv, the same as CSV.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "exploration_run.h"
#include "saviour/simulator/world_file.h"
#include "saviour/slam/slam_option_names.h"

namespace {

using saviour::navigation::ExplorationOptions;
using saviour::navigation::ExplorationResult;
using saviour::navigation::Explorer;
using saviour::navigation::PoseSource;
using saviour::slam::SetSlamOption;

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

bool ApplyParameter(const std::string& assignment, ExplorationOptions* options,
                    std::string* error) {
  const size_t eq = assignment.find(":=");
  if (eq == std::string::npos) {
    *error = "expected name:=value, got '" + assignment + "'";
    return false;
  }
  const std::string name = assignment.substr(0, eq);
  double value = 0;
  try {
    size_t used = 0;
    value = std::stod(assignment.substr(eq + 2), &used);
    if (used != assignment.size() - eq - 2 || !std::isfinite(value)) {
      throw std::invalid_argument("trailing or not finite");
    }
  } catch (const std::exception&) {
    *error = "'" + name + "': not a finite number (for no cap use a large one, 1e12)";
    return false;
  }
  // Every robot's SLAM: the names of `saviour slam run --set` (slam_option_names.h).
  const std::string slam_prefix = "slam.";
  if (name.rfind(slam_prefix, 0) == 0) {
    if (SetSlamOption(name.substr(slam_prefix.size()), value, &options->slam)) return true;
    *error = "unknown parameter '" + name + "'; SLAM options are those of saviour slam run --set";
    return false;
  }
  auto& n = options->navigator;
  auto& f = options->frontier;
  if (name == "static_after_scans") {
    if (value < 0 || value != std::floor(value) || value > 1e6) {
      *error = "'static_after_scans': a whole number of scans >= 0";
      return false;
    }
    n.static_after_scans = static_cast<int>(value);
    return true;
  }
  const std::vector<std::pair<std::string, double*>> fields = {
      {"field.walls.gain", &n.field.walls.gain},
      {"field.walls.influence_m", &n.field.walls.influence_m},
      {"field.walls.near_distance_m", &n.field.walls.near_distance_m},
      {"field.walls.near_gain", &n.field.walls.near_gain},
      {"field.walls.max_force", &n.field.walls.max_force},
      {"field.walls_max_total", &n.field.walls_max_total},
      {"field.repellers.gain", &n.field.repellers.gain},
      {"field.repellers.influence_m", &n.field.repellers.influence_m},
      {"field.repellers.max_force", &n.field.repellers.max_force},
      {"turn_hysteresis_rad", &n.turn_hysteresis_rad},
      {"blocked_fraction", &n.blocked_fraction},
      {"scan_memory_s", &n.scan_memory_s},
      {"field.uncleared_gain", &n.field.uncleared_gain},
      {"field.rotational_reduction", &n.field.rotational_reduction},
      {"coverage.clear_range_m", &n.coverage.clear_range_m},
      {"coverage.lookahead_m", &n.coverage.lookahead_m},
      {"coverage.min_target_distance_m", &n.coverage.min_target_distance_m},
      {"coverage.wall_margin_m", &n.coverage.wall_margin_m},
      {"exploration.grid.inflation_m", &n.exploration.grid.inflation_m},
      {"exploration.lookahead_m", &n.exploration.lookahead_m},
      {"exploration.progress_timeout_s", &n.exploration.progress_timeout_s},
      {"exploration.path_repulsion_max", &n.exploration.path_repulsion_max},
      {"exploration.teammate_margin_m", &n.exploration.teammate_margin_m},
      {"exploration.interior_cost_m", &n.exploration.interior_cost_m},
      {"exploration.frontier_radius_m", &n.exploration.frontier_radius_m},
      {"exploration.frontier_unknown_fraction", &n.exploration.frontier_unknown_fraction},
      {"exploration.gain_radius_m", &n.exploration.gain_radius_m},
      {"exploration.gain_cost_m", &n.exploration.gain_cost_m},
      {"safety_memory_m", &n.safety_memory_m},
      {"exploration.turn_cost_m_per_rad", &n.exploration.turn_cost_m_per_rad},
      {"exploration.solo_turn_cost_m_per_rad", &n.exploration.solo_turn_cost_m_per_rad},
      {"max_speed_mps", &n.max_speed_mps},
      {"turn_gain", &n.turn_gain},
      {"force_for_full_speed", &n.force_for_full_speed},
      {"repeller_period_s", &n.repeller_period_s},
      {"stuck_window_s", &n.stuck_window_s},
      {"safety.margin_m", &n.safety.margin_m},
      {"safety.moving_obstacle_speed_mps", &n.safety.moving_obstacle_speed_mps},
      {"frontier.max_speed_mps", &f.max_speed_mps},
      {"frontier.inflation_m", &f.grid.inflation_m},
      {"frontier.lookahead_m", &f.lookahead_m},
  };
  for (const auto& [field_name, field] : fields) {
    if (field_name == name) {
      *field = value;
      return true;
    }
  }
  *error = "unknown parameter '" + name + "'; known: static_after_scans";
  for (const auto& [field_name, field] : fields) *error += " " + field_name;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Explored area over simulated time: potential field vs frontier baseline"};
  std::string worlds = "office,collapsed_building", robots = "1,2,4", explorers = "field,frontier";
  std::string pose = "slam", csv_path,
              world_dir = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds";
  double minutes = 10, trace = 0;
  std::vector<double> goal;
  uint64_t seed = 1;
  std::vector<std::string> parameters;
  app.add_option("--worlds", worlds, "world names (files in --world-dir) or .yaml paths");
  app.add_option("--robots", robots, "robot counts, comma-separated");
  app.add_option("--explorers", explorers, "field, frontier or both");
  app.add_option("--pose", pose, "slam (each robot's SLAM) or truth (ground truth)")
      ->check(CLI::IsMember({"slam", "truth"}));
  app.add_option("--minutes", minutes, "simulated minutes per run")->check(CLI::Range(0.05, 600.0));
  app.add_option("--seed", seed, "simulator seed");
  app.add_option("--csv", csv_path, "also write the rows as CSV here");
  app.add_option("--world-dir", world_dir, "where world names are looked up");
  app.add_option("--trace", trace,
                 "every this many simulated s, each robot's true pose, command, forces and SLAM "
                 "position error to stderr");
  app.add_option("--goal", goal, "X Y: the field drives robot 1 there (GOAL order), no exploring")
      ->expected(2);
  app.add_option("-p,--param", parameters,
                 "name:=value (navigator / frontier options; slam.NAME: every robot's SLAM)");
  double latency = 0;
  app.add_option("--latency", latency,
                 "seconds from a scan to its command reaching the base (0: at once; real "
                 "processes: about 0.1)")
      ->check(CLI::Range(0.0, 0.99));
  bool deaf = false;
  app.add_flag("--no-teammates", deaf,
               "the fields do not hear their teammates' positions (they do in missions)");
  CLI11_PARSE(app, argc, argv);

  ExplorationOptions base;
  base.pose = pose == "truth" ? PoseSource::kTruth : PoseSource::kSlam;
  base.seed = seed;
  base.duration_s = minutes * 60;
  base.trace_period_s = trace;
  base.hear_teammates = !deaf;
  base.command_latency_s = latency;
  if (goal.size() == 2) base.goal = saviour::navigation::Vec2(goal[0], goal[1]);
  base.sample_times_s.clear();
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m <= minutes + 1e-9) base.sample_times_s.push_back(m * 60);
  }
  if (base.sample_times_s.empty() || base.sample_times_s.back() < base.duration_s - 1e-9) {
    base.sample_times_s.push_back(base.duration_s);
  }
  for (const std::string& parameter : parameters) {
    std::string error;
    if (!ApplyParameter(parameter, &base, &error)) {
      std::cerr << "error: " << error << "\n";
      return 2;
    }
  }
  std::vector<int> robot_counts;
  for (const std::string& r : Split(robots)) {
    try {
      robot_counts.push_back(std::stoi(r));
    } catch (const std::exception&) {
      std::cerr << "error: --robots: '" << r << "' is not a number\n";
      return 2;
    }
    if (robot_counts.back() < 1 || robot_counts.back() > 16) {
      std::cerr << "error: --robots: " << r << " is outside 1..16\n";
      return 2;
    }
  }
  std::vector<Explorer> explorer_list;
  for (const std::string& e : Split(explorers)) {
    if (e == "field") {
      explorer_list.push_back(Explorer::kField);
    } else if (e == "frontier") {
      explorer_list.push_back(Explorer::kFrontier);
    } else {
      std::cerr << "error: --explorers: unknown '" << e << "' (field, frontier)\n";
      return 2;
    }
  }
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) {
      std::cerr << "error: cannot write " << csv_path << "\n";
      return 2;
    }
    csv << "world,pose,robots,explorer,free_m2,time_s,explored_m2,explored_pct,collisions,"
           "max_pose_error_m,wall_s,searched_m2,searched_pct\n";
  }
  std::printf("pose: %s, seed %llu, %.1f simulated minutes\n",
              pose == "truth" ? "ground truth" : "SLAM per robot",
              static_cast<unsigned long long>(seed), minutes);
  std::printf("%-20s %2s %-8s %7s", "world", "n", "explorer", "free");
  for (double t : base.sample_times_s)
    std::printf(" %14s", (std::to_string(t / 60.0).substr(0, 4) + " min").c_str());
  std::printf(" %9s %5s %7s %7s\n", "searched", "coll", "poseerr", "wall_s");
  for (const std::string& name : Split(worlds)) {
    const std::string path =
        name.find(".yaml") != std::string::npos ? name : world_dir + "/" + name + ".yaml";
    auto world = saviour::simulator::LoadWorldFile(path);
    if (!world.ok()) {
      std::cerr << "error: " << world.status().message() << "\n";
      return 2;
    }
    for (int n : robot_counts) {
      for (Explorer explorer : explorer_list) {
        ExplorationOptions options = base;
        options.robots = n;
        options.explorer = explorer;
        auto result = saviour::navigation::RunExploration(world.value(), options);
        if (!result.ok()) {
          std::cerr << "error: " << name << ", " << n << " robots: " << result.status().message()
                    << "\n";
          return 1;
        }
        const ExplorationResult& r = result.value();
        const char* explorer_name = explorer == Explorer::kField ? "field" : "frontier";
        std::printf("%-20s %2d %-8s %7.0f", world.value().name.c_str(), n, explorer_name,
                    r.free_area_m2);
        for (const auto& sample : r.samples) {
          std::printf(" %7.0f (%3.0f%%)", sample.explored_m2,
                      100.0 * sample.explored_m2 / r.free_area_m2);
          if (csv) {
            csv << world.value().name << "," << pose << "," << n << "," << explorer_name << ","
                << r.free_area_m2 << "," << sample.time_s << "," << sample.explored_m2 << ","
                << 100.0 * sample.explored_m2 / r.free_area_m2 << "," << sample.collisions << ","
                << r.max_pose_error_m << "," << r.wall_s << "," << sample.searched_m2 << ","
                << 100.0 * sample.searched_m2 / r.free_area_m2 << "\n";
          }
        }
        const double searched = r.samples.empty() ? 0 : r.samples.back().searched_m2;
        std::printf("  %7.0f%% %5d %7.2f %7.1f\n", 100.0 * searched / r.free_area_m2, r.collisions,
                    r.max_pose_error_m, r.wall_s);
        if (options.goal)
          std::printf("    goal reached after %.1f s (-1: not)\n", r.goal_reached_s);
        for (const std::string& event : r.collision_events)
          std::printf("    contact: %s\n", event.c_str());
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
