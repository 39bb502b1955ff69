// Cutting rounds into batches: whole tournaments, even shares, limits.
#include <gtest/gtest.h>

#include "coordinator/scheduler/batching.h"

namespace mg::coordinator {
namespace {

// `tournaments` tournaments of `size` items, each with its own seed and
// genomes of `bytes` bytes.
EvalBatch round_of(int tournaments, int size, std::size_t bytes = 10) {
  EvalBatch b;
  for (int t = 0; t < tournaments; ++t) {
    for (int i = 0; i < size; ++i) b.items.push_back({std::vector<std::uint8_t>(bytes, 1), 100u + static_cast<unsigned>(t)});
  }
  return b;
}

std::size_t count(const std::vector<ItemSpan>& batch) {
  std::size_t n = 0;
  for (const ItemSpan& s : batch) n += s.count;
  return n;
}

TEST(Batching, SpansFollowTheGivenTournaments) {
  const EvalBatch b = round_of(3, 3);
  const std::vector<TournamentSize> t = {{7, 3}, {8, 3}, {9, 3}};
  auto spans = round_spans(b, t);
  ASSERT_TRUE(spans.ok()) << spans.status().to_string();
  ASSERT_EQ(spans->size(), 3u);
  EXPECT_EQ((*spans)[1].tournament, 8);
  EXPECT_EQ((*spans)[1].first, 3u);
  EXPECT_EQ((*spans)[1].count, 3u);
  EXPECT_EQ((*spans)[1].env_seed, 101u);
}

TEST(Batching, WithoutTournamentsRunsOfEqualSeedsAreSpans) {
  const EvalBatch b = round_of(4, 2);
  auto spans = round_spans(b, {});
  ASSERT_TRUE(spans.ok());
  ASSERT_EQ(spans->size(), 4u);
  for (const ItemSpan& s : *spans) {
    EXPECT_EQ(s.tournament, -1);
    EXPECT_EQ(s.count, 2u);
  }
}

TEST(Batching, RejectsSpansThatDoNotCoverTheRound) {
  const EvalBatch b = round_of(2, 3);
  const std::vector<TournamentSize> short_cover = {{0, 3}};
  EXPECT_FALSE(round_spans(b, short_cover).ok());
  const std::vector<TournamentSize> overrun = {{0, 3}, {1, 4}};
  EXPECT_FALSE(round_spans(b, overrun).ok());
  const std::vector<TournamentSize> mixed_seeds = {{0, 2}, {1, 4}};
  auto s = round_spans(b, mixed_seeds);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("round.tournaments[1]"), std::string::npos) << s.status().message();
  EXPECT_FALSE(round_spans(EvalBatch{}, {}).ok());
}

TEST(Batching, KeepsTournamentsWholeAndSharesEvenly) {
  const EvalBatch b = round_of(10, 3);  // 30 creatures
  auto spans = round_spans(b, {});
  ASSERT_TRUE(spans.ok());
  const auto batches = split_round(b, *spans, {24, 1u << 20});
  ASSERT_EQ(batches.size(), 2u);
  EXPECT_EQ(count(batches[0]), 15u);
  EXPECT_EQ(count(batches[1]), 15u);
  std::size_t next = 0;
  for (const auto& batch : batches) {
    for (const ItemSpan& s : batch) {
      EXPECT_EQ(s.count, 3u);  // no tournament was cut
      EXPECT_EQ(s.first, next);
      next += s.count;
    }
  }
  EXPECT_EQ(next, 30u);
}

TEST(Batching, CutsACensusRunAtTheCreatureLimit) {
  const EvalBatch b = round_of(1, 50);  // one seed: a census pass
  auto spans = round_spans(b, {});
  ASSERT_TRUE(spans.ok());
  const auto batches = split_round(b, *spans, {24, 1u << 20});
  ASSERT_EQ(batches.size(), 3u);
  std::size_t total = 0;
  for (const auto& batch : batches) {
    EXPECT_LE(count(batch), 24u);
    total += count(batch);
  }
  EXPECT_EQ(total, 50u);
}

TEST(Batching, RespectsTheByteLimit) {
  const EvalBatch b = round_of(6, 3, 1000);  // 3000 bytes per tournament
  auto spans = round_spans(b, {});
  ASSERT_TRUE(spans.ok());
  const auto batches = split_round(b, *spans, {100, 7000});
  ASSERT_EQ(batches.size(), 3u);  // two tournaments (6000 bytes) per batch
  for (const auto& batch : batches) EXPECT_EQ(count(batch), 6u);
  // A tournament over the byte limit on its own is cut too.
  const auto tiny = split_round(b, *spans, {100, 2500});
  for (const auto& batch : tiny) EXPECT_LE(count(batch), 2u);
}

}  // namespace
}  // namespace mg::coordinator
