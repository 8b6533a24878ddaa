#include "saviour/victim_detection/victim_tracker.h"

#include <gtest/gtest.h>

namespace saviour::victims {
namespace {

constexpr int64_t kSecond = 1'000'000'000;

Observation At(double x, double y, double confidence = 0.9) {
  return {{x, y}, confidence, kEvidenceUpperBody, 2.0, "test"};
}

TEST(VictimTrackerTest, RepeatedDetectionsBecomeOneVictimReportedWhenProbableAndDefinite) {
  VictimTracker tracker("robot1", {});
  std::vector<std::string> reported;
  for (int frame = 0; frame < 20; ++frame) {
    const double jitter = (frame % 3 - 1) * 0.1;
    for (size_t i : tracker.AddFrame({At(5 + jitter, 2 - jitter)}, frame * kSecond / 5)) {
      reported.push_back(tracker.victims()[i].id);
      tracker.MarkReported(i);
    }
  }
  ASSERT_EQ(tracker.victims().size(), 1u);
  const auto& v = tracker.victims()[0];
  EXPECT_EQ(v.id, "robot1/1");
  EXPECT_EQ(v.state, VictimState::kDefinite);
  EXPECT_EQ(v.hits, 20);
  EXPECT_NEAR(v.position.x, 5, 0.05);
  EXPECT_NEAR(v.position.y, 2, 0.05);
  EXPECT_GT(v.confidence, 0.95);
  // Once when it became probable, once when definite.
  EXPECT_EQ(reported, (std::vector<std::string>{"robot1/1", "robot1/1"}));
}

TEST(VictimTrackerTest, ASingleDetectionIsNotReportedAndExpires) {
  VictimTracker tracker("robot1", {});
  EXPECT_TRUE(tracker.AddFrame({At(1, 1)}, 0).empty());
  EXPECT_EQ(tracker.victims()[0].state, VictimState::kCandidate);
  EXPECT_TRUE(tracker.AddFrame({}, 11 * kSecond).empty());
  EXPECT_TRUE(tracker.victims().empty());
}

TEST(VictimTrackerTest, VictimsFartherApartThanTheGateStaySeparate) {
  VictimTracker tracker("robot2", {});
  for (int frame = 0; frame < 3; ++frame) {
    for (size_t i : tracker.AddFrame({At(0, 0), At(3, 0)}, frame * kSecond))
      tracker.MarkReported(i);
  }
  ASSERT_EQ(tracker.victims().size(), 2u);
  EXPECT_EQ(tracker.victims()[0].id, "robot2/1");
  EXPECT_EQ(tracker.victims()[1].id, "robot2/2");
  EXPECT_EQ(tracker.victims()[0].hits, 3);
  // Two detections in one frame near one victim: one of them starts a new candidate.
  tracker.AddFrame({At(0.1, 0), At(-0.1, 0)}, 4 * kSecond);
  EXPECT_EQ(tracker.victims().size(), 3u);
}

TEST(VictimTrackerTest, AVictimAnotherRobotReportedIsNotReportedAgain) {
  VictimTracker tracker("robot1", {});
  tracker.AddForeignReport("robot2/4", {5, 5}, 0.97f, 0);
  for (int frame = 0; frame < 10; ++frame) {
    EXPECT_TRUE(tracker.AddFrame({At(5.3, 5.1)}, frame * kSecond).empty());
  }
  ASSERT_EQ(tracker.victims().size(), 1u);
  EXPECT_EQ(tracker.victims()[0].id, "robot2/4");
  EXPECT_NEAR(tracker.victims()[0].position.x, 5, 1e-9);  // the first reporter's position
}

TEST(VictimTrackerTest, ALargeShiftOfTheFusedPositionIsReportedAgain) {
  TrackerOptions options;
  options.gate_m = 3.0;
  VictimTracker tracker("robot1", options);
  int reports = 0;
  for (int frame = 0; frame < 10; ++frame) {
    for (size_t i : tracker.AddFrame({At(0, 0)}, frame * kSecond))
      tracker.MarkReported(i), ++reports;
  }
  EXPECT_EQ(reports, 2);
  for (int frame = 10; frame < 40; ++frame) {
    for (size_t i : tracker.AddFrame({At(2.5, 0)}, frame * kSecond))
      tracker.MarkReported(i), ++reports;
  }
  EXPECT_GE(reports, 3);
  EXPECT_LE(reports, 8);
}

TEST(VictimTrackerTest, NonFiniteOrZeroConfidenceObservationsAreIgnored) {
  VictimTracker tracker("robot1", {});
  EXPECT_TRUE(tracker.AddFrame({At(NAN, 0), At(0, INFINITY), At(1, 1, 0.0)}, 0).empty());
  EXPECT_TRUE(tracker.victims().empty());
}

}  // namespace
}  // namespace saviour::victims
