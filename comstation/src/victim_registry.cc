#include "saviour/comstation/victim_registry.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

namespace saviour::comstation {

const char* VictimStatusName(VictimStatus status) {
  switch (status) {
    case VictimStatus::kReported:
      return "reported";
    case VictimStatus::kConfirmed:
      return "confirmed";
    case VictimStatus::kRejected:
      return "rejected";
  }
  return "unknown";
}

bool LooksLikeJpeg(const std::vector<uint8_t>& bytes) {
  return bytes.size() > 4 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

VictimRegistry::VictimRegistry(VictimRegistryOptions options) : options_(std::move(options)) {}

void VictimRegistry::Recompute(Victim& victim) {
  Vec2 sum = Vec2::Zero();
  double weight = 0, miss = 1.0;
  victim.evidence = 0;
  for (const auto& [id, r] : victim.reports) {
    const double w = std::max(r.confidence, 1e-3);
    sum += w * r.position;
    weight += w;
    miss *= 1.0 - std::clamp(r.confidence, 0.0, 1.0);
    victim.evidence |= r.evidence;
  }
  if (weight > 0) victim.position = sum / weight;
  victim.confidence = victim.status == VictimStatus::kConfirmed ? 1.0 : 1.0 - miss;
  victim.revision = ++revision_;
}

Result<VictimUpdate> VictimRegistry::Add(const VictimObservation& o, std::string* warning) {
  if (o.report_id.empty()) return Status::Error("victim report without a victim_id");
  if (!IsFinite(o.position) || !std::isfinite(o.confidence)) {
    return Status::Error("victim report " + o.report_id +
                         " has a non-finite position or confidence");
  }
  if (o.confidence < 0 || o.confidence > 1) {
    return Status::Error("victim report " + o.report_id + " has confidence " +
                         std::to_string(o.confidence) + " outside [0, 1]");
  }
  VictimUpdate update;
  auto known = report_to_victim_.find(o.report_id);
  if (known != report_to_victim_.end()) {
    update.victim_id = known->second;
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [id, v] : victims_) {
      const double d = (v.position - o.position).norm();
      if (d <= options_.fuse_radius_m && d < best) {
        best = d;
        update.victim_id = id;
      }
    }
    if (update.victim_id.empty()) {
      update.victim_id = "V" + std::to_string(next_id_++);
      update.created = true;
      Victim v;
      v.id = update.victim_id;
      v.first_seen_ns = o.stamp_ns;
      victims_[v.id] = v;
    }
    report_to_victim_[o.report_id] = update.victim_id;
  }
  Victim& v = victims_[update.victim_id];
  VictimObservation stored = o;
  stored.jpeg.clear();
  v.reports[o.report_id] = stored;
  v.robots.insert(o.robot_id);
  v.detector = o.detector;
  v.last_seen_ns = std::max(v.last_seen_ns, o.stamp_ns);
  if (!o.jpeg.empty() && !options_.photos_dir.empty() && v.photos.size() < options_.max_photos) {
    if (!LooksLikeJpeg(o.jpeg)) {
      if (warning) *warning = "snapshot of " + o.report_id + " is not a JPEG; not saved";
    } else {
      std::error_code ec;
      std::filesystem::create_directories(options_.photos_dir, ec);
      const std::string name = v.id + "-" + std::to_string(v.photos.size() + 1) + ".jpg";
      const std::filesystem::path path = std::filesystem::path(options_.photos_dir) / name;
      std::ofstream out(path, std::ios::binary);
      out.write(reinterpret_cast<const char*>(o.jpeg.data()),
                static_cast<std::streamsize>(o.jpeg.size()));
      out.close();
      if (!out) {
        if (warning) *warning = "cannot write " + path.string();
      } else {
        v.photos.push_back(name);
        update.photo = name;
      }
    }
  }
  Recompute(v);
  return update;
}

Status VictimRegistry::Confirm(const std::string& victim_id) {
  auto it = victims_.find(victim_id);
  if (it == victims_.end()) return Status::Error("unknown victim '" + victim_id + "'");
  it->second.status = VictimStatus::kConfirmed;
  Recompute(it->second);
  return Status();
}

Status VictimRegistry::Reject(const std::string& victim_id) {
  auto it = victims_.find(victim_id);
  if (it == victims_.end()) return Status::Error("unknown victim '" + victim_id + "'");
  it->second.status = VictimStatus::kRejected;
  Recompute(it->second);
  return Status();
}

const Victim* VictimRegistry::Find(const std::string& victim_id) const {
  auto it = victims_.find(victim_id);
  return it == victims_.end() ? nullptr : &it->second;
}

size_t VictimRegistry::Count(VictimStatus status) const {
  size_t n = 0;
  for (const auto& [id, v] : victims_) n += v.status == status;
  return n;
}

}  // namespace saviour::comstation
