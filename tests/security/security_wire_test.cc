// What DDS Security puts on the wire: two hosts in network namespaces, DDS over UDP only (no
// shared memory, which would bypass the link), and a packet capture (an AF_PACKET socket
// opened inside host b's namespace) of everything b receives. A publisher on host a sends
// RobotStatus samples whose robot_id is a marker string; without security the marker and the
// type name (endpoint discovery) cross the wire in clear, with security neither does, while
// the samples still arrive. Needs root (ip netns). Domain 44, subnets 10.77.110-113.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <poll.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "json_lines.h"
#include "subprocess.h"
#include "virtual_network.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using saviour::testing::LastJsonLine;
using saviour::testing::RunProcess;
using saviour::testing::Subprocess;
using saviour::testing::VirtualNetwork;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kPeer = std::string(SAVIOUR_TEST_BIN_DIR) + "/dds_peer";
const std::string kMarker = "SaviourWireMarker7391";
const std::string kTypeName = "saviour_msgs::msg::dds_::RobotStatus_";

// Captures every frame arriving in (or leaving) network namespace `ns` on a thread of its own.
class Capture {
 public:
  explicit Capture(const std::string& ns) {
    std::atomic<int> ready{0};
    thread_ = std::thread([this, ns, &ready] {
      const int ns_fd = open(("/var/run/netns/" + ns).c_str(), O_RDONLY);
      if (ns_fd < 0 || setns(ns_fd, CLONE_NEWNET) != 0) {
        ready = -1;
        return;
      }
      close(ns_fd);
      fd_ = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
      ready = fd_ >= 0 ? 1 : -1;
      if (fd_ < 0) return;
      std::vector<char> frame(70000);
      while (!stop_) {
        pollfd p{fd_, POLLIN, 0};
        if (poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = recv(fd_, frame.data(), frame.size(), 0);
        if (n <= 0) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        bytes_.append(frame.data(), static_cast<size_t>(n));
        ++frames_;
      }
      close(fd_);
    });
    while (ready == 0) std::this_thread::sleep_for(1ms);
    ok_ = ready == 1;
  }
  ~Capture() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return ok_; }
  bool Contains(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    return bytes_.find(text) != std::string::npos;
  }
  size_t bytes() {
    std::lock_guard<std::mutex> lock(mutex_);
    return bytes_.size();
  }
  int frames() {
    std::lock_guard<std::mutex> lock(mutex_);
    return frames_;
  }

 private:
  std::thread thread_;
  std::atomic<bool> stop_{false};
  bool ok_ = false;
  int fd_ = -1;
  std::mutex mutex_;
  std::string bytes_;
  int frames_ = 0;
};

class SecurityWireTest : public ::testing::TestWithParam<std::tuple<std::string, bool, int>> {
 protected:
  static void SetUpTestSuite() {
    keystore_ =
        (fs::temp_directory_path() / ("saviour_wire_ks_" + std::to_string(getpid()))).string();
    fs::remove_all(keystore_);
    auto create = RunProcess({kSaviour, "keystore", "create", keystore_}, 60s);
    ASSERT_EQ(create.exit_code, 0) << create.err;
    auto add = RunProcess(
        {kSaviour, "keystore", "add", keystore_, "/robot1/navigation", "/robot2/navigation"}, 60s);
    ASSERT_EQ(add.exit_code, 0) << add.err;
  }
  static void TearDownTestSuite() { fs::remove_all(keystore_); }
  static std::string keystore_;
};
std::string SecurityWireTest::keystore_;

TEST_P(SecurityWireTest, PayloadAndEndpointDiscoveryAreHiddenOnlyWhenSecured) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns";
  const auto& [vendor, secured, subnet] = GetParam();
  VirtualNetwork network(subnet, {"a", "b"});
  ASSERT_TRUE(network.ok()) << network.error();
  // Fast DDS: UDP on the host's address only (its default adds shared memory).
  std::vector<std::string> profiles;
  for (const char* host : {"a", "b"}) {
    const std::string path = "/tmp/" + network.Namespace(host) + "_wire_fastdds.xml";
    std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>)"
                        << network.Address(host) << R"(</address></interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="saviour_wire" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>udp</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
)";
    profiles.push_back(path);
  }
  auto in = [&](const std::string& host, std::vector<std::string> args,
                const std::string& enclave) {
    args.insert(args.end(), {"--dds", vendor, "--domain", "44"});
    if (secured) args.insert(args.end(), {"--keystore", keystore_, "--enclave", enclave});
    return network.In(host, args,
                      {"FASTRTPS_DEFAULT_PROFILES_FILE=" + profiles[host == "a" ? 0 : 1]});
  };
  Capture capture(network.Namespace("b"));
  ASSERT_TRUE(capture.ok()) << "cannot open an AF_PACKET socket in " << network.Namespace("b");
  const int kSamples = 20;
  Subprocess sub(in("b",
                    {kPeer, "sub", "--topic", "/robot1/status", "--qos", "events", "--expect",
                     std::to_string(kSamples), "--timeout", "60"},
                    "/robot2/navigation"));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 30s)) << sub.err();
  Subprocess pub(in(
      "a",
      {kPeer, "pub", "--topic", "/robot1/status", "--qos", "events", "--robots", kMarker, "--count",
       std::to_string(kSamples), "--rate", "20", "--linger", "30", "--wait-subscribers", "1"},
      "/robot1/navigation"));
  ASSERT_EQ(sub.Wait(90s), 0) << sub.err();
  pub.Signal(SIGTERM);
  pub.Wait(10s);
  capture.Stop();
  for (const auto& path : profiles) std::remove(path.c_str());
  const auto summary = LastJsonLine(sub.out());
  ASSERT_EQ(summary["received"], kSamples)
      << "publisher: " << pub.err() << "\nsubscriber: " << sub.err();
  EXPECT_GT(capture.frames(), 20) << "the capture saw no traffic: it proves nothing";
  if (secured) {
    EXPECT_FALSE(capture.Contains(kMarker)) << "a secured payload crossed the wire in clear";
    // Endpoint discovery is encrypted too. (Topic names still cross in clear inside the
    // permissions document of the authentication handshake: docs/SECURITY.md.)
    EXPECT_FALSE(capture.Contains(kTypeName)) << "endpoint discovery crossed the wire in clear";
  } else {
    EXPECT_TRUE(capture.Contains(kMarker)) << "the capture missed the plain payload";
    EXPECT_TRUE(capture.Contains(kTypeName));
  }
  std::printf("%s %s: %d frames, %zu bytes captured\n", vendor.c_str(),
              secured ? "secured" : "plain", capture.frames(), capture.bytes());
}

INSTANTIATE_TEST_SUITE_P(Vendors, SecurityWireTest,
                         ::testing::Values(std::make_tuple("fastdds", false, 110),
                                           std::make_tuple("fastdds", true, 111),
                                           std::make_tuple("cyclonedds", false, 112),
                                           std::make_tuple("cyclonedds", true, 113)),
                         [](const auto& test) {
                           return std::get<0>(test.param) +
                                  (std::get<1>(test.param) ? "_secured" : "_plain");
                         });

}  // namespace
