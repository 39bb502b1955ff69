// Strings of received samples must be well-formed UTF-8: a ground status
// whose message was not once crashed `morphogrid status --json` (found by
// fuzz_wire; tests/fuzz/wire_corpus/crash-ground-status-not-utf8). Every
// message refuses such a string, naming the field.
#include <gtest/gtest.h>

#include <string>

#include "proto/idl/wire.h"

namespace mg::proto::wire {
namespace {

char kBad[] = "walk\xc3(";  // a lead byte without its continuation

template <typename R>
std::string refusal(const R& r) {
  return r.ok() ? std::string("accepted") : r.status().message();
}

TEST(TextWire, AGroundStatusWithAStringThatIsNotUtf8IsRefusedNamingTheField) {
  GroundStatus g;
  g.ground = "walk#0";
  g.message = "started \xe2\x82\xac";  // well formed: accepted
  {
    const GroundStatusView view(g);
    EXPECT_TRUE(from_wire(*view.sample()).ok());
  }
  for (const char* field : {"ground", "experiment_name", "message"}) {
    const GroundStatusView view(g);
    mg_idl_GroundStatus sample = *view.sample();
    char** slot = std::string(field) == "ground"            ? &sample.ground
                  : std::string(field) == "experiment_name" ? &sample.experiment_name
                                                            : &sample.message;
    *slot = kBad;
    const auto r = from_wire(sample);
    ASSERT_FALSE(r.ok()) << field;
    EXPECT_EQ(r.status().code(), Status::Code::kCorruption);
    EXPECT_EQ(r.status().message(), std::string(field) + ": not UTF-8 (byte 4 of 6)");
  }
}

TEST(TextWire, EveryOtherMessageRefusesAStringThatIsNotUtf8) {
  WorkerStatus w;
  w.worker_id = "w.h.1.01";
  w.name = "w";
  {
    const WorkerStatusView view(w);
    mg_idl_WorkerStatus s = *view.sample();
    s.host = kBad;
    EXPECT_EQ(refusal(from_wire(s)), "host: not UTF-8 (byte 4 of 6)");
  }
  BatchResult r;
  r.worker_id = "w.h.1.01";
  r.creatures.push_back({0, {}});
  {
    const BatchResultView view(r);
    mg_idl_BatchResult s = *view.sample();
    s.error = kBad;
    EXPECT_EQ(refusal(from_wire(s)), "error: not UTF-8 (byte 4 of 6)");
    s.error = nullptr;
    mg_idl_CreatureResult c = s.creatures._buffer[0];
    c.detail = kBad;
    s.creatures._buffer = &c;
    EXPECT_EQ(refusal(from_wire(s)), "creatures[0].detail: not UTF-8 (byte 4 of 6)");
  }
  PromotionEvent e;
  e.pool = "p";
  e.ground = "g";
  {
    const PromotionEventView view(e);
    mg_idl_PromotionEvent s = *view.sample();
    s.pool = kBad;
    EXPECT_EQ(refusal(from_wire(s)), "pool: not UTF-8 (byte 4 of 6)");
  }
  CoordinatorStatus c;
  c.host = "h";
  c.rejected = {{"batch_result", "late", 1}};
  const CoordinatorStatusView cview(c);
  mg_idl_CoordinatorStatus cs = *cview.sample();
  cs.version = kBad;
  EXPECT_EQ(refusal(from_wire(cs)), "version: not UTF-8 (byte 4 of 6)");
  cs = *cview.sample();
  cs.rejected._buffer[0].kind = kBad;
  EXPECT_EQ(refusal(from_wire(cs)), "rejected[0].kind: not UTF-8 (byte 4 of 6)");
}

}  // namespace
}  // namespace mg::proto::wire
