// An in-process backend for unit tests (cf. LevelDB's memenv): writers and readers of all
// participants in the process meet on a shared bus per domain and topic. It applies the QoS
// rules tests care about — reliability/durability/deadline compatibility, keep-last depth,
// transient-local replay to late joiners, per-instance history — and serialises every sample,
// so (de)serialisation is exercised. No discovery callbacks, no timing policies.
#ifndef SAVIOUR_DDS_SRC_FAKE_BACKEND_H_
#define SAVIOUR_DDS_SRC_FAKE_BACKEND_H_

#include "saviour/dds/backend.h"

namespace saviour::dds {

Backend& FakeBackend();

}  // namespace saviour::dds

#endif  // SAVIOUR_DDS_SRC_FAKE_BACKEND_H_
