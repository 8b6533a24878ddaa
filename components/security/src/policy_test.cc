#include "saviour/security/policy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "saviour/security/documents.h"

namespace saviour::security {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

SecurityPolicy BuiltIn() {
  auto policy = SecurityPolicy::Parse(SecurityPolicy::BuiltInYaml(), "built-in");
  EXPECT_TRUE(policy.ok()) << policy.status().message();
  return std::move(policy).value();
}

TEST(SecurityPolicyTest, OnlyARobotsOwnNavigationAndTheStationRoutingPublishItsCmdVel) {
  const SecurityPolicy policy = BuiltIn();
  auto navigation = policy.GrantFor("/robot1/navigation");
  ASSERT_TRUE(navigation.ok()) << navigation.status().message();
  EXPECT_THAT(navigation.value().publish, Contains("rt/robot1/cmd_vel"));
  EXPECT_THAT(navigation.value().publish, Not(Contains("rt/robot2/cmd_vel")));
  auto other = policy.GrantFor("/robot2/navigation").value();
  EXPECT_THAT(other.publish, Not(Contains("rt/robot1/cmd_vel")));
  // The exact /station/routing rule wins over the /<robot>/routing template.
  auto station = policy.GrantFor("/station/routing").value();
  EXPECT_THAT(station.publish, Contains("rt/*/cmd_vel"));
  auto robot_routing = policy.GrantFor("/robot1/routing").value();
  EXPECT_THAT(robot_routing.publish, Not(Contains("rt/*/cmd_vel")));
  for (const char* enclave :
       {"/robot1/slam", "/robot1/victims", "/sim", "/observer", "/launch", "/station/comstation"}) {
    auto grant = policy.GrantFor(enclave).value();
    for (const auto& topic : grant.publish) {
      EXPECT_NE(topic, "rt/robot1/cmd_vel") << enclave;
      EXPECT_NE(topic, "rt/*/cmd_vel") << enclave;
      EXPECT_NE(topic, "*") << enclave;
    }
  }
}

TEST(SecurityPolicyTest, TheObserverReadsNoVictimReports) {
  auto observer = BuiltIn().GrantFor("/observer").value();
  EXPECT_TRUE(observer.publish.empty());
  for (const auto& topic : observer.subscribe) {
    EXPECT_THAT(topic, Not(HasSubstr("victims")));
    EXPECT_NE(topic, "*");
  }
  EXPECT_THAT(observer.subscribe, Contains("rt/*/pose"));
}

TEST(SecurityPolicyTest, UnknownAndInvalidEnclavesAreClearErrors) {
  const SecurityPolicy policy = BuiltIn();
  auto unknown = policy.GrantFor("/intruder");
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.status().message(), HasSubstr("no rule for enclave '/intruder'"));
  EXPECT_THAT(unknown.status().message(), HasSubstr("/<robot>/navigation"));
  for (const char* bad : {"", "robot1", "/", "/robot1/", "//x", "/a b", "/a/../b"}) {
    EXPECT_FALSE(policy.GrantFor(bad).ok()) << bad;
  }
  EXPECT_FALSE(policy.GrantFor("/robot1/sub/navigation").ok())
      << "<robot> matches one name component only";
}

TEST(SecurityPolicyTest, MalformedPoliciesAreRejectedWithTheReason) {
  struct Case {
    const char* yaml;
    const char* message;
  };
  for (const Case& c : {
           Case{"[1, 2]", "expected a map"},
           Case{"version: 2\nenclaves: {/a: {}}", "unknown policy version 2"},
           Case{"enclaves: {}", "'enclaves' must map"},
           Case{"enclaves: {a: {}}", "enclave name 'a'"},
           Case{"enclaves: {/a: {publish: x}}", "expected a list"},
           Case{"enclaves: {/a: {publish: [cmd_vel]}}", "absolute ROS name"},
           Case{"governance: {data_protection: MAYBE}\nenclaves: {/a: {}}", "NONE, SIGN or"},
           Case{"domains: {min: 5, max: 300}\nenclaves: {/a: {}}", "0 <= min <= max <= 230"},
           Case{"enclaves: {/a: {publish: [/x}", "test"},
       }) {
    auto policy = SecurityPolicy::Parse(c.yaml, "test");
    ASSERT_FALSE(policy.ok()) << c.yaml;
    EXPECT_THAT(policy.status().message(), HasSubstr(c.message)) << c.yaml;
  }
}

TEST(DocumentsTest, PermissionsNameTheSubjectTheTopicsAndDenyTheRest) {
  GovernanceOptions g;
  Grant grant{"/robot1/navigation", {"rt/robot1/cmd_vel"}, {"rt/robot1/scan", "rt/*/victims"}};
  const std::string xml = PermissionsXml(grant, "CN=/robot1/navigation,O=Saviour", g, 0, 86400);
  EXPECT_THAT(xml, HasSubstr("<subject_name>CN=/robot1/navigation,O=Saviour</subject_name>"));
  EXPECT_THAT(xml, HasSubstr("<not_before>1970-01-01T00:00:00Z</not_before>"));
  EXPECT_THAT(xml, HasSubstr("<not_after>1970-01-02T00:00:00Z</not_after>"));
  EXPECT_THAT(xml, HasSubstr("<publish>\n          <topics>\n            "
                             "<topic>rt/robot1/cmd_vel</topic>"));
  EXPECT_THAT(xml, HasSubstr("<topic>rt/*/victims</topic>"));
  EXPECT_THAT(xml, HasSubstr("<default>DENY</default>"));
  const std::string governance = GovernanceXml(g);
  EXPECT_THAT(governance, HasSubstr("<rtps_protection_kind>SIGN</rtps_protection_kind>"));
  EXPECT_THAT(governance, HasSubstr("<data_protection_kind>ENCRYPT</data_protection_kind>"));
  EXPECT_THAT(governance,
              HasSubstr("<allow_unauthenticated_participants>false</allow_unauthenticated_"
                        "participants>"));
}

}  // namespace
}  // namespace saviour::security
