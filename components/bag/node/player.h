// `saviour bag play`: publishes a recording's messages, byte for byte, at their original
// timing (scaled by the rate) with the QoS each channel was recorded with, so transient-local
// topics reach late joiners as the live ones did. Optional /clock, looping, a time window,
// topic selection and remapping; space pauses and resumes, 's' steps one message and 'q' quits
// when stdin is a terminal. Play() is called once from one thread.
#ifndef SAVIOUR_BAG_NODE_PLAYER_H_
#define SAVIOUR_BAG_NODE_PLAYER_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "saviour/dds/status.h"

namespace saviour::bag {

struct PlayOptions {
  std::string input;
  std::optional<int> domain;  // publish every channel here (else in its recorded domain)
  double rate = 1.0;
  bool loop = false;
  double start_offset_s = 0;
  std::optional<double> duration_s;
  std::vector<std::string> topics;            // only these (recorded names); empty = all
  std::map<std::string, std::string> remaps;  // recorded name -> published name
  bool clock = false;                         // publish /clock from the bag's time
  double clock_hz = 100;
  double delay_s = 0;       // wait after creating the publishers (discovery) before playing
  double keep_alive_s = 0;  // keep publishing endpoints up this long after the last message
  std::string backend;
  bool quiet = false;
  bool keyboard = true;  // read keys when stdin is a terminal
};

struct PlayStats {
  uint64_t published = 0;
  uint64_t publish_errors = 0;
  int loops = 0;
  // Publish time minus due time of every message, ns (>= 0 unless the clock jumps).
  std::vector<int64_t> lateness_ns;
};

Result<PlayStats> Play(const PlayOptions& options);

}  // namespace saviour::bag

#endif  // SAVIOUR_BAG_NODE_PLAYER_H_
