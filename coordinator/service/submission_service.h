// `morphogrid submit` and `morphogrid cancel` as a coordinator process
// answers them: requests arrive over DDS (coordinator/transport/
// dds_submission.h) and are decided by a SubmissionDesk
// (coordinator/experiment/submissions.h) on the process's Runner, between
// commits.
//
// Thread rules: the thread that drives the Runner.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coordinator/experiment/runner.h"
#include "coordinator/experiment/submissions.h"
#include "coordinator/transport/dds_submission.h"
#include "proto/rejections.h"
#include "proto/status.h"

namespace mg::coordinator {

class SubmissionService {
 public:
  using Log = std::function<void(const std::string& line)>;

  // Serves requests on `domain` for `runner`; `log` (may be empty) gets
  // one line per request answered, except for refused requests
  // (SubmitReply::refusal), which are counted in rejections() and logged
  // once per kind. REQUIRES: `runner` outlives the service.
  // Errors: the DDS entities could not be made.
  // `security`: empty, or the coordinator's identity directory.
  static Result<std::unique_ptr<SubmissionService>> create(std::uint32_t domain, const std::string& security,
                                                           Runner& runner, Log log);

  // Answers every pending request. The experiment of an accepted
  // submission is appended to `experiments` unless already there.
  // Errors: taking requests or sending a reply failed (DDS).
  Status serve(std::vector<std::int64_t>& experiments);

  const proto::RejectionLedger& rejections() const { return rejections_; }

 private:
  SubmissionService(std::unique_ptr<DdsSubmissionServer> server, Runner& runner, Log log);

  std::unique_ptr<DdsSubmissionServer> server_;
  SubmissionDesk desk_;
  Log log_;
  proto::RejectionLedger rejections_;
};

}  // namespace mg::coordinator
