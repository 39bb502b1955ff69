// `morphogrid submit` and `morphogrid cancel` over Cyclone DDS
// (proto/idl/submission.idl): requests on "mg_submission" / "mg_cancel",
// replies with the same request id on "mg_submission_reply" /
// "mg_cancel_reply"; RELIABLE, KEEP_LAST(1) per request id, VOLATILE.
// What the coordinator does with a request is SubmissionDesk's business
// (coordinator/experiment/submissions.h).
//
// A requester waits until a coordinator's request reader and reply writer
// have both matched its own writer and reader (so neither the request nor
// the reply is written into the void), writes the request, and waits for
// the reply with its request id. Configuration (interfaces, peers) comes
// from CYCLONEDDS_URI, as for the rest of the runtime.
//
// Thread rules: one thread uses a server; DDS listeners only make
// notify_fd() readable.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "coordinator/experiment/submissions.h"
#include "proto/status.h"

namespace mg::coordinator {

inline constexpr const char* kSubmissionTopic = "mg_submission";
inline constexpr const char* kSubmissionReplyTopic = "mg_submission_reply";
inline constexpr const char* kCancelTopic = "mg_cancel";
inline constexpr const char* kCancelReplyTopic = "mg_cancel_reply";

// The coordinator's side.
class DdsSubmissionServer {
 public:
  // domain: as DdsCoordinatorTransport (0xFFFFFFFF: the configuration's).
  // Errors: a DDS entity could not be made (dds_strretcode in the message).
  static Result<std::unique_ptr<DdsSubmissionServer>> create(std::uint32_t domain, const std::string& security);
  ~DdsSubmissionServer();
  DdsSubmissionServer(const DdsSubmissionServer&) = delete;
  DdsSubmissionServer& operator=(const DdsSubmissionServer&) = delete;

  // Readable when requests may be waiting; take() resets it.
  int notify_fd() const;
  // Appends the requests that arrived since the last call.
  Status take(std::vector<SubmitRequest>& submits, std::vector<CancelRequest>& cancels);
  Status reply(const SubmitReply& reply);
  Status reply(const CancelReply& reply);

 private:
  struct Impl;
  explicit DdsSubmissionServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The requester's side. Errors: no coordinator matched, or no reply came,
// within timeout_s (kNotFound, saying which); a DDS call failed (kInternal).
// `security`: empty, or an identity directory (a submitter's).
Result<SubmitReply> request_submit(const SubmitRequest& request, std::uint32_t domain, const std::string& security,
                                   double timeout_s);
Result<CancelReply> request_cancel(const CancelRequest& request, std::uint32_t domain, const std::string& security,
                                   double timeout_s);

}  // namespace mg::coordinator
