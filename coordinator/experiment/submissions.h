// What a running coordinator does with `morphogrid submit` and `morphogrid
// cancel` requests, independent of how they arrive (the DDS transport is
// coordinator/transport/dds_submission.h): a submitted topology is parsed
// and validated completely under the submitter's file name, stored as a
// new experiment and attached to the runner, which interleaves it with the
// experiments already running; nothing is stored when it is rejected, and
// the reply carries the file:line:column error. A cancel stops one
// experiment (Runner::cancel).
//
// A request id seen before gets the reply it got then (a submitter that
// retries never starts an experiment twice); the latest kRememberedReplies
// replies are kept.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/experiment/runner.h"
#include "proto/rejections.h"

namespace mg::coordinator {

struct SubmitRequest {
  std::string request_id;     // chosen by the submitter, unique per request
  std::string submitter;      // "<user>@<host>", for the log
  std::string topology_name;  // file name, used in error messages
  std::string topology;       // the TOML text
};

struct SubmitReply {
  std::string request_id;
  bool accepted = false;
  std::string message;               // when rejected: why (the topology error, or the store's)
  std::uint64_t experiment = 0;      // when accepted
  std::vector<std::string> grounds;  // when accepted: the ground instance labels
  // When the request itself was refused (proto/rejections.h): why, by kind.
  // Not sent; a store failure is not a refusal.
  std::optional<proto::Refusal> refusal;
};

struct CancelRequest {
  std::string request_id;
  std::string submitter;
  std::uint64_t experiment = 0;
};

struct CancelReply {
  std::string request_id;
  bool accepted = false;
  std::string message;  // when rejected: why (unknown id ...); when accepted: the experiment's status before
  // When the request itself was refused: no request id, or an experiment
  // this coordinator does not have. Not sent.
  std::optional<proto::Refusal> refusal;
};

inline constexpr std::size_t kMaxTopologyBytes = 1 << 20;
inline constexpr std::size_t kRememberedReplies = 1000;

class SubmissionDesk {
 public:
  // REQUIRES: `runner` outlives the desk.
  explicit SubmissionDesk(Runner& runner) : runner_(runner) {}

  SubmitReply submit(const SubmitRequest& request);
  CancelReply cancel(const CancelRequest& request);

 private:
  Runner& runner_;
  std::deque<SubmitReply> submitted_;
  std::deque<CancelReply> cancelled_;
};

}  // namespace mg::coordinator
