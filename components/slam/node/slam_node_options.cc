#include "slam_node_options.h"

#include <cmath>
#include <functional>
#include <map>

#include "saviour/slam/slam_option_names.h"

namespace saviour::slam {

Result<SlamNodeOptions> SlamNodeOptionsFromParameters(const dds::Parameters& parameters,
                                                      SlamNodeOptions o) {
  std::map<std::string, std::function<Status(const std::string&)>> own;
  auto number = [&](const char* name, double* field, double min) {
    own[name] = [&parameters, field, min](const std::string& n) {
      auto v = parameters.Get<double>(n, *field);
      if (!v.ok()) return v.status();
      if (!std::isfinite(v.value()) || v.value() < min) {
        return Status::Error("parameter '" + n + "' must be a number >= " + std::to_string(min));
      }
      *field = v.value();
      return Status();
    };
  };
  auto integer = [&](const char* name, int* field, int min) {
    own[name] = [&parameters, field, min](const std::string& n) {
      auto v = parameters.Get<int>(n, *field);
      if (!v.ok()) return v.status();
      if (v.value() < min) {
        return Status::Error("parameter '" + n + "' must be an integer >= " + std::to_string(min));
      }
      *field = v.value();
      return Status();
    };
  };
  integer("expected_beams", &o.scan_check.expected_beams, 0);
  number("max_nan_fraction", &o.scan_check.max_nan_fraction, 0.0);
  number("segment_map_period_s", &o.segment_map_period_s, 0.01);
  number("trajectory_period_s", &o.trajectory_period_s, 0.01);
  number("trajectory_min_spacing_m", &o.trajectory_min_spacing_m, 0.0);
  number("warn_period_s", &o.warn_period_s, 0.0);
  number("odometry_wait_s", &o.odometry_wait_s, 0.0);
  integer("max_pending_scans", &o.max_pending_scans, 1);
  number("time_jump_s", &o.time_jump_s, 0.0);

  for (const auto& [name, value] : parameters.values()) {
    if (name == "use_sim_time") continue;
    if (auto it = own.find(name); it != own.end()) {
      if (Status s = it->second(name); !s.ok()) return s;
      continue;
    }
    OptionKind kind;
    if (!SlamOptionKind(name, &kind)) {
      return Status::Error(
          "unknown SLAM parameter '" + name +
          "' (node parameters: expected_beams, max_nan_fraction, "
          "segment_map_period_s, trajectory_period_s, trajectory_min_spacing_m, "
          "warn_period_s, odometry_wait_s, max_pending_scans, time_jump_s; SLAM options: "
          "components/slam/README.md)");
    }
    double v = 0.0;
    if (kind == OptionKind::kFlag) {
      auto b = parameters.Get<bool>(name, false);
      if (!b.ok()) return b.status();
      v = b.value() ? 1.0 : 0.0;
    } else {
      auto d = parameters.Get<double>(name, 0.0);
      if (!d.ok()) return d.status();
      v = d.value();
      if (kind == OptionKind::kInteger && v != std::round(v)) {
        return Status::Error("parameter '" + name + "' must be an integer");
      }
    }
    if (!SetSlamOption(name, v, &o.slam)) {
      return Status::Error("parameter '" + name + "': value out of range");
    }
  }
  return o;
}

}  // namespace saviour::slam
