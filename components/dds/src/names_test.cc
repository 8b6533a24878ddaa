#include "saviour/dds/names.h"

#include <gtest/gtest.h>

namespace saviour::dds {
namespace {

std::string Resolve(const std::string& topic, const std::string& ns, const std::string& node) {
  auto r = ResolveTopicName(topic, ns, node);
  return r.ok() ? r.value() : "ERROR: " + r.status().message();
}

TEST(NamesTest, ResolvesLikeRos2) {
  EXPECT_EQ(Resolve("scan", "/robot1", "slam"), "/robot1/scan");
  EXPECT_EQ(Resolve("/clock", "/robot1", "slam"), "/clock");
  EXPECT_EQ(Resolve("~/debug", "/robot1", "slam"), "/robot1/slam/debug");
  EXPECT_EQ(Resolve("scan", "/", "slam"), "/scan");
  EXPECT_EQ(Resolve("scan", "robot1", "slam"), "/robot1/scan");
  EXPECT_EQ(Resolve("a/b", "/r", "n"), "/r/a/b");
}

TEST(NamesTest, RejectsInvalidNames) {
  EXPECT_FALSE(ResolveTopicName("", "/", "n").ok());
  EXPECT_FALSE(ResolveTopicName("a//b", "/", "n").ok());
  EXPECT_FALSE(ResolveTopicName("scan/", "/", "n").ok());
  EXPECT_FALSE(ResolveTopicName("sc an", "/", "n").ok());
  EXPECT_FALSE(ResolveTopicName("1scan", "/", "n").ok());
  EXPECT_FALSE(ResolveTopicName("~x", "/", "n").ok());
  EXPECT_FALSE(NormalizeNamespace("/robot-1").ok());
}

TEST(NamesTest, DdsMangling) {
  EXPECT_EQ(DdsTopicName("/robot1/scan"), "rt/robot1/scan");
  EXPECT_EQ(RosTopicName("rt/robot1/scan"), "/robot1/scan");
  EXPECT_EQ(RosTopicName("DCPSParticipant"), "DCPSParticipant");
}

}  // namespace
}  // namespace saviour::dds
