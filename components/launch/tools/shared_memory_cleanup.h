// Removes the shared-memory files of Fast DDS participants that no longer exist (a component
// killed with SIGKILL cannot remove its own), with Fast DDS's own `fastdds shm clean`, which
// checks each file's lock so that live participants of any program keep theirs. Port
// segments a dead participant shared with a later one can outlive both (they have no lock
// of their own); removing those by guesswork broke live participants of other programs, so
// they are left alone.
#ifndef SAVIOUR_LAUNCH_TOOLS_SHARED_MEMORY_CLEANUP_H_
#define SAVIOUR_LAUNCH_TOOLS_SHARED_MEMORY_CLEANUP_H_

namespace saviour::launch {

void CleanStaleFastDdsSharedMemory();

}  // namespace saviour::launch

#endif  // SAVIOUR_LAUNCH_TOOLS_SHARED_MEMORY_CLEANUP_H_
