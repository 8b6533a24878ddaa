// How a channel's QoS is written into MCAP channel metadata and read back for replay, and how
// the recorder names the profile of a discovered topic. Discovery only tells a writer's
// reliability and durability (history depth is not on the wire), so the profile is the one
// docs/TOPICS.md gives the topic's name when that agrees with what was discovered, else the
// first profile with the discovered reliability and durability. Pure functions.
#ifndef SAVIOUR_BAG_NODE_QOS_METADATA_H_
#define SAVIOUR_BAG_NODE_QOS_METADATA_H_

#include <map>
#include <string>

#include "saviour/dds/qos.h"

namespace saviour::bag {

// The profile for a topic whose writers offer `reliable` / `transient_local`.
dds::QosProfile InferProfile(const std::string& ros_topic, bool reliable, bool transient_local,
                             const dds::QosProfileSet& profiles);

// Adds "qos_profile" and the profile's fields ("qos.reliability", "qos.depth", ...).
void PutQos(const dds::QosProfile& qos, std::map<std::string, std::string>* metadata);

// The QoS recorded in `metadata`: the named profile's fields as recorded; a channel without
// QoS metadata (another recorder's file) gets reliable, volatile, keep_last 10.
dds::QosProfile QosFromMetadata(const std::map<std::string, std::string>& metadata);

}  // namespace saviour::bag

#endif  // SAVIOUR_BAG_NODE_QOS_METADATA_H_
