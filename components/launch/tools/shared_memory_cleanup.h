// Removes Fast DDS shared-memory files that no live process uses. A component killed with
// SIGKILL cannot remove its own; Fast DDS's `fastdds shm clean` removes those whose lock file
// is free, and this also removes port segments that lost their lock file (left when a
// respawned participant took over a dead one's port and then exited cleanly) and that no
// process maps. Files of live participants, of any program, are left alone.
#ifndef SAVIOUR_LAUNCH_TOOLS_SHARED_MEMORY_CLEANUP_H_
#define SAVIOUR_LAUNCH_TOOLS_SHARED_MEMORY_CLEANUP_H_

namespace saviour::launch {

// Returns the number of files removed by the second step.
int CleanStaleFastDdsSharedMemory();

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_TOOLS_SHARED_MEMORY_CLEANUP_H_
