// Node, executor and QoS semantics on the in-process fake backend: fast and deterministic.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <thread>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"

namespace saviour::dds {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<Node> MakeNode(const std::string& name, int domain, const std::string& ns = "/") {
  NodeOptions options;
  options.name = name;
  options.namespace_ = ns;
  options.domain_id = domain;
  options.backend = "fake";
  auto node = Node::Create(std::move(options));
  EXPECT_TRUE(node.ok()) << node.status().message();
  return std::move(node).value();
}

saviour_msgs::msg::RobotStatus Status(const std::string& robot, float battery) {
  saviour_msgs::msg::RobotStatus s;
  s.robot_id(robot);
  s.battery_fraction(battery);
  return s;
}

TEST(NodeFakeTest, PublishSubscribeThroughTheExecutor) {
  auto talker = MakeNode("talker", 1, "/robot1");
  auto listener = MakeNode("listener", 1, "/robot1");
  std::vector<double> received;
  auto sub = listener->CreateSubscription<geometry_msgs::msg::Twist>(
      "cmd_vel", "command", [&](const geometry_msgs::msg::Twist& t, const SampleInfo&) {
        received.push_back(t.linear().x());
      });
  ASSERT_TRUE(sub.ok());
  EXPECT_EQ(sub.value()->topic(), "/robot1/cmd_vel");
  auto pub = talker->CreatePublisher<geometry_msgs::msg::Twist>("cmd_vel", "command");
  ASSERT_TRUE(pub.ok());
  for (int i = 0; i < 3; ++i) {
    geometry_msgs::msg::Twist t;
    t.linear().x(i);
    ASSERT_TRUE(pub.value()->Publish(t).ok());
  }
  EXPECT_TRUE(received.empty());  // callbacks only run on the executor
  listener->executor().SpinUntil([&] { return received.size() == 3; }, 2s);
  EXPECT_EQ(received, (std::vector<double>{0, 1, 2}));
}

// Subscriptions run on the receive thread (the recorder's) are created while samples of their
// topic arrive. The vendor announces a sample holding its reader lock, which the first take
// after creation needs as well; a node that waited for the announcing thread there deadlocked
// both (the recorder's hang in CI, 2026-12-20). The overlap is a race, hence the repetitions.
TEST(NodeFakeTest, ReceiveThreadSubscriptionsCreatedWhileSamplesArriveDoNotDeadlock) {
  auto talker = MakeNode("talker", 2);
  auto listener = MakeNode("listener", 2);
  auto pub = talker->CreatePublisher<geometry_msgs::msg::Twist>("flood", "sensor_data");
  ASSERT_TRUE(pub.ok());
  std::atomic<bool> stop{false};
  std::thread flood([&] {
    const geometry_msgs::msg::Twist twist;
    while (!stop) (void)pub.value()->Publish(twist);
  });
  std::atomic<int> received{0};
  auto subscribing = std::async(std::launch::async, [&] {
    SubscriptionOptions options;
    options.run_on_receive_thread = true;
    for (int i = 0; i < 500; ++i) {
      auto sub = listener->CreateSubscription<geometry_msgs::msg::Twist>(
          "flood", "sensor_data",
          [&](const geometry_msgs::msg::Twist&, const SampleInfo&) { ++received; }, options);
      if (!sub.ok()) return false;
      // Keep it until a sample came through it.
      const auto until = std::chrono::steady_clock::now() + 1s;
      while (received.load() <= i && std::chrono::steady_clock::now() < until) {
        std::this_thread::yield();
      }
    }
    return true;
  });
  if (subscribing.wait_for(60s) != std::future_status::ready) {
    std::fprintf(stderr, "deadlocked: a subscription's first take never returned\n");
    std::abort();  // the deadlocked threads cannot be joined
  }
  stop = true;
  flood.join();
  EXPECT_TRUE(subscribing.get());
  EXPECT_GE(received.load(), 500);
}

TEST(NodeFakeTest, TransientLocalLateJoinerGetsLastStatePerInstance) {
  auto robot = MakeNode("robot", 2);
  auto pub = robot->CreatePublisher<saviour_msgs::msg::RobotStatus>("/status", "state");
  ASSERT_TRUE(pub.ok());
  for (float b : {0.9f, 0.8f}) ASSERT_TRUE(pub.value()->Publish(Status("robot1", b)).ok());
  ASSERT_TRUE(pub.value()->Publish(Status("robot2", 0.5f)).ok());
  auto station = MakeNode("station", 2);
  std::map<std::string, float> last;
  int count = 0;
  auto sub = station->CreateSubscription<saviour_msgs::msg::RobotStatus>(
      "/status", "state", [&](const saviour_msgs::msg::RobotStatus& s, const SampleInfo&) {
        last[s.robot_id()] = s.battery_fraction();
        ++count;
      });
  ASSERT_TRUE(sub.ok());
  station->executor().SpinUntil([&] { return count >= 2; }, 2s);
  EXPECT_EQ(count, 2);  // depth 1 per instance: only the last of each robot
  EXPECT_FLOAT_EQ(last["robot1"], 0.8f);
  EXPECT_FLOAT_EQ(last["robot2"], 0.5f);
}

TEST(NodeFakeTest, IncompatibleQosIsReportedAndNothingDelivered) {
  auto a = MakeNode("a", 3);
  auto b = MakeNode("b", 3);
  int received = 0;
  auto sub = b->CreateSubscription<geometry_msgs::msg::Twist>(
      "/x", "state", [&](const geometry_msgs::msg::Twist&, const SampleInfo&) { ++received; });
  auto pub = a->CreatePublisher<geometry_msgs::msg::Twist>("/x", "sensor_data");
  ASSERT_TRUE(sub.ok() && pub.ok());
  ASSERT_TRUE(pub.value()->Publish(geometry_msgs::msg::Twist()).ok());
  b->executor().SpinUntil([&] { return sub.value()->counters().incompatible_qos > 0; }, 2s);
  EXPECT_EQ(sub.value()->counters().incompatible_qos, 1);
  EXPECT_EQ(sub.value()->counters().last_incompatible_policy, "RELIABILITY");
  EXPECT_EQ(received, 0);
}

TEST(NodeFakeTest, UnknownProfileAndBadTopicAreErrors) {
  auto a = MakeNode("a", 4);
  auto pub = a->CreatePublisher<geometry_msgs::msg::Twist>("/x", "fastest");
  ASSERT_FALSE(pub.ok());
  EXPECT_NE(pub.status().message().find("unknown QoS profile 'fastest'"), std::string::npos);
  EXPECT_FALSE(a->CreatePublisher<geometry_msgs::msg::Twist>("bad topic", "default").ok());
  NodeOptions options;
  options.name = "n";
  options.backend = "carrier_pigeon";
  auto node = Node::Create(options);
  ASSERT_FALSE(node.ok());
  EXPECT_NE(node.status().message().find("unknown DDS backend 'carrier_pigeon'"),
            std::string::npos);
}

// Every node's process prints its stack when it crashes, then dies of the same signal.
TEST(NodeFakeDeathTest, ACrashPrintsItsStackAndDiesOfTheSignal) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the executor starts a thread
  EXPECT_EXIT(
      {
        auto node = MakeNode("crashing", 3);
        std::raise(SIGSEGV);
      },
      ::testing::KilledBySignal(SIGSEGV), "\\*\\*\\* SIGSEGV; stack:\n.*0x");
}

TEST(NodeFakeTest, TimersFireOnTheExecutor) {
  auto a = MakeNode("a", 5);
  int ticks = 0;
  auto timer = a->CreateTimer(10ms, [&] { ++ticks; });
  a->executor().SpinUntil([&] { return ticks >= 3; }, 5s);
  EXPECT_GE(ticks, 3);
  timer->Cancel();
  const int after = ticks;
  a->executor().SpinOnce(50ms);
  EXPECT_EQ(ticks, after);
}

TEST(NodeFakeTest, SimTimeFollowsClock) {
  NodeOptions options;
  options.name = "sim";
  options.domain_id = 6;
  options.backend = "fake";
  options.use_sim_time = true;
  auto node = Node::Create(options).value();
  auto clock_node = MakeNode("clock", 6);
  auto pub = clock_node->CreatePublisher<rosgraph_msgs::msg::Clock>("/clock", "clock").value();
  int ticks = 0;
  auto timer = node->CreateTimer(1s, [&] { ++ticks; });
  for (int sec = 1; sec <= 3; ++sec) {
    rosgraph_msgs::msg::Clock c;
    c.clock().sec(sec);
    ASSERT_TRUE(pub->Publish(c).ok());
    node->executor().SpinUntil([&] { return node->NowNs() == sec * 1000000000LL; }, 2s);
    node->executor().SpinOnce(1ms);
  }
  EXPECT_EQ(node->NowNs(), 3000000000LL);
  EXPECT_GE(ticks, 2);
}

TEST(NodeFakeTest, SecurityArgumentsAreParsedAndAMissingEnclaveIsNamed) {
  const char* argv[] = {"n", "--keystore", "/nonexistent/keystore", "--enclave", "/robot1/slam"};
  auto options = ParseNodeArguments(5, argv, NodeOptions{});
  ASSERT_TRUE(options.ok()) << options.status().message();
  EXPECT_EQ(options.value().keystore, "/nonexistent/keystore");
  EXPECT_EQ(options.value().enclave, "/robot1/slam");
  options.value().name = "slam";
  options.value().backend = "fake";
  auto node = Node::Create(options.value());
  ASSERT_FALSE(node.ok());
  EXPECT_NE(node.status().message().find("enclave /robot1/slam is not in it"), std::string::npos)
      << node.status().message();
  EXPECT_NE(node.status().message().find("saviour keystore add /nonexistent/keystore /robot1/slam"),
            std::string::npos);
  options.value().enclave = "robot1 slam";
  node = Node::Create(options.value());
  ASSERT_FALSE(node.ok());
  EXPECT_NE(node.status().message().find("not a valid name"), std::string::npos);
  // An enclave that exists: the fake backend refuses rather than run unsecured.
  const auto dir =
      std::filesystem::temp_directory_path() / ("node_fake_security_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir / "enclaves" / "robot1" / "slam");
  options.value().keystore = dir.string();
  options.value().enclave = "/robot1/slam";
  node = Node::Create(options.value());
  std::filesystem::remove_all(dir);
  ASSERT_FALSE(node.ok());
  EXPECT_NE(node.status().message().find("the fake backend has no DDS Security"), std::string::npos)
      << node.status().message();
}

}  // namespace
}  // namespace saviour::dds
