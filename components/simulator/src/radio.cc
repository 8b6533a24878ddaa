#include "saviour/simulator/radio.h"

#include <algorithm>
#include <cmath>

namespace saviour::simulator {

double WssSignalDbm(const RadioParameters& radio, double distance_m, int walls) {
  const double d = std::max(distance_m, radio.d0_m);
  return radio.p0_dbm - 10.0 * radio.path_loss_exponent * std::log10(d / radio.d0_m) -
         std::min(walls, radio.max_walls) * radio.wall_attenuation_db;
}

double DeliveryRatio(const RadioParameters& radio, double signal_dbm) {
  if (signal_dbm < radio.cutoff_dbm) {
    return 0.0;
  }
  return std::min(1.0, (signal_dbm - radio.cutoff_dbm) / radio.lossy_margin_db);
}

int RadioModel::WallsBetween(const Vec2& a, const Vec2& b) const {
  return index_.CountCrossings(a, b, [](SurfaceKind kind) { return kind != SurfaceKind::kDebris; });
}

double RadioModel::SignalDbm(const Vec2& a, const Vec2& b) const {
  return WssSignalDbm(radio_, (b - a).norm(), WallsBetween(a, b));
}

void RadioModel::Measure(const std::vector<Vec2>& nodes, std::mt19937_64* rng,
                         std::vector<float>* signal_dbm, std::vector<float>* delivery_ratio) const {
  const size_t n = nodes.size();
  signal_dbm->assign(n * n, 0.0f);
  delivery_ratio->assign(n * n, 1.0f);
  std::normal_distribution<double> noise(0.0, radio_.noise_stddev_db);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const double truth = SignalDbm(nodes[i], nodes[j]);  // symmetric: computed once
      for (size_t k : {i * n + j, j * n + i}) {
        const double measured = radio_.noise_stddev_db > 0 ? truth + noise(*rng) : truth;
        (*signal_dbm)[k] = static_cast<float>(measured);
        (*delivery_ratio)[k] = static_cast<float>(DeliveryRatio(radio_, measured));
      }
    }
  }
}

}  // namespace saviour::simulator
