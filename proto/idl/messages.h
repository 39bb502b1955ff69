// The messages of the distributed runtime as plain C++ values: what the
// scheduler, the worker service and their tests work with. The DDS types
// are generated from the .idl files next to this header (one per concern,
// documented there); proto/idl/wire.h converts between the two and is used
// only by the transport parts. Nothing here includes dds/dds.h.
//
// Batch size: the coordinator packs tournaments into a batch up to
// kTargetBatchBytes of genome bytes and its creature limit, so a sample
// stays under about 1 MiB; a receiver rejects a batch over
// kMaxBatchCreatures creatures or with a genome over kMaxWireGenomeBytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "proto/eval_result.h"
#include "proto/genome/limits.h"
#include "proto/rejections.h"
#include "proto/task.h"
#include "proto/worker_name.h"

namespace mg::proto {

// Bumped whenever a message changes meaning; a coordinator gives no work to
// a worker of another protocol, and a worker answers a batch of another
// protocol with an error result. 2: the light options of Batch
// (trials and the vision readings).
inline constexpr std::uint32_t kRuntimeProtocol = 2;

inline constexpr std::uint32_t kMaxBatchCreatures = 4096;
inline constexpr std::size_t kMaxWireGenomeBytes = 256 * 1024;
inline constexpr std::size_t kTargetBatchBytes = 768 * 1024;
inline constexpr std::size_t kMaxDetailChars = 240;

// Topic names (the .idl files document QoS and keys).
inline constexpr const char* kWorkerStatusTopic = "mg_worker_status";
inline constexpr const char* kBatchTopic = "mg_batch";
inline constexpr const char* kBatchResultTopic = "mg_batch_result";
inline constexpr const char* kGroundStatusTopic = "mg_ground_status";
inline constexpr const char* kPromotionTopic = "mg_promotion";
inline constexpr const char* kCoordinatorStatusTopic = "mg_coordinator_status";
// The partition a worker's batches are published in.
std::string worker_partition(std::string_view worker_id);

enum class WorkerState : std::uint8_t { kServing = 0, kDraining = 1 };
std::string_view worker_state_name(WorkerState s);  // "serving", "draining"

struct WorkerStatus {
  std::string worker_id;  // unique per process incarnation
  std::string name;
  std::string host;
  std::uint32_t pid = 0;
  std::string version;
  std::uint32_t protocol = kRuntimeProtocol;
  WorkerState state = WorkerState::kServing;
  bool stand_in = false;  // benchmark mode: no physics
  std::uint32_t processes = 0;
  std::uint32_t capacity = 0;       // batches held at once
  std::uint32_t free_capacity = 0;  // capacity minus batches in hand
  std::vector<std::uint64_t> in_hand;
  std::uint64_t batches_done = 0;
  std::uint64_t creatures_done = 0;
};

// Everything an evaluation depends on besides the genome and the seed.
struct EvalSettings {
  TaskSpec task;
  PhysicsSettings physics;
  GenomeBudget budget;
};

struct BatchCreature {
  std::uint32_t item = 0;             // index of the creature in its round
  std::vector<std::uint8_t> genome;   // encode_genome bytes
};

struct BatchTournament {
  std::int64_t index = -1;  // tournament number; -1 for census work
  std::uint64_t env_seed = 0;
  std::vector<BatchCreature> creatures;
};

struct BatchAssignment {
  std::string worker_id;
  std::uint32_t protocol = kRuntimeProtocol;
  std::uint64_t session = 0;
  std::uint64_t batch_id = 0;
  std::uint32_t attempt = 1;
  std::uint64_t ground = 0;
  std::int64_t round = 0;
  bool census = false;
  bool stand_in = false;
  EvalSettings settings;
  std::vector<BatchTournament> tournaments;
};

std::size_t creature_count(const BatchAssignment& batch);
std::size_t genome_bytes(const BatchAssignment& batch);

struct CreatureResult {
  std::uint32_t item = 0;
  EvalResult result;
};

struct BatchResult {
  std::string worker_id;
  std::uint32_t protocol = kRuntimeProtocol;
  std::uint64_t session = 0;
  std::uint64_t batch_id = 0;
  std::uint32_t attempt = 0;
  bool ok = false;
  std::string error;  // when !ok
  bool stand_in = false;
  std::vector<CreatureResult> creatures;  // when ok: one per creature, in batch order
  std::int64_t wall_ns = 0;
  std::int64_t eval_ns = 0;
};

// An error result for `batch`, naming the problem.
BatchResult error_result(const BatchAssignment& batch, std::string_view worker_id,
                         std::string error);

// The most (message, kind) pairs a CoordinatorStatus carries: far more than
// proto/rejections.h names, so a newer coordinator's kinds still fit.
inline constexpr std::size_t kMaxRejectionKinds = 256;

// The coordinator's own status (coordinator.idl "CoordinatorStatus"):
// who it is, whether it is secured, and its counters since it started.
struct CoordinatorStatus {
  std::uint64_t session = 0;
  std::string host;
  std::uint32_t pid = 0;
  std::string version;
  std::uint32_t protocol = kRuntimeProtocol;
  bool secured = false;
  std::uint64_t participants_refused = 0;
  std::uint64_t workers_seen = 0;
  std::uint64_t workers_lost = 0;
  std::uint64_t batches_created = 0;
  std::uint64_t batches_completed = 0;
  std::uint64_t batches_reissued = 0;
  std::uint64_t results_foreign = 0;
  std::uint64_t results_duplicate = 0;
  std::uint64_t results_late = 0;
  std::uint64_t results_malformed = 0;
  std::uint64_t transport_problems = 0;
  std::uint64_t evaluations = 0;
  std::vector<RejectionCount> rejected;  // by message type and kind, at most kMaxRejectionKinds
  bool operator==(const CoordinatorStatus&) const = default;
};

enum class GroundState : std::uint8_t { kWaiting = 0, kRunning = 1, kFinished = 2, kFailed = 3 };
std::string_view ground_state_name(GroundState s);  // "waiting", "running", "finished", "failed"

struct GroundStatus {
  std::int64_t experiment = 0;  // id in the coordinator's database
  std::string ground;           // instance label
  std::string experiment_name;
  GroundState state = GroundState::kWaiting;
  std::int64_t tournaments = 0;
  std::int64_t tournaments_total = 0;
  std::int32_t evaluated = 0;
  std::int32_t valid = 0;
  double best = 0.0;
  double mean = 0.0;
  std::string message;
};

// A finished ground's elites promoted into a seed pool (ground.idl
// "PromotionEvent"): published by the coordinator when the commit that
// finishes the ground (and holds its promotions) is done. A receiver
// rejects an event with more than kMaxPromotedCreatures creatures or a
// genome over kMaxWireGenomeBytes.
inline constexpr std::size_t kMaxPromotedCreatures = 1024;

struct PromotedCreature {
  // The user-facing individual id: the individuals row id in the
  // coordinator's database (coordinator::IndividualRef::id), which
  // `morphogrid status` prints and `export`/`replay --individual` accept.
  std::uint64_t id = 0;
  double fitness = 0.0;
  std::vector<std::uint8_t> genome;  // encode_genome bytes
};

struct PromotionEvent {
  std::int64_t experiment = 0;  // id in the coordinator's database
  std::string pool;             // seed pool name
  std::string ground;           // instance label the elites come from
  std::vector<PromotedCreature> creatures;  // best first
};

// `text` cut to at most `max_chars` bytes (on a UTF-8 boundary).
std::string truncate_detail(std::string_view text, std::size_t max_chars = kMaxDetailChars);

}  // namespace mg::proto
