#include <fcntl.h>
#include <lz4frame.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <new>
#include <set>

#include "mcap_internal.h"
#include "saviour/bag/mcap.h"

namespace saviour::bag {

namespace internal {

Status Decompress(const std::string& compression, const uint8_t* data, uint64_t size,
                  uint64_t uncompressed_size, std::string* out) {
  // A corrupt size must not make us allocate the moon; no sane chunk is this large.
  constexpr uint64_t kMaxChunk = 1ull << 31;
  if (uncompressed_size > kMaxChunk) {
    return Status::Error("uncompressed size " + std::to_string(uncompressed_size) +
                         " is implausible");
  }
  try {
    out->resize(uncompressed_size);
  } catch (const std::bad_alloc&) {
    return Status::Error("cannot allocate " + std::to_string(uncompressed_size) + " bytes");
  }
  if (compression.empty()) {
    if (size != uncompressed_size) return Status::Error("uncompressed chunk has the wrong size");
    if (size > 0) std::memcpy(out->data(), data, size);
    return Status();
  }
  if (compression == "zstd") {
    const size_t n = ZSTD_decompress(out->data(), out->size(), data, size);
    if (ZSTD_isError(n)) return Status::Error(std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size) return Status::Error("zstd: decompressed size differs");
    return Status();
  }
  if (compression == "lz4") {
    LZ4F_dctx* dctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) {
      return Status::Error("lz4: cannot create a decompression context");
    }
    size_t in_pos = 0, out_pos = 0;
    Status status;
    while (true) {
      size_t in_left = size - in_pos, out_left = out->size() - out_pos;
      const size_t hint =
          LZ4F_decompress(dctx, out->data() + out_pos, &out_left, data + in_pos, &in_left, nullptr);
      if (LZ4F_isError(hint)) {
        status = Status::Error(std::string("lz4: ") + LZ4F_getErrorName(hint));
        break;
      }
      in_pos += in_left;
      out_pos += out_left;
      if (hint == 0) break;  // frame complete
      if (in_left == 0 && out_left == 0) {
        status = Status::Error("lz4: the frame is truncated");
        break;
      }
    }
    LZ4F_freeDecompressionContext(dctx);
    if (status.ok() && out_pos != uncompressed_size) {
      status = Status::Error("lz4: decompressed size differs");
    }
    return status;
  }
  return Status::Error("unsupported compression '" + compression + "'");
}

}  // namespace internal

using internal::Cursor;

namespace {

constexpr uint64_t kRecordHead = 9;  // opcode + length
constexpr uint64_t kFooterRecord = kRecordHead + 8 + 8 + 4;

bool ParseSchema(Cursor& c, Schema* s) {
  s->id = c.U16();
  s->name = c.String();
  s->encoding = c.String();
  const uint32_t n = c.U32();
  const uint8_t* p = c.Bytes(n);
  if (p) s->data.assign(reinterpret_cast<const char*>(p), n);
  return c.ok() && s->id != 0;
}

bool ParseChannel(Cursor& c, Channel* ch) {
  ch->id = c.U16();
  ch->schema_id = c.U16();
  ch->topic = c.String();
  ch->message_encoding = c.String();
  ch->metadata = c.StringMap();
  return c.ok();
}

bool ParseMessage(Cursor& c, MessageView* m) {
  m->channel_id = c.U16();
  m->sequence = c.U32();
  m->log_time_ns = c.U64();
  m->publish_time_ns = c.U64();
  m->size = c.remaining();
  m->data = c.Bytes(m->size);
  return c.ok();
}

bool ParseStatistics(Cursor& c, Statistics* s) {
  s->message_count = c.U64();
  s->schema_count = c.U16();
  s->channel_count = c.U32();
  s->attachment_count = c.U32();
  s->metadata_count = c.U32();
  s->chunk_count = c.U32();
  s->message_start_time_ns = c.U64();
  s->message_end_time_ns = c.U64();
  const uint32_t n = c.U32();
  const uint8_t* p = c.Bytes(n);
  if (!p || n % 10 != 0) return false;
  Cursor inner(p, n);
  while (inner.remaining() > 0) {
    const uint16_t channel = inner.U16();
    s->channel_message_counts[channel] = inner.U64();
  }
  return c.ok();
}

bool ParseChunkIndex(Cursor& c, ChunkIndex* ci) {
  ci->message_start_time_ns = c.U64();
  ci->message_end_time_ns = c.U64();
  ci->chunk_start_offset = c.U64();
  ci->chunk_length = c.U64();
  const uint32_t n = c.U32();
  const uint8_t* p = c.Bytes(n);
  if (!p || n % 10 != 0) return false;
  Cursor inner(p, n);
  while (inner.remaining() > 0) {
    const uint16_t channel = inner.U16();
    ci->message_index_offsets[channel] = inner.U64();
  }
  ci->message_index_length = c.U64();
  ci->compression = c.String();
  ci->compressed_size = c.U64();
  ci->uncompressed_size = c.U64();
  return c.ok();
}

// The fixed part of a Chunk record, parsed and checked for internal consistency.
struct ChunkHead {
  uint64_t start_ns = 0, end_ns = 0, uncompressed_size = 0;
  uint32_t crc = 0;
  std::string compression;
  const uint8_t* records = nullptr;
  uint64_t records_size = 0;
};

bool ParseChunkHead(const uint8_t* body, uint64_t length, ChunkHead* h, std::string* why) {
  Cursor c(body, length);
  h->start_ns = c.U64();
  h->end_ns = c.U64();
  h->uncompressed_size = c.U64();
  h->crc = c.U32();
  const uint32_t name_length = c.U32();
  if (!c.ok() || name_length > 16) {
    *why = "bad chunk header";
    return false;
  }
  const uint8_t* name = c.Bytes(name_length);
  if (name == nullptr) {
    *why = "bad chunk header";
    return false;
  }
  h->compression.assign(reinterpret_cast<const char*>(name), name_length);
  if (!h->compression.empty() && h->compression != "zstd" && h->compression != "lz4") {
    *why = "unknown chunk compression '" + h->compression + "'";
    return false;
  }
  h->records_size = c.U64();
  if (!c.ok() || h->records_size != c.remaining()) {
    *why = "chunk records length does not match the record length";
    return false;
  }
  h->records = c.here();
  if (h->end_ns < h->start_ns) {
    *why = "chunk ends before it starts";
    return false;
  }
  return true;
}

// Whether a record that a resynchronising scan may trust starts at `p`: a chunk whose header
// is consistent, a schema or channel that parses to exactly its length, or the footer.
bool PlausibleRecordAt(const uint8_t* data, uint64_t size, uint64_t p) {
  if (p + kRecordHead > size) return false;
  const uint8_t opcode = data[p];
  if (opcode != static_cast<uint8_t>(Opcode::kChunk) &&
      opcode != static_cast<uint8_t>(Opcode::kSchema) &&
      opcode != static_cast<uint8_t>(Opcode::kChannel) &&
      opcode != static_cast<uint8_t>(Opcode::kFooter)) {
    return false;
  }
  Cursor head(data + p + 1, 8);
  const uint64_t length = head.U64();
  if (length > size - p - kRecordHead) return false;
  const uint8_t* body = data + p + kRecordHead;
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kChunk: {
      ChunkHead h;
      std::string why;
      return length >= 36 && ParseChunkHead(body, length, &h, &why);
    }
    case Opcode::kSchema: {
      Cursor c(body, length);
      Schema s;
      return ParseSchema(c, &s) && c.remaining() == 0;
    }
    case Opcode::kChannel: {
      Cursor c(body, length);
      Channel ch;
      return ParseChannel(c, &ch) && c.remaining() == 0 && !ch.topic.empty();
    }
    case Opcode::kFooter:
      return length == 20 && p + kFooterRecord + sizeof(kMagic) <= size &&
             std::memcmp(data + p + kFooterRecord, kMagic, sizeof(kMagic)) == 0;
    default:
      return false;
  }
}

}  // namespace

McapReader::McapReader(std::string path, const uint8_t* data, uint64_t size)
    : path_(std::move(path)), data_(data), size_(size) {}

McapReader::~McapReader() {
  if (data_ != nullptr && mapped_) ::munmap(const_cast<uint8_t*>(data_), size_);
}

Result<std::unique_ptr<McapReader>> McapReader::FromBytes(std::string bytes) {
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    return Status::Error("not an MCAP file (bad magic)");
  }
  std::unique_ptr<McapReader> reader(new McapReader("(memory)", nullptr, 0));
  reader->mapped_ = false;
  reader->owned_ = std::move(bytes);
  reader->data_ = reinterpret_cast<const uint8_t*>(reader->owned_.data());
  reader->size_ = reader->owned_.size();
  return reader;
}

Result<std::unique_ptr<McapReader>> McapReader::Open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Status::Error("cannot open " + path + ": " + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return Status::Error("cannot stat " + path + ": " + std::strerror(errno));
  }
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size < sizeof(kMagic)) {
    ::close(fd);
    return Status::Error(path + ": not an MCAP file (" + std::to_string(size) + " bytes)");
  }
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) return Status::Error("cannot map " + path + ": " + std::strerror(errno));
  ::madvise(map, size, MADV_SEQUENTIAL);
  std::unique_ptr<McapReader> reader(new McapReader(path, static_cast<uint8_t*>(map), size));
  if (std::memcmp(map, kMagic, sizeof(kMagic)) != 0) {
    return Status::Error(path + ": not an MCAP file (bad magic)");
  }
  return reader;
}

Summary McapReader::ReadSummary(const ProblemCallback& on_problem) const {
  Summary summary;
  auto problem = [&](uint64_t offset, const std::string& message) {
    if (on_problem) on_problem({offset, message});
  };
  if (size_ < 2 * sizeof(kMagic) + kFooterRecord ||
      std::memcmp(data_ + size_ - sizeof(kMagic), kMagic, sizeof(kMagic)) != 0) {
    problem(size_,
            "the file does not end with the MCAP magic: it was cut short (or has bytes "
            "appended); no summary");
    return summary;
  }
  const uint64_t footer = size_ - sizeof(kMagic) - kFooterRecord;
  Cursor f(data_ + footer, kFooterRecord);
  const uint8_t opcode = f.U8();
  const uint64_t length = f.U64();
  const uint64_t summary_start = f.U64();
  const uint64_t summary_offset_start = f.U64();
  const uint32_t crc = f.U32();
  if (opcode != static_cast<uint8_t>(Opcode::kFooter) || length != 20) {
    problem(footer, "no Footer record before the end magic; no summary");
    return summary;
  }
  if (summary_start == 0) {
    problem(footer, "the file has no summary section");
    return summary;
  }
  if (summary_start < sizeof(kMagic) || summary_start > footer ||
      (summary_offset_start != 0 &&
       (summary_offset_start < summary_start || summary_offset_start > footer))) {
    problem(footer, "the Footer points outside the file; no summary");
    return summary;
  }
  if (crc != 0) {
    const uint32_t actual =
        internal::Crc32(0, data_ + summary_start, footer + 1 + 8 + 16 - summary_start);
    if (actual != crc) {
      problem(summary_start, "summary CRC mismatch; the summary is ignored");
      return summary;
    }
  }
  Cursor c(data_ + summary_start, footer - summary_start);
  while (c.remaining() > 0) {
    const uint64_t at = summary_start + c.pos();
    const uint8_t op = c.U8();
    const uint64_t len = c.U64();
    const uint8_t* body = c.Bytes(len);
    if (body == nullptr) {
      problem(at, "summary record overruns the summary section; the summary is ignored");
      return Summary();
    }
    Cursor r(body, len);
    bool ok = true;
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        Schema s;
        ok = ParseSchema(r, &s);
        if (ok) summary.schemas.push_back(std::move(s));
        break;
      }
      case Opcode::kChannel: {
        Channel ch;
        ok = ParseChannel(r, &ch);
        if (ok) summary.channels.push_back(std::move(ch));
        break;
      }
      case Opcode::kStatistics:
        ok = ParseStatistics(r, &summary.statistics);
        summary.has_statistics = ok;
        break;
      case Opcode::kChunkIndex: {
        ChunkIndex ci;
        ok = ParseChunkIndex(r, &ci);
        if (ok) summary.chunk_indexes.push_back(std::move(ci));
        break;
      }
      default:
        break;  // summary offsets, attachment and metadata indexes: not needed here
    }
    if (!ok) problem(at, "malformed summary record (opcode " + std::to_string(op) + ")");
  }
  summary.present = true;
  return summary;
}

ScanResult McapReader::Scan(
    const std::function<bool(const MessageView&, const ScanResult&)>& on_message,
    const ProblemCallback& on_problem) const {
  ScanResult result;
  auto problem = [&](uint64_t offset, const std::string& message) {
    if (on_problem) on_problem({offset, message});
  };
  // An intact summary supplies channels whose data-section records were damaged.
  const Summary summary = ReadSummary(nullptr);
  for (const auto& s : summary.schemas) result.schemas.emplace(s.id, s);
  for (const auto& ch : summary.channels) result.channels.emplace(ch.id, ch);

  std::set<uint16_t> unknown_channels;
  bool stop = false;
  auto deliver = [&](const MessageView& m) {
    if (result.channels.count(m.channel_id) == 0) {
      if (unknown_channels.insert(m.channel_id).second) {
        problem(0, "messages on channel " + std::to_string(m.channel_id) +
                       ", which no Channel record defines, are skipped");
      }
      return;
    }
    ++result.messages;
    if (on_message && !on_message(m, result)) stop = true;
  };
  // Handles the records of a chunk or of the data section itself; false on a framing error.
  auto handle_record = [&](uint8_t opcode, Cursor& body, uint64_t at) -> bool {
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kSchema: {
        Schema s;
        if (!ParseSchema(body, &s)) {
          problem(at, "malformed Schema record; skipped");
          return true;
        }
        result.schemas[s.id] = std::move(s);
        return true;
      }
      case Opcode::kChannel: {
        Channel ch;
        if (!ParseChannel(body, &ch)) {
          problem(at, "malformed Channel record; skipped");
          return true;
        }
        result.channels[ch.id] = std::move(ch);
        return true;
      }
      case Opcode::kMessage: {
        MessageView m;
        if (!ParseMessage(body, &m)) {
          problem(at, "malformed Message record; skipped");
          return true;
        }
        deliver(m);
        return true;
      }
      default:
        return true;
    }
  };

  std::string decompressed;
  uint64_t pos = sizeof(kMagic);
  // Looks for the next record a scan can trust after a framing error at `from`.
  auto resync = [&](uint64_t from, const std::string& why) {
    uint64_t p = from + 1;
    while (p < size_ && !PlausibleRecordAt(data_, size_, p)) ++p;
    if (p < size_) {
      problem(from, why + "; skipped " + std::to_string(p - from) +
                        " bytes to the next valid record at offset " + std::to_string(p));
    } else {
      problem(from,
              why + "; no valid record follows (" + std::to_string(size_ - from) + " bytes lost)");
    }
    result.skipped_bytes += p - from;
    pos = p;
  };

  while (!stop && pos < size_) {
    if (size_ - pos < kRecordHead) {
      problem(pos, "the file ends inside a record header: it was cut short at byte " +
                       std::to_string(size_));
      result.skipped_bytes += size_ - pos;
      break;
    }
    const uint8_t opcode = data_[pos];
    Cursor head(data_ + pos + 1, 8);
    const uint64_t length = head.U64();
    if (opcode == 0 || (opcode > static_cast<uint8_t>(Opcode::kDataEnd) && opcode < 0x80)) {
      resync(pos, "unknown record opcode " + std::to_string(opcode) + " at offset " +
                      std::to_string(pos) + " (corrupt data)");
      continue;
    }
    if (length > size_ - pos - kRecordHead) {
      resync(pos, "record at offset " + std::to_string(pos) + " (opcode " + std::to_string(opcode) +
                      ") claims " + std::to_string(length) + " bytes but only " +
                      std::to_string(size_ - pos - kRecordHead) +
                      " remain: the file was cut short or the length is corrupt");
      continue;
    }
    const uint8_t* body = data_ + pos + kRecordHead;
    const uint64_t next = pos + kRecordHead + length;
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kChunk: {
        ChunkHead h;
        std::string why;
        if (!ParseChunkHead(body, length, &h, &why)) {
          ++result.bad_chunks;
          resync(pos, "chunk at offset " + std::to_string(pos) + ": " + why);
          continue;
        }
        Status s = internal::Decompress(h.compression, h.records, h.records_size,
                                        h.uncompressed_size, &decompressed);
        if (s.ok() && h.crc != 0) {
          const uint32_t actual = internal::Crc32(
              0, reinterpret_cast<const uint8_t*>(decompressed.data()), decompressed.size());
          if (actual != h.crc) s = Status::Error("CRC mismatch");
        }
        if (!s.ok()) {
          ++result.bad_chunks;
          result.skipped_bytes += next - pos;
          problem(pos, "chunk at offset " + std::to_string(pos) + " is corrupt (" + s.message() +
                           "); its messages are lost");
          pos = next;
          continue;
        }
        ++result.chunks;
        ++result.compression_chunks[h.compression.empty() ? "none" : h.compression];
        result.compressed_bytes += h.records_size;
        result.uncompressed_bytes += h.uncompressed_size;
        Cursor records(reinterpret_cast<const uint8_t*>(decompressed.data()), decompressed.size());
        while (!stop && records.remaining() > 0) {
          const uint64_t at = pos;  // offsets inside a chunk are not file offsets
          const uint8_t op = records.U8();
          const uint64_t len = records.U64();
          const uint8_t* inner = records.Bytes(len);
          if (inner == nullptr) {
            problem(at, "chunk at offset " + std::to_string(pos) +
                            ": a record overruns the chunk; the rest of the chunk is skipped");
            break;
          }
          Cursor rc(inner, len);
          handle_record(op, rc, at);
        }
        pos = next;
        continue;
      }
      case Opcode::kDataEnd: {
        Cursor c(body, length);
        const uint32_t crc = c.U32();
        if (c.ok() && crc != 0 && internal::Crc32(0, data_, pos) != crc) {
          problem(pos, "data section CRC mismatch (some bytes before offset " +
                           std::to_string(pos) + " changed)");
        }
        break;
      }
      case Opcode::kFooter: {
        const uint64_t end = next + sizeof(kMagic);
        if (end <= size_ && std::memcmp(data_ + next, kMagic, sizeof(kMagic)) == 0) {
          result.complete = end == size_;
          if (end < size_) {
            problem(end, std::to_string(size_ - end) +
                             " bytes of garbage after the end magic are ignored");
          }
        } else {
          problem(next, "the Footer is not followed by the end magic");
        }
        stop = true;
        break;
      }
      default: {
        Cursor c(body, length);
        handle_record(opcode, c, pos);
        break;
      }
    }
    pos = next;
  }
  if (!result.complete && !stop) {
    problem(size_, "the file has no Footer: it was not closed (cut short by a crash?); " +
                       std::to_string(result.messages) +
                       " messages in complete chunks were read; `saviour bag recover` repairs it");
  }
  return result;
}

Result<uint64_t> Recover(const std::string& input, const std::string& output,
                         const WriterOptions& options, const ProblemCallback& on_problem) {
  return Filter(
      input, output, options, [](const Channel&) { return true; }, on_problem);
}

Result<uint64_t> Filter(const std::string& input, const std::string& output,
                        const WriterOptions& options,
                        const std::function<bool(const Channel&)>& keep,
                        const ProblemCallback& on_problem) {
  auto reader = McapReader::Open(input);
  if (!reader.ok()) return reader.status();
  auto writer = McapWriter::Open(output, options);
  if (!writer.ok()) return writer.status();
  McapWriter& w = *writer.value();
  std::map<uint16_t, uint16_t> schema_ids, channel_ids;
  std::set<uint16_t> dropped_channels;
  uint64_t kept = 0;
  Status failure;
  reader.value()->Scan(
      [&](const MessageView& m, const ScanResult& so_far) {
        if (dropped_channels.count(m.channel_id)) return true;
        auto it = channel_ids.find(m.channel_id);
        if (it == channel_ids.end()) {
          const Channel& ch = so_far.channels.at(m.channel_id);
          if (!keep(ch)) {
            dropped_channels.insert(m.channel_id);
            return true;
          }
          uint16_t schema = 0;
          if (ch.schema_id != 0) {
            auto s = schema_ids.find(ch.schema_id);
            if (s != schema_ids.end()) {
              schema = s->second;
            } else if (auto known = so_far.schemas.find(ch.schema_id);
                       known != so_far.schemas.end()) {
              auto id = w.AddSchema(known->second.name, known->second.encoding, known->second.data);
              if (!id.ok()) {
                failure = id.status();
                return false;
              }
              schema = schema_ids[ch.schema_id] = id.value();
            }
          }
          auto id = w.AddChannel(schema, ch.topic, ch.message_encoding, ch.metadata);
          if (!id.ok()) {
            failure = id.status();
            return false;
          }
          it = channel_ids.emplace(m.channel_id, id.value()).first;
        }
        Status s =
            w.Write(it->second, m.sequence, m.log_time_ns, m.publish_time_ns, m.data, m.size);
        if (!s.ok()) {
          failure = s;
          return false;
        }
        ++kept;
        return true;
      },
      on_problem);
  if (!failure.ok()) return failure;
  if (Status s = w.Close(); !s.ok()) return s;
  return kept;
}

}  // namespace saviour::bag
