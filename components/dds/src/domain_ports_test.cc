#include "saviour/dds/domain_ports.h"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace saviour::dds {
namespace {

// A UDP socket on `port`, sharing it or not; -1 if the port could not be had.
int BindUdp(int port, bool share) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  const int on = 1;
  if (share) setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

TEST(DomainPortsTest, TheStandardMappingsMulticastPorts) {
  EXPECT_EQ(DomainMulticastPorts(0), (std::vector<int>{7400, 7401}));
  EXPECT_EQ(DomainMulticastPorts(196), (std::vector<int>{56400, 56401}));
}

// Domain 232 (65400, 65401) is used by no test.
TEST(DomainPortsTest, NamesAPortHeldBySocketThatDoesNotShareIt) {
  EXPECT_TRUE(TakenDomainPorts(232).empty());
  EXPECT_EQ(DescribeTakenDomainPorts(232), "");
  const int exclusive = BindUdp(65400, false);
  const int shared = BindUdp(65401, true);  // as DDS's own sockets: no obstacle
  if (exclusive < 0 || shared < 0) GTEST_SKIP() << "ports 65400-65401 are in use here";
  EXPECT_EQ(TakenDomainPorts(232), std::vector<int>{65400});
  const std::string said = DescribeTakenDomainPorts(232);
  EXPECT_NE(said.find("UDP port 65400 of domain 232 is held"), std::string::npos) << said;
  EXPECT_NE(said.find("will not discover peers through it"), std::string::npos) << said;
  close(exclusive);
  close(shared);
  EXPECT_TRUE(TakenDomainPorts(232).empty());
}

}  // namespace
}  // namespace saviour::dds
