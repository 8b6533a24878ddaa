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

std::vector<double> AmortisedTotals(const std::vector<StageTimings>& timings) {
  double loop_sum = 0.0;
  for (const StageTimings& t : timings) loop_sum += t.loop_ms;
  const double loop_mean = timings.empty() ? 0.0 : loop_sum / timings.size();
  std::vector<double> totals;
  totals.reserve(timings.size());
  for (const StageTimings& t : timings) totals.push_back(t.total_ms - t.loop_ms + loop_mean);
  return totals;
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
                          {"total", &StageTimings::total_ms},
                          {"total_cpu", &StageTimings::total_cpu_ms}};
  std::string out = "stage        median_ms  p99_ms    max_ms\n";
  auto row = [&out](const char* name, const std::vector<double>& v) {
    char buf[128];
    std::snprintf(buf, sizeof(buf), "%-12s %-10.4f %-9.4f %.4f\n", name, Quantile(v, 0.5),
                  Quantile(v, 0.99), v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()));
    out += buf;
  };
  for (const Stage& s : stages) {
    std::vector<double> v;
    v.reserve(t.size());
    for (const StageTimings& x : t) v.push_back(x.*(s.field));
    row(s.name, v);
  }
  row("amortised", AmortisedTotals(t));
  return out;
}

}  // namespace saviour::slam
