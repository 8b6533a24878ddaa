#include "saviour/routing/reliable_delivery.h"

#include <gtest/gtest.h>

namespace saviour::routing {
namespace {

constexpr int64_t kSecond = 1'000'000'000;

std::vector<uint32_t> Numbers(const std::vector<ReliableSender::Pending*>& due) {
  std::vector<uint32_t> out;
  for (auto* p : due) out.push_back(p->frame.stream_sequence_number);
  return out;
}

void SendAll(ReliableSender* sender, int64_t now) {
  for (auto* p : sender->Due(now)) sender->MarkSent(p, now);
}

TEST(ReliableSenderTest, NumbersFramesAndKeepsThemUntilAcknowledged) {
  ReliableSender sender(7, {});
  for (int i = 0; i < 5; ++i) sender.Add(0, Frame{});
  EXPECT_EQ(Numbers(sender.Due(0)), (std::vector<uint32_t>{1, 2, 3, 4, 5}));
  SendAll(&sender, 0);
  EXPECT_TRUE(sender.Due(kSecond / 2).empty());  // in flight, not timed out
  EXPECT_EQ(sender.OnAck(7, 2, {4}), (std::vector<uint32_t>{1, 2, 4}));
  EXPECT_EQ(sender.base(), 3u);
  // 3 was sent before 4 arrived, so it was lost: resent at once. 5 waits for its timeout.
  EXPECT_EQ(Numbers(sender.Due(kSecond / 2)), (std::vector<uint32_t>{3}));
  EXPECT_TRUE(sender.OnAck(8, 5, {}).empty());  // another epoch's acknowledgement
  EXPECT_EQ(sender.OnAck(7, 5, {}).size(), 2u);
  EXPECT_EQ(sender.pending(), 0u);
  EXPECT_EQ(sender.base(), 6u);
}

TEST(ReliableSenderTest, TimeoutBacksOffWhileNothingIsHeard) {
  RetransmitOptions options;
  options.initial_timeout_s = 1;
  options.max_timeout_s = 4;
  ReliableSender sender(1, options);
  sender.Add(0, Frame{});
  int64_t now = 0;
  std::vector<int64_t> sent_at;
  for (; now <= 20 * kSecond; now += kSecond / 10) {
    for (auto* p : sender.Due(now)) {
      sender.MarkSent(p, now);
      sent_at.push_back(now);
    }
  }
  // 0, +1, +2, +4, +4, +4 ...
  ASSERT_GE(sent_at.size(), 5u);
  EXPECT_NEAR((sent_at[1] - sent_at[0]) / 1e9, 1, 1e-6);
  EXPECT_NEAR((sent_at[2] - sent_at[1]) / 1e9, 2, 1e-6);
  EXPECT_NEAR((sent_at[3] - sent_at[2]) / 1e9, 4, 1e-6);
  EXPECT_NEAR((sent_at[4] - sent_at[3]) / 1e9, 4, 1e-6);
  // A path appears again: everything goes at once.
  sender.ResetBackoff();
  EXPECT_EQ(sender.Due(now).size(), 1u);
}

TEST(ReliableSenderTest, BacklogBeyondTheLimitDropsTheOldest) {
  RetransmitOptions options;
  options.max_pending = 3;
  ReliableSender sender(1, options);
  for (int i = 0; i < 5; ++i) sender.Add(0, Frame{});
  EXPECT_EQ(sender.dropped(), 2u);
  EXPECT_EQ(sender.base(), 3u);
}

TEST(ReliableReceiverTest, CumulativeAndSelectiveAcknowledgement) {
  ReliableReceiver receiver;
  EXPECT_TRUE(receiver.Accept(5, 1, 1));
  EXPECT_TRUE(receiver.Accept(5, 3, 1));
  EXPECT_TRUE(receiver.Accept(5, 4, 1));
  EXPECT_FALSE(receiver.Accept(5, 3, 1));  // duplicate
  EXPECT_EQ(receiver.cumulative(), 1u);
  EXPECT_EQ(receiver.Selective(10), (std::vector<uint32_t>{3, 4}));
  EXPECT_EQ(receiver.Selective(1), (std::vector<uint32_t>{3}));
  EXPECT_TRUE(receiver.Accept(5, 2, 1));
  EXPECT_EQ(receiver.cumulative(), 4u);
  EXPECT_TRUE(receiver.Selective(10).empty());
  EXPECT_FALSE(receiver.Accept(5, 1, 1));
}

TEST(ReliableReceiverTest, BaseSettlesWhatTheSenderGaveUp) {
  ReliableReceiver receiver;
  EXPECT_TRUE(receiver.Accept(1, 10, 8));  // a receiver that restarted mid-stream
  EXPECT_EQ(receiver.cumulative(), 7u);
  EXPECT_EQ(receiver.Selective(10), (std::vector<uint32_t>{10}));
  EXPECT_TRUE(receiver.Accept(1, 8, 8));
  EXPECT_TRUE(receiver.Accept(1, 9, 8));
  EXPECT_EQ(receiver.cumulative(), 10u);
}

TEST(ReliableReceiverTest, NewEpochRestartsTheStream) {
  ReliableReceiver receiver;
  for (uint32_t n = 1; n <= 50; ++n) receiver.Accept(1, n, 1);
  EXPECT_TRUE(receiver.Accept(2, 1, 1));  // the source restarted without a journal
  EXPECT_EQ(receiver.epoch(), 2u);
  EXPECT_EQ(receiver.cumulative(), 1u);
}

}  // namespace
}  // namespace saviour::routing
