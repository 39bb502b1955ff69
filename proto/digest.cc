#include "proto/digest.h"

#include <bit>
#include <cmath>
#include <cstdio>

#define XXH_INLINE_ALL
#include <xxhash.h>

#include "proto/assert.h"

namespace mg {

struct Digest::State {
  XXH3_state_t xxh;
};

std::string Digest128::hex() const {
  char buf[33];
  std::snprintf(buf, sizeof buf, "%016llx%016llx", static_cast<unsigned long long>(high),
                static_cast<unsigned long long>(low));
  return std::string(buf, 32);
}

Digest::Digest() : state_(std::make_unique<State>()) {
  const XXH_errorcode rc = XXH3_128bits_reset(&state_->xxh);
  MG_ASSERT(rc == XXH_OK, "XXH3_128bits_reset failed");
}

Digest::~Digest() = default;

Digest& Digest::bytes(const void* data, std::size_t size) {
  const XXH_errorcode rc = XXH3_128bits_update(&state_->xxh, data, size);
  MG_ASSERT(rc == XXH_OK, "XXH3_128bits_update failed");
  return *this;
}

Digest& Digest::bytes(std::span<const std::uint8_t> data) { return bytes(data.data(), data.size()); }

Digest& Digest::u64(std::uint64_t v) {
  std::array<std::uint8_t, 8> le{};
  for (int i = 0; i < 8; ++i) le[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  return bytes(le.data(), le.size());
}

Digest& Digest::f64(double v) {
  if (std::isnan(v)) return u64(0x7ff8000000000000ULL);
  return u64(std::bit_cast<std::uint64_t>(v));
}

Digest& Digest::str(std::string_view s) {
  u64(s.size());
  return bytes(s.data(), s.size());
}

Digest128 Digest::finish() const {
  const XXH128_hash_t h = XXH3_128bits_digest(&state_->xxh);
  return Digest128{h.high64, h.low64};
}

}  // namespace mg
