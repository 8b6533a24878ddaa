#include "saviour/routing/router.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>

namespace saviour::routing {
namespace {

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kSecond = 1000 * kMs;

// A handful of routers on one emulated air: every transmission reaches every other router
// (as on the DDS air domain), whose link emulation decides what it really heard.
class Air {
 public:
  Router& Add(const std::string& id, RouterOptions options = {}) {
    options.self_id = id;
    routers_.emplace(id, std::make_unique<Router>(options));
    return *routers_[id];
  }
  Router& operator[](const std::string& id) { return *routers_.at(id); }
  void Replace(const std::string& id, std::unique_ptr<Router> router) {
    routers_[id] = std::move(router);
  }

  // Symmetric link quality between a and b (0 removes it).
  void SetLink(const std::string& a, const std::string& b, float quality) {
    quality_[{a, b}] = quality;
    quality_[{b, a}] = quality;
  }

  // Advances time, feeding measurements every second like the simulator does.
  void Run(int64_t duration_ns) {
    for (int64_t end = now_ + duration_ns; now_ < end; now_ += 10 * kMs) {
      if (now_ % kSecond == 0) {
        for (auto& [id, router] : routers_) router->UpdateLinks(now_, Links(id));
      }
      for (auto& [id, router] : routers_) router->Tick(now_);
      for (auto& [id, router] : routers_) {
        for (Frame& f : router->TakeTransmissions()) {
          ++transmissions_;
          for (auto& [other_id, other] : routers_) {
            if (other_id != id) other->Receive(now_, f);
          }
        }
      }
      for (auto& [id, router] : routers_) {
        for (Delivery& d : router->TakeDeliveries()) delivered_[id].push_back(std::move(d));
      }
    }
  }

  std::vector<LinkMeasurement> Links(const std::string& id) const {
    std::vector<LinkMeasurement> links;
    for (const auto& [key, q] : quality_) {
      if (key.first == id && q > 0) links.push_back({key.second, -70, q});
    }
    return links;
  }

  std::vector<Delivery>& delivered(const std::string& id) { return delivered_[id]; }
  int64_t now() const { return now_; }
  uint64_t transmissions() const { return transmissions_; }

 private:
  std::map<std::string, std::unique_ptr<Router>> routers_;
  std::map<std::pair<std::string, std::string>, float> quality_;
  std::map<std::string, std::vector<Delivery>> delivered_;
  int64_t now_ = 0;
  uint64_t transmissions_ = 0;
};

Outgoing Message(const std::string& topic, const std::string& to, DeliveryClass c,
                 const std::string& text, int64_t stamp = 0) {
  Outgoing m;
  m.topic = topic;
  m.type = "std_msgs/msg/String";
  m.payload.assign(text.begin(), text.end());
  m.destination = to;
  m.delivery_class = c;
  m.stamp_ns = stamp;
  return m;
}

std::set<std::string> Texts(const std::vector<Delivery>& deliveries) {
  std::set<std::string> out;
  for (const auto& d : deliveries) out.emplace(d.payload.begin(), d.payload.end());
  return out;
}

// station - robot1 - robot2, robot2 out of the station's range.
void Line(Air* air, RouterOptions options = {}) {
  air->Add("station", options);
  air->Add("robot1", options);
  air->Add("robot2", options);
  air->SetLink("station", "robot1", 1);
  air->SetLink("robot1", "robot2", 1);
}

TEST(RouterTest, RelaysThroughTheTeammateInTheMiddle) {
  Air air;
  Line(&air);
  air.Run(3 * kSecond);  // link state floods, routes form
  ASSERT_EQ(air["robot2"].routes().count("station"), 1u);
  EXPECT_EQ(air["robot2"].routes().at("station").next_hop, "robot1");
  air["robot2"].Send(
      air.now(), Message("/robot2/victims", "station", DeliveryClass::kMustDeliver, "victim-1"));
  air.Run(kSecond);
  ASSERT_EQ(air.delivered("station").size(), 1u);
  EXPECT_EQ(air.delivered("station")[0].source, "robot2");
  EXPECT_EQ(air.delivered("station")[0].hop_count, 2);
  EXPECT_EQ(air.delivered("station")[0].topic, "/robot2/victims");
  EXPECT_TRUE(air.delivered("robot1").empty());  // the relay only forwards
  EXPECT_GE(air["robot1"].counters().forwarded, 1u);
  EXPECT_EQ(air["robot2"].unacknowledged(), 0u);  // the acknowledgement came back
}

TEST(RouterTest, WithoutRelayingTheFarRobotCannotReport) {
  Air air;
  RouterOptions options;
  options.routes.relaying = false;
  Line(&air, options);
  air.Run(3 * kSecond);
  air["robot2"].Send(air.now(),
                     Message("/robot2/victims", "station", DeliveryClass::kMustDeliver, "v"));
  air.Run(3 * kSecond);
  EXPECT_TRUE(air.delivered("station").empty());
  EXPECT_EQ(air["robot2"].unacknowledged(), 1u);  // still owed
}

TEST(RouterTest, MustDeliverWaitsForAPathAndArrivesExactlyOnce) {
  Air air;
  Line(&air);
  air.SetLink("robot1", "robot2", 0);  // the relay drove away
  air.Run(6 * kSecond);
  EXPECT_EQ(air["robot2"].routes().count("station"), 0u);
  for (int i = 0; i < 5; ++i) {
    air["robot2"].Send(air.now(), Message("/robot2/victims", "station", DeliveryClass::kMustDeliver,
                                          "v" + std::to_string(i)));
  }
  air.Run(20 * kSecond);
  EXPECT_TRUE(air.delivered("station").empty());
  air.SetLink("robot1", "robot2", 1);  // and came back
  air.Run(4 * kSecond);
  EXPECT_EQ(Texts(air.delivered("station")), (std::set<std::string>{"v0", "v1", "v2", "v3", "v4"}));
  EXPECT_EQ(air.delivered("station").size(), 5u);  // no duplicates delivered
  EXPECT_EQ(air["robot2"].unacknowledged(), 0u);
}

TEST(RouterTest, ReliableStreamIsRepairedUnderHeavyLoss) {
  Air air;
  RouterOptions options;
  options.air_loss = 0.3;  // on every hop, both ways
  Line(&air, options);
  air.Run(5 * kSecond);
  for (int i = 0; i < 300; ++i) {
    air["robot2"].Send(air.now(), Message("/robot2/map_segments", "station",
                                          DeliveryClass::kReliable, std::to_string(i)));
    air.Run(20 * kMs);
  }
  air.Run(30 * kSecond);
  EXPECT_EQ(Texts(air.delivered("station")).size(), 300u);
  EXPECT_EQ(air.delivered("station").size(), 300u);
  EXPECT_GT(air["robot2"].counters().retransmissions, 0u);
  EXPECT_GT(air["station"].counters().dropped_by_link + air["robot1"].counters().dropped_by_link,
            0u);
}

TEST(RouterTest, LatestOnlySendsTheNewestAtItsRateAndDropsStaleOnes) {
  Air air;
  Line(&air);
  air.Run(3 * kSecond);
  for (int i = 0; i < 50; ++i) {  // 100 Hz of poses, sent at most at 2 Hz
    Outgoing m = Message("/robot1/pose", "station", DeliveryClass::kLatestOnly, std::to_string(i),
                         air.now());
    m.min_interval_s = 0.5;
    air["robot1"].Send(air.now(), m);
    air.Run(10 * kMs);
  }
  air.Run(kSecond);
  const auto& got = air.delivered("station");
  ASSERT_GE(got.size(), 1u);
  EXPECT_LE(got.size(), 3u);
  EXPECT_EQ(std::string(got.back().payload.begin(), got.back().payload.end()), "49");
  // No path: a teleop sample older than its max age never goes out.
  air.SetLink("station", "robot1", 0);
  air.Run(5 * kSecond);
  Outgoing teleop = Message("/robot1/teleop", "robot1", DeliveryClass::kLatestOnly, "t", air.now());
  teleop.max_age_s = 0.5;
  air["station"].Send(air.now(), teleop);
  air.Run(2 * kSecond);
  air.SetLink("station", "robot1", 1);
  air.Run(3 * kSecond);
  EXPECT_TRUE(air.delivered("robot1").empty());
  EXPECT_EQ(air["station"].counters().stale_dropped, 1u);
}

TEST(RouterTest, RouteChangesWhenTheRelayLeaves) {
  Air air;
  Line(&air);
  air.Add("robot3");
  air.SetLink("robot3", "station", 0.9f);
  air.SetLink("robot3", "robot2", 0.7f);
  air.Run(4 * kSecond);
  EXPECT_EQ(air["robot2"].routes().at("station").next_hop, "robot1");
  air.SetLink("robot1", "robot2", 0);
  const int64_t changed_at = air.now();
  int64_t repaired_at = -1;
  for (int i = 0; i < 500 && repaired_at < 0; ++i) {
    air.Run(10 * kMs);
    auto it = air["robot2"].routes().find("station");
    if (it != air["robot2"].routes().end() && it->second.next_hop == "robot3") {
      repaired_at = air.now();
    }
  }
  ASSERT_GE(repaired_at, 0);
  // Measurements come every second; the route follows the next one.
  EXPECT_LE(repaired_at - changed_at, 2 * kSecond);
  ::testing::Test::RecordProperty("repair_ms", std::to_string((repaired_at - changed_at) / kMs));
  air["robot2"].Send(air.now(),
                     Message("/robot2/victims", "station", DeliveryClass::kMustDeliver, "v"));
  air.Run(2 * kSecond);
  ASSERT_EQ(air.delivered("station").size(), 1u);
}

TEST(RouterTest, BandwidthGoesToVictimsBeforeImages) {
  Air air;
  RouterOptions options;
  options.link_bandwidth_bytes_per_s = 20'000;
  options.link_burst_bytes = 4'000;
  air.Add("station", options);
  air.Add("robot1", options);
  air.SetLink("station", "robot1", 1);
  air.Run(3 * kSecond);
  const std::string image(15'000, 'i');
  for (int i = 0; i < 10; ++i) {
    Outgoing m = Message("/robot1/camera/image/compressed", "station", DeliveryClass::kLatestOnly,
                         image + std::to_string(i), air.now());
    m.priority = 4;
    air["robot1"].Send(air.now(), m);
    air["robot1"].Send(air.now(), Message("/robot1/victims", "station", DeliveryClass::kMustDeliver,
                                          "v" + std::to_string(i)));
    air.Run(100 * kMs);
  }
  air.Run(3 * kSecond);
  std::set<std::string> victims;
  int images = 0;
  for (const auto& d : air.delivered("station")) {
    if (d.topic == "/robot1/victims") victims.emplace(d.payload.begin(), d.payload.end());
    if (d.topic == "/robot1/camera/image/compressed") ++images;
  }
  EXPECT_EQ(victims.size(), 10u);
  EXPECT_GE(images, 1);
  EXPECT_LT(images, 10);  // 150 kB of images cannot fit in 20 kB/s; the newest wins
}

TEST(RouterTest, TtlLimitsHops) {
  Air air;
  RouterOptions options;
  options.ttl = 1;
  Line(&air, options);
  air.Run(3 * kSecond);
  air["robot2"].Send(
      air.now(), Message("/robot2/status", "station", DeliveryClass::kLatestOnly, "s", air.now()));
  air.Run(kSecond);
  EXPECT_TRUE(air.delivered("station").empty());
  EXPECT_GE(air["robot1"].counters().ttl_expired, 1u);
}

TEST(RouterTest, SameSeedSameLosses) {
  auto run = [](uint64_t seed) {
    Air air;
    RouterOptions options;
    options.seed = seed;
    options.air_loss = 0.5;
    Line(&air, options);
    air.Run(20 * kSecond);
    return air["robot1"].counters().dropped_by_link;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_GT(run(4), 0u);
}

TEST(RouterTest, JournalCarriesMustDeliverAcrossARestart) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("router_journal_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "robot2.journal").string();
  Air air;
  Line(&air);
  air.SetLink("robot1", "robot2", 0);
  auto open = [&](uint32_t epoch) {
    std::map<std::string, JournalStream> streams;
    auto journal = Journal::Open(path, &streams);
    EXPECT_TRUE(journal.ok());
    RouterOptions options;
    options.self_id = "robot2";
    options.epoch = epoch;
    return std::make_unique<Router>(options, std::move(journal).value(), std::move(streams));
  };
  air.Replace("robot2", open(1));
  air.Run(3 * kSecond);
  air["robot2"].Send(air.now(), Message("/robot2/victims", "station", DeliveryClass::kMustDeliver,
                                        "before restart"));
  air.Run(kSecond);
  air.Replace("robot2", open(2));  // the process died and respawned
  EXPECT_EQ(air["robot2"].unacknowledged(), 1u);
  air.SetLink("robot1", "robot2", 1);
  air.Run(5 * kSecond);
  EXPECT_EQ(Texts(air.delivered("station")), (std::set<std::string>{"before restart"}));
  EXPECT_EQ(air["robot2"].unacknowledged(), 0u);
  std::filesystem::remove_all(dir);
}

TEST(RouterTest, OverheadIsSmallForSteadyTraffic) {
  Air air;
  Line(&air);
  for (int i = 0; i < 600; ++i) {  // 60 s of 10 Hz segments of 300 bytes
    air["robot2"].Send(air.now(), Message("/robot2/map_segments", "station",
                                          DeliveryClass::kReliable, std::string(300, 's')));
    air.Run(100 * kMs);
  }
  uint64_t control = 0, data = 0;
  for (const char* id : {"station", "robot1", "robot2"}) {
    control += air[id].counters().control_bytes_sent;
    data += air[id].counters().data_bytes_sent;
  }
  EXPECT_EQ(air.delivered("station").size(), 600u);
  const double overhead = static_cast<double>(control) / static_cast<double>(control + data);
  ::testing::Test::RecordProperty("overhead", std::to_string(overhead));
  EXPECT_LT(overhead, 0.1) << control << " control bytes, " << data << " data bytes";
}

}  // namespace
}  // namespace saviour::routing
