// A Cyclone DDS sertype/serdata pair that carries samples as the CDR bytes a Saviour
// TypeSupport produces. Internal to the Cyclone backend.
#ifndef SAVIOUR_DDS_CYCLONEDDS_CYCLONE_SERDATA_H_
#define SAVIOUR_DDS_CYCLONEDDS_CYCLONE_SERDATA_H_

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>

#include <vector>

#include "saviour/dds/type_support.h"

namespace saviour::dds::cyclone {

struct Sertype {
  ddsi_sertype c;  // first: Cyclone casts between the two
  const TypeSupport* type;
};

struct Serdata {
  ddsi_serdata c;  // first: Cyclone casts between the two
  // RTPS payload with encapsulation header (empty for keys), zero-padded to a multiple of 4
  // so references handed to the protocol can cover the alignment bytes.
  std::vector<uint8_t> bytes;
  size_t size = 0;           // the payload's size, without the padding
  std::vector<uint8_t> key;  // big-endian key fields (keyed types)
  ddsi_keyhash_t keyhash{};
};

// A new sertype for `type` (which must outlive it); hand it to dds_create_topic_sertype.
Sertype* NewSertype(const TypeSupport& type);

// A serdata holding `sample` serialised; nullptr if serialisation fails. Refcount 1.
Serdata* SerdataFromSample(const Sertype* sertype, const void* sample);

}  // namespace saviour::dds::cyclone

#endif  // SAVIOUR_DDS_CYCLONEDDS_CYCLONE_SERDATA_H_
