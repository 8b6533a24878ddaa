#include "saviour/dds/domain_ports.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>

namespace saviour::dds {
namespace {

// True when binding a socket that shares its port fails because one that does not holds it.
bool HeldWithoutSharing(int port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;  // cannot tell; DDS will report what it finds itself
  const int on = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
  setsockopt(fd, SOL_SOCKET, SO_REUSEPORT, &on, sizeof(on));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  const bool held = bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 &&
                    errno == EADDRINUSE;
  close(fd);
  return held;
}

bool InEphemeralRange(int port) {
  std::ifstream range("/proc/sys/net/ipv4/ip_local_port_range");
  int low = 0, high = -1;
  range >> low >> high;
  return port >= low && port <= high;
}

}  // namespace

std::vector<int> DomainMulticastPorts(int domain_id) {
  const int base = 7400 + 250 * domain_id;
  return {base, base + 1};
}

std::vector<int> TakenDomainPorts(int domain_id) {
  std::vector<int> taken;
  for (int port : DomainMulticastPorts(domain_id)) {
    if (port <= 65535 && HeldWithoutSharing(port)) taken.push_back(port);
  }
  return taken;
}

std::string DescribeTakenDomainPorts(int domain_id) {
  const std::vector<int> taken = TakenDomainPorts(domain_id);
  if (taken.empty()) return "";
  const bool one = taken.size() == 1;
  std::string ports;
  for (int port : taken) ports += (ports.empty() ? "" : " and ") + std::to_string(port);
  return std::string(one ? "UDP port " : "UDP ports ") + ports + " of domain " +
         std::to_string(domain_id) +
         (one ? " is held by a socket that does not share it"
              : " are held by sockets that do not share them") +
         ", so DDS cannot listen there and will not discover peers through " +
         (one ? "it" : "them") +
         (InEphemeralRange(taken.front())
              ? " (the kernel's ephemeral range: use a domain id of 101 or lower, or run "
                "scripts/reserve-dds-ports as root; docs/MULTI_HOST.md)"
              : "");
}

}  // namespace saviour::dds
