#include "shared_memory_cleanup.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>

namespace saviour::launch {
namespace {

namespace fs = std::filesystem;

// Every /dev/shm file some process has mapped.
std::set<std::string> MappedSharedMemory() {
  std::set<std::string> mapped;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator("/proc", error)) {
    const std::string pid = entry.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(entry.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const size_t at = line.find("/dev/shm/");
      if (at != std::string::npos) mapped.insert(fs::path(line.substr(at)).filename().string());
    }
  }
  return mapped;
}

}  // namespace

int CleanStaleFastDdsSharedMemory() {
  if (access("/usr/bin/fastdds", R_OK) == 0 && access("/usr/bin/python3", X_OK) == 0 &&
      std::system("/usr/bin/python3 /usr/bin/fastdds shm clean > /dev/null 2>&1") != 0) {
    std::cerr << "[launch] 'fastdds shm clean' failed\n";
  }
  const std::set<std::string> mapped = MappedSharedMemory();
  int removed = 0;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator("/dev/shm", error)) {
    const std::string name = entry.path().filename();
    if (name.rfind("fastrtps_port", 0) != 0 || name.find('_', 13) != std::string::npos) continue;
    if (fs::exists("/dev/shm/" + name + "_el") || mapped.count(name)) continue;
    fs::remove(entry.path(), error);
    fs::remove("/dev/shm/sem." + name + "_mutex", error);
    ++removed;
  }
  return removed;
}

}  // namespace saviour::launch
