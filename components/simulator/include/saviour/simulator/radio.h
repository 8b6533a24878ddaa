// Radio propagation after USARSim's Wireless Simulation Server (WSS):
//   S = P0 - 10 n log10(d / d0) - min(walls, Wmax) * WAF       [dBm]
// with walls counted by intersecting the straight line between the two nodes with the world's
// wall, obstacle and closed-door segments (debris does not count). Distances below d0 give P0.
// Immutable after construction; const methods are safe to call concurrently.
#ifndef SAVIOUR_SIMULATOR_RADIO_H_
#define SAVIOUR_SIMULATOR_RADIO_H_

#include <random>
#include <vector>

#include "saviour/simulator/geometry.h"
#include "saviour/simulator/segment_index.h"
#include "saviour/simulator/world.h"

namespace saviour::simulator {

// The model's formula alone.
double WssSignalDbm(const RadioParameters& radio, double distance_m, int walls);

// Probability in [0, 1] that a frame gets through at `signal_dbm`: 0 below the cutoff, then a
// linear ramp to 1 over lossy_margin_db.
double DeliveryRatio(const RadioParameters& radio, double signal_dbm);

class RadioModel {
 public:
  // `index` must outlive the model.
  RadioModel(const RadioParameters& radio, const SegmentIndex& index)
      : radio_(radio), index_(index) {}

  // Walls between a and b that the model counts (before the Wmax cap).
  int WallsBetween(const Vec2& a, const Vec2& b) const;
  // Noise-free signal between a and b.
  double SignalDbm(const Vec2& a, const Vec2& b) const;

  // One measurement round for n nodes: signal_dbm and delivery_ratio get n*n row-major entries
  // ([i*n + j]: transmitter i, receiver j). Each directed pair gets its own Gaussian noise
  // (noise_stddev_db) from `rng`; the diagonal is 0 dBm and ratio 1.
  void Measure(const std::vector<Vec2>& nodes, std::mt19937_64* rng, std::vector<float>* signal_dbm,
               std::vector<float>* delivery_ratio) const;

  const RadioParameters& parameters() const { return radio_; }

 private:
  RadioParameters radio_;
  const SegmentIndex& index_;
};

}  // namespace saviour::simulator

#endif  // SAVIOUR_SIMULATOR_RADIO_H_
