// Messages a process refused on arrival, counted by what they were and why
// (docs/reliability.md, "Hostile messages"). A refused message is never
// applied; the ledger keeps the count, and the first refusal of each
// (message, kind) is logged with its details, the rest only counted, so a
// flood of one bad sample costs one log line.
//
// Thread rules: one thread uses a ledger.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mg::proto {

// The message types a process receives.
enum class Incoming : std::uint8_t {
  kWorkerStatus,  // at the coordinator
  kBatchResult,   // at the coordinator
  kSubmission,    // at the coordinator (`morphogrid submit`)
  kCancel,        // at the coordinator (`morphogrid cancel`)
  kBatch,         // at a worker
};
// "worker_status", "batch_result", "submission", "cancel", "batch".
std::string_view incoming_name(Incoming message);

// Why a message was refused.
enum class Refusal : std::uint8_t {
  kMalformed,          // did not decode: a field out of range, bad UTF-8, counts that disagree
  kOversized,          // a sequence or a string longer than its bound
  kProtocol,           // another runtime protocol version
  kForeignSession,     // another coordinator's session
  kUnknownBatch,       // a batch id this coordinator never issued
  kUnknownAttempt,     // an attempt of a batch that was never issued (0, or in the future)
  kWrongWorker,        // from (or for) another worker than the batch's
  kImpostor,           // published by another DDS participant than the worker's
  kDuplicate,          // a result already accepted
  kLate,               // a result of an attempt that was revoked
  kModeMismatch,       // benchmark stand-in against a real run, or the reverse
  kNoRequestId,        // a request without its id
  kInvalidTopology,    // a submitted topology that does not parse or validate
  kUnknownExperiment,  // a cancel of an experiment this coordinator does not have
};
// "malformed", "oversized", "protocol", "foreign_session", "unknown_batch",
// "unknown_attempt", "wrong_worker", "impostor", "duplicate", "late",
// "mode_mismatch", "no_request_id", "invalid_topology",
// "unknown_experiment".
std::string_view refusal_name(Refusal kind);

// One line of a ledger, as status messages carry it (coordinator.idl
// "RejectionCount").
struct RejectionCount {
  std::string message;  // incoming_name()
  std::string kind;     // refusal_name()
  std::uint64_t count = 0;
  bool operator==(const RejectionCount&) const = default;
};

class RejectionLedger {
 public:
  using Log = std::function<void(const std::string&)>;
  // `log` gets the first refusal of each (message, kind); may be empty.
  explicit RejectionLedger(Log log = {}) : log_(std::move(log)) {}

  // Counts one refusal; `detail` names the sample and the field, e.g.
  // "batch 12 attempt 2 from w1: creatures: 3 results for 2 creatures".
  void refuse(Incoming message, Refusal kind, const std::string& detail);

  std::uint64_t count(Incoming message, Refusal kind) const;
  std::uint64_t total() const;
  // Every (message, kind) seen, in enumeration order.
  std::vector<RejectionCount> counts() const;

 private:
  Log log_;
  std::map<std::pair<Incoming, Refusal>, std::uint64_t> counts_;
};

}  // namespace mg::proto
