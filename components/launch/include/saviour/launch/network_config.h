// Turns a launch file's `discovery:` section into what each DDS vendor reads on one host:
// a Fast DDS XML profile (FASTRTPS_DEFAULT_PROFILES_FILE), a Cyclone DDS configuration
// (CYCLONEDDS_URI) and, on the discovery server's host, the server's own profile. Pure.
#ifndef SAVIOUR_LAUNCH_NETWORK_CONFIG_H_
#define SAVIOUR_LAUNCH_NETWORK_CONFIG_H_

#include <string>

#include "saviour/launch/launch_description.h"

namespace saviour::launch {

struct HostNetworkConfig {
  std::string fastdds_profiles_xml;  // "" = vendor defaults
  std::string cyclonedds_xml;        // "" = vendor defaults
  // Transports only, for `fast-discovery-server` itself (server mode, its host only).
  std::string fastdds_server_profiles_xml;
};

// `host` is the name given with --host ("" when the whole launch runs on one machine).
HostNetworkConfig MakeHostNetworkConfig(const LaunchDescription& description,
                                        const std::string& host);

// The discovery server as a component of `description.discovery.server_host` (kServer only).
ComponentSpec MakeDiscoveryServerComponent(const LaunchDescription& description,
                                           const std::string& executable);

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_NETWORK_CONFIG_H_
