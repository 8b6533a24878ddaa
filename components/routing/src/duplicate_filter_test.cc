#include "saviour/routing/duplicate_filter.h"

#include <gtest/gtest.h>

namespace saviour::routing {
namespace {

TEST(DuplicateFilterTest, EachNumberPassesOncePerSource) {
  DuplicateFilter filter(16);
  EXPECT_TRUE(filter.FirstTime("robot1", 1));
  EXPECT_FALSE(filter.FirstTime("robot1", 1));
  EXPECT_TRUE(filter.FirstTime("robot2", 1));  // sources are independent
  EXPECT_TRUE(filter.FirstTime("robot1", 3));
  EXPECT_TRUE(filter.FirstTime("robot1", 2));  // late, but new
  EXPECT_FALSE(filter.FirstTime("robot1", 2));
  EXPECT_FALSE(filter.FirstTime("robot1", 3));
}

TEST(DuplicateFilterTest, SlotsReusedAfterTheWindowMovesAreFresh) {
  DuplicateFilter filter(4);
  for (uint32_t n = 1; n <= 4; ++n) EXPECT_TRUE(filter.FirstTime("a", n));
  EXPECT_TRUE(filter.FirstTime("a", 6));  // slot of 2 is now 6's
  EXPECT_TRUE(filter.FirstTime("a", 5));
  EXPECT_FALSE(filter.FirstTime("a", 6));
}

TEST(DuplicateFilterTest, RestartedSourceIsHeardAgain) {
  DuplicateFilter filter(8);
  for (uint32_t n = 1; n <= 100; ++n) ASSERT_TRUE(filter.FirstTime("a", n));
  EXPECT_TRUE(filter.FirstTime("a", 1));  // far behind: it restarted
  EXPECT_TRUE(filter.FirstTime("a", 2));
  EXPECT_FALSE(filter.FirstTime("a", 2));
}

}  // namespace
}  // namespace saviour::routing
