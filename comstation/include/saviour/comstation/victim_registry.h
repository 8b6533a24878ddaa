// VictimRegistry: the station's list of victims, fused from every robot's VictimReports.
//
// Reports with the same victim_id update their victim; a report with a new id joins the
// nearest known victim within fuse_radius_m, else starts a new one. A victim's position is the
// confidence-weighted mean of its reports' latest positions; its confidence combines the
// reports as independent evidence, 1 - prod(1 - c), and is 1 once the operator confirms it.
// JPEG snapshots are written to photos_dir as <station id>-<n>.jpg (at most max_photos each).
// A rejected victim stays in the registry (so later reports of it stay rejected).
// Not thread-safe; the station guards it with its own lock.
#ifndef SAVIOUR_COMSTATION_VICTIM_REGISTRY_H_
#define SAVIOUR_COMSTATION_VICTIM_REGISTRY_H_

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "saviour/comstation/geometry.h"
#include "saviour/dds/status.h"

namespace saviour::comstation {

struct VictimObservation {
  std::string report_id;  // VictimReport.victim_id
  std::string robot_id;
  Vec2 position;          // map frame
  double confidence = 0;  // [0, 1]
  uint32_t evidence = 0;
  std::string detector;
  int64_t stamp_ns = 0;
  std::vector<uint8_t> jpeg;  // empty: no snapshot
};

enum class VictimStatus { kReported, kConfirmed, kRejected };
const char* VictimStatusName(VictimStatus status);

struct Victim {
  std::string id;  // station id: "V1", "V2", ...
  Vec2 position = Vec2::Zero();
  double confidence = 0;
  uint32_t evidence = 0;
  std::string detector;  // the latest report's
  std::set<std::string> robots;
  std::map<std::string, VictimObservation> reports;  // latest per report id (no jpeg kept)
  std::vector<std::string> photos;                   // file names under photos_dir
  VictimStatus status = VictimStatus::kReported;
  int64_t first_seen_ns = 0, last_seen_ns = 0;
  uint64_t revision = 0;  // increases with every change (for deltas)
};

struct VictimRegistryOptions {
  double fuse_radius_m = 1.0;
  std::string photos_dir;  // "" = do not save photos
  size_t max_photos = 8;
};

struct VictimUpdate {
  std::string victim_id;  // station id
  bool created = false;
  std::string photo;  // file name written, or ""
};

class VictimRegistry {
 public:
  explicit VictimRegistry(VictimRegistryOptions options);

  // Fuses one report. Errors: non-finite position or confidence, empty report id. A failed
  // photo write is logged in `warning` and does not fail the report.
  Result<VictimUpdate> Add(const VictimObservation& observation, std::string* warning = nullptr);
  // Operator decisions; errors for an unknown id.
  Status Confirm(const std::string& victim_id);
  Status Reject(const std::string& victim_id);

  const Victim* Find(const std::string& victim_id) const;
  const std::map<std::string, Victim>& victims() const { return victims_; }
  size_t Count(VictimStatus status) const;
  uint64_t revision() const { return revision_; }
  const VictimRegistryOptions& options() const { return options_; }

 private:
  void Recompute(Victim& victim);
  VictimRegistryOptions options_;
  std::map<std::string, Victim> victims_;
  std::map<std::string, std::string> report_to_victim_;
  int next_id_ = 1;
  uint64_t revision_ = 0;
};

// True if `bytes` start like a JPEG (SOI marker).
bool LooksLikeJpeg(const std::vector<uint8_t>& bytes);

}  // namespace saviour::comstation

#endif  // SAVIOUR_COMSTATION_VICTIM_REGISTRY_H_
