// Whether a DDS domain's well-known multicast ports are free for DDS to share.
//
// Both vendors listen for discovery on 7400 + 250 d (and Cyclone for data on 7400 + 250 d + 1),
// the RTPS standard port mapping, with sockets that share the port (SO_REUSEADDR). A socket
// that does not share it, such as another program's socket bound to port 0 that the kernel
// gave a port in its ephemeral range (domains 102 and up), shuts DDS out of that port: Cyclone
// then refuses to create the domain, Fast DDS starts and never hears a peer. This names the
// cause while it lasts (docs/MULTI_HOST.md, "Real machines").
#ifndef SAVIOUR_DDS_DOMAIN_PORTS_H_
#define SAVIOUR_DDS_DOMAIN_PORTS_H_

#include <string>
#include <vector>

namespace saviour::dds {

// The standard mapping's multicast ports of `domain_id`: discovery, then user data.
std::vector<int> DomainMulticastPorts(int domain_id);

// Those of them that a socket which does not share its port holds now. Probes by binding a
// sharing UDP socket to each and closing it at once.
std::vector<int> TakenDomainPorts(int domain_id);

// One sentence for the log naming the taken ports and the remedy; empty when none is taken.
std::string DescribeTakenDomainPorts(int domain_id);

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_DOMAIN_PORTS_H_
