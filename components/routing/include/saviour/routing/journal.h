// Journal: the must-deliver frames a node still owes, kept on disk until their destination
// acknowledges them, so a restarted routing component (respawn, power loss) loses none and
// keeps numbering each stream where it stopped. An append-only file of records, each with its
// length and CRC-32; Open() replays it, ignores a torn last record, and compacts the file to
// what is still pending. Not thread-safe.
#ifndef SAVIOUR_ROUTING_JOURNAL_H_
#define SAVIOUR_ROUTING_JOURNAL_H_

#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "saviour/dds/status.h"
#include "saviour/routing/frame.h"

namespace saviour::routing {

// One destination's must-deliver stream as the journal remembers it.
struct JournalStream {
  uint32_t epoch = 0;
  uint32_t next_number = 1;
  std::vector<Frame> pending;  // stream_sequence_number set, oldest first
};

class Journal {
 public:
  // Opens (or creates) the journal at `path` and returns what it held.
  static Result<std::unique_ptr<Journal>> Open(const std::string& path,
                                               std::map<std::string, JournalStream>* streams);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // A must-deliver frame was queued (its destination, epoch and number are in the frame).
  Status Added(const Frame& frame);
  // The destination acknowledged `number` of its stream `epoch`.
  Status Settled(const std::string& destination, uint32_t epoch, uint32_t number);

  const std::string& path() const { return path_; }
  uint64_t corrupt_records() const { return corrupt_records_; }

 private:
  Journal(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}
  Status Write(const std::vector<uint8_t>& record);

  std::string path_;
  std::FILE* file_;
  uint64_t corrupt_records_ = 0;
};

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_JOURNAL_H_
