#include "cyclone_serdata.h"

#include <dds/ddsi/q_radmin.h>
#include <dds/ddsrt/md5.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

namespace saviour::dds::cyclone {
namespace {

const Sertype* SertypeOf(const ddsi_sertype* t) { return reinterpret_cast<const Sertype*>(t); }
Serdata* SerdataOf(ddsi_serdata* d) { return reinterpret_cast<Serdata*>(d); }
const Serdata* SerdataOf(const ddsi_serdata* d) { return reinterpret_cast<const Serdata*>(d); }

extern const ddsi_serdata_ops kSerdataOps;

uint32_t HashBytes(const unsigned char* data, size_t size) {
  uint32_t h = 2166136261u;  // FNV-1a
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
  return h;
}

// The RTPS key hash (DDSI-RTPS 2.3, 9.6.3.8): the big-endian key zero-padded to 16 bytes, or
// its MD5 when the key can be longer than 16 bytes — what Fast DDS computes too.
void ComputeKeyhash(const std::vector<uint8_t>& key, bool md5, ddsi_keyhash_t* out) {
  std::memset(out->value, 0, sizeof(out->value));
  if (md5) {
    ddsrt_md5_state_t state;
    ddsrt_md5_init(&state);
    ddsrt_md5_append(&state, key.data(), static_cast<uint32_t>(key.size()));
    ddsrt_md5_finish(&state, out->value);
  } else {
    std::memcpy(out->value, key.data(), std::min<size_t>(key.size(), 16));
  }
}

// Records the payload size and pads the buffer; call once the bytes are complete.
void SealBytes(Serdata* d) {
  d->size = d->bytes.size();
  d->bytes.resize((d->size + 3) & ~size_t{3}, 0);
}

Serdata* NewSerdata(const ddsi_sertype* type, ddsi_serdata_kind kind) {
  auto* d = new Serdata();
  ddsi_serdata_init(&d->c, type, kind);
  return d;
}

// Sets key and hash from the sample (keyed types) or from the bytes via a decoded copy.
void FinishKey(Serdata* d, const TypeSupport& type, const void* sample) {
  const Sertype* st = SertypeOf(d->c.type);
  d->c.hash = st->c.serdata_basehash;
  if (!type.is_keyed) return;
  std::unique_ptr<void, void (*)(void*)> decoded(nullptr, type.destroy);
  if (sample == nullptr) {
    decoded.reset(type.create());
    if (!type.deserialize(d->bytes.data(), d->size, decoded.get())) return;
    sample = decoded.get();
  }
  d->key.assign(std::max<size_t>(type.max_key_size, 16), 0);
  d->key.resize(type.serialize_key(sample, d->key.data(), d->key.size()));
  ComputeKeyhash(d->key, type.max_key_size > 16, &d->keyhash);
  d->c.hash = HashBytes(d->keyhash.value, 16) ^ st->c.serdata_basehash;
}

// Completes a serdata built from received bytes: padding, then the key of a data sample.
ddsi_serdata* FinishReceived(Serdata* d, ddsi_serdata_kind kind) {
  SealBytes(d);
  if (kind == SDK_DATA) {
    FinishKey(d, *SertypeOf(d->c.type)->type, nullptr);
  } else {
    d->c.hash = SertypeOf(d->c.type)->c.serdata_basehash;
  }
  return &d->c;
}

bool EqKey(const ddsi_serdata* a, const ddsi_serdata* b) {
  return std::memcmp(SerdataOf(a)->keyhash.value, SerdataOf(b)->keyhash.value, 16) == 0;
}

uint32_t GetSize(const ddsi_serdata* d) { return static_cast<uint32_t>(SerdataOf(d)->size); }

ddsi_serdata* FromSer(const ddsi_sertype* type, ddsi_serdata_kind kind, const nn_rdata* fragchain,
                      size_t size) {
  Serdata* d = NewSerdata(type, kind);
  d->bytes.resize(size);
  uint32_t off = 0;
  // Fragments arrive in order and may overlap; copy what each one adds.
  for (; fragchain != nullptr; fragchain = fragchain->nextfrag) {
    if (fragchain->maxp1 <= off) continue;
    const unsigned char* payload =
        NN_RMSG_PAYLOADOFF(fragchain->rmsg, NN_RDATA_PAYLOAD_OFF(fragchain));
    const uint32_t end = std::min<uint32_t>(fragchain->maxp1, static_cast<uint32_t>(size));
    std::memcpy(d->bytes.data() + off, payload + off - fragchain->min, end - off);
    off = end;
  }
  return FinishReceived(d, kind);
}

ddsi_serdata* FromSerIov(const ddsi_sertype* type, ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov,
                         const ddsrt_iovec_t* iov, size_t size) {
  Serdata* d = NewSerdata(type, kind);
  d->bytes.reserve(size);
  for (ddsrt_msg_iovlen_t i = 0; i < niov; ++i) {
    const auto* base = static_cast<const uint8_t*>(iov[i].iov_base);
    d->bytes.insert(d->bytes.end(), base, base + iov[i].iov_len);
  }
  d->bytes.resize(size);
  return FinishReceived(d, kind);
}

ddsi_serdata* FromKeyhash(const ddsi_sertype* type, const ddsi_keyhash* keyhash) {
  Serdata* d = NewSerdata(type, SDK_KEY);
  d->keyhash = *keyhash;
  d->c.hash = HashBytes(d->keyhash.value, 16) ^ SertypeOf(type)->c.serdata_basehash;
  return &d->c;
}

ddsi_serdata* FromSample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample) {
  const TypeSupport& ts = *SertypeOf(type)->type;
  Serdata* d = NewSerdata(type, kind);
  if (kind == SDK_DATA) {
    d->bytes.resize(ts.serialized_size(sample));
    if (ts.serialize(sample, d->bytes.data(), d->bytes.size()) == 0) {
      delete d;
      return nullptr;
    }
    SealBytes(d);
  }
  FinishKey(d, ts, sample);
  return &d->c;
}

void ToSer(const ddsi_serdata* d, size_t off, size_t sz, void* buf) {
  const auto& bytes = SerdataOf(d)->bytes;
  // The protocol may ask for the padding up to a multiple of 4 past the end.
  const size_t available = off < bytes.size() ? std::min(sz, bytes.size() - off) : 0;
  std::memcpy(buf, bytes.data() + off, available);
  std::memset(static_cast<char*>(buf) + available, 0, sz - available);
}

ddsi_serdata* ToSerRef(const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  auto* self = const_cast<Serdata*>(SerdataOf(d));
  ref->iov_base = self->bytes.data() + off;
  ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
  return ddsi_serdata_ref(d);
}

void ToSerUnref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool ToSample(const ddsi_serdata* d, void* sample, void**, void*) {
  const Serdata* self = SerdataOf(d);
  if (self->c.kind != SDK_DATA) return true;
  const TypeSupport& ts = *SertypeOf(self->c.type)->type;
  return ts.deserialize(self->bytes.data(), self->size, sample);
}

ddsi_serdata* ToUntyped(const ddsi_serdata* d) {
  const Serdata* self = SerdataOf(d);
  Serdata* untyped = NewSerdata(self->c.type, SDK_KEY);
  untyped->key = self->key;
  untyped->keyhash = self->keyhash;
  untyped->c.hash = self->c.hash;
  untyped->c.type = nullptr;  // untyped: shared across topics in Cyclone's instance map
  return &untyped->c;
}

// Key fields cannot be rebuilt from a (possibly hashed) key; invalid samples carry none.
bool UntypedToSample(const ddsi_sertype*, const ddsi_serdata*, void*, void**, void*) {
  return true;
}

void Free(ddsi_serdata* d) { delete SerdataOf(d); }

size_t Print(const ddsi_sertype* type, const ddsi_serdata* d, char* buf, size_t size) {
  const int n = std::snprintf(buf, size, "%s: %zu bytes",
                              type ? SertypeOf(type)->type->dds_name.c_str() : "(untyped)",
                              SerdataOf(d)->size);
  return n < 0 ? 0 : static_cast<size_t>(n);
}

void GetKeyhash(const ddsi_serdata* d, ddsi_keyhash* buf, bool force_md5) {
  const Serdata* self = SerdataOf(d);
  const bool already_md5 =
      self->c.type != nullptr && SertypeOf(self->c.type)->type->max_key_size > 16;
  if (force_md5 && !already_md5 && !self->key.empty()) {
    ComputeKeyhash(self->key, true, buf);
  } else {
    *buf = self->keyhash;
  }
}

const ddsi_serdata_ops kSerdataOps = {
    &EqKey,      &GetSize,         &FromSer,  &FromSerIov, &FromKeyhash,
    &FromSample, &ToSer,           &ToSerRef, &ToSerUnref, &ToSample,
    &ToUntyped,  &UntypedToSample, &Free,     &Print,      &GetKeyhash,
#ifdef DDS_HAS_SHM
    nullptr,  // get_sample_size: no Iceoryx shared memory
    nullptr,  // from_iox_buffer
#endif
};

void FreeSertype(ddsi_sertype* t) {
  ddsi_sertype_fini(t);
  delete reinterpret_cast<Sertype*>(t);
}

// This backend reads and writes serialised samples only (dds_takecdr/dds_writecdr), so Cyclone
// never asks it to manage arrays of application samples.
void ZeroSamples(const ddsi_sertype*, void*, size_t) {}
void ReallocSamples(void** ptrs, const ddsi_sertype*, void*, size_t, size_t count) {
  for (size_t i = 0; i < count; ++i) ptrs[i] = nullptr;
}
void FreeSamples(const ddsi_sertype* t, void** ptrs, size_t count, dds_free_op_t op) {
  if ((op & DDS_FREE_CONTENTS_BIT) == 0) return;
  for (size_t i = 0; i < count; ++i) {
    if (ptrs[i] != nullptr) SertypeOf(t)->type->destroy(ptrs[i]);
  }
}

bool EqualSertype(const ddsi_sertype* a, const ddsi_sertype* b) {
  return SertypeOf(a)->type == SertypeOf(b)->type;
}

uint32_t HashSertype(const ddsi_sertype* t) {
  const std::string& name = SertypeOf(t)->type->dds_name;
  return HashBytes(reinterpret_cast<const unsigned char*>(name.data()), name.size());
}

const ddsi_sertype_ops kSertypeOps = {
    ddsi_sertype_v0,
    nullptr,
    &FreeSertype,
    &ZeroSamples,
    &ReallocSamples,
    &FreeSamples,
    &EqualSertype,
    &HashSertype,
    nullptr /* type_id */,
    nullptr /* type_map */,
    nullptr /* type_info */,
    nullptr /* derive_sertype */,
    nullptr /* get_serialized_size */,
    nullptr /* serialize_into */,
};

}  // namespace

Sertype* NewSertype(const TypeSupport& type) {
  auto* st = new Sertype();
  st->type = &type;
  ddsi_sertype_init(&st->c, type.dds_name.c_str(), &kSertypeOps, &kSerdataOps, !type.is_keyed);
  st->c.allowed_data_representation = DDS_DATA_REPRESENTATION_FLAG_XCDR1;
  return st;
}

Serdata* SerdataFromSample(const Sertype* sertype, const void* sample) {
  return SerdataOf(FromSample(&sertype->c, SDK_DATA, sample));
}

}  // namespace saviour::dds::cyclone
