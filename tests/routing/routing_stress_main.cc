// routing_stress: the radio's QoS stress run (issue [radio]). Real processes — the simulator
// in the relay fringe world (tests/data/worlds/relay_fringe.yaml) and three `saviour routing
// node`s — with this program producing robot2's traffic (map segments 10 Hz, victim reports,
// poses 10 Hz, 20 kB camera images 1 Hz) and the station's orders, and counting what arrives
// where. Per delivery class it prints the delivery ratio and the latency (first arrival,
// wall clock), then the routing overhead from the nodes' summaries. Exit code 1 if a goal is
// missed: every victim report and order delivered, >= 99 % of the segments after repair.
//
//   routing_stress [--loss 0.2] [--bandwidth 200000] [--no-relay] [--seconds 40]
//                  [--base 71] [--air 74] [--robot-dds cyclonedds]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <mutex>
#include <regex>
#include <thread>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/message_conversions.h"
#include "saviour/dds/node.h"
#include "subprocess.h"

namespace {

using saviour::testing::Subprocess;
using namespace std::chrono_literals;
namespace dds = saviour::dds;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kWorld = std::string(SAVIOUR_SOURCE_DIR) + "/tests/data/worlds/relay_fringe.yaml";

int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Arrivals of one stream: first-arrival latency per id.
struct Arrivals {
  std::map<std::string, double> latency_ms;
  int samples = 0;
  void Add(const std::string& id, int64_t stamp_ns) {
    ++samples;
    latency_ms.emplace(id, static_cast<double>(WallNs() - stamp_ns) / 1e6);
  }
  double Percentile(double p) const {
    if (latency_ms.empty()) return 0;
    std::vector<double> v;
    for (const auto& [id, ms] : latency_ms) v.push_back(ms);
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size())))];
  }
};

std::unique_ptr<dds::Node> MakeNode(const std::string& name, int domain) {
  dds::NodeOptions options;
  options.name = name;
  options.domain_id = domain;
  auto node = dds::Node::Create(options);
  if (!node.ok()) {
    std::fprintf(stderr, "routing_stress: %s\n", node.status().message().c_str());
    std::exit(2);
  }
  return std::move(node).value();
}

template <class T>
std::shared_ptr<dds::Publisher<T>> Pub(dds::Node& node, const std::string& topic, const char* qos) {
  auto pub = node.CreatePublisher<T>(topic, qos);
  if (!pub.ok()) std::exit(2);
  return pub.value();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Saviour routing QoS stress run"};
  double loss = 0.2, bandwidth = 200e3, seconds = 40;
  bool no_relay = false;
  int base = 71, air = 74;
  std::string robot_dds;
  app.add_option("--loss", loss, "Extra loss per radio hop, 0..0.99");
  app.add_option("--bandwidth", bandwidth, "Per-link cap, bytes/s (0: none)");
  app.add_flag("--no-relay", no_relay, "Routing nodes do not forward");
  app.add_option("--seconds", seconds, "How long robot2 produces traffic");
  app.add_option("--base", base, "Simulator domain base (station; robots base+1, base+2)");
  app.add_option("--air", air, "Air domain");
  app.add_option("--robot-dds", robot_dds, "DDS vendor of the robots' routing (mixed fleets)");
  CLI11_PARSE(app, argc, argv);

  Subprocess sim({kSaviour, "sim", "run", "--world", kWorld, "--robots", "2", "--domain-base",
                  std::to_string(base), "--real-time-factor", "1", "--duration", "3600", "-p",
                  "camera_enabled:=false"});
  std::vector<std::unique_ptr<Subprocess>> routing;
  const char* ids[] = {"station", "robot1", "robot2"};
  for (int k = 0; k < 3; ++k) {
    std::vector<std::string> args = {kSaviour,
                                     "routing",
                                     "node",
                                     "--id",
                                     ids[k],
                                     "--team",
                                     "robot1,robot2",
                                     "--air-domain",
                                     std::to_string(air),
                                     "--domain",
                                     std::to_string(base + k),
                                     "--use-sim-time",
                                     "--air-loss",
                                     std::to_string(loss),
                                     "--bandwidth",
                                     std::to_string(bandwidth)};
    if (no_relay) args.push_back("--no-relay");
    if (k > 0 && !robot_dds.empty()) {
      args.push_back("--dds");
      args.push_back(robot_dds);
    }
    routing.push_back(std::make_unique<Subprocess>(args));
  }
  if (!sim.WaitForOutput("domains:", 60s)) {
    std::fprintf(stderr, "simulator did not start:\n%s%s", sim.out().c_str(), sim.err().c_str());
    return 2;
  }
  for (auto& r : routing) {
    if (!r->WaitForOutput("routing node", 60s)) {
      std::fprintf(stderr, "routing did not start:\n%s%s", r->out().c_str(), r->err().c_str());
      return 2;
    }
  }

  auto station = MakeNode("stress_station", base);
  auto robot2 = MakeNode("stress_robot2", base + 2);
  station->executor().Add(*robot2);
  std::mutex mutex;
  Arrivals segments, victims, poses, images, commands;
  std::vector<std::shared_ptr<void>> keep;
  auto on = [&](Arrivals* a, std::string id, const builtin_interfaces::msg::Time& stamp) {
    std::lock_guard<std::mutex> lock(mutex);
    a->Add(id, dds::StampToNs(stamp));
  };
  keep.push_back(station
                     ->CreateSubscription<saviour_msgs::msg::MapSegment>(
                         "/robot2/map_segments", "segments",
                         [&](const saviour_msgs::msg::MapSegment& m, const dds::SampleInfo&) {
                           on(&segments, std::to_string(m.sequence_number()), m.header().stamp());
                         })
                     .value());
  keep.push_back(station
                     ->CreateSubscription<saviour_msgs::msg::VictimReport>(
                         "/robot2/victims", "events",
                         [&](const saviour_msgs::msg::VictimReport& m, const dds::SampleInfo&) {
                           on(&victims, m.victim_id(), m.header().stamp());
                         })
                     .value());
  keep.push_back(station
                     ->CreateSubscription<geometry_msgs::msg::PoseStamped>(
                         "/robot2/pose", "state",
                         [&](const geometry_msgs::msg::PoseStamped& m, const dds::SampleInfo&) {
                           on(&poses, m.header().frame_id(), m.header().stamp());
                         })
                     .value());
  keep.push_back(station
                     ->CreateSubscription<sensor_msgs::msg::CompressedImage>(
                         "/robot2/camera/image/compressed", "sensor_data",
                         [&](const sensor_msgs::msg::CompressedImage& m, const dds::SampleInfo&) {
                           on(&images, m.header().frame_id(), m.header().stamp());
                         })
                     .value());
  keep.push_back(robot2
                     ->CreateSubscription<saviour_msgs::msg::OperatorCommand>(
                         "/robot2/command", "command",
                         [&](const saviour_msgs::msg::OperatorCommand& m, const dds::SampleInfo&) {
                           on(&commands, std::to_string(m.command_id()), m.header().stamp());
                         })
                     .value());
  auto segment_pub =
      Pub<saviour_msgs::msg::MapSegment>(*robot2, "/robot2/map_segments", "segments");
  auto victim_pub = Pub<saviour_msgs::msg::VictimReport>(*robot2, "/robot2/victims", "events");
  auto pose_pub = Pub<geometry_msgs::msg::PoseStamped>(*robot2, "/robot2/pose", "state");
  auto image_pub = Pub<sensor_msgs::msg::CompressedImage>(
      *robot2, "/robot2/camera/image/compressed", "sensor_data");
  auto command_pub =
      Pub<saviour_msgs::msg::OperatorCommand>(*station, "/robot2/command", "command");
  std::atomic<bool> stop{false};
  std::thread spinner([&] { station->executor().SpinUntil([&] { return stop.load(); }, 24h); });
  std::this_thread::sleep_for(8s);  // routes form (link state every 2 s)

  int produced_segments = 0, produced_victims = 0, produced_poses = 0, produced_images = 0,
      produced_commands = 0;
  const int ticks = static_cast<int>(seconds * 10);
  for (int tick = 0; tick < ticks; ++tick) {
    const auto stamp = dds::StampFromNs(WallNs());
    saviour_msgs::msg::MapSegment segment;
    segment.robot_id("robot2");
    segment.header().stamp(stamp);
    segment.sequence_number(++produced_segments);
    segment.segments().resize(5);  // a typical keyframe's worth
    (void)segment_pub->Publish(segment);
    geometry_msgs::msg::PoseStamped pose;
    pose.header().stamp(stamp);
    pose.header().frame_id(std::to_string(++produced_poses));
    (void)pose_pub->Publish(pose);
    if (tick % 10 == 0) {
      sensor_msgs::msg::CompressedImage image;
      image.header().stamp(stamp);
      image.header().frame_id(std::to_string(++produced_images));
      image.format("jpeg");
      image.data().assign(20000, static_cast<uint8_t>(tick));
      (void)image_pub->Publish(image);
    }
    if (tick % 20 == 5) {
      saviour_msgs::msg::VictimReport victim;
      victim.header().stamp(stamp);
      victim.victim_id("robot2/" + std::to_string(++produced_victims));
      victim.robot_id("robot2");
      (void)victim_pub->Publish(victim);
      saviour_msgs::msg::OperatorCommand command;
      command.header().stamp(stamp);
      command.robot_id("robot2");
      command.command_id(++produced_commands);
      command.kind(saviour_msgs::msg::OperatorCommand_Constants::KIND_MODE);
      command.issuer("stress");
      (void)command_pub->Publish(command);
    }
    std::this_thread::sleep_for(100ms);
  }
  // Repair: wait until every reliable sample is in, or a minute passes.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (static_cast<int>(segments.latency_ms.size()) == produced_segments &&
          static_cast<int>(victims.latency_ms.size()) == produced_victims &&
          static_cast<int>(commands.latency_ms.size()) == produced_commands) {
        break;
      }
    }
    std::this_thread::sleep_for(200ms);
  }
  stop = true;
  spinner.join();

  // Overhead from the nodes' own accounting.
  uint64_t data_bytes = 0, control_bytes = 0;
  bool clean_exit = true;
  for (auto& r : routing) {
    r->Signal(SIGINT);
    const int code = r->Wait(30s);
    if (code != 0)
      std::printf("routing exited with %d: %s%s\n", code, r->out().c_str(), r->err().c_str());
    std::smatch m;
    if (std::regex_search(r->out(), m, std::regex(R"(\((\d+) data bytes, (\d+) control bytes)"))) {
      data_bytes += std::stoull(m[1]);
      control_bytes += std::stoull(m[2]);
    }
    const size_t summary = r->out().find("\nrouting ");
    if (summary != std::string::npos) std::printf("%s", r->out().substr(summary + 1).c_str());
  }
  sim.Signal(SIGINT);
  sim.Wait(30s);

  auto ratio = [](const Arrivals& a, int produced) {
    return produced == 0 ? 0.0 : 100.0 * static_cast<double>(a.latency_ms.size()) / produced;
  };
  std::printf(
      "loss %.0f %%, bandwidth %.0f B/s, relaying %s, %.0f s, robots on %s\n"
      "  class         stream     delivered          p50 ms   p90 ms\n"
      "  must_deliver  victims    %4zu/%-4d %6.1f %%  %7.1f  %7.1f\n"
      "  must_deliver  commands   %4zu/%-4d %6.1f %%  %7.1f  %7.1f\n"
      "  reliable      segments   %4zu/%-4d %6.1f %%  %7.1f  %7.1f\n"
      "  latest_only   poses      %4zu/%-4d %6.1f %%  %7.1f  %7.1f  (sent at 2 Hz of 10)\n"
      "  latest_only   images     %4zu/%-4d %6.1f %%  %7.1f  %7.1f\n"
      "  overhead %.2f %% (%llu control of %llu bytes on the air)\n",
      100 * loss, bandwidth, no_relay ? "off" : "on", seconds,
      robot_dds.empty() ? "the default vendor" : robot_dds.c_str(), victims.latency_ms.size(),
      produced_victims, ratio(victims, produced_victims), victims.Percentile(0.5),
      victims.Percentile(0.9), commands.latency_ms.size(), produced_commands,
      ratio(commands, produced_commands), commands.Percentile(0.5), commands.Percentile(0.9),
      segments.latency_ms.size(), produced_segments, ratio(segments, produced_segments),
      segments.Percentile(0.5), segments.Percentile(0.9), poses.latency_ms.size(), produced_poses,
      ratio(poses, produced_poses), poses.Percentile(0.5), poses.Percentile(0.9),
      images.latency_ms.size(), produced_images, ratio(images, produced_images),
      images.Percentile(0.5), images.Percentile(0.9),
      100.0 * static_cast<double>(control_bytes) /
          static_cast<double>(std::max<uint64_t>(1, control_bytes + data_bytes)),
      static_cast<unsigned long long>(control_bytes),
      static_cast<unsigned long long>(control_bytes + data_bytes));
  const bool goals = ratio(victims, produced_victims) == 100 &&
                     ratio(commands, produced_commands) == 100 &&
                     ratio(segments, produced_segments) >= 99;
  std::printf("goals (all victims and orders, >= 99 %% segments): %s\n", goals ? "met" : "MISSED");
  return goals && clean_exit ? 0 : 1;
}
