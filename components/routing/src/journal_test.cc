#include "saviour/routing/journal.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace saviour::routing {
namespace {

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("journal_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "robot1.journal").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  static Frame Victim(uint32_t epoch, uint32_t number, const std::string& text) {
    Frame f;
    f.source = "robot1";
    f.destination = "station";
    f.stream_epoch = epoch;
    f.stream_sequence_number = number;
    f.stamp_ns = 1000 + number;
    f.inner_topic = "/robot1/victims";
    f.inner_type = "saviour_msgs/msg/VictimReport";
    f.payload.assign(text.begin(), text.end());
    return f;
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(JournalTest, KeepsWhatIsPendingAcrossReopen) {
  std::map<std::string, JournalStream> streams;
  {
    auto journal = Journal::Open(path_, &streams);
    ASSERT_TRUE(journal.ok()) << journal.status().message();
    EXPECT_TRUE(streams.empty());
    for (uint32_t n = 1; n <= 3; ++n) ASSERT_TRUE(journal.value()->Added(Victim(9, n, "v")).ok());
    ASSERT_TRUE(journal.value()->Settled("station", 9, 2).ok());
  }
  auto journal = Journal::Open(path_, &streams);
  ASSERT_TRUE(journal.ok());
  ASSERT_EQ(streams.count("station"), 1u);
  const JournalStream& s = streams["station"];
  EXPECT_EQ(s.epoch, 9u);
  EXPECT_EQ(s.next_number, 4u);
  ASSERT_EQ(s.pending.size(), 2u);
  EXPECT_EQ(s.pending[0].stream_sequence_number, 1u);
  EXPECT_EQ(s.pending[1].stream_sequence_number, 3u);
  EXPECT_EQ(s.pending[1].inner_topic, "/robot1/victims");
  EXPECT_EQ(s.pending[1].stamp_ns, 1003);
  EXPECT_EQ(std::string(s.pending[1].payload.begin(), s.pending[1].payload.end()), "v");
}

TEST_F(JournalTest, NumberingSurvivesWhenEverythingWasSettled) {
  std::map<std::string, JournalStream> streams;
  {
    auto journal = Journal::Open(path_, &streams);
    ASSERT_TRUE(journal.value()->Added(Victim(3, 1, "a")).ok());
    ASSERT_TRUE(journal.value()->Settled("station", 3, 1).ok());
  }
  { auto again = Journal::Open(path_, &streams); }  // compacts to the numbering alone
  auto journal = Journal::Open(path_, &streams);
  EXPECT_TRUE(streams["station"].pending.empty());
  EXPECT_EQ(streams["station"].next_number, 2u);
  EXPECT_EQ(streams["station"].epoch, 3u);
}

TEST_F(JournalTest, TornTailAndCorruptRecordsLoseOnlyThemselves) {
  std::map<std::string, JournalStream> streams;
  {
    auto journal = Journal::Open(path_, &streams);
    for (uint32_t n = 1; n <= 3; ++n) ASSERT_TRUE(journal.value()->Added(Victim(1, n, "x")).ok());
  }
  const auto size = std::filesystem::file_size(path_);
  {
    // Flip a byte inside the second record's body, then cut the file mid-record.
    std::fstream f(path_, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    f.put('\x7f');
  }
  std::filesystem::resize_file(path_, size - 5);
  auto journal = Journal::Open(path_, &streams);
  ASSERT_TRUE(journal.ok());
  EXPECT_EQ(journal.value()->corrupt_records(), 1u);
  ASSERT_EQ(streams["station"].pending.size(), 1u);
  EXPECT_EQ(streams["station"].pending[0].stream_sequence_number, 1u);
}

TEST_F(JournalTest, UnwritablePathIsAnError) {
  std::map<std::string, JournalStream> streams;
  auto journal = Journal::Open((dir_ / "missing" / "x.journal").string(), &streams);
  ASSERT_FALSE(journal.ok());
  EXPECT_NE(journal.status().message().find("missing"), std::string::npos);
}

}  // namespace
}  // namespace saviour::routing
