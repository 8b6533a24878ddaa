#include "saviour/routing/link_state.h"

#include <gtest/gtest.h>

namespace saviour::routing {
namespace {

constexpr int64_t kSecond = 1'000'000'000;

LinkState State(const std::string& id, uint32_t seq,
                std::vector<std::pair<std::string, float>> links) {
  LinkState s{id, 0, seq, {}};
  for (auto& [n, q] : links) s.links.push_back({n, -60, q});
  return s;
}

TEST(LinkStateTest, NewerReportsReplaceOlderOnes) {
  LinkStateDatabase db;
  EXPECT_TRUE(db.Update(0, State("a", 2, {{"b", 1}})));
  EXPECT_FALSE(db.Update(0, State("a", 2, {{"b", 0.5}})));  // duplicate flood copy
  EXPECT_FALSE(db.Update(0, State("a", 1, {{"b", 0.5}})));  // older
  EXPECT_DOUBLE_EQ(db.Quality("a", "b"), 1);
  EXPECT_TRUE(db.Update(0, State("a", 3, {{"b", 0.5}})));
  EXPECT_DOUBLE_EQ(db.Quality("a", "b"), 0.5);
}

TEST(LinkStateTest, QualityIsTheWorseOfBothEndsOrTheOneReported) {
  LinkStateDatabase db;
  db.Update(0, State("a", 1, {{"b", 0.9}, {"c", 0.7}}));
  db.Update(0, State("b", 1, {{"a", 0.6}}));
  EXPECT_FLOAT_EQ(db.Quality("a", "b"), 0.6f);
  EXPECT_FLOAT_EQ(db.Quality("b", "a"), 0.6f);
  EXPECT_FLOAT_EQ(db.Quality("c", "a"), 0.7f);  // c has not reported yet
  EXPECT_DOUBLE_EQ(db.Quality("b", "c"), 0);
}

TEST(LinkStateTest, SilentNodesAgeOut) {
  LinkStateDatabase db(3.0);
  db.Update(0, State("a", 1, {{"b", 1}}));
  db.Update(2 * kSecond, State("b", 1, {{"a", 1}}));
  EXPECT_FALSE(db.Expire(3 * kSecond));
  EXPECT_TRUE(db.Expire(3 * kSecond + 1));
  EXPECT_EQ(db.states().count("a"), 0u);
  EXPECT_EQ(db.states().count("b"), 1u);
  // Once gone, a restarted node numbering from 1 is accepted again.
  EXPECT_TRUE(db.Update(4 * kSecond, State("a", 1, {})));
}

TEST(LinkStateTest, ShortestPathsRelayThroughTheMiddle) {
  // station - robot1 - robot2 in a line; robot2 cannot hear the station.
  LinkStateDatabase db;
  db.Update(0, State("station", 1, {{"robot1", 1}}));
  db.Update(0, State("robot1", 1, {{"station", 1}, {"robot2", 1}}));
  db.Update(0, State("robot2", 1, {{"robot1", 1}}));
  const RoutingTable table = ComputeRoutes(db, "robot2", {});
  ASSERT_EQ(table.count("station"), 1u);
  const Route& r = table.at("station");
  EXPECT_EQ(r.next_hop, "robot1");
  EXPECT_EQ(r.hop_count, 2);
  EXPECT_EQ(r.path, (std::vector<std::string>{"robot2", "robot1", "station"}));
  EXPECT_DOUBLE_EQ(r.cost, 2 * (1 + 0.5));
}

TEST(LinkStateTest, CostWeighsNoiseAgainstHops) {
  LinkStateDatabase db;
  // a-c direct but lossy (q 0.5: ETX 4), or a-b-c clean (2 hops: 1.5 + 1.5).
  db.Update(0, State("a", 1, {{"b", 1}, {"c", 0.5}}));
  db.Update(0, State("b", 1, {{"a", 1}, {"c", 1}}));
  db.Update(0, State("c", 1, {{"a", 0.5}, {"b", 1}}));
  EXPECT_EQ(ComputeRoutes(db, "a", {}).at("c").next_hop, "b");
  // A good direct link (q 0.9: 1/0.81 + 0.5 = 1.73) beats two clean hops (3.0).
  db.Update(0, State("a", 2, {{"b", 1}, {"c", 0.9}}));
  db.Update(0, State("c", 2, {{"a", 0.9}, {"b", 1}}));
  const Route r = ComputeRoutes(db, "a", {}).at("c");
  EXPECT_EQ(r.next_hop, "c");
  EXPECT_EQ(r.hop_count, 1);
}

TEST(LinkStateTest, TableFollowsALinkChange) {
  LinkStateDatabase db;
  db.Update(0, State("s", 1, {{"r1", 1}, {"r3", 1}}));
  db.Update(0, State("r1", 1, {{"s", 1}, {"r2", 1}}));
  db.Update(0, State("r3", 1, {{"s", 1}, {"r2", 0.8}}));
  db.Update(0, State("r2", 1, {{"r1", 1}, {"r3", 0.8}}));
  EXPECT_EQ(ComputeRoutes(db, "r2", {}).at("s").next_hop, "r1");
  // r1 drives away from r2: both ends stop reporting the link.
  db.Update(0, State("r1", 2, {{"s", 1}}));
  db.Update(0, State("r2", 2, {{"r3", 0.8}}));
  EXPECT_EQ(ComputeRoutes(db, "r2", {}).at("s").next_hop, "r3");
  // And r3 too: the station is unreachable, so it has no route at all.
  db.Update(0, State("r2", 3, {}));
  db.Update(0, State("r3", 2, {{"s", 1}}));
  EXPECT_EQ(ComputeRoutes(db, "r2", {}).count("s"), 0u);
}

TEST(LinkStateTest, WithoutRelayingOnlyNeighboursAreReachable) {
  LinkStateDatabase db;
  db.Update(0, State("s", 1, {{"r1", 1}}));
  db.Update(0, State("r1", 1, {{"s", 1}, {"r2", 1}}));
  db.Update(0, State("r2", 1, {{"r1", 1}}));
  RouteOptions options;
  options.relaying = false;
  const RoutingTable table = ComputeRoutes(db, "r2", options);
  EXPECT_EQ(table.count("r1"), 1u);
  EXPECT_EQ(table.count("s"), 0u);
}

TEST(LinkStateTest, TooWeakLinksAreIgnored) {
  LinkStateDatabase db;
  db.Update(0, State("a", 1, {{"b", 0.01f}}));
  EXPECT_TRUE(ComputeRoutes(db, "a", {}).empty());
}

}  // namespace
}  // namespace saviour::routing
