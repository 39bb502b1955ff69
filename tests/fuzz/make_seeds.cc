// Writes the generated seed corpora of the fuzz targets, with the
// project's own encoders and the receivers of wire_fixture.h:
//   fuzz_make_seeds DIR   (DIR: tests/fuzz of the source tree)
// writes DIR/genome_binary_corpus/gen_*, DIR/db_rows_corpus/* and
// DIR/wire_corpus/*. The other seeds are files of the tree (experiments/,
// tests/data/), copied by hand (docs/reliability.md, "Fuzzing").
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "coordinator/evolution/ga_state.h"
#include "coordinator/evolution/ground.h"
#include "proto/genome/binary_codec.h"
#include "proto/genome/random_genome.h"
#include "proto/idl/wire.h"
#include "tests/fuzz/db_rows_fixture.h"
#include "tests/fuzz/wire_bytes.h"
#include "tests/fuzz/wire_fixture.h"

namespace {

using namespace mg;
using namespace mg::fuzz;
namespace fs = std::filesystem;

using Bytes = std::vector<std::uint8_t>;

void write(const fs::path& file, const Bytes& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) fail("cannot write " + file.string());
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot read " + file.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// --- genomes and database rows -------------------------------------------------

void genome_seeds(const fs::path& dir) {
  Rng rng(2024);
  for (int i = 0; i < 4; ++i) {
    write(dir / ("gen_" + std::to_string(i) + ".mgg"), proto::encode_genome(proto::random_genome(rng)));
  }
}

Bytes row(Column c, const Bytes& value) {
  Bytes out{static_cast<std::uint8_t>(c)};
  out.insert(out.end(), value.begin(), value.end());
  return out;
}

Bytes text_row(Column c, const std::string& text) { return row(c, Bytes(text.begin(), text.end())); }

void db_row_seeds(const fs::path& dir) {
  RowEvaluator evaluator;
  auto ground = coordinator::Ground::create(resume_spec(4));
  if (!ground.ok()) fail("seed ground: " + ground.status().to_string());
  write(dir / "state_initial", row(Column::kGaState, coordinator::encode_state(ground->state())));
  write(dir / "snapshot_initial", row(Column::kSnapshot, coordinator::encode_snapshot(ground->state())));
  for (int step = 0; step < 3 && !ground->finished(); ++step) {
    if (!ground->step(evaluator).ok()) fail("seed ground: a step failed");
  }
  write(dir / "state_evolving", row(Column::kGaState, coordinator::encode_state(ground->state())));
  write(dir / "snapshot_evolving", row(Column::kSnapshot, coordinator::encode_snapshot(ground->state())));
  write(dir / "genome", row(Column::kGenome, proto::encode_genome(ground->state().population[0].genome)));
  write(dir / "workers", text_row(Column::kWorkers, "a.host.1.00000000000000aa,b.host.2.00000000000000bb"));
  write(dir / "vision", text_row(Column::kVision, "sva,svd,svaz"));
  write(dir / "evaluation", text_row(Column::kEvaluation, "stand_in"));
}

// --- wire messages -------------------------------------------------------------

template <typename Sample>
Bytes message(Message m, const Sample& sample) {
  Sample copy = sample;
  SampleWriter w;
  w.out.push_back(static_cast<std::uint8_t>(m));
  visit(w, copy);
  return std::move(w.out);
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// The worker's answer to `batch` as the stand-in worker would give it.
proto::BatchResult answer(const proto::BatchAssignment& batch) {
  proto::BatchResult r;
  r.worker_id = kWorkerId;
  r.session = batch.session;
  r.batch_id = batch.batch_id;
  r.attempt = batch.attempt;
  r.ok = true;
  for (const proto::BatchTournament& t : batch.tournaments) {
    for (const proto::BatchCreature& c : t.creatures) {
      proto::CreatureResult cr;
      cr.item = c.item;
      cr.result.valid = true;
      cr.result.fitness = 0.25 + 0.01 * c.item;
      cr.result.steps = 100;
      cr.result.bodies = 3;
      r.creatures.push_back(cr);
    }
  }
  return r;
}

Bytes result_message(const proto::BatchResult& r) {
  return message(Message::kBatchResult, *proto::wire::BatchResultView(r).sample());
}

void coordinator_seeds(const fs::path& dir) {
  const proto::WorkerStatus worker = fixture_worker_status();
  const Bytes status = message(Message::kWorkerStatus, *proto::wire::WorkerStatusView(worker).sample());
  write(dir / "worker_status", status);
  CoordinatorFixture c;  // the batches the seeds answer
  const proto::BatchResult first = answer(c.transport.sent[0]);
  const proto::BatchResult second = answer(c.transport.sent[1]);
  write(dir / "result_first", result_message(first));
  write(dir / "results_whole_round", concat({result_message(first), result_message(second)}));
  write(dir / "result_twice", concat({result_message(first), result_message(first)}));
  write(dir / "result_error", result_message(proto::error_result(c.transport.sent[1], kWorkerId, "evaluator died")));
  proto::WorkerStatus draining = fixture_worker_status();
  draining.state = proto::WorkerState::kDraining;
  draining.in_hand = {1, 2};
  write(dir / "status_draining_then_result",
        concat({message(Message::kWorkerStatus, *proto::wire::WorkerStatusView(draining).sample()),
                result_message(second)}));

  proto::BatchAssignment batch = c.transport.sent[0];
  write(dir / "batch_real", message(Message::kBatch, *proto::wire::BatchView(batch).sample()));
  batch.stand_in = true;
  Rng rng(5);
  batch.tournaments[0].creatures[0].genome = proto::encode_genome(proto::random_genome(rng));
  write(dir / "batch_stand_in", message(Message::kBatch, *proto::wire::BatchView(batch).sample()));
}

void status_seeds(const fs::path& dir) {
  proto::GroundStatus g;
  g.experiment = 1;
  g.ground = "walk#0";
  g.experiment_name = "smoke";
  g.state = proto::GroundState::kRunning;
  g.tournaments = 10;
  g.tournaments_total = 40;
  g.evaluated = 12;
  g.valid = 11;
  g.best = 1.5;
  g.mean = 0.75;
  g.message = "started";
  write(dir / "ground_status", message(Message::kGroundStatus, *proto::wire::GroundStatusView(g).sample()));

  proto::PromotionEvent e;
  e.experiment = 1;
  e.pool = "walkers";
  e.ground = "walk#0";
  Rng rng(6);
  e.creatures.push_back({7, 1.5, proto::encode_genome(proto::random_genome(rng))});
  e.creatures.push_back({9, 1.25, proto::encode_genome(proto::random_genome(rng))});
  write(dir / "promotion", message(Message::kPromotion, *proto::wire::PromotionEventView(e).sample()));

  proto::CoordinatorStatus s;
  s.session = kSession;
  s.host = "host";
  s.pid = 2;
  s.version = "0.1.0";
  s.batches_created = 4;
  s.batches_completed = 3;
  s.evaluations = 12;
  s.rejected = {{"batch_result", "late", 2}, {"worker_status", "protocol", 1}};
  write(dir / "coordinator_status",
        message(Message::kCoordinatorStatus, *proto::wire::CoordinatorStatusView(s).sample()));
}

void submission_seeds(const fs::path& dir, const fs::path& source) {
  std::string topology = read_text(source / "experiments" / "smoke.toml");
  std::string user = "tester@host";
  std::string name = "smoke.toml";
  std::string id = "req-1";
  mg_idl_Submission sub{id.data(), user.data(), name.data(), topology.data()};
  const Bytes submit = message(Message::kSubmission, sub);
  write(dir / "submission", submit);
  std::string cancel_id = "req-2";
  mg_idl_CancelRequest cancel{cancel_id.data(), user.data(), 1};
  write(dir / "submission_then_cancel", concat({submit, message(Message::kCancel, cancel)}));
  write(dir / "cancel_unknown", message(Message::kCancel, cancel));

  std::string message_text = "accepted";
  std::vector<char*> grounds = {name.data(), id.data()};
  mg_idl_SubmissionReply reply{};
  reply.request_id = id.data();
  reply.accepted = true;
  reply.message = message_text.data();
  reply.experiment = 1;
  reply.grounds._length = reply.grounds._maximum = static_cast<std::uint32_t>(grounds.size());
  reply.grounds._buffer = grounds.data();
  write(dir / "submission_reply", message(Message::kSubmissionReply, reply));
  mg_idl_CancelReply cancel_reply{cancel_id.data(), false, message_text.data()};
  write(dir / "cancel_reply", message(Message::kCancelReply, cancel_reply));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds DIR   (DIR: tests/fuzz of the source tree)\n");
    return 2;
  }
  const fs::path dir = fs::weakly_canonical(fs::path(argv[1]));
  const fs::path source = dir.parent_path().parent_path();
  genome_seeds(dir / "genome_binary_corpus");
  db_row_seeds(dir / "db_rows_corpus");
  coordinator_seeds(dir / "wire_corpus");
  status_seeds(dir / "wire_corpus");
  submission_seeds(dir / "wire_corpus", source);
  std::printf("seeds written under %s\n", dir.c_str());
  return 0;
}
