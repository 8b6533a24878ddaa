#include <fcntl.h>
#include <lz4frame.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>

#include "mcap_internal.h"
#include "saviour/bag/mcap.h"

namespace saviour::bag {

const char* CompressionName(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "";
}

Result<Compression> ParseCompression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return Status::Error("unknown compression '" + name + "' (expected zstd, lz4 or none)");
}

namespace internal {

uint32_t Crc32(uint32_t crc, const uint8_t* data, size_t size) {
  // zlib's crc32 is the CRC-32 (ISO-HDLC) that MCAP specifies; feed it in <4 GiB pieces.
  while (size > 0) {
    const uInt piece = static_cast<uInt>(std::min<size_t>(size, 1u << 30));
    crc = static_cast<uint32_t>(crc32(crc, data, piece));
    data += piece;
    size -= piece;
  }
  return crc;
}

Status Compress(Compression compression, int zstd_level, const std::string& in, std::string* out) {
  switch (compression) {
    case Compression::kNone:
      out->assign(in);
      return Status();
    case Compression::kZstd: {
      out->resize(ZSTD_compressBound(in.size()));
      const size_t n = ZSTD_compress(out->data(), out->size(), in.data(), in.size(), zstd_level);
      if (ZSTD_isError(n)) return Status::Error(std::string("zstd: ") + ZSTD_getErrorName(n));
      out->resize(n);
      return Status();
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof(prefs));
      prefs.frameInfo.contentSize = in.size();
      out->resize(LZ4F_compressFrameBound(in.size(), &prefs));
      const size_t n = LZ4F_compressFrame(out->data(), out->size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) return Status::Error(std::string("lz4: ") + LZ4F_getErrorName(n));
      out->resize(n);
      return Status();
    }
  }
  return Status::Error("unknown compression");
}

}  // namespace internal

using internal::PutMap;
using internal::PutString;
using internal::PutU16;
using internal::PutU32;
using internal::PutU64;
using internal::PutU8;

McapWriter::McapWriter(std::string path, int fd, const WriterOptions& options)
    : path_(std::move(path)), fd_(fd), options_(options) {}

McapWriter::~McapWriter() {
  if (!closed_) (void)Close();
}

Result<std::unique_ptr<McapWriter>> McapWriter::Open(const std::string& path,
                                                     const WriterOptions& options) {
  if (options.chunk_size == 0) return Status::Error("chunk size must be positive");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error("cannot create " + path + ": " + std::strerror(errno));
  std::unique_ptr<McapWriter> writer(new McapWriter(path, fd, options));
  if (Status s = writer->WriteRaw(kMagic, sizeof(kMagic)); !s.ok()) return s;
  std::string header;
  PutString(&header, options.profile);
  PutString(&header, options.library);
  if (Status s = writer->WriteRecord(Opcode::kHeader, header); !s.ok()) return s;
  return writer;
}

Status McapWriter::WriteRaw(const uint8_t* data, size_t size) {
  if (fd_ < 0) return Status::Error(path_ + ": the file is closed");
  data_crc_ = internal::Crc32(data_crc_, data, size);
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::Error("cannot write " + path_ + ": " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  offset_ += size;
  return Status();
}

Status McapWriter::WriteRecord(Opcode opcode, const std::string& body) {
  std::string record;
  record.reserve(9 + body.size());
  PutU8(&record, static_cast<uint8_t>(opcode));
  PutU64(&record, body.size());
  record += body;
  return WriteRaw(reinterpret_cast<const uint8_t*>(record.data()), record.size());
}

namespace {

std::string SchemaBody(const Schema& s) {
  std::string body;
  PutU16(&body, s.id);
  PutString(&body, s.name);
  PutString(&body, s.encoding);
  PutU32(&body, static_cast<uint32_t>(s.data.size()));
  body += s.data;
  return body;
}

std::string ChannelBody(const Channel& c) {
  std::string body;
  PutU16(&body, c.id);
  PutU16(&body, c.schema_id);
  PutString(&body, c.topic);
  PutString(&body, c.message_encoding);
  PutMap(&body, c.metadata);
  return body;
}

}  // namespace

Result<uint16_t> McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                       const std::string& data) {
  if (closed_) return Status::Error(path_ + ": the file is closed");
  if (schemas_.size() >= 65534) return Status::Error("too many schemas");
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  if (Status st = WriteRecord(Opcode::kSchema, SchemaBody(s)); !st.ok()) return st;
  schemas_.push_back(s);
  statistics_.schema_count = static_cast<uint16_t>(schemas_.size());
  return s.id;
}

Result<uint16_t> McapWriter::AddChannel(uint16_t schema_id, const std::string& topic,
                                        const std::string& message_encoding,
                                        const std::map<std::string, std::string>& metadata) {
  if (closed_) return Status::Error(path_ + ": the file is closed");
  if (schema_id > schemas_.size()) {
    return Status::Error("channel " + topic + ": unknown schema id " + std::to_string(schema_id));
  }
  if (channels_.size() >= 65535) return Status::Error("too many channels");
  Channel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  if (Status st = WriteRecord(Opcode::kChannel, ChannelBody(c)); !st.ok()) return st;
  channels_.push_back(c);
  statistics_.channel_count = static_cast<uint32_t>(channels_.size());
  return c.id;
}

Status McapWriter::Write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                         uint64_t publish_time_ns, const uint8_t* data, size_t size) {
  if (closed_) return Status::Error(path_ + ": the file is closed");
  if (channel_id >= channels_.size()) {
    return Status::Error("message on unknown channel id " + std::to_string(channel_id));
  }
  if (chunk_messages_ == 0) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  } else {
    chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
    chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  }
  chunk_message_index_[channel_id].emplace_back(log_time_ns, chunk_records_.size());
  const uint64_t length = 2 + 4 + 8 + 8 + size;
  PutU8(&chunk_records_, static_cast<uint8_t>(Opcode::kMessage));
  PutU64(&chunk_records_, length);
  PutU16(&chunk_records_, channel_id);
  PutU32(&chunk_records_, sequence);
  PutU64(&chunk_records_, log_time_ns);
  PutU64(&chunk_records_, publish_time_ns);
  chunk_records_.append(reinterpret_cast<const char*>(data), size);
  ++chunk_messages_;

  if (statistics_.message_count == 0) {
    statistics_.message_start_time_ns = statistics_.message_end_time_ns = log_time_ns;
  } else {
    statistics_.message_start_time_ns = std::min(statistics_.message_start_time_ns, log_time_ns);
    statistics_.message_end_time_ns = std::max(statistics_.message_end_time_ns, log_time_ns);
  }
  ++statistics_.message_count;
  ++statistics_.channel_message_counts[channel_id];
  if (chunk_records_.size() >= options_.chunk_size) return Flush();
  return Status();
}

Status McapWriter::Flush() {
  if (chunk_messages_ == 0) return Status();
  const uint32_t uncompressed_crc = internal::Crc32(
      0, reinterpret_cast<const uint8_t*>(chunk_records_.data()), chunk_records_.size());
  // Uncompressed chunks are written straight from the record buffer.
  const bool raw = options_.compression == Compression::kNone;
  if (!raw) {
    if (Status s = internal::Compress(options_.compression, options_.zstd_level, chunk_records_,
                                      &compressed_);
        !s.ok()) {
      return s;
    }
  }
  const std::string& payload = raw ? chunk_records_ : compressed_;
  const std::string compression = CompressionName(options_.compression);
  ChunkIndex index;
  index.message_start_time_ns = chunk_start_ns_;
  index.message_end_time_ns = chunk_end_ns_;
  index.chunk_start_offset = offset_;
  index.compression = compression;
  index.compressed_size = payload.size();
  index.uncompressed_size = chunk_records_.size();

  std::string head;
  const uint64_t body_length = 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + payload.size();
  PutU8(&head, static_cast<uint8_t>(Opcode::kChunk));
  PutU64(&head, body_length);
  PutU64(&head, chunk_start_ns_);
  PutU64(&head, chunk_end_ns_);
  PutU64(&head, chunk_records_.size());
  PutU32(&head, uncompressed_crc);
  PutString(&head, compression);
  PutU64(&head, payload.size());
  if (Status s = WriteRaw(reinterpret_cast<const uint8_t*>(head.data()), head.size()); !s.ok()) {
    return s;
  }
  if (Status s = WriteRaw(reinterpret_cast<const uint8_t*>(payload.data()), payload.size());
      !s.ok()) {
    return s;
  }
  index.chunk_length = 1 + 8 + body_length;

  const uint64_t index_start = offset_;
  std::string indexes;
  for (const auto& [channel, entries] : chunk_message_index_) {
    index.message_index_offsets[channel] = offset_ + indexes.size();
    std::string body;
    PutU16(&body, channel);
    PutU32(&body, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      PutU64(&body, time);
      PutU64(&body, offset);
    }
    PutU8(&indexes, static_cast<uint8_t>(Opcode::kMessageIndex));
    PutU64(&indexes, body.size());
    indexes += body;
  }
  if (Status s = WriteRaw(reinterpret_cast<const uint8_t*>(indexes.data()), indexes.size());
      !s.ok()) {
    return s;
  }
  index.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;

  chunk_records_.clear();
  chunk_message_index_.clear();
  chunk_messages_ = 0;
  if (options_.fsync_on_chunk) ::fdatasync(fd_);
  return Status();
}

Status McapWriter::Close() {
  if (closed_) return Status();
  Status status = Flush();
  if (status.ok()) {
    // Data End carries the CRC of everything before it.
    std::string data_end;
    PutU32(&data_end, data_crc_);
    status = WriteRecord(Opcode::kDataEnd, data_end);
  }
  if (status.ok()) {
    const uint64_t summary_start = offset_;
    std::string summary;
    struct Group {
      Opcode opcode;
      uint64_t start, length;
    };
    std::vector<Group> groups;
    auto add = [&](Opcode opcode, const std::string& body) {
      PutU8(&summary, static_cast<uint8_t>(opcode));
      PutU64(&summary, body.size());
      summary += body;
    };
    auto group = [&](Opcode opcode, const std::function<void()>& fill) {
      const uint64_t start = summary.size();
      fill();
      if (summary.size() > start) {
        groups.push_back({opcode, summary_start + start, summary.size() - start});
      }
    };
    group(Opcode::kSchema, [&] {
      for (const auto& s : schemas_) add(Opcode::kSchema, SchemaBody(s));
    });
    group(Opcode::kChannel, [&] {
      for (const auto& c : channels_) add(Opcode::kChannel, ChannelBody(c));
    });
    group(Opcode::kStatistics, [&] {
      std::string body;
      PutU64(&body, statistics_.message_count);
      PutU16(&body, statistics_.schema_count);
      PutU32(&body, statistics_.channel_count);
      PutU32(&body, statistics_.attachment_count);
      PutU32(&body, statistics_.metadata_count);
      PutU32(&body, statistics_.chunk_count);
      PutU64(&body, statistics_.message_start_time_ns);
      PutU64(&body, statistics_.message_end_time_ns);
      std::string counts;
      for (const auto& [channel, count] : statistics_.channel_message_counts) {
        PutU16(&counts, channel);
        PutU64(&counts, count);
      }
      PutU32(&body, static_cast<uint32_t>(counts.size()));
      body += counts;
      add(Opcode::kStatistics, body);
    });
    group(Opcode::kChunkIndex, [&] {
      for (const auto& ci : chunk_indexes_) {
        std::string body;
        PutU64(&body, ci.message_start_time_ns);
        PutU64(&body, ci.message_end_time_ns);
        PutU64(&body, ci.chunk_start_offset);
        PutU64(&body, ci.chunk_length);
        std::string offsets;
        for (const auto& [channel, offset] : ci.message_index_offsets) {
          PutU16(&offsets, channel);
          PutU64(&offsets, offset);
        }
        PutU32(&body, static_cast<uint32_t>(offsets.size()));
        body += offsets;
        PutU64(&body, ci.message_index_length);
        PutString(&body, ci.compression);
        PutU64(&body, ci.compressed_size);
        PutU64(&body, ci.uncompressed_size);
        add(Opcode::kChunkIndex, body);
      }
    });
    const uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& g : groups) {
      std::string body;
      PutU8(&body, static_cast<uint8_t>(g.opcode));
      PutU64(&body, g.start);
      PutU64(&body, g.length);
      add(Opcode::kSummaryOffset, body);
    }
    // The footer's CRC covers the summary through the footer's summary_offset_start field.
    std::string footer;
    PutU8(&footer, static_cast<uint8_t>(Opcode::kFooter));
    PutU64(&footer, 8 + 8 + 4);
    PutU64(&footer, summary_start);
    PutU64(&footer, summary_offset_start);
    uint32_t crc =
        internal::Crc32(0, reinterpret_cast<const uint8_t*>(summary.data()), summary.size());
    crc = internal::Crc32(crc, reinterpret_cast<const uint8_t*>(footer.data()), footer.size());
    PutU32(&footer, crc);
    summary += footer;
    summary.append(reinterpret_cast<const char*>(kMagic), sizeof(kMagic));
    status = WriteRaw(reinterpret_cast<const uint8_t*>(summary.data()), summary.size());
  }
  closed_ = true;
  if (fd_ >= 0) {
    if (::fsync(fd_) != 0 && status.ok()) {
      status = Status::Error("cannot sync " + path_ + ": " + std::strerror(errno));
    }
    ::close(fd_);
    fd_ = -1;
  }
  return status;
}

}  // namespace saviour::bag
