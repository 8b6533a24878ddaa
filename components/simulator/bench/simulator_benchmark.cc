// Cost of simulating: real-time factor on one core and CPU per robot, for 1, 4 and 16 robots
// with laser, odometry and radio, camera off and on, robots wandering (turn away from walls
// ahead); and the cost of one camera frame, rendered and JPEG-encoded. The simulation itself,
// no DDS. Results and the command line: components/simulator/RESULTS.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "conversion.h"
#include "saviour/simulator/simulation.h"
#include "saviour/simulator/world_file.h"
#include "textures.h"

namespace saviour::simulator {
namespace {

const char* const kWorlds[] = {"office", "collapsed_building", "random_building"};

// Drives every robot like a crude explorer from its latest scan.
class Wanderer : public SimulationListener {
 public:
  explicit Wanderer(int robots) : front_m_(robots, 20.0f) {}
  void OnScan(int robot, int64_t, const std::vector<float>& ranges) override {
    const size_t n = ranges.size();
    front_m_[robot] = *std::min_element(ranges.begin() + n / 3, ranges.begin() + 2 * n / 3);
  }
  VelocityCommand Command(int robot, int64_t time_ns) const {
    if (front_m_[robot] < 1.0f) {
      return {0.0, 1.0};
    }
    return {0.6, 0.3 * std::sin(time_ns * 1e-9 * 0.5 + robot)};
  }

 private:
  std::vector<float> front_m_;
};

std::vector<RgbaTexture> Textures() {
  auto textures = LoadVictimTextures(std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/textures");
  return textures.ok() ? std::move(textures).value() : std::vector<RgbaTexture>{};
}

Result<World> Load(const std::string& name) {
  return LoadWorldFile(std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/worlds/" + name +
                       ".yaml");
}

void BM_Simulate(benchmark::State& state) {
  const std::string world_name = kWorlds[state.range(0)];
  auto world = Load(world_name);
  if (!world.ok()) {
    state.SkipWithError(world.status().message().c_str());
    return;
  }
  SimulationOptions options;
  options.robots = static_cast<int>(state.range(1));
  options.laser.beams = static_cast<int>(state.range(2));
  options.camera_enabled = state.range(3) != 0;
  auto sim = Simulation::Create(std::move(world).value(), options, Textures());
  if (!sim.ok()) {
    state.SkipWithError(sim.status().message().c_str());
    return;
  }
  Simulation& s = *sim.value();
  Wanderer wanderer(s.robot_count());
  const int steps_per_second = static_cast<int>(std::lround(1 / options.step_s));
  for (auto _ : state) {
    // One iteration is one simulated second.
    for (int i = 0; i < steps_per_second; ++i) {
      if (i % 10 == 0) {
        for (int k = 0; k < s.robot_count(); ++k) {
          s.SetCommand(k, wanderer.Command(k, s.time_ns()));
        }
      }
      s.Step(&wanderer);
    }
  }
  state.SetLabel(world_name);
  const double sim_s = static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["cpu_per_robot_percent"] = benchmark::Counter(
      sim_s * s.robot_count() / 100.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  uint32_t collisions = 0;
  for (int k = 0; k < s.robot_count(); ++k) {
    collisions += s.truth(k).collisions;
  }
  state.counters["collisions"] = collisions;
}

// Args: world index, robots, laser beams, camera on.
BENCHMARK(BM_Simulate)
    ->ArgNames({"world", "robots", "beams", "camera"})
    ->ArgsProduct({{0, 1, 2}, {1, 4, 16}, {181}, {0, 1}})
    ->Args({0, 16, 1081, 0})
    ->Unit(benchmark::kMillisecond);

// One 320x240 frame from robot1's start in the office, looking along the corridor with a
// victim in view (placed 2 m ahead), then the JPEG the station gets.
void BM_CameraFrame(benchmark::State& state) {
  auto world = Load("office");
  if (!world.ok()) {
    state.SkipWithError(world.status().message().c_str());
    return;
  }
  const Pose2 pose = world.value().robot_starts[0].pose;
  world.value().victims.push_back(
      {"bench", {pose.x_m + 2.2, pose.y_m}, M_PI, Posture::kSitting, 0});
  const SegmentIndex index(world.value().segments);
  const Camera camera(CameraOptions{}, Textures());
  RgbImage image;
  const bool jpeg = state.range(0) != 0;
  for (auto _ : state) {
    camera.Render(world.value(), index, pose, &image);
    if (jpeg) {
      benchmark::DoNotOptimize(ToCompressedImage(image, 0, "robot1", 80));
    }
    benchmark::DoNotOptimize(image.rgb.data());
  }
}
BENCHMARK(BM_CameraFrame)->ArgName("jpeg")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace saviour::simulator

BENCHMARK_MAIN();
