// CoordinatorStatus over the wire (coordinator.idl): every field survives
// the round trip; a sample without a host, or with more rejection counts
// than the bound or an unnamed one, is rejected, naming the field.
#include <gtest/gtest.h>

#include "proto/idl/wire.h"

namespace mg::proto::wire {
namespace {

CoordinatorStatus sample_status() {
  CoordinatorStatus s;
  s.session = 0x0123456789abcdefULL;
  s.host = "node0";
  s.pid = 4121;
  s.version = "0.1.0";
  s.secured = true;
  s.participants_refused = 3;
  s.workers_seen = 2;
  s.workers_lost = 1;
  s.batches_created = 50;
  s.batches_completed = 41;
  s.batches_reissued = 2;
  s.results_foreign = 4;
  s.results_duplicate = 5;
  s.results_late = 6;
  s.results_malformed = 7;
  s.transport_problems = 8;
  s.evaluations = 267;
  s.rejected = {{"batch_result", "late", 9}, {"worker_status", "protocol", 1}, {"submission", "invalid_topology", 2}};
  return s;
}

TEST(CoordinatorStatusWire, EveryFieldSurvivesTheRoundTrip) {
  const CoordinatorStatus s = sample_status();
  const CoordinatorStatusView view(s);
  auto back = from_wire(*view.sample());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, s);
}

TEST(CoordinatorStatusWire, ASampleWithoutHostIsRejectedNamingTheField) {
  const CoordinatorStatus s = sample_status();
  const CoordinatorStatusView view(s);
  mg_idl_CoordinatorStatus sample = *view.sample();
  sample.host = nullptr;
  auto back = from_wire(sample);
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find("host"), std::string::npos) << back.status().message();
}

TEST(CoordinatorStatusWire, TooManyOrUnnamedRejectionCountsAreRejectedNamingTheField) {
  CoordinatorStatus s = sample_status();
  s.rejected.assign(kMaxRejectionKinds + 1, RejectionCount{"batch_result", "late", 1});
  {
    const CoordinatorStatusView view(s);
    auto back = from_wire(*view.sample());
    ASSERT_FALSE(back.ok());
    EXPECT_EQ(back.status().code(), Status::Code::kOverBudget);
    EXPECT_NE(back.status().message().find("rejected: 257 counts"), std::string::npos) << back.status().message();
  }
  s.rejected = {{"batch_result", "late", 1}, {"", "late", 1}};
  const CoordinatorStatusView view(s);
  auto back = from_wire(*view.sample());
  ASSERT_FALSE(back.ok());
  EXPECT_NE(back.status().message().find("rejected[1]"), std::string::npos) << back.status().message();
}

}  // namespace
}  // namespace mg::proto::wire
