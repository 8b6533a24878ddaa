// Reliable delivery over a lossy link between two hosts, for every vendor pair: two network
// namespaces joined by a veth pair, 20 % of incoming UDP packets dropped in each by nftables
// (this kernel has no tc netem), DDS over UDP only (no shared memory, which would bypass the
// link). Every sample must arrive, in order. Needs root (ip netns, nft).
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "subprocess.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::Subprocess;

const std::string kPeer = std::string(SAVIOUR_TEST_BIN_DIR) + "/dds_peer";

int Sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

// Two namespaces "a" and "b" on 10.77.<n>.1/.2 with `loss_percent` inbound UDP loss each.
class LossyLink {
 public:
  LossyLink(int n, int loss_percent)
      : tag_(std::to_string(getpid() % 100000) + "_" + std::to_string(n)) {
    a_ = "sav_a_" + tag_;
    b_ = "sav_b_" + tag_;
    const std::string va = "sva" + tag_, vb = "svb" + tag_;
    const std::string net = "10.77." + std::to_string(n) + ".";
    ip_a_ = net + "1";
    ip_b_ = net + "2";
    ok_ = Sh("ip netns add " + a_) == 0 && Sh("ip netns add " + b_) == 0 &&
          Sh("ip link add " + va + " type veth peer name " + vb) == 0 &&
          Sh("ip link set " + va + " netns " + a_) == 0 &&
          Sh("ip link set " + vb + " netns " + b_) == 0;
    for (const auto& [ns, dev, ip] : {std::tuple{a_, va, ip_a_}, std::tuple{b_, vb, ip_b_}}) {
      ok_ = ok_ && Sh("ip -n " + ns + " addr add " + ip + "/24 dev " + dev) == 0 &&
            Sh("ip -n " + ns + " link set " + dev + " up") == 0 &&
            Sh("ip -n " + ns + " link set lo up") == 0 &&
            // DDS discovery is multicast: route it over the link.
            Sh("ip -n " + ns + " route add 224.0.0.0/4 dev " + dev) == 0 &&
            Sh("ip netns exec " + ns + " nft add table inet saviour_loss") == 0 &&
            Sh("ip netns exec " + ns +
               " nft add chain inet saviour_loss input '{ type filter hook input priority 0; }'") ==
                0 &&
            Sh("ip netns exec " + ns + " nft add rule inet saviour_loss input iifname " + dev +
               " meta l4proto udp numgen random mod 100 '<' " + std::to_string(loss_percent) +
               " counter drop") == 0;
      // Fast DDS: UDP on the link's address only, no shared memory.
      std::ofstream(ProfilesFile(ns)) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>)" << ip
                                      << R"(</address></interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="saviour_lossy" is_default_profile="true">
    <rtps>
      <userTransports><transport_id>udp</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
)";
    }
  }
  ~LossyLink() {
    Sh("ip netns del " + a_);  // takes the veth pair with it
    Sh("ip netns del " + b_);
    std::remove(ProfilesFile(a_).c_str());
    std::remove(ProfilesFile(b_).c_str());
  }

  bool ok() const { return ok_; }

  // Packets the loss rules dropped so far, both namespaces together.
  long Dropped() const {
    long total = 0;
    for (const auto& ns : {a_, b_}) {
      saviour::testing::Subprocess list({"/usr/sbin/ip", "netns", "exec", ns, "/usr/sbin/nft",
                                         "list", "table", "inet", "saviour_loss"});
      list.Wait(std::chrono::seconds(10));
      const size_t at = list.out().find("packets ");
      if (at != std::string::npos) total += std::stol(list.out().substr(at + 8));
    }
    return total;
  }
  // argv that runs `args` inside namespace `ns` with that host's DDS configuration.
  std::vector<std::string> In(const std::string& ns, std::vector<std::string> args) const {
    std::vector<std::string> argv = {
        "/usr/sbin/ip", "netns",
        "exec",         ns,
        "/usr/bin/env", "FASTRTPS_DEFAULT_PROFILES_FILE=" + ProfilesFile(ns)};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }

 private:
  static std::string ProfilesFile(const std::string& ns) { return "/tmp/" + ns + "_fastdds.xml"; }
  std::string tag_, a_, b_, ip_a_, ip_b_;
  bool ok_ = false;
};

nlohmann::json LastJsonLine(const std::string& out) {
  const size_t start = out.rfind("\n{");
  const std::string line = out.substr(start == std::string::npos ? out.find('{') : start + 1);
  return nlohmann::json::parse(line.substr(0, line.find('\n')));
}

class LossyLinkTest : public ::testing::TestWithParam<std::tuple<std::string, std::string, int>> {};

TEST_P(LossyLinkTest, ReliableDeliversEverySampleInOrderDespiteTwentyPercentLoss) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns and nft";
  const auto& [writer_vendor, reader_vendor, n] = GetParam();
  LossyLink link(n, 20);
  ASSERT_TRUE(link.ok()) << "could not build the namespaces (ip/nft missing?)";
  const std::string domain = std::to_string(50 + n);
  const int kSamples = 300;
  Subprocess sub(
      link.In(link.b(), {kPeer, "sub", "--qos", "events", "--expect", std::to_string(kSamples),
                         "--timeout", "60", "--dds", reader_vendor, "--domain", domain}));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 20s)) << sub.err();
  Subprocess pub(link.In(
      link.a(),
      {kPeer, "pub", "--qos", "events", "--count", std::to_string(kSamples), "--rate", "200",
       "--linger", "60", "--wait-subscribers", "1", "--dds", writer_vendor, "--domain", domain}));
  ASSERT_EQ(sub.Wait(90s), 0) << sub.err();
  auto summary = LastJsonLine(sub.out());
  pub.Signal(SIGTERM);
  pub.Wait(10s);
  EXPECT_EQ(summary["received"], kSamples)
      << writer_vendor << " -> " << reader_vendor << "\npublisher: " << pub.out() << pub.err()
      << "\nsubscriber: " << sub.err();
  EXPECT_TRUE(summary["in_order"]);
  EXPECT_GT(link.Dropped(), 20) << "the link did not lose packets: the test proved nothing";
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, LossyLinkTest,
                         ::testing::Values(std::make_tuple("fastdds", "fastdds", 1),
                                           std::make_tuple("cyclonedds", "cyclonedds", 2),
                                           std::make_tuple("fastdds", "cyclonedds", 3),
                                           std::make_tuple("cyclonedds", "fastdds", 4)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_to_" + std::get<1>(info.param);
                         });

}  // namespace
