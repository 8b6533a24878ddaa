// A small MCAP (https://mcap.dev/spec, format version 0) writer and reader, written from the
// public specification: chunked files with zstd or lz4 compression, CRC-32 over chunks, the
// data section and the summary, message indexes after every chunk, and a summary with schemas,
// channels, statistics, chunk indexes and summary offsets. No DDS here: payloads are bytes.
//
// McapWriter is not thread-safe (one writer thread); McapReader is immutable after Open and
// may be shared by threads that only read.
#ifndef SAVIOUR_BAG_MCAP_H_
#define SAVIOUR_BAG_MCAP_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "saviour/dds/status.h"

namespace saviour::bag {

// Record opcodes of the specification.
enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Compression { kNone, kZstd, kLz4 };
// "" / "zstd" / "lz4", as the Chunk record names them.
const char* CompressionName(Compression compression);
Result<Compression> ParseCompression(const std::string& name);  // also accepts "none"

struct Schema {
  uint16_t id = 0;  // > 0
  std::string name;
  std::string encoding;  // "ros2msg", "omgidl", ...
  std::string data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;
};

// A message as read: the payload points into the reader's memory (valid while the reader
// and, for chunked messages, the current callback live).
struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  const uint8_t* data = nullptr;
  size_t size = 0;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct ChunkIndex {
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct WriterOptions {
  Compression compression = Compression::kZstd;
  int zstd_level = 1;                       // 1 is fast enough to record at disk speed
  size_t chunk_size = 4 * 1024 * 1024;      // uncompressed bytes before a chunk is closed
  std::string profile = "ros2";             // Header.profile
  std::string library = "saviour-bag 0.1";  // Header.library
  bool fsync_on_chunk = false;  // fdatasync after every chunk: survives power loss, slower
};

// Writes an MCAP file. Messages go into the current chunk; a chunk is compressed and written
// (with its message indexes) when it holds chunk_size bytes, on Flush(), and on Close(), so a
// file cut at any byte is readable up to its last complete chunk. Schemas and channels are
// written to the data section as they are added (before any chunk that uses them) and again in
// the summary.
class McapWriter {
 public:
  // Creates (truncates) `path` and writes the magic and Header.
  static Result<std::unique_ptr<McapWriter>> Open(const std::string& path,
                                                  const WriterOptions& options);
  ~McapWriter();  // closes the file properly if Close() was not called
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Returns the new schema's id.
  Result<uint16_t> AddSchema(const std::string& name, const std::string& encoding,
                             const std::string& data);
  // Returns the new channel's id; schema_id must have been returned by AddSchema (or be 0).
  Result<uint16_t> AddChannel(uint16_t schema_id, const std::string& topic,
                              const std::string& message_encoding,
                              const std::map<std::string, std::string>& metadata);
  // Appends one message to the current chunk; channel_id must exist.
  Status Write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
               uint64_t publish_time_ns, const uint8_t* data, size_t size);
  // Closes the current chunk (if it holds messages) and writes it to the file.
  Status Flush();
  // Writes the last chunk, Data End, the summary, Footer and magic; the file is then complete.
  Status Close();

  uint64_t file_bytes() const { return offset_; }  // bytes written to the file so far
  uint64_t message_count() const { return statistics_.message_count; }
  const Statistics& statistics() const { return statistics_; }
  const std::string& path() const { return path_; }

 private:
  McapWriter(std::string path, int fd, const WriterOptions& options);
  Status WriteRaw(const uint8_t* data, size_t size);
  Status WriteRecord(Opcode opcode, const std::string& body);

  std::string path_;
  int fd_ = -1;
  WriterOptions options_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  bool closed_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics statistics_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk.
  std::string chunk_records_;
  uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  uint64_t chunk_messages_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;
  std::string compressed_;  // reused buffer
};

// A problem found while reading: where (file offset) and what. Reading goes on after it.
struct Problem {
  uint64_t offset = 0;
  std::string message;
};
using ProblemCallback = std::function<void(const Problem&)>;

// The summary section as read through the Footer (empty when the file has none).
struct Summary {
  bool present = false;  // the file ends with a valid Footer and a summary whose CRC matches
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  Statistics statistics;
  bool has_statistics = false;
  std::vector<ChunkIndex> chunk_indexes;
};

// What a full scan found.
struct ScanResult {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  uint64_t messages = 0;
  uint64_t chunks = 0;
  uint64_t bad_chunks = 0;     // CRC mismatch, failed decompression or bad framing: skipped
  uint64_t skipped_bytes = 0;  // bytes of the file that could not be parsed
  bool complete = false;       // Footer and end magic found where they belong
  uint64_t compressed_bytes = 0, uncompressed_bytes = 0;
  std::map<std::string, uint64_t> compression_chunks;  // chunks per compression name
};

// Reads MCAP files. The file is mapped read-only.
class McapReader {
 public:
  // Fails only if the file cannot be opened or does not start with the MCAP magic.
  static Result<std::unique_ptr<McapReader>> Open(const std::string& path);
  // Reads from a copy of `bytes` held in memory (tests, pipes).
  static Result<std::unique_ptr<McapReader>> FromBytes(std::string bytes);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // Reads the summary through the Footer; a missing or corrupt summary is reported through
  // `on_problem` and gives Summary::present == false.
  Summary ReadSummary(const ProblemCallback& on_problem) const;

  // Reads every record of the data section in file order and calls `on_message` for every
  // intact message (channel records always arrive before their messages). Corrupt chunks
  // (CRC, decompression, framing) and records with impossible lengths are reported and
  // skipped: the scan resynchronises on the next valid chunk, so every intact chunk is kept.
  // `on_message` returns false to stop early.
  ScanResult Scan(const std::function<bool(const MessageView&, const ScanResult&)>& on_message,
                  const ProblemCallback& on_problem) const;

  uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

 private:
  McapReader(std::string path, const uint8_t* data, uint64_t size);
  std::string path_;
  const uint8_t* data_ = nullptr;
  uint64_t size_ = 0;
  bool mapped_ = true;
  std::string owned_;
};

// Copies every intact message of `input` (and its schemas and channels) into a new, complete
// file `output`. Returns how many messages were kept; problems go to `on_problem`.
Result<uint64_t> Recover(const std::string& input, const std::string& output,
                         const WriterOptions& options, const ProblemCallback& on_problem);

// As Recover, keeping only the channels `keep` accepts (and the schemas they use).
Result<uint64_t> Filter(const std::string& input, const std::string& output,
                        const WriterOptions& options,
                        const std::function<bool(const Channel&)>& keep,
                        const ProblemCallback& on_problem);

}  // namespace saviour::bag

#endif  // SAVIOUR_BAG_MCAP_H_
