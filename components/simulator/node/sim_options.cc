#include "sim_options.h"

#include <functional>
#include <map>

namespace saviour::simulator {

Result<SimulationOptions> SimulationOptionsFromParameters(const dds::Parameters& parameters,
                                                          SimulationOptions o) {
  // Each known name reads into its field.
  std::map<std::string, std::function<Status(const std::string&)>> fields;
  auto number = [&](const char* name, double* field) {
    fields[name] = [&parameters, field](const std::string& n) {
      auto v = parameters.Get<double>(n, *field);
      if (!v.ok()) {
        return v.status();
      }
      *field = v.value();
      return Status();
    };
  };
  auto integer = [&](const char* name, auto* field) {
    fields[name] = [&parameters, field](const std::string& n) {
      using T = std::remove_pointer_t<decltype(field)>;
      auto v = parameters.Get<T>(n, *field);
      if (!v.ok()) {
        return v.status();
      }
      *field = v.value();
      return Status();
    };
  };
  auto flag = [&](const char* name, bool* field) {
    fields[name] = [&parameters, field](const std::string& n) {
      auto v = parameters.Get<bool>(n, *field);
      if (!v.ok()) {
        return v.status();
      }
      *field = v.value();
      return Status();
    };
  };
  integer("robots", &o.robots);
  integer("seed", &o.seed);
  number("step_s", &o.step_s);
  number("scan_rate_hz", &o.scan_rate_hz);
  number("odometry_rate_hz", &o.odometry_rate_hz);
  number("battery_rate_hz", &o.battery_rate_hz);
  number("radio_rate_hz", &o.radio_rate_hz);
  number("ground_truth_rate_hz", &o.ground_truth_rate_hz);
  number("command_timeout_s", &o.command_timeout_s);
  flag("laser_enabled", &o.laser_enabled);
  flag("radio_enabled", &o.radio_enabled);
  flag("camera_enabled", &o.camera_enabled);
  number("coverage_cell_m", &o.coverage_cell_m);
  integer("laser.beams", &o.laser.beams);
  number("laser.fov_rad", &o.laser.fov_rad);
  number("laser.range_min_m", &o.laser.range_min_m);
  number("laser.range_max_m", &o.laser.range_max_m);
  number("laser.range_noise_stddev_m", &o.laser.range_noise_stddev_m);
  number("laser.mount_forward_m", &o.laser.mount_forward_m);
  number("drive.max_linear_mps", &o.drive.max_linear_mps);
  number("drive.max_angular_radps", &o.drive.max_angular_radps);
  number("drive.max_linear_accel_mps2", &o.drive.max_linear_accel_mps2);
  number("drive.max_angular_accel_radps2", &o.drive.max_angular_accel_radps2);
  number("drive.radius_m", &o.drive.radius_m);
  number("odometry.linear_scale_stddev", &o.odometry.linear_scale_stddev);
  number("odometry.angular_scale_stddev", &o.odometry.angular_scale_stddev);
  number("odometry.linear_stddev_m_per_sqrt_m", &o.odometry.linear_stddev_m_per_sqrt_m);
  number("odometry.yaw_stddev_rad_per_sqrt_m", &o.odometry.yaw_stddev_rad_per_sqrt_m);
  number("odometry.yaw_stddev_rad_per_sqrt_rad", &o.odometry.yaw_stddev_rad_per_sqrt_rad);
  integer("camera.width", &o.camera.width);
  integer("camera.height", &o.camera.height);
  number("camera.horizontal_fov_rad", &o.camera.horizontal_fov_rad);
  number("camera.height_m", &o.camera.height_m);
  number("camera.mount_forward_m", &o.camera.mount_forward_m);
  number("camera.max_range_m", &o.camera.max_range_m);
  number("camera.image_rate_hz", &o.camera.image_rate_hz);
  number("camera.compressed_rate_hz", &o.camera.compressed_rate_hz);
  number("camera.ambient", &o.camera.ambient);
  number("camera.light_range_m", &o.camera.light_range_m);
  number("battery.capacity_ah", &o.battery.capacity_ah);
  number("battery.initial_fraction", &o.battery.initial_fraction);
  number("battery.idle_power_w", &o.battery.idle_power_w);
  number("battery.drive_power_w_per_mps", &o.battery.drive_power_w_per_mps);
  number("battery.turn_power_w_per_radps", &o.battery.turn_power_w_per_radps);
  number("battery.full_voltage_v", &o.battery.full_voltage_v);
  number("battery.empty_voltage_v", &o.battery.empty_voltage_v);

  for (const auto& [name, value] : parameters.values()) {
    auto it = fields.find(name);
    if (it == fields.end()) {
      return Status::Error("unknown simulator parameter '" + name + "'");
    }
    if (Status s = it->second(name); !s.ok()) {
      return s;
    }
  }
  if (Status s = Validate(o); !s.ok()) {
    return s;
  }
  return o;
}

}  // namespace saviour::simulator
