#include "saviour/bag/mcap.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace saviour::bag {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "/bag_" + std::to_string(getpid()) + "_" + name;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Payload of message i: deterministic bytes, 100 of them (cached: tests compare many times).
const std::vector<uint8_t>& Payload(int i) {
  static std::vector<std::vector<uint8_t>> cache;
  if (cache.empty()) {
    std::mt19937 rng(42);
    for (int k = 0; k < 1000; ++k) {
      std::vector<uint8_t> p(100);
      for (auto& b : p) b = static_cast<uint8_t>(rng());
      p[0] = static_cast<uint8_t>(k);
      p[1] = static_cast<uint8_t>(k >> 8);
      cache.push_back(std::move(p));
    }
  }
  return cache.at(i);
}

constexpr int kPerChunk = 10;
// Each message record in a chunk is 9 + 22 + 100 bytes; a chunk closes after kPerChunk.
constexpr size_t kChunkSize = kPerChunk * (9 + 22 + 100);

// Writes `n` messages alternating between two channels; returns the file's bytes.
std::string WriteSample(const std::string& path, Compression compression, int n) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = kChunkSize;
  auto writer = McapWriter::Open(path, options);
  EXPECT_TRUE(writer.ok()) << writer.status().message();
  auto& w = *writer.value();
  const uint16_t schema = w.AddSchema("pkg/msg/A", "ros2msg", "int32 a").value();
  const uint16_t a = w.AddChannel(schema, "/a", "cdr", {{"qos_profile", "state"}}).value();
  const uint16_t b = w.AddChannel(schema, "/b", "cdr", {}).value();
  for (int i = 0; i < n; ++i) {
    const auto& p = Payload(i);
    EXPECT_TRUE(w.Write(i % 2 ? b : a, i, 1000 + i * 10, 900 + i * 10, p.data(), p.size()).ok());
  }
  EXPECT_TRUE(w.Close().ok());
  return ReadFile(path);
}

struct Collected {
  std::vector<int> indexes;  // message numbers in arrival order
  std::vector<Problem> problems;
  ScanResult result;
};

Collected ScanReader(Result<std::unique_ptr<McapReader>> reader);
Collected ScanFile(const std::string& path) { return ScanReader(McapReader::Open(path)); }

Collected ScanReader(Result<std::unique_ptr<McapReader>> reader) {
  Collected c;
  EXPECT_TRUE(reader.ok()) << reader.status().message();
  if (!reader.ok()) return c;
  c.result = reader.value()->Scan(
      [&](const MessageView& m, const ScanResult&) {
        const int i = m.data[0] | (m.data[1] << 8);
        const auto& expected = Payload(i);
        EXPECT_EQ(std::vector<uint8_t>(m.data, m.data + m.size), expected);
        EXPECT_EQ(m.log_time_ns, 1000u + i * 10);
        EXPECT_EQ(m.publish_time_ns, 900u + i * 10);
        EXPECT_EQ(m.sequence, static_cast<uint32_t>(i));
        c.indexes.push_back(i);
        return true;
      },
      [&](const Problem& p) { c.problems.push_back(p); });
  return c;
}

std::vector<int> Range(int from, int to) {
  std::vector<int> v;
  for (int i = from; i < to; ++i) v.push_back(i);
  return v;
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EveryMessageReadsBackWithSummaryAndIndexes) {
  const std::string path = TempPath("roundtrip.mcap");
  WriteSample(path, GetParam(), 95);
  auto reader = McapReader::Open(path).value();
  std::vector<Problem> problems;
  const Summary summary = reader->ReadSummary([&](const Problem& p) { problems.push_back(p); });
  EXPECT_TRUE(problems.empty());
  ASSERT_TRUE(summary.present);
  ASSERT_EQ(summary.schemas.size(), 1u);
  EXPECT_EQ(summary.schemas[0].data, "int32 a");
  ASSERT_EQ(summary.channels.size(), 2u);
  EXPECT_EQ(summary.channels[0].metadata.at("qos_profile"), "state");
  ASSERT_TRUE(summary.has_statistics);
  EXPECT_EQ(summary.statistics.message_count, 95u);
  EXPECT_EQ(summary.statistics.chunk_count, 10u);
  EXPECT_EQ(summary.statistics.message_start_time_ns, 1000u);
  EXPECT_EQ(summary.statistics.message_end_time_ns, 1940u);
  EXPECT_EQ(summary.statistics.channel_message_counts.at(0), 48u);
  EXPECT_EQ(summary.statistics.channel_message_counts.at(1), 47u);
  ASSERT_EQ(summary.chunk_indexes.size(), 10u);
  EXPECT_EQ(summary.chunk_indexes[0].compression, CompressionName(GetParam()));
  EXPECT_EQ(summary.chunk_indexes[0].message_index_offsets.size(), 2u);
  EXPECT_EQ(summary.chunk_indexes[9].message_start_time_ns, 1900u);

  const Collected c = ScanFile(path);
  EXPECT_TRUE(c.problems.empty()) << c.problems[0].message;
  EXPECT_TRUE(c.result.complete);
  EXPECT_EQ(c.indexes, Range(0, 95));
  EXPECT_EQ(c.result.chunks, 10u);
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4));

TEST(McapCorruption, FileCutAtAnyByteKeepsEveryCompleteChunk) {
  const std::string path = TempPath("full.mcap");
  const std::string bytes = WriteSample(path, Compression::kZstd, 40);  // 4 chunks
  auto summary = McapReader::Open(path).value()->ReadSummary(nullptr);
  ASSERT_EQ(summary.chunk_indexes.size(), 4u);
  for (size_t cut = 8; cut < bytes.size(); ++cut) {
    int complete_chunks = 0;
    for (const auto& ci : summary.chunk_indexes) {
      if (ci.chunk_start_offset + ci.chunk_length <= cut) ++complete_chunks;
    }
    const Collected c = ScanReader(McapReader::FromBytes(bytes.substr(0, cut)));
    ASSERT_EQ(c.indexes, Range(0, complete_chunks * kPerChunk)) << "cut at " << cut;
    // Only a file cut inside its last 8 bytes (the end magic) may look complete.
    EXPECT_FALSE(c.result.complete) << "cut at " << cut;
    EXPECT_FALSE(c.problems.empty()) << "cut at " << cut;
  }
  std::remove(path.c_str());
}

TEST(McapCorruption, BadChunkCrcLosesOnlyThatChunk) {
  const std::string path = TempPath("crc.mcap");
  std::string bytes = WriteSample(path, Compression::kNone, 40);
  auto summary = McapReader::Open(path).value()->ReadSummary(nullptr);
  const auto& chunk = summary.chunk_indexes[1];
  // Flip a payload byte in the middle of the second chunk's records.
  bytes[chunk.chunk_start_offset + chunk.chunk_length - 50] ^= 0x5a;
  WriteFile(path, bytes);
  const Collected c = ScanFile(path);
  std::vector<int> expected = Range(0, 10);
  for (int i = 20; i < 40; ++i) expected.push_back(i);
  EXPECT_EQ(c.indexes, expected);
  EXPECT_EQ(c.result.bad_chunks, 1u);
  bool crc_reported = false;
  for (const auto& p : c.problems)
    crc_reported |= p.message.find("CRC mismatch") != std::string::npos;
  EXPECT_TRUE(crc_reported);
  std::remove(path.c_str());
}

TEST(McapCorruption, CorruptZstdChunkIsReportedNotFatal) {
  const std::string path = TempPath("zstd_bad.mcap");
  std::string bytes = WriteSample(path, Compression::kZstd, 40);
  auto summary = McapReader::Open(path).value()->ReadSummary(nullptr);
  const auto& chunk = summary.chunk_indexes[2];
  for (int k = 0; k < 8; ++k) bytes[chunk.chunk_start_offset + chunk.chunk_length - 20 + k] ^= 0xff;
  WriteFile(path, bytes);
  const Collected c = ScanFile(path);
  std::vector<int> expected = Range(0, 20);
  for (int i = 30; i < 40; ++i) expected.push_back(i);
  EXPECT_EQ(c.indexes, expected);
  EXPECT_EQ(c.result.bad_chunks, 1u);
  std::remove(path.c_str());
}

TEST(McapCorruption, BadRecordLengthResynchronisesOnTheNextChunk) {
  for (uint64_t bad_length : {uint64_t{0xffffffffffff}, uint64_t{3}, uint64_t{500}}) {
    const std::string path = TempPath("length.mcap");
    std::string bytes = WriteSample(path, Compression::kLz4, 40);
    auto summary = McapReader::Open(path).value()->ReadSummary(nullptr);
    const uint64_t at = summary.chunk_indexes[1].chunk_start_offset;
    ASSERT_EQ(bytes[at], 0x06);
    for (int i = 0; i < 8; ++i) bytes[at + 1 + i] = static_cast<char>(bad_length >> (8 * i));
    WriteFile(path, bytes);
    const Collected c = ScanFile(path);
    std::vector<int> expected = Range(0, 10);
    for (int i = 20; i < 40; ++i) expected.push_back(i);
    EXPECT_EQ(c.indexes, expected) << "length " << bad_length;
    EXPECT_FALSE(c.problems.empty());
    std::remove(path.c_str());
  }
}

TEST(McapCorruption, GarbageAppendedIsReportedAndEveryMessageKept) {
  const std::string path = TempPath("garbage.mcap");
  std::string bytes = WriteSample(path, Compression::kZstd, 40);
  std::mt19937 rng(42);
  for (int i = 0; i < 333; ++i) bytes.push_back(static_cast<char>(rng()));
  WriteFile(path, bytes);
  auto reader = McapReader::Open(path).value();
  std::vector<Problem> summary_problems;
  EXPECT_FALSE(
      reader->ReadSummary([&](const Problem& p) { summary_problems.push_back(p); }).present);
  EXPECT_EQ(summary_problems.size(), 1u);
  const Collected c = ScanFile(path);
  EXPECT_EQ(c.indexes, Range(0, 40));
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_NE(c.problems[0].message.find("333 bytes of garbage"), std::string::npos);
  std::remove(path.c_str());
}

TEST(McapCorruption, BadSummaryCrcIsReported) {
  const std::string path = TempPath("summary_crc.mcap");
  std::string bytes = WriteSample(path, Compression::kZstd, 40);
  auto summary_before = McapReader::Open(path).value()->ReadSummary(nullptr);
  // The Statistics record's message count sits in the summary after schemas and channels.
  const size_t footer = bytes.size() - 8 - 29;
  uint64_t summary_start = 0;
  for (int i = 0; i < 8; ++i) {
    summary_start |= static_cast<uint64_t>(static_cast<uint8_t>(bytes[footer + 9 + i])) << (8 * i);
  }
  bytes[summary_start + 12] ^= 1;
  WriteFile(path, bytes);
  std::vector<Problem> problems;
  auto summary =
      McapReader::Open(path).value()->ReadSummary([&](const Problem& p) { problems.push_back(p); });
  EXPECT_FALSE(summary.present);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].message.find("summary CRC mismatch"), std::string::npos);
  EXPECT_EQ(ScanFile(path).indexes, Range(0, 40));
  std::remove(path.c_str());
}

TEST(McapRecover, TruncatedFileBecomesACompleteFile) {
  const std::string path = TempPath("to_recover.mcap");
  std::string bytes = WriteSample(path, Compression::kZstd, 40);
  auto summary = McapReader::Open(path).value()->ReadSummary(nullptr);
  // Cut in the middle of the fourth chunk, as a crash would.
  const auto& last = summary.chunk_indexes[3];
  WriteFile(path, bytes.substr(0, last.chunk_start_offset + last.chunk_length / 2));
  const std::string out = TempPath("recovered.mcap");
  std::vector<Problem> problems;
  auto kept = Recover(path, out, WriterOptions{}, [&](const Problem& p) { problems.push_back(p); });
  ASSERT_TRUE(kept.ok()) << kept.status().message();
  EXPECT_EQ(kept.value(), 30u);
  EXPECT_FALSE(problems.empty());
  auto recovered = McapReader::Open(out).value();
  std::vector<Problem> after;
  const Summary s = recovered->ReadSummary([&](const Problem& p) { after.push_back(p); });
  EXPECT_TRUE(s.present);
  EXPECT_TRUE(after.empty());
  EXPECT_EQ(s.statistics.message_count, 30u);
  ASSERT_EQ(s.channels.size(), 2u);
  EXPECT_EQ(s.channels[0].topic, "/a");
  EXPECT_EQ(s.channels[0].metadata.at("qos_profile"), "state");
  const Collected c = ScanFile(out);
  EXPECT_TRUE(c.problems.empty());
  EXPECT_EQ(c.indexes, Range(0, 30));
  std::remove(path.c_str());
  std::remove(out.c_str());
}

TEST(McapFilter, KeepsOnlyTheChosenChannelsByteForByte) {
  const std::string path = TempPath("to_filter.mcap");
  WriteSample(path, Compression::kZstd, 40);  // even messages on /a, odd ones on /b
  const std::string out = TempPath("filtered.mcap");
  auto kept = Filter(
      path, out, WriterOptions{}, [](const Channel& c) { return c.topic == "/b"; },
      [](const Problem& p) { ADD_FAILURE() << p.message; });
  ASSERT_TRUE(kept.ok()) << kept.status().message();
  EXPECT_EQ(kept.value(), 20u);
  const Summary s = McapReader::Open(out).value()->ReadSummary(nullptr);
  ASSERT_TRUE(s.present);
  ASSERT_EQ(s.channels.size(), 1u);
  EXPECT_EQ(s.channels[0].topic, "/b");
  EXPECT_EQ(s.schemas.size(), 1u);
  std::vector<int> odd;
  for (int i = 1; i < 40; i += 2) odd.push_back(i);
  EXPECT_EQ(ScanFile(out).indexes, odd);
  std::remove(path.c_str());
  std::remove(out.c_str());
}

TEST(McapReader, RejectsFilesThatAreNotMcap) {
  const std::string path = TempPath("not.mcap");
  WriteFile(path, "hello, this is not an MCAP file");
  auto reader = McapReader::Open(path);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.status().message().find("not an MCAP file"), std::string::npos);
  WriteFile(path, "");
  EXPECT_FALSE(McapReader::Open(path).ok());
  EXPECT_FALSE(McapReader::Open(path + ".missing").ok());
  std::remove(path.c_str());
}

TEST(McapWriter, RejectsUnknownChannelsAndSchemas) {
  const std::string path = TempPath("bad_ids.mcap");
  auto writer = McapWriter::Open(path, WriterOptions{}).value();
  EXPECT_FALSE(writer->AddChannel(3, "/x", "cdr", {}).ok());
  const uint8_t byte = 1;
  EXPECT_FALSE(writer->Write(0, 0, 0, 0, &byte, 1).ok());
  EXPECT_TRUE(writer->Close().ok());
  EXPECT_FALSE(ParseCompression("gzip").ok());
  EXPECT_EQ(ParseCompression("none").value(), Compression::kNone);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace saviour::bag
