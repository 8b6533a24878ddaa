// `saviour bag record`: subscribes to every topic that matches the selection as publishers of it
// appear in the chosen domains, and writes the CDR payloads, exactly as received, to MCAP with
// their schemas and QoS. DDS callbacks only queue samples; one writer thread compresses and
// writes, so a slow disk shows up as a growing queue (and, past its limit, counted drops), never
// as a stalled DDS receive thread. Run() is called once from one thread.
#ifndef SAVIOUR_BAG_NODE_RECORDER_H_
#define SAVIOUR_BAG_NODE_RECORDER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "qos_metadata.h"
#include "saviour/bag/mcap.h"

namespace saviour::bag {

struct RecordOptions {
  std::string output;  // FILE.mcap; with splitting FILE_0.mcap, FILE_1.mcap, ...
  std::vector<int> domains = {0};
  std::vector<std::string> topics;  // ROS names; empty with all = false means all as well
  bool all = false;
  std::string regex;    // record topics whose ROS name matches (ECMAScript)
  std::string exclude;  // ... and do not match this
  std::string backend;  // "" = $SAVIOUR_DDS or fastdds
  WriterOptions writer;
  uint64_t max_file_bytes = 0;               // split when a file reaches this size (0 = never)
  double max_file_duration_s = 0;            // split after this much recorded time (0 = never)
  double flush_interval_s = 1.0;             // a crash loses at most this much
  size_t max_queue_bytes = size_t{1} << 30;  // beyond this, samples are dropped and counted
  std::optional<double> duration_s;          // stop after this long (else on SIGINT/SIGTERM)
  bool quiet = false;
};

struct RecordStats {
  uint64_t messages = 0;
  uint64_t bytes = 0;    // payload bytes
  uint64_t dropped = 0;  // queue full
  uint64_t lost = 0;     // best-effort gaps the DDS readers saw
  int topics = 0;
  std::vector<std::string> files;
};

// Records until SIGINT/SIGTERM or options.duration_s; returns what was recorded, or an error
// that prevented recording (bad options, cannot create the file, DDS refused).
Result<RecordStats> Record(const RecordOptions& options);

}  // namespace saviour::bag

#endif  // SAVIOUR_BAG_NODE_RECORDER_H_
