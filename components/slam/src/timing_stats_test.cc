#include "saviour/slam/timing_stats.h"

#include <gtest/gtest.h>

namespace saviour::slam {
namespace {

StageTimings Scan(double total_ms, double loop_ms) {
  StageTimings t;
  t.total_ms = total_ms;
  t.loop_ms = loop_ms;
  return t;
}

TEST(TimingStatsTest, QuantilesByNearestRank) {
  EXPECT_EQ(Quantile({}, 0.5), 0.0);
  EXPECT_EQ(Quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_EQ(Quantile({1, 2, 3, 4}, 0.99), 4.0);
}

// Three scans of 1 ms, one of which also spent 9 ms on a loop closure: amortised, each
// carries a quarter of those 9 ms.
TEST(TimingStatsTest, TheLoopClosureIsSpreadOverEveryScan) {
  const std::vector<double> amortised =
      AmortisedTotals({Scan(1, 0), Scan(10, 9), Scan(1, 0), Scan(1, 0)});
  ASSERT_EQ(amortised.size(), 4u);
  for (double ms : amortised) EXPECT_DOUBLE_EQ(ms, 3.25);
  EXPECT_TRUE(AmortisedTotals({}).empty());
  EXPECT_NE(FormatTimingTable({Scan(10, 9)}).find("amortised"), std::string::npos);
}

}  // namespace
}  // namespace saviour::slam
