// libFuzzer target: the decoders of what the store reads back from a
// database row (docs/schema.md), and what the coordinator does with a
// decoded GA snapshot. The first byte picks the decoder, the rest is the
// column's value:
//   0 ga state (decode_state, the complete GaState form)
//   1 ground_states.state (decode_snapshot), then Ground::resume with
//     it and two steps of the resumed ground, as a restarted
//     coordinator does (coordinator/experiment/runner.cc)
//   2 individuals.genome (decode_genome)
//   3 rounds.worker (decode_worker_list)
//   4 grounds.vision (parse_vision_list)
//   5 experiments.evaluation (parse_evaluation_mode)
// Properties: errors are Status values (kCorruption for the binary
// decoders and the worker list); what decodes re-encodes to the same
// bytes (the encoders are canonical); a resumed ground either refuses the
// state with a Status or steps without breaking an assertion.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/evolution/ga_state.h"
#include "coordinator/evolution/ground.h"
#include "coordinator/evolution/streams.h"
#include "coordinator/evolution/vision_list.h"
#include "coordinator/store/store.h"
#include "proto/genome/binary_codec.h"
#include "tests/fuzz/db_rows_fixture.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using namespace mg;
using namespace mg::coordinator;
using namespace mg::fuzz;

using Bytes = std::span<const std::uint8_t>;

bool same(Bytes a, const std::vector<std::uint8_t>& b) {
  return std::vector<std::uint8_t>(a.begin(), a.end()) == b;
}

void expect_corruption(const Status& s, const char* decoder) {
  MG_FUZZ_CHECK(s.code() == Status::Code::kCorruption,
                std::string(decoder) + " error is not kCorruption: " + s.to_string());
}

void state_row(Bytes bytes) {
  const Result<GaState> s = decode_state(bytes);
  if (!s.ok()) return expect_corruption(s.status(), "decode_state");
  MG_FUZZ_CHECK(same(bytes, encode_state(*s)), "decode_state -> encode_state is not the identity");
  (void)population_digest(*s);
  (void)population_stats(*s);
}

void resume(GaState state) {
  constexpr std::size_t kMaxPopulation = 64;
  if (state.population.size() < 2 || state.population.size() > kMaxPopulation) return;
  const GroundSpec spec = resume_spec(state.population.size());
  state.ground_key = streams::ground_key(spec.experiment_seed, spec.ground);
  // The store fills genomes (and lineages) from the individuals table.
  const std::vector<proto::Genome>& genomes = row_genomes();
  for (std::size_t i = 0; i < state.population.size(); ++i) state.population[i].genome = genomes[i % genomes.size()];
  Result<Ground> ground = Ground::resume(spec, std::move(state));
  if (!ground.ok()) return;
  RowEvaluator evaluator;
  for (int step = 0; step < 2 && !ground->finished(); ++step) {
    if (!ground->step(evaluator).ok()) return;
  }
}

void snapshot_row(Bytes bytes) {
  Result<GaState> s = decode_snapshot(bytes);
  if (!s.ok()) return expect_corruption(s.status(), "decode_snapshot");
  MG_FUZZ_CHECK(same(bytes, encode_snapshot(*s)), "decode_snapshot -> encode_snapshot is not the identity");
  resume(std::move(s).value());
}

void genome_row(Bytes bytes) {
  const Result<proto::Genome> g = proto::decode_genome(bytes);
  if (!g.ok()) return expect_corruption(g.status(), "decode_genome");
  MG_FUZZ_CHECK(same(bytes, proto::encode_genome(*g)), "decode_genome -> encode_genome is not the identity");
}

void worker_row(std::string_view text) {
  const Result<std::vector<std::string>> workers = decode_worker_list(text);
  if (!workers.ok()) return expect_corruption(workers.status(), "decode_worker_list");
  const Result<std::string> again = encode_worker_list(*workers);
  MG_FUZZ_CHECK(again.ok(), "encode_worker_list refuses what decode_worker_list gave: " + again.status().to_string());
  MG_FUZZ_CHECK(*again == text, "decode_worker_list -> encode_worker_list is not the identity");
}

void vision_row(std::string_view text) {
  const Result<VisionList> list = parse_vision_list(text);
  if (!list.ok()) return;
  MG_FUZZ_CHECK(is_canonical(*list), "parse_vision_list gave a list that is not canonical");
  const Result<VisionList> again = parse_vision_list(format_vision_list(*list));
  MG_FUZZ_CHECK(again.ok() && *again == *list, "format_vision_list does not parse back to the same list");
}

void evaluation_row(std::string_view text) {
  const auto mode = parse_evaluation_mode(text);
  if (mode) MG_FUZZ_CHECK(evaluation_mode_name(*mode) == text, "parse_evaluation_mode accepted another name");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Bytes column(data + 1, size - 1);
  const std::string_view text(reinterpret_cast<const char*>(column.data()), column.size());
  switch (static_cast<Column>(data[0] % static_cast<std::uint8_t>(Column::kCount))) {
    case Column::kGaState: state_row(column); break;
    case Column::kSnapshot: snapshot_row(column); break;
    case Column::kGenome: genome_row(column); break;
    case Column::kWorkers: worker_row(text); break;
    case Column::kVision: vision_row(text); break;
    case Column::kEvaluation:
    case Column::kCount: evaluation_row(text); break;
  }
  return 0;
}
