// StationNode on the in-process fake DDS backend: robot topics in, state and orders out.
#include "station_node.h"

#include <gtest/gtest.h>

#include "saviour/dds/message_conversions.h"

namespace saviour::comstation {
namespace {

using namespace std::chrono_literals;

class StationNodeTest : public ::testing::Test {
 protected:
  void Start(std::map<std::string, int> direct = {}) {
    StationNodeOptions options;
    options.node.backend = "fake";
    options.node.domain_id = 87;
    options.node.log_level = LogLevel::kError;
    options.state.robots = {"robot1", "robot2"};
    options.direct = direct;
    auto station = StationNode::Create(options);
    ASSERT_TRUE(station.ok()) << station.status().message();
    station_ = std::move(station).value();
    dds::NodeOptions robot;
    robot.name = "fake_robot";
    robot.backend = "fake";
    robot.domain_id = direct.empty() ? 87 : direct.begin()->second;
    robot_ = dds::Node::Create(robot).value();
    station_->node().executor().Add(*robot_);
    pose_pub_ =
        robot_->CreatePublisher<geometry_msgs::msg::PoseStamped>("/robot1/pose", "state").value();
    victim_pub_ =
        robot_->CreatePublisher<saviour_msgs::msg::VictimReport>("/robot1/victims", "events")
            .value();
    commands_sub_ = robot_
                        ->CreateSubscription<saviour_msgs::msg::OperatorCommand>(
                            "/robot1/command", "command",
                            [this](const saviour_msgs::msg::OperatorCommand& c, auto&) {
                              commands_.push_back(c);
                            })
                        .value();
    marks_sub_ =
        robot_
            ->CreateSubscription<saviour_msgs::msg::VictimReport>(
                "/station/victims", "events",
                [this](const saviour_msgs::msg::VictimReport& r, auto&) { marks_.push_back(r); })
            .value();
  }
  bool SpinUntil(const std::function<bool()>& done) {
    return station_->node().executor().SpinUntil(done, 10s);
  }
  std::unique_ptr<StationNode> station_;
  std::unique_ptr<dds::Node> robot_;
  std::shared_ptr<dds::Publisher<geometry_msgs::msg::PoseStamped>> pose_pub_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::VictimReport>> victim_pub_;
  std::shared_ptr<dds::Subscription<saviour_msgs::msg::OperatorCommand>> commands_sub_;
  std::shared_ptr<dds::Subscription<saviour_msgs::msg::VictimReport>> marks_sub_;
  std::vector<saviour_msgs::msg::OperatorCommand> commands_;
  std::vector<saviour_msgs::msg::VictimReport> marks_;
};

geometry_msgs::msg::PoseStamped Pose(double x, double y) {
  geometry_msgs::msg::PoseStamped p;
  p.header().frame_id("map");
  p.pose().position().x(x);
  p.pose().position().y(y);
  p.pose().orientation(dds::QuaternionFromYaw(0.0));
  return p;
}

TEST_F(StationNodeTest, PosesVictimsAndOrdersFlowThroughTheStationDomain) {
  Start();
  // One at a time: the state profile keeps only the latest pose.
  geometry_msgs::msg::PoseStamped bad = Pose(NAN, 4);
  ASSERT_TRUE(pose_pub_->Publish(bad).ok());
  ASSERT_TRUE(SpinUntil([&] { return station_->counters().poses.load() >= 1; }));
  ASSERT_TRUE(pose_pub_->Publish(Pose(3, 4)).ok());
  ASSERT_TRUE(SpinUntil([&] { return station_->counters().poses.load() >= 2; }));
  EXPECT_EQ(station_->counters().bad_inputs.load(), 1u);
  Cursor cursor;
  auto update = station_->state().Update(&cursor);
  EXPECT_EQ(update["robots"]["robot1"]["x"], 3.0);

  saviour_msgs::msg::VictimReport report;
  report.victim_id("robot1/1");
  report.robot_id("robot1");
  report.position().x(5.0);
  report.position().y(1.0);
  report.confidence(0.8f);
  ASSERT_TRUE(victim_pub_->Publish(report).ok());
  ASSERT_TRUE(SpinUntil([&] { return station_->counters().victims.load() >= 1; }));

  auto reply = station_->HandleOrder({{"op", "goal"}, {"robot", "robot1"}, {"x", 7.5}, {"y", 2.0}});
  EXPECT_EQ(reply["ok"], true) << reply.dump();
  ASSERT_TRUE(SpinUntil([&] { return !commands_.empty(); }));
  EXPECT_EQ(commands_[0].kind(), saviour_msgs::msg::OperatorCommand_Constants::KIND_GOAL);
  EXPECT_EQ(commands_[0].goal().position().x(), 7.5);

  reply = station_->HandleOrder({{"op", "goal"}, {"robot", "robot1"}, {"x", nullptr}, {"y", 2.0}});
  EXPECT_EQ(reply["ok"], false);
  reply = station_->HandleOrder({{"op", "confirm"}, {"victim", "V1"}});
  EXPECT_EQ(reply["ok"], true) << reply.dump();
  ASSERT_TRUE(SpinUntil([&] { return !marks_.empty(); }));
  EXPECT_EQ(marks_[0].victim_id(), "robot1/1");
  EXPECT_EQ(marks_[0].confidence(), 1.0f);

  reply = station_->HandleOrder({{"op", "stop"}, {"robot", "all"}});
  EXPECT_EQ(reply["ok"], true);
  ASSERT_TRUE(SpinUntil([&] { return commands_.size() >= 2; }));  // robot1's (robot2 elsewhere)
  EXPECT_EQ(commands_.back().kind(), saviour_msgs::msg::OperatorCommand_Constants::KIND_STOP);
}

TEST_F(StationNodeTest, TeleopSwitchesModeAndTheDeadManSendsZeroWhenSamplesStop) {
  Start();
  std::vector<geometry_msgs::msg::Twist> twists;
  auto teleop = robot_
                    ->CreateSubscription<geometry_msgs::msg::Twist>(
                        "/robot1/teleop", "teleop",
                        [&](const geometry_msgs::msg::Twist& t, auto&) { twists.push_back(t); })
                    .value();
  auto reply = station_->HandleOrder(
      {{"op", "teleop"}, {"robot", "robot1"}, {"linear", 0.4}, {"angular", 0.0}});
  EXPECT_EQ(reply["ok"], true) << reply.dump();
  ASSERT_TRUE(SpinUntil([&] { return !commands_.empty() && !twists.empty(); }));
  EXPECT_EQ(commands_[0].kind(), saviour_msgs::msg::OperatorCommand_Constants::KIND_TELEOP);
  EXPECT_DOUBLE_EQ(twists[0].linear().x(), 0.4);
  // No more samples: within the 0.5 s dead-man (checked at 10 Hz) a zero twist follows.
  ASSERT_TRUE(SpinUntil([&] { return twists.size() >= 2; }));
  EXPECT_DOUBLE_EQ(twists.back().linear().x(), 0.0);
  EXPECT_DOUBLE_EQ(twists.back().angular().z(), 0.0);
  EXPECT_EQ(commands_.size(), 1u);  // one mode switch, not one per sample
}

TEST_F(StationNodeTest, DirectModeReadsTheRobotsOnboardDomain) {
  Start({{"robot1", 88}});
  ASSERT_TRUE(pose_pub_->Publish(Pose(1, 2)).ok());
  ASSERT_TRUE(SpinUntil([&] { return station_->counters().poses.load() >= 1; }));
  auto reply = station_->HandleOrder({{"op", "mode"}, {"robot", "robot1"}, {"mode", "idle"}});
  EXPECT_EQ(reply["ok"], true);
  ASSERT_TRUE(SpinUntil([&] { return !commands_.empty(); }));
  EXPECT_EQ(commands_[0].kind(), saviour_msgs::msg::OperatorCommand_Constants::KIND_MODE);
}

TEST(StationNodeCreateTest, BadOptionsAreErrors) {
  StationNodeOptions options;
  options.node.backend = "fake";
  EXPECT_FALSE(StationNode::Create(options).ok());  // no robots
  options.state.robots = {"robot1"};
  options.direct = {{"robot7", 12}};
  auto bad = StationNode::Create(options);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("robot7"), std::string::npos);
}

}  // namespace
}  // namespace saviour::comstation
