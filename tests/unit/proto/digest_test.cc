#include "proto/digest.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

#include <gtest/gtest.h>

namespace mg {
namespace {

Digest128 of_bytes(std::string_view s) {
  Digest d;
  d.bytes(s.data(), s.size());
  return d.finish();
}

// Reference values of XXH3-128 (seed 0) published with xxHash's own sanity
// tests and other implementations: "" and "abc".
TEST(Digest, MatchesXxh3Reference) {
  EXPECT_EQ(Digest().finish().hex(), "99aa06d3014798d86001c324468d497f");
  EXPECT_EQ(of_bytes("abc").hex(), "06b05ab6733a618578af5f94892f3950");
  const Digest128 empty = Digest().finish();
  EXPECT_EQ(empty.high, 0x99aa06d3014798d8ULL);
  EXPECT_EQ(empty.low, 0x6001c324468d497fULL);
}

TEST(Digest, StreamingEqualsOneShot) {
  Digest d;
  d.bytes("a", 1).bytes("", 0).bytes("bc", 2);
  EXPECT_EQ(d.finish(), of_bytes("abc"));
  // finish() does not end the stream.
  d.bytes("d", 1);
  EXPECT_EQ(d.finish(), of_bytes("abcd"));
}

TEST(Digest, HashesIntegersAsFixedWidthLittleEndian) {
  const std::array<std::uint8_t, 8> le = {0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  Digest a;
  a.u64(0x0102030405060708ULL);
  Digest b;
  b.bytes(le);
  EXPECT_EQ(a.finish(), b.finish());
  Digest c;
  c.i64(-1);
  Digest e;
  e.u64(~0ULL);
  EXPECT_EQ(c.finish(), e.finish());
}

TEST(Digest, DoublesAreHashedByBitsWithNanFolded) {
  const auto of = [](double v) {
    Digest d;
    d.f64(v);
    return d.finish();
  };
  EXPECT_NE(of(0.0), of(-0.0));
  EXPECT_NE(of(1.0), of(std::nextafter(1.0, 2.0)));
  EXPECT_EQ(of(0.1), of(0.1));
  const double nan1 = std::numeric_limits<double>::quiet_NaN();
  const double nan2 = std::bit_cast<double>(0xfff0000000000123ULL);
  const double nan3 = -nan1;
  EXPECT_EQ(of(nan1), of(nan2));
  EXPECT_EQ(of(nan1), of(nan3));
  Digest raw;
  raw.u64(std::bit_cast<std::uint64_t>(2.5));
  EXPECT_EQ(of(2.5), raw.finish());
}

TEST(Digest, StringsAreLengthPrefixed) {
  Digest a;
  a.str("ab").str("c");
  Digest b;
  b.str("a").str("bc");
  EXPECT_NE(a.finish(), b.finish());
  Digest c;
  c.str("abc");
  Digest d;
  d.u64(3).bytes("abc", 3);
  EXPECT_EQ(c.finish(), d.finish());
}

TEST(Digest, IsSensitiveToEveryByteAndOrder) {
  const Digest128 base = of_bytes("morphogrid genome");
  EXPECT_NE(base, of_bytes("morphogrid genomf"));
  EXPECT_NE(base, of_bytes("Morphogrid genome"));
  EXPECT_NE(base, of_bytes("morphogrid genome "));
  Digest x;
  x.u64(1).u64(2);
  Digest y;
  y.u64(2).u64(1);
  EXPECT_NE(x.finish(), y.finish());
  EXPECT_EQ(base.hex().size(), 32u);
}

}  // namespace
}  // namespace mg
