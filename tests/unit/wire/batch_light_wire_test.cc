// A batch's light settings over the wire (batch.idl): the @final LightSpec
// and the LightOptions appended to Batch (trials and the vision readings)
// survive the round trip; out-of-range values are refused naming the field.
#include <string>

#include <gtest/gtest.h>

#include "proto/idl/wire.h"

namespace mg::proto::wire {
namespace {

BatchAssignment light_batch() {
  BatchAssignment b;
  b.worker_id = "w1.host.12.00000000000000ab";
  b.session = 9;
  b.batch_id = 4;
  b.settings.task.kind = TaskKind::kLight;
  b.settings.task.eval_seconds = 2.0;
  b.settings.task.light.start_distance_m = 5.0;
  b.settings.task.light.height_m = 0.25;
  b.settings.task.light.sensing_radius_m = 12.0;
  b.settings.task.light.angles_beyond_radius = false;
  b.settings.task.light.relocation_period_s = 1.5;
  b.settings.task.light.trials = 7;
  b.settings.task.light.distance = DistanceReading::kInverse;
  b.settings.task.light.alpha_range = AlphaRange::kFull;
  b.settings.task.light.beta_signed = false;
  BatchTournament t;
  t.index = 3;
  t.env_seed = 77;
  t.creatures.push_back({0, {1, 2, 3}});
  b.tournaments.push_back(t);
  return b;
}

Result<BatchAssignment> round_trip(const BatchAssignment& b, void (*edit)(mg_idl_Batch&) = nullptr) {
  const BatchView view(b);
  mg_idl_Batch sample = *view.sample();  // shallow: still points into `b`
  if (edit != nullptr) edit(sample);
  return from_wire(sample);
}

TEST(BatchLightWire, EveryLightFieldSurvivesTheRoundTrip) {
  const BatchAssignment b = light_batch();
  auto back = round_trip(b);
  ASSERT_TRUE(back.ok()) << back.status().message();
  const LightSpec& l = back->settings.task.light;
  EXPECT_EQ(back->settings.task.kind, TaskKind::kLight);
  EXPECT_EQ(l.start_distance_m, 5.0);
  EXPECT_EQ(l.height_m, 0.25);
  EXPECT_EQ(l.sensing_radius_m, 12.0);
  EXPECT_FALSE(l.angles_beyond_radius);
  EXPECT_EQ(l.relocation_period_s, 1.5);
  EXPECT_EQ(l.trials, 7);
  EXPECT_EQ(l.distance, DistanceReading::kInverse);
  EXPECT_EQ(l.alpha_range, AlphaRange::kFull);
  EXPECT_FALSE(l.beta_signed);
}

TEST(BatchLightWire, DefaultsTravelAsDefaults) {
  BatchAssignment b = light_batch();
  b.settings.task.light = LightSpec{};
  const BatchView view(b);
  EXPECT_EQ(view.sample()->light_options.trials, 1);
  EXPECT_EQ(view.sample()->light_options.distance, 0);
  EXPECT_EQ(view.sample()->light_options.alpha_range, 0);
  EXPECT_TRUE(view.sample()->light_options.beta_signed);
  auto back = from_wire(*view.sample());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->settings.task.light.trials, 1);
  EXPECT_EQ(back->settings.task.light.distance, DistanceReading::kLog);
  EXPECT_EQ(back->settings.task.light.alpha_range, AlphaRange::kHalf);
  EXPECT_TRUE(back->settings.task.light.beta_signed);
}

TEST(BatchLightWire, TrialsOutOfRangeAreRefusedNamingTheField) {
  auto zero = round_trip(light_batch(), [](mg_idl_Batch& s) { s.light_options.trials = 0; });
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(zero.status().message(), "task.light.trials: must lie in [1, 64], got 0");
  auto many = round_trip(light_batch(), [](mg_idl_Batch& s) { s.light_options.trials = 65; });
  ASSERT_FALSE(many.ok());
  EXPECT_EQ(many.status().message(), "task.light.trials: must lie in [1, 64], got 65");
  auto edge = round_trip(light_batch(), [](mg_idl_Batch& s) { s.light_options.trials = 64; });
  ASSERT_TRUE(edge.ok()) << edge.status().message();
  EXPECT_EQ(edge->settings.task.light.trials, 64);
}

TEST(BatchLightWire, UnknownReadingsAreRefusedByName) {
  auto distance = round_trip(light_batch(), [](mg_idl_Batch& s) { s.light_options.distance = 2; });
  ASSERT_FALSE(distance.ok());
  EXPECT_EQ(distance.status().code(), Status::Code::kCorruption);
  EXPECT_EQ(distance.status().message(), "task.light.distance: unknown distance reading 2");
  auto alpha = round_trip(light_batch(), [](mg_idl_Batch& s) { s.light_options.alpha_range = 9; });
  ASSERT_FALSE(alpha.ok());
  EXPECT_EQ(alpha.status().message(), "task.light.alpha_range: unknown alpha range 9");
}

}  // namespace
}  // namespace mg::proto::wire
