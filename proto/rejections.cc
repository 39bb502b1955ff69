#include "proto/rejections.h"

namespace mg::proto {

std::string_view incoming_name(Incoming message) {
  switch (message) {
    case Incoming::kWorkerStatus: return "worker_status";
    case Incoming::kBatchResult: return "batch_result";
    case Incoming::kSubmission: return "submission";
    case Incoming::kCancel: return "cancel";
    case Incoming::kBatch: return "batch";
  }
  return "unknown";
}

std::string_view refusal_name(Refusal kind) {
  switch (kind) {
    case Refusal::kMalformed: return "malformed";
    case Refusal::kOversized: return "oversized";
    case Refusal::kProtocol: return "protocol";
    case Refusal::kForeignSession: return "foreign_session";
    case Refusal::kUnknownBatch: return "unknown_batch";
    case Refusal::kUnknownAttempt: return "unknown_attempt";
    case Refusal::kWrongWorker: return "wrong_worker";
    case Refusal::kImpostor: return "impostor";
    case Refusal::kDuplicate: return "duplicate";
    case Refusal::kLate: return "late";
    case Refusal::kModeMismatch: return "mode_mismatch";
    case Refusal::kNoRequestId: return "no_request_id";
    case Refusal::kInvalidTopology: return "invalid_topology";
    case Refusal::kUnknownExperiment: return "unknown_experiment";
  }
  return "unknown";
}

void RejectionLedger::refuse(Incoming message, Refusal kind, const std::string& detail) {
  const std::uint64_t n = ++counts_[{message, kind}];
  if (n != 1 || !log_) return;
  const std::string what = std::string(incoming_name(message)) + " (" + std::string(refusal_name(kind)) + ")";
  log_("rejected " + what + ": " + detail + "; further rejections of this kind are counted, not logged");
}

std::uint64_t RejectionLedger::count(Incoming message, Refusal kind) const {
  auto it = counts_.find({message, kind});
  return it != counts_.end() ? it->second : 0;
}

std::uint64_t RejectionLedger::total() const {
  std::uint64_t n = 0;
  for (const auto& [key, count] : counts_) n += count;
  return n;
}

std::vector<RejectionCount> RejectionLedger::counts() const {
  std::vector<RejectionCount> out;
  out.reserve(counts_.size());
  for (const auto& [key, count] : counts_) {
    out.push_back({std::string(incoming_name(key.first)), std::string(refusal_name(key.second)), count});
  }
  return out;
}

}  // namespace mg::proto
