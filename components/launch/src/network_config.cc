#include "saviour/launch/network_config.h"

#include <vector>

namespace saviour::launch {
namespace {

const HostSpec* FindHost(const LaunchDescription& description, const std::string& name) {
  for (const HostSpec& host : description.hosts) {
    if (host.name == name) return &host;
  }
  return nullptr;
}

std::vector<std::string> StaticPeers(const LaunchDescription& description) {
  if (!description.discovery.peers.empty()) return description.discovery.peers;
  std::vector<std::string> peers;
  for (const HostSpec& host : description.hosts) peers.push_back(host.address);
  return peers;
}

// Several components share a host, each with its own participant: unicast discovery must
// probe that many participant ports per peer (Fast DDS's default is 4).
constexpr int kParticipantsPerHost = 32;

// UDP socket buffers: a raw camera frame (230 KB) is larger than Linux's default receive
// buffer (208 KiB), so between hosts most frames lost a fragment and with it the frame. The
// kernel caps the request at net.core.{r,w}mem_max (docs/MULTI_HOST.md).
constexpr int kUdpBufferBytes = 4 << 20;

// The GUID prefix `fast-discovery-server -i 0` takes ("DS" 00 "_EPROSIMA").
constexpr const char* kServerZeroPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";

// `as_client`: in server mode, participants are discovery SUPER_CLIENTs of the server, so
// tools that list everything (topic echo, the launcher's wait_for) see every endpoint.
std::string FastDdsProfile(const LaunchDescription& description, const std::string& address,
                           bool as_client) {
  const DiscoverySpec& discovery = description.discovery;
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      "<!-- Written by saviour launch from " +
      description.file +
      " -->\n"
      "<profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
      "  <transport_descriptors>\n"
      "    <transport_descriptor>\n"
      "      <transport_id>saviour_udp</transport_id>\n"
      "      <type>UDPv4</type>\n"
      "      <sendBufferSize>" +
      std::to_string(kUdpBufferBytes) +
      "</sendBufferSize>\n"
      "      <receiveBufferSize>" +
      std::to_string(kUdpBufferBytes) +
      "</receiveBufferSize>\n"
      "      <maxInitialPeersRange>" +
      std::to_string(kParticipantsPerHost) + "</maxInitialPeersRange>\n";
  // Fast DDS 2.9 clients of a discovery server never match with an interface whitelist (the
  // server's and the clients' locators on the same host stop resolving), so server mode
  // leaves the choice of interface to Fast DDS.
  if (!address.empty() && discovery.mode != DiscoverySpec::Mode::kServer) {
    xml += "      <interfaceWhiteList><address>" + address + "</address></interfaceWhiteList>\n";
  }
  xml += "    </transport_descriptor>\n";
  if (!discovery.udp_only) {
    xml +=
        "    <transport_descriptor>\n"
        "      <transport_id>saviour_shm</transport_id>\n"
        "      <type>SHM</type>\n";
    if (discovery.shm_segment_mb > 0) {
      xml += "      <segment_size>" +
             std::to_string(static_cast<long long>(discovery.shm_segment_mb) << 20) +
             "</segment_size>\n";
    }
    if (discovery.shm_port_queue > 0) {
      xml += "      <port_queue_capacity>" + std::to_string(discovery.shm_port_queue) +
             "</port_queue_capacity>\n";
    }
    xml += "    </transport_descriptor>\n";
  }
  xml +=
      "  </transport_descriptors>\n"
      "  <participant profile_name=\"saviour_launch\" is_default_profile=\"true\">\n"
      "    <rtps>\n";
  if (discovery.mode == DiscoverySpec::Mode::kStaticPeers) {
    xml += "      <builtin>\n        <initialPeersList>\n";
    for (const std::string& peer : StaticPeers(description)) {
      xml += "          <locator><udpv4><address>" + peer + "</address></udpv4></locator>\n";
    }
    xml += "        </initialPeersList>\n      </builtin>\n";
  }
  if (discovery.mode == DiscoverySpec::Mode::kServer && as_client) {
    const HostSpec* server = FindHost(description, discovery.server_host);
    xml += std::string(
               "      <builtin>\n"
               "        <discovery_config>\n"
               "          <discoveryProtocol>SUPER_CLIENT</discoveryProtocol>\n"
               "          <discoveryServersList>\n"
               "            <RemoteServer prefix=\"") +
           kServerZeroPrefix +
           "\">\n"
           "              <metatrafficUnicastLocatorList>\n"
           "                <locator><udpv4><address>" +
           (server ? server->address : "127.0.0.1") + "</address><port>" +
           std::to_string(discovery.server_port) +
           "</port></udpv4></locator>\n"
           "              </metatrafficUnicastLocatorList>\n"
           "            </RemoteServer>\n"
           "          </discoveryServersList>\n"
           "        </discovery_config>\n"
           "      </builtin>\n";
  }
  xml += "      <userTransports>\n        <transport_id>saviour_udp</transport_id>\n";
  if (!discovery.udp_only) xml += "        <transport_id>saviour_shm</transport_id>\n";
  xml +=
      "      </userTransports>\n"
      "      <useBuiltinTransports>false</useBuiltinTransports>\n"
      "    </rtps>\n"
      "  </participant>\n"
      "</profiles>\n";
  return xml;
}

std::string CycloneConfig(const LaunchDescription& description, const std::string& address) {
  const DiscoverySpec& discovery = description.discovery;
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      "<CycloneDDS xmlns=\"https://cdds.io/config\">\n"
      "  <Domain id=\"any\">\n"
      "    <General>\n";
  if (!address.empty()) {
    xml += "      <Interfaces><NetworkInterface address=\"" + address + "\"/></Interfaces>\n";
  }
  if (discovery.mode == DiscoverySpec::Mode::kStaticPeers) {
    xml += "      <AllowMulticast>false</AllowMulticast>\n";
  }
  xml += "    </General>\n";
  if (discovery.mode == DiscoverySpec::Mode::kStaticPeers) {
    xml +=
        "    <Discovery>\n"
        "      <ParticipantIndex>auto</ParticipantIndex>\n"
        "      <MaxAutoParticipantIndex>" +
        std::to_string(kParticipantsPerHost - 1) +
        "</MaxAutoParticipantIndex>\n"
        "      <Peers>\n";
    for (const std::string& peer : StaticPeers(description)) {
      xml += "        <Peer address=\"" + peer + "\"/>\n";
    }
    xml += "      </Peers>\n    </Discovery>\n";
  }
  xml += "  </Domain>\n</CycloneDDS>\n";
  return xml;
}

}  // namespace

HostNetworkConfig MakeHostNetworkConfig(const LaunchDescription& description,
                                        const std::string& host) {
  HostNetworkConfig config;
  const DiscoverySpec& discovery = description.discovery;
  const HostSpec* spec = host.empty() ? nullptr : FindHost(description, host);
  const std::string address = spec ? spec->address : "";
  // Multicast on one machine with shared memory: the vendors' defaults are right.
  const bool defaults = discovery.mode == DiscoverySpec::Mode::kMulticast && !discovery.udp_only &&
                        address.empty() && !discovery.SizesSharedMemory();
  if (defaults) return config;
  config.fastdds_profiles_xml = FastDdsProfile(description, address, /*as_client=*/true);
  config.cyclonedds_xml = CycloneConfig(description, address);
  if (discovery.mode == DiscoverySpec::Mode::kServer && host == discovery.server_host) {
    config.fastdds_server_profiles_xml = FastDdsProfile(description, address, /*as_client=*/false);
  }
  return config;
}

ComponentSpec MakeDiscoveryServerComponent(const LaunchDescription& description,
                                           const std::string& executable) {
  const DiscoverySpec& discovery = description.discovery;
  const HostSpec* server = FindHost(description, discovery.server_host);
  ComponentSpec component;
  component.name = "discovery_server";
  component.executable = executable;
  component.arguments = {"-i", "0",
                         "-l", server ? server->address : "0.0.0.0",
                         "-p", std::to_string(discovery.server_port)};
  component.host = discovery.server_host;
  component.respawn = true;
  component.respawn_max = -1;
  component.location.file = description.file;
  return component;
}

}  // namespace saviour::launch
