// Digest: a streaming 128-bit content hash (XXH3-128) with helpers for the
// value types morphogrid hashes. Used for evaluation state digests, genome
// structure hashes and the database digest.
//
// Doubles are hashed by their IEEE-754 bit pattern, so two digests are equal
// only if the values are bit-identical; every NaN is folded to one pattern.
// Integers are hashed little-endian at a fixed width, so a digest is the
// same on every platform.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace mg {

struct Digest128 {
  std::uint64_t high = 0;
  std::uint64_t low = 0;
  // 32 lowercase hex digits, high word first.
  std::string hex() const;
  friend bool operator==(const Digest128&, const Digest128&) = default;
};

class Digest {
 public:
  Digest();
  ~Digest();
  Digest(const Digest&) = delete;
  Digest& operator=(const Digest&) = delete;

  Digest& bytes(std::span<const std::uint8_t> data);
  Digest& bytes(const void* data, std::size_t size);
  Digest& u64(std::uint64_t v);
  Digest& i64(std::int64_t v) { return u64(static_cast<std::uint64_t>(v)); }
  Digest& f64(double v);
  // Length-prefixed, so ("ab","c") and ("a","bc") differ.
  Digest& str(std::string_view s);

  Digest128 finish() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mg
