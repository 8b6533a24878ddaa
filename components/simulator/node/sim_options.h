// Simulation options from node parameters (--params-file, -p name:=value); names are the
// option fields, dotted for nested ones: seed, step_s, scan_rate_hz, laser.beams,
// laser.range_noise_stddev_m, drive.max_linear_mps, odometry.linear_scale_stddev,
// battery.capacity_ah, ... (README.md lists them). Pure function; thread-safe.
#ifndef SAVIOUR_SIMULATOR_NODE_SIM_OPTIONS_H_
#define SAVIOUR_SIMULATOR_NODE_SIM_OPTIONS_H_

#include "saviour/dds/parameters.h"
#include "saviour/simulator/simulation.h"

namespace saviour::simulator {

// Starts from `defaults`; an unknown or wrongly typed parameter is an error.
Result<SimulationOptions> SimulationOptionsFromParameters(const dds::Parameters& parameters,
                                                          SimulationOptions defaults);

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_NODE_SIM_OPTIONS_H_
