#include "saviour/routing/forwarding_plan.h"

#include <gtest/gtest.h>

#include <fstream>

namespace saviour::routing {
namespace {

constexpr char kRules[] = R"(
robots:
  - {topic: "/{self}/victims", type: saviour_msgs/msg/VictimReport, qos: events,
     class: must_deliver, to: [station, team]}
  - {topic: "/{self}/pose", type: geometry_msgs/msg/PoseStamped, qos: state,
     class: latest_only, period_s: 0.5, to: [station]}
station:
  - {topic: "/{robot}/command", type: saviour_msgs/msg/OperatorCommand, qos: command,
     class: must_deliver, to: ["{robot}"]}
  - {topic: /station/victims, type: saviour_msgs/msg/VictimReport, qos: events,
     class: must_deliver, to: [team]}
)";

const std::vector<std::string> kTeam = {"robot1", "robot2", "robot3"};

TEST(ForwardingPlanTest, RobotSendsItsOwnTopicsAndHearsTeamAndStation) {
  auto plan = ParseForwardingPlan(kRules, "routing.yaml", "robot2", kTeam);
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  ASSERT_EQ(plan.value().outbound.size(), 2u);
  const ForwardRule& victims = plan.value().outbound[0];
  EXPECT_EQ(victims.topic, "/robot2/victims");
  EXPECT_EQ(victims.delivery_class, DeliveryClass::kMustDeliver);
  EXPECT_EQ(victims.destinations, (std::vector<std::string>{"station", "robot1", "robot3"}));
  EXPECT_DOUBLE_EQ(plan.value().outbound[1].min_interval_s, 0.5);
  // Teammates' victims, its own commands and the station's marks; not others' commands.
  std::vector<std::string> inbound;
  for (const auto& [topic, rule] : plan.value().inbound) inbound.push_back(topic);
  EXPECT_EQ(inbound, (std::vector<std::string>{"/robot1/victims", "/robot2/command",
                                               "/robot3/victims", "/station/victims"}));
}

TEST(ForwardingPlanTest, StationRepeatsRobotRulesPerRobot) {
  auto plan = ParseForwardingPlan(kRules, "routing.yaml", "station", kTeam);
  ASSERT_TRUE(plan.ok()) << plan.status().message();
  EXPECT_EQ(plan.value().outbound.size(), 4u);  // three commands and the marks
  EXPECT_EQ(plan.value().outbound[1].topic, "/robot2/command");
  EXPECT_EQ(plan.value().outbound[1].destinations, (std::vector<std::string>{"robot2"}));
  EXPECT_EQ(plan.value().inbound.size(), 6u);  // victims and pose of each robot
  EXPECT_EQ(plan.value().inbound.count("/robot3/pose"), 1u);
}

TEST(ForwardingPlanTest, ErrorsNameFileLineAndReason) {
  auto bad_class = ParseForwardingPlan(
      "robots:\n  - {topic: \"/{self}/x\", type: a/msg/B, qos: state, class: sometimes, to: "
      "[station]}\n",
      "r.yaml", "robot1", kTeam);
  ASSERT_FALSE(bad_class.ok());
  EXPECT_EQ(bad_class.status().message().rfind("r.yaml:2: class 'sometimes'", 0), 0u)
      << bad_class.status().message();
  auto unknown = ParseForwardingPlan(
      "robots:\n  - {topic: /x, type: a/msg/B, qos: state, class: reliable, to: [base], rate: 3}\n",
      "r.yaml", "robot1", kTeam);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("unknown key 'rate'"), std::string::npos);
  auto nowhere = ParseForwardingPlan(
      "robots:\n  - {topic: /x, type: a/msg/B, qos: state, class: reliable, to: [base]}\n",
      "r.yaml", "robot1", kTeam);
  ASSERT_FALSE(nowhere.ok());
  EXPECT_NE(nowhere.status().message().find("'base'"), std::string::npos);
  EXPECT_FALSE(ParseForwardingPlan("robots: [", "r.yaml", "robot1", kTeam).ok());
  EXPECT_FALSE(ParseForwardingPlan(kRules, "r.yaml", "robot9", kTeam).ok());
  EXPECT_FALSE(LoadForwardingPlan("/nonexistent/routing.yaml", "robot1", kTeam).ok());
}

TEST(ForwardingPlanTest, ShippedRulesParseForEveryNode) {
  const std::string path = std::string(SAVIOUR_SOURCE_DIR) + "/launch_configs/routing.yaml";
  for (const std::string self : {"station", "robot1", "robot2", "robot3"}) {
    auto plan = LoadForwardingPlan(path, self, kTeam);
    ASSERT_TRUE(plan.ok()) << plan.status().message();
    EXPECT_FALSE(plan.value().outbound.empty());
    EXPECT_FALSE(plan.value().inbound.empty());
  }
}

}  // namespace
}  // namespace saviour::routing
