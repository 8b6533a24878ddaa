// routing_probe: a robot's producers and the station's consumer for routing tests that run in
// network namespaces (where the test process itself cannot join DDS).
//
//   routing_probe produce --domain D --robot R --first N --segments K [--victim-every V]
//       publishes MapSegments N .. N+K-1 at 10 Hz and a VictimReport after every V-th, then
//       lingers so reliable delivery completes.
//   routing_probe expect --domain D --robot R --segments K --victims M --timeout S
//       exits 0 once segments 1..K and M distinct victims arrived; prints what arrived.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <set>
#include <thread>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"

namespace {

namespace dds = saviour::dds;
using namespace std::chrono_literals;

std::unique_ptr<dds::Node> MakeNode(int domain) {
  dds::NodeOptions options;
  options.name = "routing_probe";
  options.domain_id = domain;
  auto node = dds::Node::Create(options);
  if (!node.ok()) {
    std::fprintf(stderr, "routing_probe: %s\n", node.status().message().c_str());
    std::exit(2);
  }
  return std::move(node).value();
}

int Produce(int domain, const std::string& robot, int first, int count, int victim_every,
            double linger_s) {
  auto node = MakeNode(domain);
  auto segments = node->CreatePublisher<saviour_msgs::msg::MapSegment>(
      "/" + robot + "/map_segments", "segments");
  auto victims =
      node->CreatePublisher<saviour_msgs::msg::VictimReport>("/" + robot + "/victims", "events");
  if (!segments.ok() || !victims.ok()) return 2;
  // The routing node on this host must be matched before anything is sent.
  for (int i = 0; i < 300 && segments.value()->MatchedSubscriptions() == 0; ++i) {
    std::this_thread::sleep_for(100ms);
  }
  if (segments.value()->MatchedSubscriptions() == 0) {
    std::fprintf(stderr, "routing_probe: no routing node subscribed on domain %d\n", domain);
    return 1;
  }
  int victims_sent = 0;
  for (int n = first; n < first + count; ++n) {
    saviour_msgs::msg::MapSegment m;
    m.robot_id(robot);
    m.header().frame_id("map");
    m.sequence_number(static_cast<uint32_t>(n));
    m.segments().resize(3);
    if (!segments.value()->Publish(m).ok()) return 1;
    if (victim_every > 0 && n % victim_every == 0) {
      saviour_msgs::msg::VictimReport v;
      v.victim_id(robot + "/" + std::to_string(n / victim_every));
      v.robot_id(robot);
      if (!victims.value()->Publish(v).ok()) return 1;
      ++victims_sent;
    }
    std::this_thread::sleep_for(100ms);
  }
  std::printf("produced segments %d..%d and %d victims\n", first, first + count - 1, victims_sent);
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::duration<double>(linger_s));
  return 0;
}

int Expect(int domain, const std::string& robot, int count, int victim_count, double timeout_s) {
  auto node = MakeNode(domain);
  std::mutex mutex;
  std::set<uint32_t> segments;
  std::set<std::string> victims;
  auto s = node->CreateSubscription<saviour_msgs::msg::MapSegment>(
      "/" + robot + "/map_segments", "segments",
      [&](const saviour_msgs::msg::MapSegment& m, const dds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        segments.insert(m.sequence_number());
      });
  auto v = node->CreateSubscription<saviour_msgs::msg::VictimReport>(
      "/" + robot + "/victims", "events",
      [&](const saviour_msgs::msg::VictimReport& m, const dds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        victims.insert(m.victim_id());
      });
  if (!s.ok() || !v.ok()) return 2;
  auto complete = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return static_cast<int>(segments.size()) >= count &&
           static_cast<int>(victims.size()) >= victim_count;
  };
  const bool done = node->executor().SpinUntil(
      complete, std::chrono::nanoseconds(static_cast<int64_t>(timeout_s * 1e9)));
  std::lock_guard<std::mutex> lock(mutex);
  std::printf("received %zu segments (%u..%u) and %zu victims\n", segments.size(),
              segments.empty() ? 0 : *segments.begin(), segments.empty() ? 0 : *segments.rbegin(),
              victims.size());
  return done ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Producers and consumers for routing tests"};
  app.require_subcommand(1);
  int domain = 0, first = 1, count = 0, victim_every = 25, victim_count = 0;
  double linger = 10, timeout = 60;
  std::string robot = "robot2";
  CLI::App* produce = app.add_subcommand("produce", "Publish a robot's segments and victims");
  CLI::App* expect = app.add_subcommand("expect", "Wait for a robot's segments and victims");
  for (CLI::App* c : {produce, expect}) {
    c->add_option("--domain", domain)->required();
    c->add_option("--robot", robot);
    c->add_option("--segments", count)->required();
  }
  produce->add_option("--first", first);
  produce->add_option("--victim-every", victim_every);
  produce->add_option("--linger", linger);
  expect->add_option("--victims", victim_count);
  expect->add_option("--timeout", timeout);
  CLI11_PARSE(app, argc, argv);
  if (*produce) return Produce(domain, robot, first, count, victim_every, linger);
  return Expect(domain, robot, count, victim_count, timeout);
}
