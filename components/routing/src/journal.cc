#include "saviour/routing/journal.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace saviour::routing {
namespace {

enum : uint8_t { kAdded = 1, kSettled = 2 };

class Encoder {
 public:
  void U8(uint8_t v) { bytes.push_back(v); }
  void U32(uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void I64(int64_t v) {
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<uint8_t>(uint64_t(v) >> (8 * i)));
  }
  void Bytes(const void* data, size_t size) {
    U32(static_cast<uint32_t>(size));
    const auto* p = static_cast<const uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
  }
  void Str(const std::string& s) { Bytes(s.data(), s.size()); }
  std::vector<uint8_t> bytes;
};

class Decoder {
 public:
  Decoder(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}
  bool U8(uint8_t* v) {
    if (end_ - p_ < 1) return false;
    *v = *p_++;
    return true;
  }
  bool U32(uint32_t* v) {
    if (end_ - p_ < 4) return false;
    *v = 0;
    for (int i = 0; i < 4; ++i) *v |= uint32_t{*p_++} << (8 * i);
    return true;
  }
  bool I64(int64_t* v) {
    if (end_ - p_ < 8) return false;
    uint64_t u = 0;
    for (int i = 0; i < 8; ++i) u |= uint64_t{*p_++} << (8 * i);
    *v = static_cast<int64_t>(u);
    return true;
  }
  bool Bytes(std::vector<uint8_t>* out) {
    uint32_t n;
    return U32(&n) && Raw(n, out);
  }
  bool Raw(size_t n, std::vector<uint8_t>* out) {
    if (static_cast<size_t>(end_ - p_) < n) return false;
    out->assign(p_, p_ + n);
    p_ += n;
    return true;
  }
  bool Str(std::string* out) {
    std::vector<uint8_t> b;
    if (!Bytes(&b)) return false;
    out->assign(b.begin(), b.end());
    return true;
  }
  bool done() const { return p_ == end_; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

std::vector<uint8_t> EncodeAdded(const Frame& f) {
  Encoder e;
  e.U8(kAdded);
  e.Str(f.destination);
  e.U32(f.stream_epoch);
  e.U32(f.stream_sequence_number);
  e.I64(f.stamp_ns);
  e.Str(f.source);
  e.Str(f.inner_topic);
  e.Str(f.inner_type);
  e.Bytes(f.payload.data(), f.payload.size());
  return e.bytes;
}

uint32_t Crc(const std::vector<uint8_t>& bytes) {
  return static_cast<uint32_t>(crc32(0, bytes.data(), static_cast<uInt>(bytes.size())));
}

// Applies one record; false if it does not parse.
bool Apply(const std::vector<uint8_t>& record, std::map<std::string, JournalStream>* streams) {
  Decoder d(record.data(), record.size());
  uint8_t kind;
  std::string destination;
  uint32_t epoch, number;
  if (!d.U8(&kind) || !d.Str(&destination) || !d.U32(&epoch) || !d.U32(&number)) return false;
  JournalStream& stream = (*streams)[destination];
  if (stream.epoch != epoch) stream = JournalStream{epoch, 1, {}};
  if (kind == kSettled) {
    if (!d.done()) return false;
    stream.next_number = std::max(stream.next_number, number + 1);
    auto& v = stream.pending;
    v.erase(std::remove_if(v.begin(), v.end(),
                           [number](const Frame& f) { return f.stream_sequence_number == number; }),
            v.end());
    return true;
  }
  if (kind != kAdded) return false;
  Frame f;
  f.destination = destination;
  f.stream_epoch = epoch;
  f.stream_sequence_number = number;
  f.delivery_class = DeliveryClass::kMustDeliver;
  f.flags = kFlagAckRequested;
  if (!d.I64(&f.stamp_ns) || !d.Str(&f.source) || !d.Str(&f.inner_topic) || !d.Str(&f.inner_type) ||
      !d.Bytes(&f.payload) || !d.done()) {
    return false;
  }
  stream.next_number = std::max(stream.next_number, number + 1);
  stream.pending.push_back(std::move(f));
  return true;
}

std::vector<uint8_t> Framed(const std::vector<uint8_t>& record) {
  Encoder e;
  e.U32(static_cast<uint32_t>(record.size()));
  e.U32(Crc(record));
  e.bytes.insert(e.bytes.end(), record.begin(), record.end());
  return e.bytes;
}

}  // namespace

Result<std::unique_ptr<Journal>> Journal::Open(const std::string& path,
                                               std::map<std::string, JournalStream>* streams) {
  streams->clear();
  uint64_t corrupt = 0;
  {
    std::ifstream in(path, std::ios::binary);
    std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
    Decoder d(data.data(), data.size());
    while (!d.done()) {
      uint32_t size, crc;
      std::vector<uint8_t> record;
      if (!d.U32(&size) || !d.U32(&crc) || !d.Raw(size, &record)) break;  // torn tail
      if (Crc(record) != crc || !Apply(record, streams)) ++corrupt;
    }
  }
  // Compact: what is still pending, and each stream's number, survive.
  const std::string temporary = path + ".tmp";
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) {
    return Status::Error("journal " + temporary + ": " + std::strerror(errno));
  }
  std::unique_ptr<Journal> journal(new Journal(path, file));
  journal->corrupt_records_ = corrupt;
  for (const auto& [destination, stream] : *streams) {
    // A settled marker of the number before next keeps the numbering when nothing is pending.
    Encoder e;
    e.U8(kSettled);
    e.Str(destination);
    e.U32(stream.epoch);
    e.U32(stream.next_number - 1);
    if (Status s = journal->Write(e.bytes); !s.ok()) return s;
    for (const Frame& f : stream.pending) {
      if (Status s = journal->Added(f); !s.ok()) return s;
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    return Status::Error("journal " + path + ": " + std::strerror(errno));
  }
  return journal;
}

Journal::~Journal() { std::fclose(file_); }

Status Journal::Write(const std::vector<uint8_t>& record) {
  const auto framed = Framed(record);
  if (std::fwrite(framed.data(), 1, framed.size(), file_) != framed.size() ||
      std::fflush(file_) != 0) {
    return Status::Error("journal " + path_ + ": write failed: " + std::strerror(errno));
  }
  // Must-deliver traffic is rare (victims, orders): a sync per record costs little and is
  // what "persisted until acknowledged" means after a power loss.
  fdatasync(fileno(file_));
  return {};
}

Status Journal::Added(const Frame& frame) { return Write(EncodeAdded(frame)); }

Status Journal::Settled(const std::string& destination, uint32_t epoch, uint32_t number) {
  Encoder e;
  e.U8(kSettled);
  e.Str(destination);
  e.U32(epoch);
  e.U32(number);
  return Write(e.bytes);
}

}  // namespace saviour::routing
