// Reliable delivery over a lossy link between two hosts, for every vendor pair: two network
// namespaces on a virtual switch, 20 % of incoming UDP packets dropped in each by nftables
// (this kernel has no tc netem), DDS over UDP only (no shared memory, which would bypass the
// link). Every sample must arrive, in order. A host that hears nothing must still stop, and
// one whose other programs hold every ephemeral port must still start DDS on a domain whose
// ports lie in that range (scripts/reserve-dds-ports). Needs root (ip netns, nft).
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "json_lines.h"
#include "subprocess.h"
#include "virtual_network.h"

namespace {

using namespace std::chrono_literals;
using saviour::testing::LastJsonLine;
using saviour::testing::Subprocess;
using saviour::testing::VirtualNetwork;

const std::string kPeer = std::string(SAVIOUR_TEST_BIN_DIR) + "/dds_peer";
const std::string kHoldPorts = std::string(SAVIOUR_TEST_BIN_DIR) + "/hold_ephemeral_ports";

// Hosts "a" and "b" on one switch with `loss_percent` inbound UDP loss each, and a Fast DDS
// profile per host: UDP on the host's address only.
class LossyLink {
 public:
  LossyLink(int n, int loss_percent) : network_(n, {"a", "b"}) {
    ok_ = network_.ok() && network_.SetIncomingLoss("a", loss_percent) &&
          network_.SetIncomingLoss("b", loss_percent);
    for (const char* host : {"a", "b"}) {
      std::ofstream(ProfilesFile(host)) << R"(<?xml version="1.0" encoding="UTF-8" ?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList><address>)" << network_.Address(host)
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
    for (const char* host : {"a", "b"}) std::remove(ProfilesFile(host).c_str());
  }

  bool ok() const { return ok_; }
  std::string error() const { return network_.error(); }
  long Dropped() const { return network_.Dropped("a") + network_.Dropped("b"); }
  // argv that runs `args` on `host` with that host's DDS configuration.
  std::vector<std::string> In(const std::string& host, std::vector<std::string> args) const {
    return network_.In(host, std::move(args),
                       {"FASTRTPS_DEFAULT_PROFILES_FILE=" + ProfilesFile(host)});
  }

 private:
  std::string ProfilesFile(const std::string& host) const {
    return "/tmp/" + network_.Namespace(host) + "_fastdds.xml";
  }
  VirtualNetwork network_;
  bool ok_ = false;
};

class LossyLinkTest : public ::testing::TestWithParam<std::tuple<std::string, std::string, int>> {};

TEST_P(LossyLinkTest, ReliableDeliversEverySampleInOrderDespiteTwentyPercentLoss) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns and nft";
  const auto& [writer_vendor, reader_vendor, n] = GetParam();
  LossyLink link(n, 20);
  ASSERT_TRUE(link.ok()) << "could not build the namespaces: " << link.error();
  const std::string domain = std::to_string(50 + n);
  const int kSamples = 300;
  Subprocess sub(
      link.In("b", {kPeer, "sub", "--qos", "events", "--expect", std::to_string(kSamples),
                    "--timeout", "60", "--dds", reader_vendor, "--domain", domain}));
  ASSERT_TRUE(sub.WaitForOutput("subscribed", 20s)) << sub.err();
  Subprocess pub(link.In("a", {kPeer, "pub", "--qos", "events", "--count", std::to_string(kSamples),
                               "--rate", "200", "--linger", "60", "--wait-subscribers", "1",
                               "--dds", writer_vendor, "--domain", domain}));
  ASSERT_EQ(sub.Wait(90s), 0) << sub.err();
  auto summary = LastJsonLine(sub.out());
  pub.Signal(SIGTERM);
  pub.Wait(10s);
  EXPECT_EQ(summary["received"], kSamples)
      << writer_vendor << " -> " << reader_vendor << "\npublisher: " << pub.out() << pub.err()
      << "\nsubscriber: " << sub.err() << "\nsummary: " << summary.dump();
  EXPECT_TRUE(summary["in_order"]);
  EXPECT_GT(link.Dropped(), 20) << "the link did not lose packets: the test proved nothing";
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, LossyLinkTest,
                         ::testing::Values(std::make_tuple("fastdds", "fastdds", 1),
                                           std::make_tuple("cyclonedds", "cyclonedds", 2),
                                           std::make_tuple("fastdds", "cyclonedds", 3),
                                           std::make_tuple("cyclonedds", "fastdds", 4)),
                         [](const auto& test) {
                           return std::get<0>(test.param) + "_to_" + std::get<1>(test.param);
                         });

// A host that hears nothing at all, not even itself, must still be able to stop: Cyclone's
// default receive threads wait for a datagram they send themselves, so its node hung on exit
// until the backend chose one polling receive thread.
TEST(DeafHostTest, NodesStopWhenEveryIncomingPacketIsDropped) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns and nft";
  VirtualNetwork network(5, {"deaf"});
  ASSERT_TRUE(network.ok()) << network.error();
  ASSERT_TRUE(network.Deafen("deaf"));
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    SCOPED_TRACE(vendor);
    Subprocess sub(network.In("deaf", {kPeer, "sub", "--qos", "events", "--expect", "1",
                                       "--timeout", "2", "--dds", vendor, "--domain", "55"}));
    EXPECT_EQ(sub.Wait(30s), 0) << "still running 30 s after a 2 s wait, or failed: " << sub.err();
    EXPECT_EQ(LastJsonLine(sub.out())["received"], 0);
  }
  EXPECT_GT(network.Dropped("deaf"), 0) << "nothing was dropped: the test proved nothing";
}

// Host "busy" on a network of its own, whose kernel hands out only the 1000 ports 56000-56999,
// round domain 196's (56400-56519: in Linux's ephemeral range), so that holding all of them
// fits the allowed number of open files. The host keeps the reservation scripts/test made
// (VirtualNetwork copies it) unless a test releases it.
class BusyHostTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns";
  }
  void StartHost(int subnet) {
    network_ = std::make_unique<VirtualNetwork>(subnet, std::vector<std::string>{"busy"});
    ASSERT_TRUE(network_->ok()) << network_->error();
    ASSERT_TRUE(network_->SetEphemeralPorts("busy", 56000, 56999)) << network_->error();
  }
  // `shell` runs on the host after hold_ephemeral_ports took every port it can get but 64.
  std::vector<std::string> WhileEveryPortIsHeld(const std::string& shell) const {
    return network_->In("busy", {kHoldPorts, "--give-back", "64", "--", "/bin/sh", "-c", shell});
  }
  std::unique_ptr<VirtualNetwork> network_;
};

// With the reservation the held sockets leave domain 196's ports alone: both vendors deliver.
TEST_F(BusyHostTest, DdsStartsOnAHighDomainWhileEveryEphemeralPortIsTaken) {
  ASSERT_NO_FATAL_FAILURE(StartHost(6));
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    SCOPED_TRACE(vendor);
    const std::string on_domain = " --dds " + vendor + " --domain 196 --qos events";
    Subprocess pair(WhileEveryPortIsHeld(
        kPeer + " pub --count 20 --rate 20 --wait-subscribers 1 --linger 2" + on_domain +
        " >/dev/null & " + kPeer + " sub --expect 20 --timeout 30" + on_domain +
        "; status=$?; wait; exit $status"));
    EXPECT_EQ(pair.Wait(60s), 0) << pair.err();
    EXPECT_NE(pair.err().find("holding "), std::string::npos) << "took no ports: proved nothing";
    EXPECT_EQ(LastJsonLine(pair.out())["received"], 20) << pair.out() << pair.err();
    EXPECT_EQ(pair.err().find("held by"), std::string::npos) << pair.err();
  }
}

// Without it the held sockets include domain 196's multicast ports, and each vendor's
// participant must say so (Cyclone fails to start, Fast DDS starts deaf) rather than wait in
// silence.
TEST_F(BusyHostTest, AParticipantShutOutOfItsPortsSaysWhy) {
  ASSERT_NO_FATAL_FAILURE(StartHost(7));
  ASSERT_TRUE(network_->ReleaseReservedPorts("busy")) << network_->error();
  for (const std::string vendor : {"fastdds", "cyclonedds"}) {
    SCOPED_TRACE(vendor);
    Subprocess sub(WhileEveryPortIsHeld(kPeer + " sub --timeout 1 --domain 196 --dds " + vendor));
    sub.Wait(60s);
    EXPECT_NE(sub.err().find("UDP ports 56400 and 56401 of domain 196 are held"), std::string::npos)
        << sub.err();
  }
}

}  // namespace
