// The coordinator's SQLite store (docs/schema.md): experiments, grounds,
// rounds, tournaments, evaluations, individuals, per-tournament statistics,
// pools, promotions, GA/RNG state and the workers seen.
//
// Rules (docs/architecture.md, "SQLite rules"): WAL mode, synchronous=FULL
// (Sync); the coordinator is the only writer (a read-write Store holds an
// exclusive advisory lock on the file, so a second writer is refused); every
// write below is one transaction, so a process killed at any instant leaves
// the database at the last commit; statements are prepared once and reused.
//
// Errors (every message starts with the file's path): a file that is not
// a morphogrid database or has another schema version is refused at open
// (kInvalidArgument, naming both versions); a damaged file (cut short,
// pages overwritten: SQLite's SQLITE_CORRUPT/SQLITE_NOTADB, or the checks
// at open, Check::kVerify) and a row that cannot be read back (unknown enum
// text, undecodable state or genome, a genome or state of a future format)
// are kCorruption naming what and where; the file system refusing a read
// or write (full, read-only, I/O error) is kIoError with SQLite's message
// and the system's (docs/reliability.md, "Disk and database faults").
//
// Thread rules: every public method may be called from any thread; they
// are serialized by a mutex of the Store, so a read never sees a write
// half done (experiment/step_writer.h commits on a thread of its own).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/evolution/ga_state.h"
#include "coordinator/evolution/ground.h"
#include "coordinator/evolution/vision_list.h"
#include "coordinator/topology/topology.h"
#include "proto/digest.h"
#include "proto/eval_result.h"
#include "proto/genome/genome.h"
#include "proto/status.h"

namespace mg::coordinator {

namespace sqlite {
class Db;
}

enum class ExperimentStage : std::uint8_t { kRunning, kFinished, kFailed, kCancelled };
enum class GroundStage : std::uint8_t { kWaiting, kRunning, kFinished, kFailed, kCancelled };
std::string_view status_name(ExperimentStage s);  // "running", "finished", "failed", "cancelled"
std::string_view status_name(GroundStage s);      // "waiting", "running", ...
// experiments.topology_hash of a topology text: Digest128 hex of the text.
std::string topology_text_hash(std::string_view text);

// rounds.worker, the workers that evaluated a step, is a list in one
// column: their ids, distinct, in byte order, joined by ','. A worker id
// never holds ',' (proto/worker_name.h), so the text is unambiguous.
// encode: the workers in any order, repeats allowed. Errors: no workers,
// or an id that proto::check_worker_id refuses (kInvalidArgument
// "rounds.worker[i]: ...").
Result<std::string> encode_worker_list(std::span<const std::string> workers);
// decode: the inverse. Errors: a text that encode_worker_list cannot have
// made (an empty item, an id that check_worker_id refuses, items out of
// order or repeated): kCorruption naming the item.
Result<std::vector<std::string>> decode_worker_list(std::string_view text);

struct ExperimentRow {
  std::int64_t id = 0;
  std::string name;
  std::uint64_t seed = 0;
  std::string topology_file;
  std::string topology;       // the TOML text as submitted
  std::string topology_hash;  // Digest128 hex of the text
  ExperimentStage status = ExperimentStage::kRunning;
  std::string error;
  EvaluationMode evaluation = EvaluationMode::kPhysics;  // how its creatures were evaluated
};

// The stored experiment that a topology resumes: the same name and the same
// text (topology_text_hash). Of several, the running one if any, else the
// most recent. nullptr when none matches.
const ExperimentRow* find_stored_experiment(const std::vector<ExperimentRow>& rows,
                                            std::string_view name, std::string_view text);

struct GroundRow {
  std::int64_t id = 0;
  std::int64_t experiment_id = 0;
  int ground_index = 0;
  int replica = 0;
  std::string label;
  int tier = 1;
  std::uint64_t seed = 0;
  GroundStage status = GroundStage::kWaiting;
  std::string error;
  std::optional<std::int64_t> seed_promotion;  // Tier 2: promotions.id it started from
  std::int64_t steps = 0;
  std::int64_t tournaments_done = 0;
  std::int64_t evaluations = 0;
  std::string name;                      // ground name (label without "#replica")
  std::string task;                      // "walk", "jump", "light"
  VisionList vision;                     // canonical; grounds.vision holds format_vision_list()
  std::int64_t tournaments_total = 0;    // the ground's target
  std::optional<std::int64_t> source_pool_id;     // pools.id it draws its seed from
  std::optional<std::int64_t> promotion_pool_id;  // pools.id it promotes into
};

// One point of a ground's fitness curve (tournament_stats): the population
// after `tournaments` tournaments were applied (0: after the census).
struct CurvePoint {
  std::int64_t tournaments = 0;
  int evaluated = 0;
  int valid = 0;
  std::optional<double> best;  // over valid individuals; empty when none
  std::optional<double> mean;
};

// A row of `workers`: a worker seen by the coordinator (metadata).
struct WorkerRow {
  std::string name;
  std::string first_seen;  // ISO-8601 UTC
  std::string last_seen;
  std::int64_t batches = 0;
  std::int64_t evaluations = 0;
};

// One held-out light placement of an assessment (`morphogrid assess`).
struct AssessmentPlacement {
  int placement = 0;           // 0 .. placements - 1
  std::uint64_t env_seed = 0;  // the evaluation's environment seed
  bool valid = false;
  double fitness = 0.0;        // 0 when !valid
  std::string failure;         // proto::failure_name(); "none" when valid
};

// A row of `assessments` with its placements: an individual evaluated on
// `placements` light placements no tournament used (docs/schema.md).
struct AssessmentRow {
  std::int64_t ground_id = 0;
  std::uint64_t individual = 0;   // the GA number within its ground
  int placements = 0;
  std::uint64_t seed = 0;         // root of the placements' environment seeds
  int valid = 0;                  // valid placements
  std::optional<double> mean;     // over the valid placements; none without one
  std::optional<double> sd;       // sample standard deviation; none below 2 valid
  std::optional<double> ci_low;   // Student-t interval of the mean at `level`; none below 2 valid
  std::optional<double> ci_high;
  double level = 0.95;
  std::optional<double> tournament_fitness;  // its latest fitness in the GA, for comparison
  std::string assessed_at;        // ISO-8601 UTC (metadata)
  std::vector<AssessmentPlacement> by_placement;  // by placement
};

// An individual as users name it: `id` is its individuals row id, unique in
// the file (what `status`, `export --individual` and `replay --individual`
// print and accept); `ground_id` and `number` (the GA id within its
// ground, from 1) are what the other tables refer to.
struct IndividualRef {
  std::int64_t id = 0;
  std::int64_t ground_id = 0;
  std::uint64_t number = 0;
};

// The best valid evaluation of a ground: who, how fit, in which step.
struct BestEvaluation {
  std::uint64_t individual = 0;
  double fitness = 0.0;
  std::int64_t step = 0;
};

// One row of `evaluations` (for export and replay): an individual's
// evaluation in step `step`, item `item` of that step's batch.
struct EvaluationRow {
  std::int64_t step = 0;
  int item = 0;
  std::optional<std::int64_t> tournament;  // empty: census
  std::uint64_t env_seed = 0;
  bool valid = false;
  double fitness = 0.0;
  std::string failure;  // failure_name text
};

struct PoolRow {
  std::int64_t id = 0;
  int pool_index = 0;
  std::string name;
  int min_members = 0;
};

struct PromotionRow {
  std::int64_t id = 0;
  std::int64_t pool_id = 0;
  std::int64_t ground_id = 0;
  std::uint64_t individual = 0;  // GA id within its ground
  std::int64_t individual_id = 0;  // the user-facing id (IndividualRef::id)
  int rank = 0;                  // 0: best of its ground
  double fitness = 0.0;
};

// One line of a run's summary.
struct GroundSummary {
  std::string label;
  int tier = 1;
  GroundStage status = GroundStage::kWaiting;
  std::string error;
  std::int64_t tournaments_done = 0;
  std::int64_t evaluations = 0;
  std::optional<double> best;  // of the latest tournament_stats row, if any valid
  std::optional<double> mean;
  std::int64_t promoted = 0;   // promotions made by this ground
  std::string pool;            // where they went
};

struct StoredState {
  std::int64_t step = 0;  // steps committed
  GaState state;
};

// A ground's first commit: its initial population (step 0).
struct GroundStart {
  std::int64_t ground_id = 0;
  const GaState* state = nullptr;              // REQUIRES: non-null
  std::optional<std::int64_t> seed_promotion;  // Tier 2
  // The population's genomes in the binary codec, by slot
  // (Ground::encoded_population()); empty: encoded here from `state`.
  std::span<const std::vector<std::uint8_t>> genomes;
};

struct NewPromotion {
  std::int64_t pool_id = 0;
  std::uint64_t individual = 0;
  int rank = 0;
  double fitness = 0.0;
};

// What ground_states holds after a step (ga_state.h encode_snapshot).
struct StateRow {
  std::uint64_t ground_key = 0;
  int census_passes = 0;
  std::int64_t rounds = 0;
  std::int64_t tournaments = 0;
  std::uint64_t next_id = 0;
  std::vector<std::uint8_t> snapshot;  // encode_snapshot()
  std::string digest;                  // population_digest() hex: the finishing step only, else empty
};
StateRow state_row(const GaState& state, bool with_digest);

// An individual born in a step, with its genome already encoded.
struct NewIndividual {
  std::uint64_t id = 0;
  int slot = 0;
  Lineage lineage;
  std::vector<std::uint8_t> genome;  // proto::encode_genome()
};

// One applied step (census pass or round) of one ground. It owns all it
// writes, so it can be committed after the ground has moved on
// (experiment/step_writer.h).
struct StepRecord {
  std::int64_t ground_id = 0;
  std::int64_t step = 0;                   // 1, 2, ...: steps applied so far
  RoundPlan plan;
  std::vector<proto::EvalResult> results;  // one per plan item
  StepOutcome outcome;
  StateRow state;                          // after apply
  std::vector<NewIndividual> births;       // outcome.births, in order
  std::vector<std::string> workers;        // who evaluated: worker ids (metadata: rounds, workers); empty: none named
  bool finished = false;                   // the ground finished with this step
  std::vector<NewPromotion> promotions;    // when finished
};

// The record of the step `ground` has just applied (plan, results and
// outcome of that apply()): its state row and the births' genomes
// (Ground::encoded_genome) are taken from the ground now. Errors: a birth
// that is not in its slot (kInternal).
Result<StepRecord> step_record(std::int64_t ground_id, std::int64_t step, const Ground& ground, RoundPlan plan,
                               std::vector<proto::EvalResult> results, StepOutcome outcome);

class Store {
 public:
  enum class Mode : std::uint8_t { kReadWrite, kReadOnly };
  // kFull: a commit is on disk when it returns (PRAGMA synchronous=FULL),
  // so it survives a power loss. kNormal (synchronous=NORMAL): it survives
  // a killed process but the latest commits may be lost on power loss;
  // much faster where fsync is slow (tests).
  enum class Sync : std::uint8_t { kFull, kNormal };
  // What open() checks of an existing file beyond its schema version.
  // kVerify: the file is a whole number of pages, at least as long as its
  // header says; PRAGMA quick_check finds every page readable and every
  // b-tree well formed; every genome and GA state blob has the magic and
  // format version this build reads. It reads the whole file once
  // (docs/reliability.md has its cost). kTrust: none of that, for opens
  // of a file that its process has verified already (the dashboard's
  // per-request reads) and for tests that meet damaged rows on purpose.
  enum class Check : std::uint8_t { kVerify, kTrust };

  // Read-write creates the file and the schema when the file is new or
  // empty. Read-only never writes (and fails on a missing file).
  static Result<std::unique_ptr<Store>> open(const std::string& path, Mode mode, Sync sync = Sync::kFull,
                                             Check check = Check::kVerify);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const { return path_; }

  // ---- reads
  Result<std::vector<ExperimentRow>> experiments() const;
  Result<ExperimentRow> experiment(std::int64_t id) const;  // kNotFound for an unknown id
  Result<std::vector<GroundRow>> grounds(std::int64_t experiment) const;  // by (ground_index, replica)
  Result<std::vector<PoolRow>> pools(std::int64_t experiment) const;      // by pool_index
  // By pool_index, then the ground's (ground_index, replica), then rank.
  Result<std::vector<PromotionRow>> promotions(std::int64_t experiment) const;
  Result<proto::Genome> genome(std::int64_t ground_id, std::uint64_t individual) const;
  // The latest snapshot with every genome and lineage read back from
  // `individuals`; a slot whose individual is missing is kCorruption.
  Result<std::optional<StoredState>> ground_state(std::int64_t ground_id) const;
  Result<std::int64_t> count_rows(std::string_view table) const;  // for tests and summaries
  Result<std::vector<GroundSummary>> summary(std::int64_t experiment) const;  // by (ground_index, replica)
  // A ground's fitness curve, by tournaments (empty for an unknown id).
  Result<std::vector<CurvePoint>> fitness_curve(std::int64_t ground_id) const;
  // Every worker seen, by name.
  Result<std::vector<WorkerRow>> workers() const;
  // The ground's best valid evaluation ever (ties: the earliest); empty
  // when it has none.
  Result<std::optional<BestEvaluation>> best_evaluation(std::int64_t ground_id) const;
  // Whether the file holds an individual (for "unknown id" errors).
  Result<bool> has_individual(std::int64_t ground_id, std::uint64_t individual) const;
  // By the user-facing id, or by ground and number. kNotFound (naming the
  // id) when there is no such individual.
  Result<IndividualRef> individual_by_id(std::int64_t id) const;
  Result<IndividualRef> individual_ref(std::int64_t ground_id, std::uint64_t number) const;
  // Every assessment of the experiment's grounds, by (ground_index,
  // replica, individual, placements, seed), each with its placements.
  Result<std::vector<AssessmentRow>> assessments(std::int64_t experiment) const;
  // ---- reads for export and replay
  // Every evaluation of one individual, by (step, item); empty when it was
  // never evaluated (or there is no such individual).
  Result<std::vector<EvaluationRow>> evaluations_of(std::int64_t ground_id, std::uint64_t individual) const;
  // Digest128 of an experiment's scientific content (docs/schema.md
  // "Digest"): independent of ids, timestamps, worker names and of other
  // experiments in the file.
  Result<Digest128> experiment_digest(std::int64_t id) const;
  // Of the whole file: the experiment's digest when it holds one (so a
  // file with one experiment has the digest of that experiment wherever it
  // ran), else a Digest128 over every experiment's digest in id order.
  Result<Digest128> digest() const;

  // ---- writes (read-write only), one transaction each
  // The experiment, its pools and its ground instances (all "waiting"),
  // recorded as evaluated in `evaluation` mode.
  Result<std::int64_t> create_experiment(const Topology& topology,
                                         EvaluationMode evaluation = EvaluationMode::kPhysics);
  Status start_ground(const GroundStart& start);
  // Several grounds' starts in one transaction: all of them or none.
  Status start_grounds(std::span<const GroundStart> starts);
  Status commit_step(const StepRecord& record);
  // Several steps, in order, in one transaction (group commit): all of
  // them or none.
  Status commit_steps(std::span<const StepRecord> records);
  Status fail_ground(std::int64_t ground_id, std::string_view error);
  // Stores an assessment and its placements, replacing one of the same
  // (ground, individual, placements, seed), in one transaction. Written
  // by `assess`, never by a coordinator; not part of the digest.
  Status write_assessment(const AssessmentRow& row);
  Status set_experiment_status(std::int64_t id, ExperimentStage status, std::string_view error = {});
  // Marks every unfinished ground of the experiment, and the experiment, cancelled.
  Status cancel_experiment(std::int64_t id);

  // Called inside every write transaction just before COMMIT, with a name
  // for the write ("commit_step" ...). For fault-injection tests.
  void set_commit_hook(std::function<void(std::string_view)> hook) { hook_ = std::move(hook); }

 private:
  Store(std::unique_ptr<sqlite::Db> db, std::string path, int lock_fd, bool read_only);
  Status check_schema(bool read_only);
  // The checks of Check::kVerify (store_check.cc): verify_length() before
  // the schema is read, verify() (pages, then blob formats) after.
  Status verify() const;
  Status verify_length() const;
  Status verify_pages() const;
  Status verify_blob_formats() const;
  Status transaction(std::string_view what, const std::function<Status()>& body);
  // "path: what: message" of a failed write transaction.
  Status write_failed(std::string_view what, const Status& s) const;
  Status insert_individuals(std::int64_t ground_id, std::span<const NewIndividual> individuals, std::int64_t step);
  Status write_state(std::int64_t ground_id, std::int64_t step, const StateRow& state);
  Status write_step(const StepRecord& record, bool with_state);
  std::unique_lock<std::recursive_mutex> lock() const { return std::unique_lock<std::recursive_mutex>(mutex_); }

  std::unique_ptr<sqlite::Db> db_;
  std::string path_;
  int lock_fd_ = -1;
  bool read_only_ = false;
  std::function<void(std::string_view)> hook_;
  mutable std::recursive_mutex mutex_;
};

}  // namespace mg::coordinator
