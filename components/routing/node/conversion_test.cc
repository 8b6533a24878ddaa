#include "conversion.h"

#include <gtest/gtest.h>

#include <cmath>

namespace saviour::routing {
namespace {

TEST(RoutingConversionTest, FrameRoundTripsWithAndWithoutLinkState) {
  Frame f;
  f.stamp_ns = 12'500'000'000;
  f.source = "robot2";
  f.destination = "station";
  f.next_hop = "robot1";
  f.previous_hop = "robot2";
  f.sequence_number = 77;
  f.ttl = 9;
  f.hop_count = 3;
  f.flags = kFlagAckRequested | kFlagRetransmission;
  f.delivery_class = DeliveryClass::kMustDeliver;
  f.stream_epoch = 5;
  f.stream_sequence_number = 12;
  f.stream_base = 10;
  f.inner_topic = "/robot2/victims";
  f.inner_type = "saviour_msgs/msg/VictimReport";
  f.payload = {0, 1, 0, 0, 42};
  auto back = FromMessage(ToMessage(f));
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back.value().stamp_ns, f.stamp_ns);
  EXPECT_EQ(back.value().next_hop, "robot1");
  EXPECT_EQ(back.value().flags, f.flags);
  EXPECT_EQ(back.value().delivery_class, DeliveryClass::kMustDeliver);
  EXPECT_EQ(back.value().stream_base, 10u);
  EXPECT_EQ(back.value().payload, f.payload);

  Frame ls;
  ls.source = ls.previous_hop = "robot1";
  ls.destination = ls.next_hop = kBroadcast;
  ls.flags = kFlagLinkState;
  ls.delivery_class = DeliveryClass::kControl;
  ls.link_state = LinkState{"robot1", 3'000'000'000, 4, {{"station", -80.5f, 0.75f}}};
  auto ls_back = FromMessage(ToMessage(ls));
  ASSERT_TRUE(ls_back.ok()) << ls_back.status().message();
  ASSERT_TRUE(ls_back.value().link_state.has_value());
  EXPECT_EQ(ls_back.value().link_state->sequence_number, 4u);
  ASSERT_EQ(ls_back.value().link_state->links.size(), 1u);
  EXPECT_FLOAT_EQ(ls_back.value().link_state->links[0].quality, 0.75f);
}

TEST(RoutingConversionTest, MalformedFramesAreRejected) {
  Frame f;
  f.source = "robot1";
  f.next_hop = "*";
  auto m = ToMessage(f);
  m.delivery_class(9);
  EXPECT_FALSE(FromMessage(m).ok());
  m.delivery_class(0);
  m.flags(kFlagLinkState);
  m.payload({1, 2, 3});  // not a LinkReport
  EXPECT_FALSE(FromMessage(m).ok());
  m.flags(0);
  m.source("");
  EXPECT_FALSE(FromMessage(m).ok());
}

TEST(RoutingConversionTest, OwnRowOfTheSignalMatrix) {
  saviour_msgs::msg::SignalMatrix matrix;
  matrix.node_ids({"robot1", "robot2", "station"});
  matrix.signal_dbm({0, -70, -95, -70, 0, -88, -95, -88, 0});
  matrix.delivery_ratio({1, 1, 0, 1, 1, 0.8f, 0, 0.8f, 1});
  auto links = OwnLinks(matrix, "robot2");
  ASSERT_TRUE(links.ok());
  ASSERT_EQ(links.value().size(), 2u);
  EXPECT_EQ(links.value()[0].neighbour_id, "robot1");
  EXPECT_FLOAT_EQ(links.value()[1].quality, 0.8f);
  EXPECT_EQ(OwnLinks(matrix, "robot1").value().size(), 1u);  // station below the cutoff
  EXPECT_FALSE(OwnLinks(matrix, "robot7").ok());
  matrix.delivery_ratio()[5] = std::nanf("");
  EXPECT_FALSE(OwnLinks(matrix, "robot2").ok());
  matrix.signal_dbm().pop_back();
  EXPECT_FALSE(OwnLinks(matrix, "robot2").ok());
}

}  // namespace
}  // namespace saviour::routing
