// The Cyclone DDS backend: Saviour's Participant/Writer/Reader on Eclipse Cyclone DDS 0.10's C
// API. Samples cross it as CDR produced by the same TypeSupport the Fast DDS backend uses,
// through a Saviour sertype/serdata (the approach of ROS 2's rmw_cyclonedds), so both vendors
// put identical bytes, type names and key hashes on the wire.
#ifndef SAVIOUR_DDS_CYCLONEDDS_CYCLONEDDS_BACKEND_H_
#define SAVIOUR_DDS_CYCLONEDDS_CYCLONEDDS_BACKEND_H_

#include "saviour/dds/backend.h"

namespace saviour::dds {

// The process-wide Cyclone DDS backend.
Backend& CycloneDdsBackend();

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_CYCLONEDDS_CYCLONEDDS_BACKEND_H_
