#include "shared_memory_cleanup.h"

#include <unistd.h>

#include <cstdlib>
#include <iostream>

namespace saviour::launch {

void CleanStaleFastDdsSharedMemory() {
  if (access("/usr/bin/fastdds", R_OK) != 0 || access("/usr/bin/python3", X_OK) != 0) return;
  if (std::system("/usr/bin/python3 /usr/bin/fastdds shm clean > /dev/null 2>&1") != 0) {
    std::cerr << "[launch] 'fastdds shm clean' failed; stale /dev/shm/fastrtps_* files may "
                 "remain\n";
  }
}

}  // namespace saviour::launch
