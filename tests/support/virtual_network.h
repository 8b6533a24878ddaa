// VirtualNetwork: hosts in network namespaces on one Ethernet switch (a bridge in its own
// namespace), for tests that need separate machines: multi-host launches, lossy radio links.
// Each host gets 10.77.<subnet>.<i+1>/24 on its eth0 and a multicast route, so DDS discovers
// across it as on a LAN. Needs root (ip netns, nft). Everything is removed on destruction.
#ifndef SAVIOUR_TESTS_SUPPORT_VIRTUAL_NETWORK_H_
#define SAVIOUR_TESTS_SUPPORT_VIRTUAL_NETWORK_H_

#include <string>
#include <vector>

namespace saviour::testing {

class VirtualNetwork {
 public:
  // `subnet` (1..254) keeps concurrent tests apart; host names are up to 6 characters.
  VirtualNetwork(int subnet, std::vector<std::string> hosts);
  ~VirtualNetwork();
  VirtualNetwork(const VirtualNetwork&) = delete;
  VirtualNetwork& operator=(const VirtualNetwork&) = delete;

  // False if the namespaces could not be built (not root, ip/nft missing); see error().
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

  const std::string& Namespace(const std::string& host) const;
  std::string Address(const std::string& host) const;
  // `argv` run inside `host`'s namespace, with the extra environment `env` (NAME=value).
  std::vector<std::string> In(const std::string& host, std::vector<std::string> argv,
                              const std::vector<std::string>& env = {}) const;

  // Drops `percent` % of the UDP packets `host` receives (nftables), e.g. a lossy radio.
  bool SetIncomingLoss(const std::string& host, int percent);
  // Caps what `host` sends to `kbit_per_s` (a tbf queue on its eth0), e.g. a slow radio.
  bool SetOutgoingBandwidth(const std::string& host, int kbit_per_s);
  // Drops every multicast packet `host` receives: discovery must then be unicast.
  bool BlockMulticast(const std::string& host);
  // Drops every UDP packet `host` receives, its own to itself over loopback included.
  bool Deafen(const std::string& host);
  // The ports `host`'s kernel hands out to sockets bound to port 0 (ip_local_port_range).
  bool SetEphemeralPorts(const std::string& host, int low, int high);
  // Lets `host`'s kernel hand out any of them, DDS's too (no ip_local_reserved_ports).
  bool ReleaseReservedPorts(const std::string& host);
  // Packets dropped by the rules above on `host` so far.
  long Dropped(const std::string& host) const;

 private:
  int Index(const std::string& host) const;
  bool Run(const std::string& command);
  bool AddRule(const std::string& host, const std::string& rule);
  bool ReserveDdsPorts(const std::string& ns);

  std::string tag_;
  int subnet_;
  std::vector<std::string> hosts_, namespaces_;
  std::string switch_namespace_;
  bool ok_ = false;
  std::string error_;
};

}  // namespace saviour::testing

#endif  // SAVIOUR_TESTS_SUPPORT_VIRTUAL_NETWORK_H_
