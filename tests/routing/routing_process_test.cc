// Routing with real processes (issue [radio]): the simulator plays the radio in the relay
// corridor world (tests/data/worlds/relay_corridor.yaml), one `saviour routing node` per robot
// and one at the station bridge each node's own domain to the air domain, and this test plays
// robot2's producers and the station's consumer on real DDS. robot2 is out of the station's
// range and reports through robot1; robot1 then drives away (no path: the traffic waits) and
// back, and the station must end up with every segment and every victim report robot2 produced.
// Domains 47-50 (sim base 47: station 47, robot1 48, robot2 49; air 50).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "saviour/dds/generated_types.h"
#include "saviour/dds/node.h"
#include "subprocess.h"

namespace {

using saviour::testing::Subprocess;
using namespace std::chrono_literals;
namespace dds = saviour::dds;

const std::string kSaviour = std::string(SAVIOUR_BIN_DIR) + "/saviour";
const std::string kWorld =
    std::string(SAVIOUR_SOURCE_DIR) + "/tests/data/worlds/relay_corridor.yaml";

std::unique_ptr<dds::Node> MakeNode(const std::string& name, int domain) {
  dds::NodeOptions options;
  options.name = name;
  options.domain_id = domain;
  auto node = dds::Node::Create(options);
  EXPECT_TRUE(node.ok()) << node.status().message();
  return node.ok() ? std::move(node).value() : nullptr;
}

// What the station has received from robot2, filled on the station node's executor thread.
struct StationView {
  std::mutex mutex;
  std::set<uint32_t> segments;
  std::set<std::string> victims;
  int victim_samples = 0;
  double robot1_x = NAN;
  int collisions = 0;
  // Sim times (s) of the radio's truth and of robot2's routing table: when the path to the
  // station went and came back (signal matrix), and when robot2's table followed.
  bool path_up = true, route_up = true, repair_pending = false;
  double path_changed_s = NAN;
  std::vector<double> repair_s;

  size_t segment_count() {
    std::lock_guard<std::mutex> lock(mutex);
    return segments.size();
  }
  size_t victim_count() {
    std::lock_guard<std::mutex> lock(mutex);
    return victims.size();
  }
  double x() {
    std::lock_guard<std::mutex> lock(mutex);
    return robot1_x;
  }
};

class RelayScenario : public ::testing::Test {
 protected:
  static constexpr int kBase = 47, kAir = 50;

  void SetUp() override {
    state_dir_ = ::testing::TempDir() + "routing_process_test_" + std::to_string(::getpid());
    sim_ = std::make_unique<Subprocess>(
        std::vector<std::string>{kSaviour, "sim", "run", "--world", kWorld, "--robots", "2",
                                 "--domain-base", std::to_string(kBase), "--real-time-factor", "3",
                                 "--duration", "900", "-p", "camera_enabled:=false"});
    const std::string team = "robot1,robot2";
    auto routing = [&](const std::string& id, int domain) {
      return std::make_unique<Subprocess>(std::vector<std::string>{
          kSaviour, "routing", "node", "--id", id, "--team", team, "--air-domain",
          std::to_string(kAir), "--domain", std::to_string(domain), "--use-sim-time", "--state-dir",
          state_dir_});
    };
    station_routing_ = routing("station", kBase);
    robot1_routing_ = routing("robot1", kBase + 1);
    robot2_routing_ = routing("robot2", kBase + 2);
    ASSERT_TRUE(sim_->WaitForOutput("domains:", 60s)) << sim_->out() << sim_->err();
    for (auto* p : {station_routing_.get(), robot1_routing_.get(), robot2_routing_.get()}) {
      ASSERT_TRUE(p->WaitForOutput("routing node", 60s)) << p->out() << p->err();
    }

    station_ = MakeNode("station_probe", kBase);
    robot1_ = MakeNode("robot1_driver", kBase + 1);
    robot2_ = MakeNode("robot2_producer", kBase + 2);
    ASSERT_TRUE(station_ && robot1_ && robot2_);
    station_->executor().Add(*robot2_);  // before subscribing: one thread runs both
    keep_.push_back(station_
                        ->CreateSubscription<saviour_msgs::msg::MapSegment>(
                            "/robot2/map_segments", "segments",
                            [this](const saviour_msgs::msg::MapSegment& m, const dds::SampleInfo&) {
                              std::lock_guard<std::mutex> lock(view_.mutex);
                              view_.segments.insert(m.sequence_number());
                            })
                        .value());
    keep_.push_back(
        station_
            ->CreateSubscription<saviour_msgs::msg::VictimReport>(
                "/robot2/victims", "events",
                [this](const saviour_msgs::msg::VictimReport& m, const dds::SampleInfo&) {
                  std::lock_guard<std::mutex> lock(view_.mutex);
                  view_.victims.insert(m.victim_id());
                  ++view_.victim_samples;
                })
            .value());
    keep_.push_back(
        station_
            ->CreateSubscription<saviour_msgs::msg::GroundTruth>(
                "/sim/ground_truth", "state",
                [this](const saviour_msgs::msg::GroundTruth& m, const dds::SampleInfo&) {
                  std::lock_guard<std::mutex> lock(view_.mutex);
                  for (const auto& r : m.robots()) {
                    if (r.robot_id() == "robot1") view_.robot1_x = r.pose().position().x();
                    view_.collisions = std::max<int>(view_.collisions, r.collisions());
                  }
                })
            .value());
    keep_.push_back(station_
                        ->CreateSubscription<saviour_msgs::msg::SignalMatrix>(
                            "/sim/signal_matrix", "state",
                            [this](const saviour_msgs::msg::SignalMatrix& m,
                                   const dds::SampleInfo&) { OnMatrix(m); })
                        .value());
    keep_.push_back(robot2_
                        ->CreateSubscription<saviour_msgs::msg::RouteTable>(
                            "/robot2/routes", "state",
                            [this](const saviour_msgs::msg::RouteTable& m, const dds::SampleInfo&) {
                              OnRoutes(m);
                            })
                        .value());
    segments_ =
        robot2_->CreatePublisher<saviour_msgs::msg::MapSegment>("/robot2/map_segments", "segments")
            .value();
    victims_ =
        robot2_->CreatePublisher<saviour_msgs::msg::VictimReport>("/robot2/victims", "events")
            .value();
    cmd_vel_ =
        robot1_->CreatePublisher<geometry_msgs::msg::Twist>("/robot1/cmd_vel", "teleop").value();
    spinner_ = std::thread(
        [this] { station_->executor().SpinUntil([this] { return stop_.load(); }, 3600s); });
  }

  void TearDown() override {
    stop_ = true;
    if (spinner_.joinable()) spinner_.join();
    std::error_code ec;
    std::filesystem::remove_all(state_dir_, ec);
  }

  static double Seconds(const builtin_interfaces::msg::Time& t) {
    return t.sec() + t.nanosec() * 1e-9;
  }

  // The true path from robot2 to the station exists while robot2 -> robot1 -> station or the
  // direct link (which flickers at the edge of the range) deliver more than routing's 5 %.
  void OnMatrix(const saviour_msgs::msg::SignalMatrix& m) {
    const auto& ids = m.node_ids();
    if (m.delivery_ratio().size() != ids.size() * ids.size()) return;
    auto link = [&](const std::string& a, const std::string& b) {
      size_t i = 0, j = 0;
      for (size_t k = 0; k < ids.size(); ++k) {
        if (ids[k] == a) i = k;
        if (ids[k] == b) j = k;
      }
      return m.delivery_ratio()[i * ids.size() + j] > 0.05f;
    };
    const bool up =
        (link("robot1", "station") && link("robot2", "robot1")) || link("robot2", "station");
    std::lock_guard<std::mutex> lock(view_.mutex);
    if (up != view_.path_up) {
      view_.path_up = up;
      view_.path_changed_s = Seconds(m.header().stamp());
      view_.repair_pending = view_.route_up != up;
    }
  }

  void OnRoutes(const saviour_msgs::msg::RouteTable& m) {
    bool up = false;
    for (const auto& r : m.routes()) up = up || r.destination() == "station";
    std::lock_guard<std::mutex> lock(view_.mutex);
    view_.route_up = up;
    if (view_.repair_pending && up == view_.path_up) {
      view_.repair_pending = false;
      view_.repair_s.push_back(Seconds(m.header().stamp()) - view_.path_changed_s);
    }
  }

  // Publishes `count` segments and one victim report per 25 segments from robot2, at 10 Hz.
  void Produce(int count) {
    for (int i = 0; i < count; ++i) {
      saviour_msgs::msg::MapSegment m;
      m.robot_id("robot2");
      m.header().frame_id("map");
      m.sequence_number(++produced_segments_);
      saviour_msgs::msg::LineSegment s;
      s.start().x(produced_segments_ * 0.1);
      s.end().x(produced_segments_ * 0.1 + 0.5);
      m.segments().push_back(s);
      ASSERT_TRUE(segments_->Publish(m).ok());
      if (produced_segments_ % 25 == 0) {
        saviour_msgs::msg::VictimReport v;
        v.victim_id("robot2/" + std::to_string(++produced_victims_));
        v.robot_id("robot2");
        v.confidence(0.9f);
        ASSERT_TRUE(victims_->Publish(v).ok());
      }
      std::this_thread::sleep_for(100ms);
    }
  }

  // Drives robot1 (straight, forward or back) until its true x passes `target`.
  bool DriveRobot1To(double target) {
    const auto deadline = std::chrono::steady_clock::now() + 120s;
    while (std::chrono::steady_clock::now() < deadline) {
      const double x = view_.x();
      if (!std::isnan(x) && std::abs(x - target) < 0.3) break;
      geometry_msgs::msg::Twist twist;
      twist.linear().x(std::isnan(x) ? 0.0 : std::clamp(target - x, -0.7, 0.7));
      EXPECT_TRUE(cmd_vel_->Publish(twist).ok());
      std::this_thread::sleep_for(50ms);
    }
    EXPECT_TRUE(cmd_vel_->Publish(geometry_msgs::msg::Twist()).ok());
    return std::abs(view_.x() - target) < 0.3;
  }

  template <class F>
  bool WaitFor(F done, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(100ms);
    }
    return true;
  }

  std::string Logs() {
    std::string out;
    for (auto* p : {station_routing_.get(), robot1_routing_.get(), robot2_routing_.get()}) {
      out += p->out() + p->err();
    }
    return out;
  }

  std::string state_dir_;
  std::unique_ptr<Subprocess> sim_, station_routing_, robot1_routing_, robot2_routing_;
  std::unique_ptr<dds::Node> station_, robot1_, robot2_;
  std::vector<std::shared_ptr<void>> keep_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::MapSegment>> segments_;
  std::shared_ptr<dds::Publisher<saviour_msgs::msg::VictimReport>> victims_;
  std::shared_ptr<dds::Publisher<geometry_msgs::msg::Twist>> cmd_vel_;
  StationView view_;
  std::atomic<bool> stop_{false};
  std::thread spinner_;
  uint32_t produced_segments_ = 0;
  int produced_victims_ = 0;
};

TEST_F(RelayScenario, FarRobotReportsThroughTheRelayAndLosesNothingWhileCutOff) {
  // Connected through robot1: everything arrives.
  Produce(50);
  ASSERT_TRUE(
      WaitFor([&] { return view_.segment_count() == 50 && view_.victim_count() == 2; }, 90s))
      << view_.segment_count() << " segments, " << view_.victim_count() << " victims\n"
      << Logs();

  // robot1 drives out of the station's range: robot2 has no path any more.
  ASSERT_TRUE(DriveRobot1To(21.0)) << "robot1 at x = " << view_.x();
  std::this_thread::sleep_for(5s);  // measurements and link state catch up
  Produce(50);
  std::this_thread::sleep_for(5s);
  EXPECT_LT(view_.segment_count(), 100u) << "the station heard robot2 without a path";

  // Back in the middle: the backlog is repaired.
  ASSERT_TRUE(DriveRobot1To(9.0)) << "robot1 at x = " << view_.x();
  ASSERT_TRUE(
      WaitFor([&] { return view_.segment_count() == 100 && view_.victim_count() == 4; }, 120s))
      << view_.segment_count() << " segments, " << view_.victim_count() << " victims\n"
      << Logs();
  {
    std::lock_guard<std::mutex> lock(view_.mutex);
    EXPECT_EQ(*view_.segments.begin(), 1u);
    EXPECT_EQ(*view_.segments.rbegin(), 100u);
    EXPECT_EQ(view_.victim_samples, 4) << "a victim report was delivered twice";
    EXPECT_EQ(view_.collisions, 0);
    // robot2's table followed the radio when the path went and when it came back, well within
    // the time link state would take to age out (5 s).
    ASSERT_GE(view_.repair_s.size(), 2u);
    for (double s : view_.repair_s) {
      std::printf("route followed the radio after %.2f s (sim time)\n", s);
      EXPECT_LT(s, 4.0);
    }
  }
  // The relay really relayed, and the station's routing exits cleanly with its summary.
  for (auto* p : {station_routing_.get(), robot1_routing_.get(), robot2_routing_.get()}) {
    p->Signal(SIGINT);
    EXPECT_EQ(p->Wait(30s), 0) << p->out() << p->err();
  }
  EXPECT_NE(robot1_routing_->out().find("forwarded"), std::string::npos);
  EXPECT_EQ(robot1_routing_->out().find("forwarded 0,"), std::string::npos)
      << robot1_routing_->out();
  std::printf("%s", Logs().c_str());
}

}  // namespace
