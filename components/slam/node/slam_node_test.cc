// SlamNode on the in-process fake DDS backend: synthetic scans and odometry in, pose, map
// segments and the segment map out. Deterministic (seeded noise, no wall-clock dependence
// beyond generous timeouts).
#include "slam_node.h"

#include <gtest/gtest.h>

#include <random>

#include "../src/synthetic_world.h"

namespace saviour::slam {
namespace {

using namespace std::chrono_literals;
using testing::Cast;
using testing::LRoom;
using testing::Wall;

double DistanceToWalls(const Eigen::Vector2d& p, const std::vector<Wall>& walls) {
  double best = 1e9;
  for (const Wall& w : walls) best = std::min(best, PointToSegmentDistance(p, w.a, w.b));
  return best;
}

class SlamNodeTest : public ::testing::Test {
 protected:
  void Start(SlamNodeOptions options) {
    options.node.backend = "fake";
    options.node.domain_id = 65;
    options.node.log_level = LogLevel::kError;
    auto slam = SlamNode::Create(options);
    ASSERT_TRUE(slam.ok()) << slam.status().message();
    slam_ = std::move(slam).value();
    dds::NodeOptions sim_options;
    sim_options.name = "fake_sim";
    sim_options.namespace_ = "/" + options.robot_id;
    sim_options.backend = "fake";
    sim_options.domain_id = 65;
    auto sim = dds::Node::Create(sim_options);
    ASSERT_TRUE(sim.ok()) << sim.status().message();
    sim_ = std::move(sim).value();
    executor_.Add(slam_->node());
    executor_.Add(*sim_);
    scan_pub_ = sim_->CreatePublisher<sensor_msgs::msg::LaserScan>("scan", "sensor_data").value();
    odom_pub_ = sim_->CreatePublisher<nav_msgs::msg::Odometry>("odom", "sensor_data").value();
    poses_sub_ = sim_->CreateSubscription<geometry_msgs::msg::PoseStamped>(
                         "pose", "state",
                         [this](const geometry_msgs::msg::PoseStamped& p, const dds::SampleInfo&) {
                           poses_.push_back(p);
                         })
                     .value();
    segments_sub_ = sim_->CreateSubscription<saviour_msgs::msg::MapSegment>(
                            "map_segments", "segments",
                            [this](const saviour_msgs::msg::MapSegment& m, const dds::SampleInfo&) {
                              segments_.push_back(m);
                            })
                        .value();
    map_sub_ = sim_->CreateSubscription<saviour_msgs::msg::SegmentMap>(
                       "segment_map", "state",
                       [this](const saviour_msgs::msg::SegmentMap& m, const dds::SampleInfo&) {
                         maps_.push_back(m);
                       })
                   .value();
    map_odom_sub_ = sim_->CreateSubscription<nav_msgs::msg::Odometry>(
                            "slam/odom", "sensor_data",
                            [this](const nav_msgs::msg::Odometry& m, const dds::SampleInfo&) {
                              map_odoms_.push_back(m);
                            })
                        .value();
    path_sub_ = sim_->CreateSubscription<nav_msgs::msg::Path>(
                        "trajectory", "state",
                        [this](const nav_msgs::msg::Path& p, const dds::SampleInfo&) {
                          paths_.push_back(p);
                        })
                    .value();
    markers_sub_ = sim_->CreateSubscription<visualization_msgs::msg::MarkerArray>(
                           "slam/markers", "state",
                           [this](const visualization_msgs::msg::MarkerArray& m,
                                  const dds::SampleInfo&) { markers_.push_back(m); })
                       .value();
  }

  sensor_msgs::msg::LaserScan ScanMessage(const LaserScan& scan, int64_t stamp_ns) {
    sensor_msgs::msg::LaserScan msg;
    msg.header().stamp(StampFromNs(stamp_ns));
    msg.header().frame_id("robot1/laser");
    msg.angle_min(static_cast<float>(scan.angle_min_rad));
    msg.angle_increment(static_cast<float>(scan.angle_increment_rad));
    msg.angle_max(static_cast<float>(scan.angle_min_rad +
                                     (scan.ranges_m.size() - 1) * scan.angle_increment_rad));
    msg.range_min(0.1f);
    msg.range_max(static_cast<float>(scan.max_range_m));
    msg.ranges(scan.ranges_m);
    return msg;
  }

  nav_msgs::msg::Odometry OdomMessage(const Pose2& pose, int64_t stamp_ns) {
    nav_msgs::msg::Odometry msg;
    msg.header().stamp(StampFromNs(stamp_ns));
    msg.header().frame_id("robot1/odom");
    msg.pose().pose().position().x(pose.x);
    msg.pose().pose().position().y(pose.y);
    msg.pose().pose().orientation(QuaternionFromYaw(pose.theta));
    msg.twist().twist().linear().x(0.5);
    return msg;
  }

  // Waits until the node has seen `scans` scans (processed or not).
  bool WaitForScans(int scans) {
    return executor_.SpinUntil([&] { return slam_->counters().scans_received >= scans; }, 10s);
  }

  std::unique_ptr<SlamNode> slam_;
  std::unique_ptr<dds::Node> sim_;
  dds::Executor executor_;
  std::shared_ptr<dds::Publisher<sensor_msgs::msg::LaserScan>> scan_pub_;
  std::shared_ptr<dds::Publisher<nav_msgs::msg::Odometry>> odom_pub_;
  std::shared_ptr<void> poses_sub_, segments_sub_, map_sub_, map_odom_sub_, path_sub_, markers_sub_;
  std::vector<geometry_msgs::msg::PoseStamped> poses_;
  std::vector<saviour_msgs::msg::MapSegment> segments_;
  std::vector<saviour_msgs::msg::SegmentMap> maps_;
  std::vector<nav_msgs::msg::Odometry> map_odoms_;
  std::vector<nav_msgs::msg::Path> paths_;
  std::vector<visualization_msgs::msg::MarkerArray> markers_;
};

// The robot drives 6 m along the L room with odometry that overestimates distance by 4 %;
// the node, told the start pose, publishes map-frame poses that stay on the true path and a
// map whose segments lie on the walls.
TEST_F(SlamNodeTest, DrivesThroughARoomAndPublishesPoseSegmentsAndMap) {
  SlamNodeOptions options;
  const Pose2 start(1.5, 1.5, 0.2);
  options.map_from_odom = start;
  options.trajectory_period_s = 0.2;  // in scan time: every other scan
  Start(options);
  const std::vector<Wall> walls = LRoom();
  std::mt19937 rng(42);
  Pose2 truth = start, odom;
  const Pose2 step(0.1, 0.0, 0.0);
  const int steps = 60;
  for (int i = 0; i <= steps; ++i) {
    if (i > 0) {
      truth = truth * step;
      odom = odom * Pose2(0.104, 0.0, 0.0);
    }
    const int64_t stamp = 1'000'000'000 + i * 100'000'000LL;
    const auto scan = ScanMessage(Cast(walls, truth, 181, 0.01, &rng, 20.0), stamp);
    // Alternate which stream arrives first: the node must pair them by stamp either way.
    if (i % 2 == 0) {
      ASSERT_TRUE(scan_pub_->Publish(scan).ok());
      ASSERT_TRUE(odom_pub_->Publish(OdomMessage(odom, stamp)).ok());
    } else {
      ASSERT_TRUE(odom_pub_->Publish(OdomMessage(odom, stamp)).ok());
      ASSERT_TRUE(scan_pub_->Publish(scan).ok());
    }
    ASSERT_TRUE(executor_.SpinUntil([&] { return static_cast<int>(poses_.size()) == i + 1; }, 10s))
        << "scan " << i << "\n"
        << slam_->Summary();
  }
  EXPECT_EQ(slam_->counters().scans_processed, steps + 1);
  // Poses: stamped like their scans, in the map frame, on the true path.
  const auto& last = poses_.back();
  EXPECT_EQ(last.header().frame_id(), "map");
  EXPECT_EQ(StampToNs(last.header().stamp()), 1'000'000'000 + steps * 100'000'000LL);
  EXPECT_NEAR(last.pose().position().x(), truth.x, 0.05);
  EXPECT_NEAR(last.pose().position().y(), truth.y, 0.05);
  double yaw = 0.0;
  ASSERT_TRUE(YawFromQuaternion(last.pose().orientation(), &yaw));
  EXPECT_NEAR(yaw, truth.theta, DegToRad(1.0));
  // Odometry alone would be 0.24 m ahead: the correction is real.
  EXPECT_GT(std::hypot(start.x + 6.24 * std::cos(0.2) - truth.x,
                       start.y + 6.24 * std::sin(0.2) - truth.y),
            0.2);
  ASSERT_EQ(map_odoms_.size(), poses_.size());
  EXPECT_EQ(map_odoms_.back().header().frame_id(), "map");
  EXPECT_EQ(map_odoms_.back().child_frame_id(), "robot1/base_link");
  EXPECT_EQ(map_odoms_.back().twist().twist().linear().x(), 0.5);

  // Map segments: sequence 1, 2, 3, ... without gaps, every segment on a wall.
  ASSERT_FALSE(segments_.empty());
  for (size_t i = 0; i < segments_.size(); ++i) {
    EXPECT_EQ(segments_[i].sequence_number(), i + 1);
    EXPECT_EQ(segments_[i].robot_id(), "robot1");
    EXPECT_EQ(segments_[i].header().frame_id(), "map");
    for (const auto& s : segments_[i].segments()) {
      EXPECT_LT(DistanceToWalls({s.start().x(), s.start().y()}, walls), 0.05);
      EXPECT_LT(DistanceToWalls({s.end().x(), s.end().y()}, walls), 0.05);
    }
  }
  // Increments are what is new: far fewer segments than keyframes times segments per scan.
  EXPECT_LT(slam_->counters().map_segments_sent, 3 * slam_->slam().num_keyframes());

  // The full map on request, covering every MapSegment sent.
  slam_->PublishSegmentMap();
  ASSERT_TRUE(executor_.SpinUntil(
      [&] { return !maps_.empty() && maps_.back().last_sequence_number() == segments_.size(); },
      10s));
  const auto& map = maps_.back();
  EXPECT_EQ(map.robot_id(), "robot1");
  EXPECT_EQ(static_cast<int>(map.segments().size()), slam_->slam().map().alive_count());
  for (const auto& s : map.segments()) {
    EXPECT_LT(DistanceToWalls({s.start().x(), s.start().y()}, walls), 0.05);
  }
  // Trajectory and markers come from the (here fast) timer.
  ASSERT_TRUE(executor_.SpinUntil([&] { return !paths_.empty() && !markers_.empty(); }, 10s));
  EXPECT_EQ(paths_.back().header().frame_id(), "map");
  EXPECT_GE(paths_.back().poses().size(), 2u);
  ASSERT_EQ(markers_.back().markers().size(), 3u);
}

TEST_F(SlamNodeTest, BadScansAndOdometryAreSkippedAndCountedAndGoodOnesStillWork) {
  SlamNodeOptions options;
  Start(options);
  const std::vector<Wall> walls = testing::Room(-3, -2, 5, 3);
  std::mt19937 rng(7);
  const LaserScan good = Cast(walls, Pose2(), 181, 0.01, &rng, 20.0);
  int sent = 0;
  auto send = [&](const sensor_msgs::msg::LaserScan& scan, int64_t stamp) {
    ASSERT_TRUE(odom_pub_->Publish(OdomMessage(Pose2(), stamp)).ok());
    ASSERT_TRUE(scan_pub_->Publish(scan).ok());
    ASSERT_TRUE(WaitForScans(++sent));
  };
  send(ScanMessage(good, 1'000'000'000), 1'000'000'000);
  auto nan = ScanMessage(good, 1'100'000'000);
  for (int i = 0; i < 181; i += 2) nan.ranges()[i] = NAN;
  send(nan, 1'100'000'000);
  auto all_max = ScanMessage(good, 1'200'000'000);
  for (float& r : all_max.ranges()) r = 20.0f;
  send(all_max, 1'200'000'000);
  auto short_scan = ScanMessage(good, 1'300'000'000);
  short_scan.ranges().resize(100);
  send(short_scan, 1'300'000'000);
  // Consistent in itself, but a different laser than the one this robot started with.
  LaserScan other = Cast(walls, Pose2(), 361, 0.01, &rng, 20.0);
  send(ScanMessage(other, 1'400'000'000), 1'400'000'000);
  send(ScanMessage(good, 1'400'000'000), 1'400'000'000);  // odometry repeats its stamp: refused
  send(ScanMessage(good, 1'300'000'000), 1'300'000'000);  // older than the last scan used
  // Bad odometry (NaN) is refused; the next scan is paired with good odometry again.
  auto bad_odom = OdomMessage(Pose2(), 1'500'000'000);
  bad_odom.pose().pose().position().x(NAN);
  ASSERT_TRUE(odom_pub_->Publish(bad_odom).ok());
  ASSERT_TRUE(executor_.SpinUntil([&] { return slam_->counters().odometry_rejected >= 3; }, 10s));
  send(ScanMessage(good, 1'600'000'000), 1'600'000'000);

  const SlamNodeCounters& c = slam_->counters();
  EXPECT_EQ(c.scans_rejected[static_cast<int>(ScanProblem::kTooManyNan)], 1);
  EXPECT_EQ(c.scans_rejected[static_cast<int>(ScanProblem::kNoReturns)], 1);
  EXPECT_EQ(c.scans_rejected[static_cast<int>(ScanProblem::kWrongBeamCount)], 2);
  EXPECT_EQ(c.scans_out_of_order, 1);
  EXPECT_EQ(c.odometry_rejected, 3);  // repeated 1.4 s, older 1.3 s, NaN
  EXPECT_EQ(c.scans_processed, 3);    // 1.0 s, 1.4 s and 1.6 s
  EXPECT_TRUE(executor_.SpinUntil([&] { return poses_.size() == 3; }, 10s)) << poses_.size();
  EXPECT_NE(slam_->Summary().find("scans_rejected_nan 1"), std::string::npos) << slam_->Summary();
}

TEST_F(SlamNodeTest, AScanWaitsForOdometryAtItsStampAndGetsTheInterpolatedPose) {
  SlamNodeOptions options;
  Start(options);
  const std::vector<Wall> walls = testing::Room(-3, -2, 5, 3);
  std::mt19937 rng(9);
  ASSERT_TRUE(odom_pub_->Publish(OdomMessage(Pose2(0, 0, 0), 1'000'000'000)).ok());
  ASSERT_TRUE(
      scan_pub_->Publish(ScanMessage(Cast(walls, Pose2(), 181, 0.0, &rng, 20.0), 1'000'000'000))
          .ok());
  ASSERT_TRUE(executor_.SpinUntil([&] { return poses_.size() == 1; }, 10s));
  // A scan at 1.05 s, taken 5 cm ahead, arrives before odometry covers it.
  ASSERT_TRUE(scan_pub_
                  ->Publish(ScanMessage(Cast(walls, Pose2(0.05, 0, 0), 181, 0.0, &rng, 20.0),
                                        1'050'000'000))
                  .ok());
  ASSERT_TRUE(WaitForScans(2));
  executor_.SpinOnce(50ms);
  EXPECT_EQ(poses_.size(), 1u);  // waiting
  ASSERT_TRUE(odom_pub_->Publish(OdomMessage(Pose2(0.1, 0, 0), 1'100'000'000)).ok());
  ASSERT_TRUE(executor_.SpinUntil([&] { return poses_.size() == 2; }, 10s));
  EXPECT_NEAR(poses_.back().pose().position().x(), 0.05, 0.01);
  EXPECT_EQ(StampToNs(poses_.back().header().stamp()), 1'050'000'000);
}

// A simulator restart sends time back to zero: the node starts a new map (announced with an
// empty SegmentMap) instead of refusing every later sample as out of order.
TEST_F(SlamNodeTest, TimeGoingBackStartsANewMap) {
  SlamNodeOptions options;
  options.segment_map_period_s = 0.5;
  Start(options);
  const std::vector<Wall> walls = testing::Room(-3, -2, 5, 3);
  std::mt19937 rng(11);
  auto drive = [&](int64_t t0_ns, int steps) {
    for (int i = 0; i < steps; ++i) {
      const int64_t stamp = t0_ns + i * 100'000'000LL;
      const Pose2 pose(0.05 * i, 0.0, 0.0);
      ASSERT_TRUE(odom_pub_->Publish(OdomMessage(pose, stamp)).ok());
      ASSERT_TRUE(
          scan_pub_->Publish(ScanMessage(Cast(walls, pose, 181, 0.01, &rng, 20.0), stamp)).ok());
      const size_t want = poses_.size() + 1;
      ASSERT_TRUE(executor_.SpinUntil([&] { return poses_.size() == want; }, 10s)) << i;
    }
  };
  drive(30'000'000'000, 20);  // 30 s .. 31.9 s
  ASSERT_TRUE(executor_.SpinUntil([&] { return !maps_.empty(); }, 10s));
  EXPECT_GT(maps_.back().segments().size(), 0u);
  const uint32_t sequence_before = slam_->counters().map_segment_messages;
  drive(100'000'000, 20);  // restarted: 0.1 s .. 2.0 s
  EXPECT_EQ(slam_->counters().restarts, 1);
  EXPECT_EQ(slam_->counters().scans_processed, 40);
  EXPECT_EQ(slam_->counters().scans_out_of_order, 0);
  // The empty announcement, then a new map that grows again; sequence numbers keep counting.
  ASSERT_TRUE(executor_.SpinUntil(
      [&] { return maps_.size() >= 2 && maps_.back().segments().size() > 0; }, 10s));
  bool saw_empty = false;
  for (const auto& m : maps_) saw_empty |= m.segments().empty();
  EXPECT_TRUE(saw_empty);
  EXPECT_GT(slam_->counters().map_segment_messages, sequence_before);
  EXPECT_NEAR(poses_.back().pose().position().x(), 0.05 * 19, 0.05);
  EXPECT_LT(StampToNs(poses_.back().header().stamp()), 3'000'000'000);
}

}  // namespace
}  // namespace saviour::slam
