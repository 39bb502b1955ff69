// A batch result's fitness values over the wire (batch.idl): a finite
// fitness comes through unchanged; NaN or an infinity in any creature
// refuses the whole result, naming the creature.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "proto/idl/wire.h"

namespace mg::proto::wire {
namespace {

BatchResult result_with(double fitness) {
  BatchResult r;
  r.worker_id = "w1.host.12.00000000000000ab";
  r.session = 7;
  r.batch_id = 3;
  r.attempt = 1;
  r.ok = true;
  for (std::uint32_t i = 0; i < 3; ++i) {
    CreatureResult c;
    c.item = i;
    c.result.valid = true;
    c.result.fitness = i == 1 ? fitness : 0.25;
    r.creatures.push_back(c);
  }
  return r;
}

TEST(ResultFitnessWire, AFiniteFitnessComesThroughUnchanged) {
  const BatchResult r = result_with(-1.5e-3);
  const BatchResultView view(r);
  auto back = from_wire(*view.sample());
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->creatures.size(), 3u);
  EXPECT_EQ(back->creatures[1].result.fitness, -1.5e-3);
}

TEST(ResultFitnessWire, NanOrInfinityRefusesTheResultNamingTheCreature) {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    const BatchResult r = result_with(bad);
    const BatchResultView view(r);
    auto back = from_wire(*view.sample());
    ASSERT_FALSE(back.ok()) << bad;
    EXPECT_NE(back.status().message().find("creatures[1].fitness"), std::string::npos) << back.status().message();
    EXPECT_NE(back.status().message().find("not finite"), std::string::npos) << back.status().message();
  }
}

}  // namespace
}  // namespace mg::proto::wire
