// dds_peer: one side of a multi-process DDS test, written against the Saviour layer like any
// component. `pub` publishes keyed RobotStatus samples or a 320x240 RGB image; `sub` counts
// what arrives and prints one JSON summary line on exit.
//
//   dds_peer pub --kind status|image --topic T --qos P --robots r1,r2 --count N [--linger S]
//   dds_peer sub --kind status|image --topic T --qos P --expect N [--timeout S] [--settle S]
// followed by node arguments (--domain D, --qos-file F, ...). Exit code 2 on bad arguments.

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"

namespace {

using namespace std::chrono_literals;
using saviour::dds::Node;
using saviour::dds::SampleInfo;

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

sensor_msgs::msg::Image MakeImage(int index) {
  sensor_msgs::msg::Image image;
  image.width(320);
  image.height(240);
  image.encoding("rgb8");
  image.step(320 * 3);
  image.data().resize(320 * 240 * 3);
  for (size_t i = 0; i < image.data().size(); ++i)
    image.data()[i] = static_cast<uint8_t>(i + index);
  image.header().frame_id("frame" + std::to_string(index));
  return image;
}

uint64_t Checksum(const std::vector<uint8_t>& data) {
  uint64_t sum = 1469598103934665603ULL;
  for (uint8_t b : data) sum = (sum ^ b) * 1099511628211ULL;
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds_peer"};
  std::string mode, kind = "status", topic = "/status", qos = "default", robots = "robot1";
  int count = 1, expect = 1;
  double linger_s = 0, timeout_s = 10, settle_s = 0, rate_hz = 0;
  app.add_option("mode", mode)->required()->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--kind", kind)->check(CLI::IsMember({"status", "image"}));
  app.add_option("--topic", topic);
  app.add_option("--qos", qos);
  app.add_option("--robots", robots);
  app.add_option("--count", count);
  app.add_option("--rate", rate_hz, "Samples per second (0: as fast as possible)");
  app.add_option("--expect", expect);
  app.add_option("--linger", linger_s, "pub: seconds to stay up after publishing");
  int wait_subscribers = -1;
  app.add_option("--wait-subscribers", wait_subscribers,
                 "pub: subscribers to wait for (default 1, or 0 with --linger)");
  app.add_option("--timeout", timeout_s);
  app.add_option("--settle", settle_s, "sub: seconds to keep listening after --expect");
  app.allow_extras();
  CLI11_PARSE(app, argc, argv);

  std::vector<std::string> extras = app.remaining();
  std::vector<const char*> node_argv{argv[0]};
  for (auto& e : extras) node_argv.push_back(e.c_str());
  saviour::dds::NodeOptions defaults;
  defaults.name = "dds_peer_" + mode;
  auto options = saviour::dds::ParseNodeArguments(static_cast<int>(node_argv.size()),
                                                  node_argv.data(), defaults);
  if (!options.ok()) {
    std::cerr << "error: " << options.status().message() << "\n";
    return 2;
  }
  auto created = Node::Create(std::move(options).value());
  if (!created.ok()) {
    std::cerr << "error: " << created.status().message() << "\n";
    return 2;
  }
  Node& node = *created.value();

  if (mode == "pub") {
    // Wait briefly for subscribers, so volatile samples are not sent into the void.
    std::function<int()> matched;
    std::function<saviour::Status(int)> publish;
    std::shared_ptr<saviour::dds::Publisher<saviour_msgs::msg::RobotStatus>> status_pub;
    std::shared_ptr<saviour::dds::Publisher<sensor_msgs::msg::Image>> image_pub;
    const auto robot_ids = Split(robots);
    if (kind == "status") {
      auto p = node.CreatePublisher<saviour_msgs::msg::RobotStatus>(topic, qos);
      if (!p.ok()) {
        std::cerr << "error: " << p.status().message() << "\n";
        return 2;
      }
      status_pub = p.value();
      matched = [&] { return status_pub->MatchedSubscriptions(); };
      publish = [&](int i) {
        saviour_msgs::msg::RobotStatus s;
        s.robot_id(robot_ids[i % robot_ids.size()]);
        s.last_command_id(static_cast<uint32_t>(i / robot_ids.size()));
        s.battery_fraction(1.0f - 0.01f * static_cast<float>(i / robot_ids.size()));
        return status_pub->Publish(s);
      };
    } else {
      auto p = node.CreatePublisher<sensor_msgs::msg::Image>(topic, qos);
      if (!p.ok()) {
        std::cerr << "error: " << p.status().message() << "\n";
        return 2;
      }
      image_pub = p.value();
      matched = [&] { return image_pub->MatchedSubscriptions(); };
      publish = [&](int i) { return image_pub->Publish(MakeImage(i)); };
    }
    const int wanted_subscribers = wait_subscribers >= 0 ? wait_subscribers : linger_s > 0 ? 0 : 1;
    node.executor().SpinUntil([&] { return matched() >= wanted_subscribers; }, 5s);
    const int total = count * static_cast<int>(kind == "status" ? robot_ids.size() : 1);
    for (int i = 0; i < total; ++i) {
      if (saviour::Status s = publish(i); !s.ok()) {
        std::cerr << "error: " << s.message() << "\n";
        return 1;
      }
      if (rate_hz > 0)
        node.executor().SpinOnce(std::chrono::microseconds(static_cast<int64_t>(1e6 / rate_hz)));
    }
    std::cout << "published " << total << std::endl;
    node.executor().SpinUntil([] { return false; },
                              std::chrono::milliseconds(static_cast<int>(linger_s * 1000) + 500));
    return 0;
  }

  // sub
  nlohmann::ordered_json summary;
  int received = 0;
  std::map<std::string, std::vector<int>> per_robot;
  std::map<std::string, float> last_battery;
  std::vector<uint64_t> checksums;
  bool in_order = true;
  std::shared_ptr<saviour::dds::SubscriptionBase> subscription;
  if (kind == "status") {
    auto s = node.CreateSubscription<saviour_msgs::msg::RobotStatus>(
        topic, qos, [&](const saviour_msgs::msg::RobotStatus& m, const SampleInfo&) {
          auto& seen = per_robot[m.robot_id()];
          if (!seen.empty() && static_cast<int>(m.last_command_id()) <= seen.back())
            in_order = false;
          seen.push_back(static_cast<int>(m.last_command_id()));
          last_battery[m.robot_id()] = m.battery_fraction();
          ++received;
          if (received == 1) std::cout << "first sample" << std::endl;  // tests wait for it
        });
    if (!s.ok()) {
      std::cerr << "error: " << s.status().message() << "\n";
      return 2;
    }
    subscription = s.value();
  } else {
    auto s = node.CreateSubscription<sensor_msgs::msg::Image>(
        topic, qos, [&](const sensor_msgs::msg::Image& m, const SampleInfo&) {
          checksums.push_back(m.data().size() == 320 * 240 * 3 ? Checksum(m.data()) : 0);
          ++received;
        });
    if (!s.ok()) {
      std::cerr << "error: " << s.status().message() << "\n";
      return 2;
    }
    subscription = s.value();
  }
  std::cout << "subscribed" << std::endl;
  int max_alive_writers = 0;  // sampled while waiting: liveliness rises, then may fall
  node.executor().SpinUntil(
      [&] {
        max_alive_writers = std::max(max_alive_writers, subscription->counters().alive_writers);
        return received >= expect;
      },
      std::chrono::milliseconds(static_cast<int>(timeout_s * 1000)));
  node.executor().SpinUntil([] { return false; },
                            std::chrono::milliseconds(static_cast<int>(settle_s * 1000)));
  // Short of the expected count, take once more without waiting for a notification: samples
  // found now were in the reader's history all along, but the vendor never announced them.
  const int announced = received;
  if (received < expect) subscription->Execute();
  summary["received"] = announced;
  summary["found_unannounced"] = received - announced;
  summary["in_order"] = in_order;
  summary["matched"] = subscription->MatchedPublications();
  summary["incompatible_qos"] = subscription->counters().incompatible_qos;
  summary["policy"] = subscription->counters().last_incompatible_policy;
  summary["deadline_missed"] = subscription->counters().deadline_missed;
  summary["alive_writers"] = subscription->counters().alive_writers;
  summary["samples_lost"] = subscription->counters().samples_lost;
  summary["max_alive_writers"] = max_alive_writers;
  nlohmann::ordered_json robots_json = nlohmann::ordered_json::object();
  for (const auto& [id, seen] : per_robot) {
    // The first gaps in what arrived: which samples a failed delivery lost.
    nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
    for (size_t i = 1; i < seen.size() && gaps.size() < 10; ++i) {
      if (seen[i] != seen[i - 1] + 1) gaps.push_back({seen[i - 1], seen[i]});
    }
    robots_json[id] = {{"count", seen.size()}, {"last_battery", last_battery[id]}, {"gaps", gaps}};
  }
  summary["robots"] = robots_json;
  if (kind == "image") {
    bool all_ok = !checksums.empty();
    for (size_t i = 0; i < checksums.size(); ++i)
      all_ok &= checksums[i] == Checksum(MakeImage(static_cast<int>(i)).data());
    summary["images_intact"] = all_ok;
  }
  std::cout << summary.dump() << std::endl;
  return 0;
}
