// Battery: charge drains with an idle load plus a load proportional to speed and turn rate;
// voltage falls linearly from full to empty with the charge. An empty battery stops the robot
// (the simulation commands zero velocity). Not thread-safe.
#ifndef SAVIOUR_SIMULATOR_BATTERY_H_
#define SAVIOUR_SIMULATOR_BATTERY_H_

namespace saviour::simulator {

struct BatteryOptions {
  double capacity_ah = 21.6;      // P2AT: three 12 V 7.2 Ah lead-acid packs
  double initial_fraction = 1.0;  // charge at start, [0, 1]
  double idle_power_w = 20.0;     // electronics, sensors, radio
  double drive_power_w_per_mps = 40.0;
  double turn_power_w_per_radps = 10.0;
  double full_voltage_v = 12.8;
  double empty_voltage_v = 11.0;
};

class Battery {
 public:
  explicit Battery(const BatteryOptions& options);

  // Drains for dt_s at the given true speeds.
  void Drain(double dt_s, double linear_mps, double angular_radps);

  double charge_ah() const { return charge_ah_; }
  double capacity_ah() const { return options_.capacity_ah; }
  double fraction() const { return charge_ah_ / options_.capacity_ah; }  // [0, 1]
  double voltage_v() const;
  double current_a() const { return current_a_; }  // drawn in the last Drain, >= 0
  bool empty() const { return charge_ah_ <= 0; }

 private:
  BatteryOptions options_;
  double charge_ah_;
  double current_a_ = 0;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_BATTERY_H_
