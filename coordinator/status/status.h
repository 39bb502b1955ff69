// The status model shared by `morphogrid status`, `morphogrid watch` and the
// dashboard: experiments with their grounds (progress, best and mean
// fitness, where Tier-2 grounds were seeded from), pools with their members,
// promotions, and the workers. Built from a database (status_from_store)
// or from the cluster's DDS topics (coordinator/transport/dds_status_reader.h);
// status_json() gives the object documented in docs/cli.md
// ("status --json").
//
// Individuals are named by their user-facing id (the individuals row id,
// Store::individual_ref), grounds by their instance label ("walk#1").
//
// What a source cannot know is empty (std::nullopt, JSON null): from a
// database a worker's `alive` and `busy`; from the cluster a ground's row
// id, tier, task, vision, source pool, evaluations and seed individual, a
// promotion's GA number and an experiment's seed (the DDS topics do not
// carry them; coordinator/transport/dds_status_reader.h).
//
// Thread rules: plain values; status_from_store() uses the store on the
// calling thread only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordinator/store/store.h"
#include "proto/rejections.h"
#include "proto/status.h"

namespace mg::coordinator {

// Where a Tier-2 ground's first individual came from.
struct SeedIndividual {
  std::int64_t individual = 0;  // user-facing id
  std::string ground;           // label of the ground that promoted it
  std::string pool;             // pool it was drawn from
};

struct GroundStatusRow {
  std::optional<std::int64_t> id;  // grounds row id (database only)
  std::string name;                // ground name (label without "#replica")
  std::string label;               // instance label
  int replica = 0;
  std::optional<int> tier;
  std::optional<std::string> task;
  std::optional<VisionList> vision;   // canonical; empty: none; nullopt unknown
  std::string state;                  // "waiting", "running", "finished", "failed", "cancelled"
  std::string message;                // why it failed, or the coordinator's latest note ("" none)
  std::int64_t tournaments_done = 0;
  std::int64_t tournaments_total = 0;
  std::optional<std::int64_t> evaluations;  // committed evaluations
  std::optional<double> best;               // of the population now, over valid individuals
  std::optional<double> mean;
  std::optional<SeedIndividual> seed_individual;  // Tier 2 from a database
  std::optional<std::string> source_pool;
  std::optional<std::string> promotion_pool;
};

struct PoolMember {
  std::int64_t individual = 0;  // user-facing id
  std::string ground;           // label it was promoted from
  int rank = 0;                 // 0: best of its ground
  double fitness = 0.0;
};

struct PoolStatus {
  std::string name;
  std::vector<PoolMember> members;  // in promotion order (Store::promotions)
};

struct PromotionStatus {
  std::int64_t individual = 0;          // user-facing id
  std::optional<std::uint64_t> number;  // GA id within its ground (database only)
  std::string from_ground;                 // label
  std::string pool;
  int rank = 0;
  double fitness = 0.0;
};

struct ExperimentStatus {
  std::int64_t id = 0;
  std::string name;
  std::string status;  // "running", "finished", "failed", "cancelled"
  std::optional<std::uint64_t> seed;
  // How its creatures were evaluated (experiments.evaluation); unknown
  // from the cluster.
  std::optional<EvaluationMode> evaluation;
  std::vector<GroundStatusRow> grounds;  // by (ground_index, replica); cluster: by label
  std::vector<PoolStatus> pools;         // by pool_index; cluster: by name
  std::vector<PromotionStatus> promotions;
};

struct WorkerStatusRow {
  std::string name;
  std::optional<std::string> id;    // cluster: the incarnation id "<name>.<host>.<pid>.<nonce>"
  std::optional<bool> alive;        // cluster: its status instance has a live writer
  std::optional<bool> busy;         // cluster: batches in hand
  std::int64_t evaluations = 0;     // creatures evaluated (database: committed ones it evaluated)
  std::optional<double> evaluations_per_s;
  std::string last_seen;            // ISO-8601 UTC
};

// A running coordinator (cluster only: coordinator.idl "CoordinatorStatus").
struct CoordinatorStatusRow {
  std::string host;
  std::uint32_t pid = 0;
  std::string session;  // 16 hex digits
  std::string version;
  bool secured = false;
  std::uint64_t participants_refused = 0;  // kept out by DDS Security
  std::uint64_t workers_seen = 0;
  std::uint64_t workers_lost = 0;
  std::uint64_t batches_completed = 0;
  std::uint64_t batches_reissued = 0;
  std::uint64_t results_ignored = 0;  // foreign + duplicate + late + malformed
  std::uint64_t transport_problems = 0;
  std::uint64_t evaluations = 0;
  std::vector<proto::RejectionCount> rejected;  // refused messages by type and kind
};

struct StatusReport {
  std::string source;                   // "database" or "cluster"
  std::optional<std::string> database;  // the file, when from a database
  std::vector<ExperimentStatus> experiments;  // by id
  std::vector<WorkerStatusRow> workers;       // by name
  std::vector<CoordinatorStatusRow> coordinators;  // cluster only, by host and pid
};

// Every experiment in the file, or just `experiment`; read-only use of the
// store. Errors: an unknown experiment id (kNotFound naming it); a store
// read that fails (its Status).
Result<StatusReport> status_from_store(const Store& store, std::optional<std::int64_t> experiment = std::nullopt);

nlohmann::json status_json(const StatusReport& report);

// The parts of status_json(), for documents that show some of the model
// in the same form (the dashboard's grouped view): one element of an
// experiment's "grounds", of its "pools", the "workers" array, and a
// vision list as "vision" has it (null when unknown).
nlohmann::json ground_status_json(const GroundStatusRow& ground);
nlohmann::json pool_status_json(const PoolStatus& pool);
// A coordinator's "rejected": [{"message", "kind", "count"}].
nlohmann::json rejections_json(const std::vector<proto::RejectionCount>& counts);
nlohmann::json workers_status_json(const std::vector<WorkerStatusRow>& workers);
nlohmann::json vision_status_json(const std::optional<VisionList>& vision);

// What `morphogrid digest` says on standard error about the experiments it
// hashes (`experiment`, or every one in the file): one line per experiment
// evaluated in stand-in mode, 'experiment 2 "smoke": ' followed by
// kStandInNote; none when all were evaluated with physics. Errors: an
// unknown experiment id (kNotFound); a store read that fails.
Result<std::vector<std::string>> digest_notes(const Store& store, std::optional<std::int64_t> experiment);

// True when every experiment of the report has ended (finished, failed or
// cancelled); false for a report without experiments.
bool all_ended(const StatusReport& report);

// Seconds between two ISO-8601 UTC timestamps as the store writes them
// ("2026-12-13T11:19:24.806Z"); nullopt when either does not parse.
std::optional<double> seconds_between(const std::string& from, const std::string& to);

}  // namespace mg::coordinator
