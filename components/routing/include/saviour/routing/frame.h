// The routing layer's own view of a radio frame (saviour_msgs/msg/RadioFrame without DDS), and
// of one measured link. The node converts both ways; the library never sees DDS types.
#ifndef SAVIOUR_ROUTING_FRAME_H_
#define SAVIOUR_ROUTING_FRAME_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace saviour::routing {

// How a carried topic crosses the air (docs/ROUTING.md). Values are RadioFrame's DELIVERY_*.
enum class DeliveryClass : uint8_t {
  kLatestOnly = 0,   // newest sample only, dropped when stale; no repair
  kReliable = 1,     // every sample, repaired by selective acknowledgements (in memory)
  kMustDeliver = 2,  // every sample, acknowledged end to end, kept on disk until acknowledged
  kControl = 3,      // routing's own traffic: link state and acknowledgements
};

// Flags (RadioFrame_Constants).
inline constexpr uint8_t kFlagAckRequested = 1;
inline constexpr uint8_t kFlagIsAck = 2;
inline constexpr uint8_t kFlagRetransmission = 4;
inline constexpr uint8_t kFlagLinkState = 8;

inline constexpr char kBroadcast[] = "*";

// One radio link as measured by a node.
struct LinkMeasurement {
  std::string neighbour_id;
  float signal_dbm = 0;
  float quality = 0;  // [0, 1] delivery ratio
};

// A node's link state as flooded (LinkReport).
struct LinkState {
  std::string node_id;
  int64_t stamp_ns = 0;
  uint32_t sequence_number = 0;
  std::vector<LinkMeasurement> links;
};

struct Frame {
  int64_t stamp_ns = 0;  // when the source created the payload (mission clock)
  std::string source;
  std::string destination;
  std::string next_hop;
  std::string previous_hop;
  uint32_t sequence_number = 0;  // per source and transmission: duplicate suppression on the way
  uint8_t ttl = 16;
  uint8_t hop_count = 0;
  uint8_t flags = 0;
  DeliveryClass delivery_class = DeliveryClass::kLatestOnly;
  // Reliable classes: the payload's number in the (source, destination, class) stream, from 1;
  // stream_epoch names the stream's incarnation (a restarted source without a journal opens a
  // new one); stream_base is the source's lowest unacknowledged number, so a receiver may
  // treat every lower one as settled.
  uint32_t stream_epoch = 0;
  uint32_t stream_sequence_number = 0;
  uint32_t stream_base = 0;
  // Acknowledgements (kFlagIsAck): every number <= ack_sequence_number arrived, and these above.
  uint32_t ack_sequence_number = 0;
  std::vector<uint32_t> selective_acks;
  std::string inner_topic;
  std::string inner_type;
  std::vector<uint8_t> payload;         // CDR with encapsulation header
  std::optional<LinkState> link_state;  // kFlagLinkState frames: the flooded report

  // Bytes this frame occupies on the air (what the bandwidth cap charges): payload, names and
  // a fixed header, close to its CDR size.
  size_t AirBytes() const;
};

}  // namespace saviour::routing

#endif  // SAVIOUR_ROUTING_FRAME_H_
