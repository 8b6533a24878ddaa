#include <cstdlib>

#include "../cyclonedds/cyclonedds_backend.h"
#include "../fastdds/fastdds_backend.h"
#include "fake_backend.h"
#include "saviour/dds/backend.h"

namespace saviour::dds {

Result<Backend*> GetBackend(const std::string& name) {
  std::string chosen = name;
  if (chosen.empty() && std::getenv("SAVIOUR_DDS") != nullptr) chosen = std::getenv("SAVIOUR_DDS");
  if (chosen.empty() || chosen == "fastdds") return &FastDdsBackend();
  if (chosen == "cyclonedds") return &CycloneDdsBackend();
  if (chosen == "fake") return &FakeBackend();
  return Status::Error("unknown DDS backend '" + chosen +
                       "' (SAVIOUR_DDS or --dds: fastdds, cyclonedds, fake)");
}

}  // namespace saviour::dds
