#include "saviour/simulator/battery.h"

#include <algorithm>
#include <cmath>

namespace saviour::simulator {

Battery::Battery(const BatteryOptions& options)
    : options_(options),
      charge_ah_(options.capacity_ah * std::clamp(options.initial_fraction, 0.0, 1.0)) {}

void Battery::Drain(double dt_s, double linear_mps, double angular_radps) {
  const double power_w = options_.idle_power_w +
                         options_.drive_power_w_per_mps * std::abs(linear_mps) +
                         options_.turn_power_w_per_radps * std::abs(angular_radps);
  current_a_ = charge_ah_ > 0 ? power_w / voltage_v() : 0;
  charge_ah_ = std::max(0.0, charge_ah_ - current_a_ * dt_s / 3600.0);
}

double Battery::voltage_v() const {
  return options_.empty_voltage_v +
         (options_.full_voltage_v - options_.empty_voltage_v) * fraction();
}

}  // namespace saviour::simulator
