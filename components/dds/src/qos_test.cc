#include "saviour/dds/qos.h"

#include <gtest/gtest.h>

namespace saviour::dds {
namespace {

std::string ErrorOf(const std::string& yaml) {
  auto set = QosProfileSet::Parse(yaml, "test.yaml");
  return set.ok() ? "OK" : set.status().message();
}

TEST(QosTest, BuiltInProfilesAreTheShippedFile) {
  const QosProfileSet& set = QosProfileSet::BuiltIn();
  for (const char* name : {"default", "sensor_data", "clock", "state", "segments", "events",
                           "command", "teleop", "radio", "status"}) {
    EXPECT_TRUE(set.Get(name).ok()) << name;
  }
  auto state = set.Get("state").value();
  EXPECT_EQ(state.reliability, QosProfile::Reliability::kReliable);
  EXPECT_EQ(state.durability, QosProfile::Durability::kTransientLocal);
  EXPECT_EQ(state.depth, 1);
  auto events = set.Get("events").value();
  EXPECT_EQ(events.history, QosProfile::History::kKeepAll);
  auto status = set.Get("status").value();
  EXPECT_DOUBLE_EQ(*status.deadline_s, 2.0);
  EXPECT_DOUBLE_EQ(*status.liveliness_lease_s, 2.0);
  auto teleop = set.Get("teleop").value();
  EXPECT_DOUBLE_EQ(*teleop.lifespan_s, 0.5);
}

TEST(QosTest, ParsesEveryKey) {
  auto set = QosProfileSet::Parse(R"(profiles:
  p:
    reliability: best_effort
    durability: transient_local
    history: keep_last
    depth: 7
    deadline_s: 0.5
    lifespan_s: 2
    liveliness: manual_by_topic
    liveliness_lease_s: 3
    heartbeat_period_s: 0.05
)",
                                  "t.yaml");
  ASSERT_TRUE(set.ok()) << set.status().message();
  auto p = set->Get("p").value();
  EXPECT_EQ(p.reliability, QosProfile::Reliability::kBestEffort);
  EXPECT_EQ(p.depth, 7);
  EXPECT_EQ(p.liveliness, QosProfile::Liveliness::kManualByTopic);
  EXPECT_DOUBLE_EQ(*p.heartbeat_period_s, 0.05);
}

TEST(QosTest, BadValuesNameFileLineProfileAndKey) {
  EXPECT_EQ(ErrorOf("profiles:\n  fast:\n    reliability: sometimes\n"),
            "test.yaml:3: profile 'fast': key 'reliability': expected reliable | best_effort, "
            "got 'sometimes'");
  EXPECT_EQ(ErrorOf("profiles:\n  fast:\n    depth: -3\n"),
            "test.yaml:3: profile 'fast': key 'depth': expected a positive integer, got '-3'");
  EXPECT_EQ(ErrorOf("profiles:\n  fast:\n    deadline_s: soon\n"),
            "test.yaml:3: profile 'fast': key 'deadline_s': expected a positive number of "
            "seconds, got 'soon'");
  EXPECT_NE(ErrorOf("profiles:\n  fast:\n    relaibility: reliable\n")
                .find("test.yaml:3: profile 'fast': key 'relaibility': unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("profiles:\n  fast:\n    history: keep_all\n    depth: 3\n")
                .find("key 'depth': depth has no meaning with history keep_all"),
            std::string::npos);
  EXPECT_EQ(ErrorOf("nothing: here\n"), "test.yaml: expected a top-level 'profiles:' mapping");
  EXPECT_NE(ErrorOf("profiles: [unclosed\n").find("test.yaml:"), std::string::npos);
}

TEST(QosTest, UnknownProfileListsKnownOnes) {
  auto set = QosProfileSet::Parse("profiles:\n  a: {depth: 1}\n  b: {depth: 2}\n", "f.yaml");
  ASSERT_TRUE(set.ok());
  auto missing = set->Get("c");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(), "f.yaml: unknown QoS profile 'c' (known: a, b)");
}

TEST(QosTest, MissingFile) {
  auto set = QosProfileSet::LoadFile("/nonexistent/qos.yaml");
  ASSERT_FALSE(set.ok());
  EXPECT_EQ(set.status().message(), "/nonexistent/qos.yaml: cannot open QoS profile file");
}

}  // namespace
}  // namespace saviour::dds
