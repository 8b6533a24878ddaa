#include "saviour/slam/timing_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace saviour::slam {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k =
      std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  return v[k];
}

std::string FormatTimingTable(const std::vector<StageTimings>& t) {
  struct Stage {
    const char* name;
    double StageTimings::*field;
  };
  const Stage stages[] = {{"extract", &StageTimings::extract_ms},
                          {"rotation", &StageTimings::rotation_ms},
                          {"translation", &StageTimings::translation_ms},
                          {"refine", &StageTimings::refine_ms},
                          {"map", &StageTimings::map_ms},
                          {"loop", &StageTimings::loop_ms},
                          {"total", &StageTimings::total_ms}};
  std::string out = "stage        median_ms  p99_ms    max_ms\n";
  for (const Stage& s : stages) {
    std::vector<double> v;
    v.reserve(t.size());
    for (const StageTimings& x : t) v.push_back(x.*(s.field));
    char buf[128];
    std::snprintf(buf, sizeof(buf), "%-12s %-10.4f %-9.4f %.4f\n", s.name, Quantile(v, 0.5),
                  Quantile(v, 0.99), v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
    out += buf;
  }
  return out;
}

}  // namespace saviour::slam
