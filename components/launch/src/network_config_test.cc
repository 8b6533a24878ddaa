#include "saviour/launch/network_config.h"

#include <gtest/gtest.h>

namespace saviour::launch {
namespace {

LaunchDescription ThreeHosts() {
  LaunchDescription description;
  description.file = "/m/three_hosts.yaml";
  description.hosts = {{"station", "10.9.0.1"}, {"robot1", "10.9.0.2"}, {"robot2", "10.9.0.3"}};
  return description;
}

TEST(NetworkConfigTest, MulticastOnOneMachineKeepsVendorDefaults) {
  LaunchDescription description;
  const HostNetworkConfig config = MakeHostNetworkConfig(description, "");
  EXPECT_TRUE(config.fastdds_profiles_xml.empty());
  EXPECT_TRUE(config.cyclonedds_xml.empty());
}

TEST(NetworkConfigTest, SharedMemorySizesGoIntoTheFastDdsTransport) {
  LaunchDescription description;
  description.discovery.shm_segment_mb = 256;
  description.discovery.shm_port_queue = 32768;
  const HostNetworkConfig config = MakeHostNetworkConfig(description, "");
  const std::string& xml = config.fastdds_profiles_xml;
  EXPECT_NE(xml.find("<type>SHM</type>\n      <segment_size>268435456</segment_size>\n"
                     "      <port_queue_capacity>32768</port_queue_capacity>"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<transport_id>saviour_shm</transport_id>\n      </userTransports>"),
            std::string::npos);
  EXPECT_EQ(xml.find("interfaceWhiteList"), std::string::npos);  // no host address given
}

TEST(NetworkConfigTest, StaticPeersListEveryHostForBothVendors) {
  LaunchDescription description = ThreeHosts();
  description.discovery.mode = DiscoverySpec::Mode::kStaticPeers;
  description.discovery.udp_only = true;
  const HostNetworkConfig config = MakeHostNetworkConfig(description, "robot1");
  for (const char* address : {"10.9.0.1", "10.9.0.2", "10.9.0.3"}) {
    EXPECT_NE(config.fastdds_profiles_xml.find(std::string("<address>") + address + "</address>"),
              std::string::npos);
    EXPECT_NE(config.cyclonedds_xml.find(std::string("<Peer address=\"") + address + "\"/>"),
              std::string::npos);
  }
  // The host's own address restricts the interface; no shared memory with udp_only.
  EXPECT_NE(config.fastdds_profiles_xml.find("<interfaceWhiteList><address>10.9.0.2"),
            std::string::npos);
  EXPECT_EQ(config.fastdds_profiles_xml.find("SHM"), std::string::npos);
  EXPECT_NE(config.cyclonedds_xml.find("<AllowMulticast>false</AllowMulticast>"),
            std::string::npos);
}

TEST(NetworkConfigTest, DiscoveryServerPointsClientsAtTheServerHost) {
  LaunchDescription description = ThreeHosts();
  description.discovery.mode = DiscoverySpec::Mode::kServer;
  description.discovery.server_host = "station";
  description.discovery.server_port = 11900;
  const HostNetworkConfig config = MakeHostNetworkConfig(description, "robot2");
  EXPECT_NE(config.fastdds_profiles_xml.find("<discoveryProtocol>SUPER_CLIENT"), std::string::npos);
  EXPECT_NE(config.fastdds_profiles_xml.find("<address>10.9.0.1</address><port>11900</port>"),
            std::string::npos);
  EXPECT_TRUE(config.fastdds_server_profiles_xml.empty());  // not the server's host
  const HostNetworkConfig station = MakeHostNetworkConfig(description, "station");
  EXPECT_FALSE(station.fastdds_server_profiles_xml.empty());
  EXPECT_EQ(station.fastdds_server_profiles_xml.find("CLIENT"), std::string::npos);
  const ComponentSpec server = MakeDiscoveryServerComponent(description, "/usr/bin/fds");
  EXPECT_EQ(server.host, "station");
  EXPECT_EQ(server.arguments,
            (std::vector<std::string>{"-i", "0", "-l", "10.9.0.1", "-p", "11900"}));
  EXPECT_TRUE(server.respawn);
}

}  // namespace
}  // namespace saviour::launch
