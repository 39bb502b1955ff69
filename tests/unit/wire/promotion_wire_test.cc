#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "proto/idl/wire.h"

namespace mg::proto::wire {
namespace {

PromotionEvent sample_event() {
  PromotionEvent e;
  e.experiment = 7;
  e.pool = "walkers";
  e.ground = "walk#2";
  e.creatures.push_back({41, 3.25, {1, 2, 3, 4}});
  e.creatures.push_back({17, 2.5, {9, 8}});
  return e;
}

TEST(PromotionWire, RoundTripsEveryField) {
  const PromotionEvent e = sample_event();
  const PromotionEventView view(e);
  auto back = from_wire(*view.sample());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->experiment, 7);
  EXPECT_EQ(back->pool, "walkers");
  EXPECT_EQ(back->ground, "walk#2");
  ASSERT_EQ(back->creatures.size(), 2U);
  EXPECT_EQ(back->creatures[0].id, 41U);
  EXPECT_EQ(back->creatures[0].fitness, 3.25);
  EXPECT_EQ(back->creatures[0].genome, (std::vector<std::uint8_t>{1, 2, 3, 4}));
  EXPECT_EQ(back->creatures[1].id, 17U);
  EXPECT_EQ(back->creatures[1].genome, (std::vector<std::uint8_t>{9, 8}));
}

TEST(PromotionWire, ViewPointsIntoTheMessage) {
  const PromotionEvent e = sample_event();
  const PromotionEventView view(e);
  EXPECT_EQ(view.sample()->creatures._length, 2U);
  EXPECT_EQ(view.sample()->creatures._buffer[0].genome._buffer, e.creatures[0].genome.data());
  EXPECT_FALSE(view.sample()->creatures._release);
}

TEST(PromotionWire, RejectsEmptyPoolOrGround) {
  PromotionEvent e = sample_event();
  e.pool.clear();
  {
    const PromotionEventView view(e);
    auto r = from_wire(*view.sample());
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.status().message().find("pool"), std::string::npos) << r.status().message();
  }
  e = sample_event();
  e.ground.clear();
  const PromotionEventView view(e);
  auto r = from_wire(*view.sample());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("ground"), std::string::npos) << r.status().message();
}

TEST(PromotionWire, RejectsNullBuffersWithALength) {
  const PromotionEvent e = sample_event();
  PromotionEventView view(e);
  mg_idl_PromotionEvent w = *view.sample();
  w.creatures._buffer = nullptr;
  auto r = from_wire(w);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "creatures: null buffer");

  std::vector<mg_idl_PromotedCreature> creatures(view.sample()->creatures._buffer,
                                                 view.sample()->creatures._buffer + 2);
  creatures[1].genome._buffer = nullptr;
  w = *view.sample();
  w.creatures._buffer = creatures.data();
  r = from_wire(w);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "creatures[1].genome: null buffer");
}

TEST(PromotionWire, RejectsTooManyCreaturesAndOversizedGenomes) {
  PromotionEvent e;
  e.pool = "p";
  e.ground = "g";
  e.creatures.assign(kMaxPromotedCreatures + 1, PromotedCreature{1, 1.0, {1}});
  {
    const PromotionEventView view(e);
    auto r = from_wire(*view.sample());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), Status::Code::kOverBudget);
    EXPECT_NE(r.status().message().find("more than 1024"), std::string::npos) << r.status().message();
  }
  e.creatures.assign(1, PromotedCreature{1, 1.0, std::vector<std::uint8_t>(kMaxWireGenomeBytes + 1, 0)});
  const PromotionEventView view(e);
  auto r = from_wire(*view.sample());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("creatures[0].genome: 262145 bytes"), std::string::npos)
      << r.status().message();
}

TEST(PromotionWire, RejectsNonFiniteFitnessAndEmptyGenome) {
  PromotionEvent e = sample_event();
  e.creatures[1].fitness = std::numeric_limits<double>::quiet_NaN();
  {
    const PromotionEventView view(e);
    auto r = from_wire(*view.sample());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().message(), "creatures[1].fitness: not finite");
  }
  e = sample_event();
  e.creatures[0].genome.clear();
  const PromotionEventView view(e);
  auto r = from_wire(*view.sample());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "creatures[0].genome: empty");
}

TEST(PromotionWire, AcceptsAnEventWithNoCreatures) {
  PromotionEvent e = sample_event();
  e.creatures.clear();
  const PromotionEventView view(e);
  auto r = from_wire(*view.sample());
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->creatures.empty());
}

}  // namespace
}  // namespace mg::proto::wire
