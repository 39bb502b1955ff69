// The per-step snapshot the store keeps in ground_states (ga_state.h
// encode_snapshot): every GaState field but genomes and lineages, a fixed
// size per slot, and a decoder that refuses damaged input.
#include <cmath>

#include <gtest/gtest.h>

#include "coordinator/evolution/ga_state.h"
#include "coordinator/evolution/ground.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

GaState evolved_state() {
  GroundSpec spec;
  spec.population = 9;
  spec.tournaments = 12;
  spec.census.min_moving_fraction = 0.0;
  auto g = Ground::create(spec);
  EXPECT_TRUE(g.ok());
  testing::FakeEvaluator eval;
  for (int i = 0; i < 3 && !g->finished(); ++i) EXPECT_TRUE(g->step(eval).ok());
  return g->state();
}

TEST(GaSnapshot, RoundTripsEverythingButGenomesAndLineages) {
  const GaState s = evolved_state();
  ASSERT_GT(s.tournaments, 0);
  const auto bytes = encode_snapshot(s);
  EXPECT_EQ(bytes.size(), 47u + 26u * s.population.size());
  auto back = decode_snapshot(bytes);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  GaState expected = s;
  for (Individual& ind : expected.population) {
    ind.genome = {};
    ind.lineage = {};
  }
  EXPECT_EQ(*back, expected);
  // The fitness bits survive as they are (a negative zero stays one).
  GaState z = s;
  z.population[0].fitness = -0.0;
  auto zb = decode_snapshot(encode_snapshot(z));
  ASSERT_TRUE(zb.ok());
  EXPECT_TRUE(std::signbit(zb->population[0].fitness));
}

TEST(GaSnapshot, RejectsTruncationTrailingBytesAndForeignInput) {
  const auto bytes = encode_snapshot(evolved_state());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = decode_snapshot(std::span<const std::uint8_t>(bytes.data(), n));
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes";
    EXPECT_EQ(r.status().code(), Status::Code::kCorruption);
  }
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(decode_snapshot(longer).ok());
  // A full encode_state() is not a snapshot, nor a snapshot of another version.
  auto full = decode_snapshot(encode_state(evolved_state()));
  ASSERT_FALSE(full.ok());
  EXPECT_NE(full.status().message().find("bad magic"), std::string::npos) << full.status().message();
  auto other = bytes;
  other[4] = 9;
  auto v = decode_snapshot(other);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.status().message().find("format version 9, expected 1"), std::string::npos) << v.status().message();
  // A flag byte other than 0/1 is refused, not read as true.
  auto flag = bytes;
  flag[47 + 8] = 2;
  EXPECT_FALSE(decode_snapshot(flag).ok());
}

TEST(GaSnapshot, SurvivesEveryFlippedByteWithoutCrashing) {
  const auto bytes = encode_snapshot(evolved_state());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    auto copy = bytes;
    copy[i] ^= 0xA5;
    auto r = decode_snapshot(copy);  // may decode (a flipped fitness bit is legal); must not crash
    if (!r.ok()) {
      EXPECT_EQ(r.status().code(), Status::Code::kCorruption);
    }
  }
}

}  // namespace
}  // namespace mg::coordinator
