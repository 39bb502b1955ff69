#include "proto/rng.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "proto/assert.h"

namespace mg {
namespace {

std::uint64_t absorb(std::uint64_t h, std::uint64_t part) {
  return Rng::mix64(h ^ Rng::mix64(part + Rng::kGamma));
}

}  // namespace

std::uint64_t Rng::derive(std::uint64_t parent, std::initializer_list<std::uint64_t> parts) {
  std::uint64_t h = Rng::mix64(parent ^ 0x6d6f7270686f6772ULL);  // "morphogr"
  for (std::uint64_t p : parts) h = absorb(h, p);
  return absorb(h, parts.size());
}

std::uint64_t Rng::derive(std::uint64_t parent, std::string_view purpose,
                          std::initializer_list<std::uint64_t> parts) {
  // FNV-1a over the purpose name, then the numeric parts.
  std::uint64_t name = 0xcbf29ce484222325ULL;
  for (unsigned char c : purpose) name = (name ^ c) * 0x100000001b3ULL;
  std::uint64_t h = absorb(Rng::mix64(parent ^ 0x6d6f7270686f6772ULL), name);
  for (std::uint64_t p : parts) h = absorb(h, p);
  return absorb(h, parts.size());
}

double Rng::uniform(double lo, double hi) {
  MG_ASSERT(lo <= hi, "uniform(lo, hi) with lo > hi");
  return lo + (hi - lo) * uniform();
}

std::uint64_t Rng::below(std::uint64_t n) {
  MG_ASSERT(n > 0, "below(0)");
  // Rejection sampling: draw from the largest multiple of n below 2^64.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x = next_u64();
  while (x >= limit) x = next_u64();
  return x % n;
}

int Rng::range(int lo, int hi) {
  MG_ASSERT(lo <= hi, "range(lo, hi) with lo > hi");
  const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  return static_cast<int>(lo + static_cast<std::int64_t>(below(span)));
}

double Rng::normal() {
  // 1 - uniform() is in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace mg
