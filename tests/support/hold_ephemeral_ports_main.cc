// hold_ephemeral_ports --give-back N -- COMMAND [ARG...]
//
// Plays a host whose other programs have taken every port the kernel hands out: binds UDP
// sockets to port 0 until none is left, closes N of them (ports no DDS domain listens on, so
// the command still has a few for its own port-0 sockets), then runs COMMAND, which inherits
// the rest. Whether COMMAND's DDS can still bind its domain's well-known ports then depends
// only on which ports the kernel kept out of its ephemeral range.
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

// The RTPS port mapping gives domain d the ports 7400 + 250 d + {0, 1, 10 + 2 p, 11 + 2 p};
// offsets 150-249 would need a 70th participant.
bool NoDdsPort(int port) { return port >= 7400 && (port - 7400) % 250 >= 150; }

int Fail(const std::string& what) {
  std::fprintf(stderr, "hold_ephemeral_ports: %s: %s\n", what.c_str(), std::strerror(errno));
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || std::string(argv[1]) != "--give-back" || std::string(argv[3]) != "--") {
    std::fprintf(stderr, "usage: hold_ephemeral_ports --give-back N -- COMMAND [ARG...]\n");
    return 2;
  }
  int give_back = std::atoi(argv[2]);
  // As many files as allowed; a test narrows the range (VirtualNetwork::SetEphemeralPorts) to
  // fit, Linux's default of 28232 ports may not.
  rlimit files{};
  if (getrlimit(RLIMIT_NOFILE, &files) != 0) return Fail("getrlimit");
  files.rlim_cur = files.rlim_max;
  if (setrlimit(RLIMIT_NOFILE, &files) != 0) return Fail("setrlimit");

  int held = 0;
  std::vector<int> returnable;
  while (true) {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) return Fail("socket (more ports than files allowed?)");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0) {
      if (errno != EADDRINUSE) return Fail("bind");
      close(fd);
      break;  // the kernel has no ephemeral port left
    }
    socklen_t length = sizeof(address);
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      return Fail("getsockname");
    }
    ++held;
    if (NoDdsPort(ntohs(address.sin_port))) returnable.push_back(fd);
  }
  for (; give_back > 0 && !returnable.empty(); --give_back, --held) {
    close(returnable.back());
    returnable.pop_back();
  }
  std::fprintf(stderr, "hold_ephemeral_ports: holding %d ports\n", held);
  execvp(argv[4], argv + 4);
  return Fail(std::string("exec ") + argv[4]);
}
