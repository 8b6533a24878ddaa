#include "virtual_network.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "subprocess.h"

namespace saviour::testing {

VirtualNetwork::VirtualNetwork(int subnet, std::vector<std::string> hosts)
    : tag_(std::to_string(getpid() % 100000) + "_" + std::to_string(subnet)),
      subnet_(subnet),
      hosts_(std::move(hosts)) {
  if (geteuid() != 0) {
    error_ = "needs root for ip netns and nft";
    return;
  }
  switch_namespace_ = "sav_sw_" + tag_;
  ok_ = Run("ip netns add " + switch_namespace_) &&
        Run("ip -n " + switch_namespace_ + " link add br0 type bridge mcast_snooping 0") &&
        Run("ip -n " + switch_namespace_ + " link set br0 up");
  for (size_t i = 0; i < hosts_.size() && ok_; ++i) {
    const std::string ns = "sav_" + hosts_[i] + "_" + tag_;
    namespaces_.push_back(ns);
    // Interface names are limited to 15 characters.
    const std::string port = "sv" + std::to_string(subnet_) + "p" + std::to_string(i);
    ok_ = Run("ip netns add " + ns) &&
          Run("ip link add " + port + " type veth peer name eth0 netns " + ns) &&
          Run("ip link set " + port + " netns " + switch_namespace_) &&
          Run("ip -n " + switch_namespace_ + " link set " + port + " master br0 up") &&
          Run("ip -n " + ns + " addr add " + Address(hosts_[i]) + "/24 dev eth0") &&
          Run("ip -n " + ns + " link set eth0 up") && Run("ip -n " + ns + " link set lo up") &&
          // DDS discovery is multicast: route it over the LAN.
          Run("ip -n " + ns + " route add 224.0.0.0/4 dev eth0") && ReserveDdsPorts(ns) &&
          Run("ip netns exec " + ns + " nft add table inet saviour_test") &&
          Run("ip netns exec " + ns +
              " nft add chain inet saviour_test input '{ type filter hook input priority 0; }'");
  }
}

VirtualNetwork::~VirtualNetwork() {
  for (const std::string& ns : namespaces_) Run("ip netns del " + ns);
  if (!switch_namespace_.empty()) Run("ip netns del " + switch_namespace_);  // with the bridge
}

bool VirtualNetwork::Run(const std::string& command) {
  if (std::system((command + " 2>/dev/null").c_str()) == 0) return true;
  if (error_.empty()) error_ = "failed: " + command;
  return false;
}

bool VirtualNetwork::ReserveDdsPorts(const std::string& ns) {
  // A namespace starts with no reserved ports; give it the ones scripts/reserve-dds-ports kept
  // from this namespace's ephemeral range, so no host's own socket takes a DDS port first.
  std::ifstream in("/proc/sys/net/ipv4/ip_local_reserved_ports");
  std::string reserved;
  std::getline(in, reserved);
  if (reserved.empty()) return true;
  return Run("ip netns exec " + ns + " sysctl -qw net.ipv4.ip_local_reserved_ports=" + reserved);
}

int VirtualNetwork::Index(const std::string& host) const {
  for (size_t i = 0; i < hosts_.size(); ++i) {
    if (hosts_[i] == host) return static_cast<int>(i);
  }
  throw std::invalid_argument("VirtualNetwork: no host " + host);
}

const std::string& VirtualNetwork::Namespace(const std::string& host) const {
  return namespaces_.at(Index(host));
}

std::string VirtualNetwork::Address(const std::string& host) const {
  return "10.77." + std::to_string(subnet_) + "." + std::to_string(Index(host) + 1);
}

std::vector<std::string> VirtualNetwork::In(const std::string& host, std::vector<std::string> argv,
                                            const std::vector<std::string>& env) const {
  std::vector<std::string> full = {"/usr/sbin/ip", "netns", "exec", Namespace(host),
                                   "/usr/bin/env"};
  full.insert(full.end(), env.begin(), env.end());
  full.insert(full.end(), argv.begin(), argv.end());
  return full;
}

bool VirtualNetwork::AddRule(const std::string& host, const std::string& rule) {
  return Run("ip netns exec " + Namespace(host) + " nft add rule inet saviour_test input " + rule);
}

bool VirtualNetwork::SetIncomingLoss(const std::string& host, int percent) {
  return AddRule(host, "iifname eth0 meta l4proto udp numgen random mod 100 '<' " +
                           std::to_string(percent) + " counter drop");
}

bool VirtualNetwork::SetOutgoingBandwidth(const std::string& host, int kbit_per_s) {
  // Burst of about 10 ms at the rate (at least a jumbo frame); 200 ms of queue before drops.
  const int burst_bytes = std::max(9000, kbit_per_s * 1000 / 8 / 100);
  return Run("ip netns exec " + Namespace(host) + " tc qdisc replace dev eth0 root tbf rate " +
             std::to_string(kbit_per_s) + "kbit burst " + std::to_string(burst_bytes) +
             " latency 200ms");
}

bool VirtualNetwork::BlockMulticast(const std::string& host) {
  return AddRule(host, "iifname eth0 ip daddr 224.0.0.0/4 counter drop");
}

bool VirtualNetwork::Deafen(const std::string& host) {
  return AddRule(host, "meta l4proto udp counter drop");
}

bool VirtualNetwork::SetEphemeralPorts(const std::string& host, int low, int high) {
  return Run("ip netns exec " + Namespace(host) + " sysctl -qw net.ipv4.ip_local_port_range='" +
             std::to_string(low) + " " + std::to_string(high) + "'");
}

bool VirtualNetwork::ReleaseReservedPorts(const std::string& host) {
  return Run("ip netns exec " + Namespace(host) + " sysctl -qw net.ipv4.ip_local_reserved_ports=");
}

long VirtualNetwork::Dropped(const std::string& host) const {
  Subprocess list({"/usr/sbin/ip", "netns", "exec", Namespace(host), "/usr/sbin/nft", "list",
                   "table", "inet", "saviour_test"});
  list.Wait(std::chrono::seconds(10));
  long total = 0;
  const std::string& out = list.out();
  for (size_t at = out.find("packets "); at != std::string::npos;
       at = out.find("packets ", at + 8)) {
    total += std::stol(out.substr(at + 8));
  }
  return total;
}

}  // namespace saviour::testing
