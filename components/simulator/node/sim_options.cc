#include "sim_options.h"

namespace saviour::simulator {

Result<SimulationOptions> SimulationOptionsFromParameters(const dds::Parameters& parameters,
                                                          SimulationOptions o) {
  dds::ParameterBindings fields;
  fields.Bind("robots", &o.robots);
  fields.Bind("seed", &o.seed);
  fields.Bind("step_s", &o.step_s);
  fields.Bind("scan_rate_hz", &o.scan_rate_hz);
  fields.Bind("odometry_rate_hz", &o.odometry_rate_hz);
  fields.Bind("battery_rate_hz", &o.battery_rate_hz);
  fields.Bind("radio_rate_hz", &o.radio_rate_hz);
  fields.Bind("ground_truth_rate_hz", &o.ground_truth_rate_hz);
  fields.Bind("command_timeout_s", &o.command_timeout_s);
  fields.Bind("laser_enabled", &o.laser_enabled);
  fields.Bind("radio_enabled", &o.radio_enabled);
  fields.Bind("camera_enabled", &o.camera_enabled);
  fields.Bind("coverage_cell_m", &o.coverage_cell_m);
  fields.Bind("laser.beams", &o.laser.beams);
  fields.Bind("laser.fov_rad", &o.laser.fov_rad);
  fields.Bind("laser.range_min_m", &o.laser.range_min_m);
  fields.Bind("laser.range_max_m", &o.laser.range_max_m);
  fields.Bind("laser.range_noise_stddev_m", &o.laser.range_noise_stddev_m);
  fields.Bind("laser.mount_forward_m", &o.laser.mount_forward_m);
  fields.Bind("drive.max_linear_mps", &o.drive.max_linear_mps);
  fields.Bind("drive.max_angular_radps", &o.drive.max_angular_radps);
  fields.Bind("drive.max_linear_accel_mps2", &o.drive.max_linear_accel_mps2);
  fields.Bind("drive.max_angular_accel_radps2", &o.drive.max_angular_accel_radps2);
  fields.Bind("drive.radius_m", &o.drive.radius_m);
  fields.Bind("odometry.linear_scale_stddev", &o.odometry.linear_scale_stddev);
  fields.Bind("odometry.angular_scale_stddev", &o.odometry.angular_scale_stddev);
  fields.Bind("odometry.linear_stddev_m_per_sqrt_m", &o.odometry.linear_stddev_m_per_sqrt_m);
  fields.Bind("odometry.yaw_stddev_rad_per_sqrt_m", &o.odometry.yaw_stddev_rad_per_sqrt_m);
  fields.Bind("odometry.yaw_stddev_rad_per_sqrt_rad", &o.odometry.yaw_stddev_rad_per_sqrt_rad);
  fields.Bind("camera.width", &o.camera.width);
  fields.Bind("camera.height", &o.camera.height);
  fields.Bind("camera.horizontal_fov_rad", &o.camera.horizontal_fov_rad);
  fields.Bind("camera.height_m", &o.camera.height_m);
  fields.Bind("camera.mount_forward_m", &o.camera.mount_forward_m);
  fields.Bind("camera.max_range_m", &o.camera.max_range_m);
  fields.Bind("camera.image_rate_hz", &o.camera.image_rate_hz);
  fields.Bind("camera.compressed_rate_hz", &o.camera.compressed_rate_hz);
  fields.Bind("camera.ambient", &o.camera.ambient);
  fields.Bind("camera.light_range_m", &o.camera.light_range_m);
  fields.Bind("battery.capacity_ah", &o.battery.capacity_ah);
  fields.Bind("battery.initial_fraction", &o.battery.initial_fraction);
  fields.Bind("battery.idle_power_w", &o.battery.idle_power_w);
  fields.Bind("battery.drive_power_w_per_mps", &o.battery.drive_power_w_per_mps);
  fields.Bind("battery.turn_power_w_per_radps", &o.battery.turn_power_w_per_radps);
  fields.Bind("battery.full_voltage_v", &o.battery.full_voltage_v);
  fields.Bind("battery.empty_voltage_v", &o.battery.empty_voltage_v);

  if (Status s = fields.Apply(parameters, "simulator"); !s.ok()) {
    return s;
  }
  if (Status s = Validate(o); !s.ok()) {
    return s;
  }
  return o;
}

}  // namespace saviour::simulator
