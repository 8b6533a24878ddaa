// Byte-level helpers shared by the MCAP writer and reader: little-endian encoding, a bounds-
// checked cursor, CRC-32 and chunk (de)compression. Internal to components/bag.
#ifndef SAVIOUR_BAG_SRC_MCAP_INTERNAL_H_
#define SAVIOUR_BAG_SRC_MCAP_INTERNAL_H_

#include <cstdint>
#include <cstring>
#include <map>
#include <string>

#include "saviour/bag/mcap.h"

namespace saviour::bag::internal {

inline void PutU8(std::string* out, uint8_t v) { out->push_back(static_cast<char>(v)); }
inline void PutU16(std::string* out, uint16_t v) {
  for (int i = 0; i < 2; ++i) out->push_back(static_cast<char>(v >> (8 * i)));
}
inline void PutU32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<char>(v >> (8 * i)));
}
inline void PutU64(std::string* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<char>(v >> (8 * i)));
}
inline void PutString(std::string* out, const std::string& s) {
  PutU32(out, static_cast<uint32_t>(s.size()));
  *out += s;
}
inline void PutMap(std::string* out, const std::map<std::string, std::string>& map) {
  std::string body;
  for (const auto& [k, v] : map) {
    PutString(&body, k);
    PutString(&body, v);
  }
  PutU32(out, static_cast<uint32_t>(body.size()));
  *out += body;
}

// Reads fields from [data, data + size); every read checks the bounds and a failed read
// leaves ok() false for good.
class Cursor {
 public:
  Cursor(const uint8_t* data, uint64_t size) : data_(data), size_(size) {}
  bool ok() const { return ok_; }
  uint64_t remaining() const { return size_ - pos_; }
  uint64_t pos() const { return pos_; }
  const uint8_t* here() const { return data_ + pos_; }

  template <class T>
  T Get() {
    T v = 0;
    if (!Need(sizeof(T))) return v;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(data_[pos_ + i]) << (8 * i);
    pos_ += sizeof(T);
    return v;
  }
  uint8_t U8() { return Get<uint8_t>(); }
  uint16_t U16() { return Get<uint16_t>(); }
  uint32_t U32() { return Get<uint32_t>(); }
  uint64_t U64() { return Get<uint64_t>(); }
  std::string String() {
    const uint32_t n = U32();
    if (!Need(n)) return {};
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  // Skips `n` bytes and returns where they start (nullptr if they are not there).
  const uint8_t* Bytes(uint64_t n) {
    if (!Need(n)) return nullptr;
    const uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  std::map<std::string, std::string> StringMap() {
    std::map<std::string, std::string> map;
    const uint32_t n = U32();
    if (!Need(n)) return map;
    Cursor inner(data_ + pos_, n);
    while (inner.ok() && inner.remaining() > 0) {
      std::string k = inner.String();
      std::string v = inner.String();
      if (inner.ok()) map.emplace(std::move(k), std::move(v));
    }
    if (!inner.ok()) ok_ = false;
    pos_ += n;
    return map;
  }

 private:
  bool Need(uint64_t n) {
    if (!ok_ || n > size_ - pos_) {
      ok_ = false;
      return false;
    }
    return true;
  }
  const uint8_t* data_;
  uint64_t size_;
  uint64_t pos_ = 0;
  bool ok_ = true;
};

uint32_t Crc32(uint32_t crc, const uint8_t* data, size_t size);

Status Compress(Compression compression, int zstd_level, const std::string& in, std::string* out);
// Decompresses a chunk's records into `out` (exactly `uncompressed_size` bytes).
Status Decompress(const std::string& compression, const uint8_t* data, uint64_t size,
                  uint64_t uncompressed_size, std::string* out);

}  // namespace saviour::bag::internal

#endif  // SAVIOUR_BAG_SRC_MCAP_INTERNAL_H_
