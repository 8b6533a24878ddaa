#include "qos_metadata.h"

#include <gtest/gtest.h>

namespace saviour::bag {
namespace {

const dds::QosProfileSet& Profiles() { return dds::QosProfileSet::BuiltIn(); }

TEST(QosMetadata, MissionTopicsGetTheirProfileWhenDiscoveryAgrees) {
  EXPECT_EQ(InferProfile("/robot1/map_segments", true, true, Profiles()).name, "segments");
  EXPECT_EQ(InferProfile("/robot1/victims", true, true, Profiles()).name, "events");
  EXPECT_EQ(InferProfile("/robot2/status", true, true, Profiles()).name, "status");
  EXPECT_EQ(InferProfile("/robot1/scan", false, false, Profiles()).name, "sensor_data");
  EXPECT_EQ(InferProfile("/robot1/camera/image/compressed", false, false, Profiles()).name,
            "sensor_data");
  EXPECT_EQ(InferProfile("/clock", false, false, Profiles()).name, "clock");
}

TEST(QosMetadata, DisagreeingOrUnknownTopicsFollowDiscovery) {
  // A scan published reliably is not sensor_data.
  EXPECT_EQ(InferProfile("/robot1/scan", true, false, Profiles()).name, "default");
  EXPECT_EQ(InferProfile("/wire/foo", true, true, Profiles()).name, "state");
  EXPECT_EQ(InferProfile("/anything", false, false, Profiles()).name, "sensor_data");
}

TEST(QosMetadata, RoundTripsEveryField) {
  for (const auto& [name, profile] : Profiles().profiles()) {
    std::map<std::string, std::string> metadata;
    PutQos(profile, &metadata);
    const dds::QosProfile back = QosFromMetadata(metadata);
    EXPECT_EQ(back.name, name);
    EXPECT_EQ(back.reliability, profile.reliability) << name;
    EXPECT_EQ(back.durability, profile.durability) << name;
    EXPECT_EQ(back.history, profile.history) << name;
    EXPECT_EQ(back.depth, profile.depth) << name;
    EXPECT_EQ(back.deadline_s, profile.deadline_s) << name;
    EXPECT_EQ(back.lifespan_s, profile.lifespan_s) << name;
    EXPECT_EQ(back.liveliness_lease_s, profile.liveliness_lease_s) << name;
    EXPECT_EQ(back.heartbeat_period_s, profile.heartbeat_period_s) << name;
    EXPECT_EQ(back.max_blocking_s, profile.max_blocking_s) << name;
  }
}

TEST(QosMetadata, ForeignOrBadMetadataGivesSafeDefaults) {
  const dds::QosProfile q = QosFromMetadata({{"qos.depth", "-3"}, {"qos.deadline_s", "nan"}});
  EXPECT_EQ(q.reliability, dds::QosProfile::Reliability::kReliable);
  EXPECT_EQ(q.durability, dds::QosProfile::Durability::kVolatile);
  EXPECT_EQ(q.depth, 10);
  EXPECT_FALSE(q.deadline_s.has_value());
}

}  // namespace
}  // namespace saviour::bag
