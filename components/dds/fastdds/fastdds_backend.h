// The Fast DDS backend: Saviour's Participant/Writer/Reader on eProsima Fast DDS 2.x's DCPS
// API. The only code in the tree that includes Fast DDS headers (besides the baseline bench).
#ifndef SAVIOUR_DDS_FASTDDS_FASTDDS_BACKEND_H_
#define SAVIOUR_DDS_FASTDDS_FASTDDS_BACKEND_H_

#include "saviour/dds/backend.h"

namespace saviour::dds {

// The process-wide Fast DDS backend.
Backend& FastDdsBackend();

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_FASTDDS_FASTDDS_BACKEND_H_
