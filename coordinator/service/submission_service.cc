#include "coordinator/service/submission_service.h"

#include <algorithm>

namespace mg::coordinator {

Result<std::unique_ptr<SubmissionService>> SubmissionService::create(std::uint32_t domain,
                                                                     const std::string& security, Runner& runner,
                                                                     Log log) {
  auto server = DdsSubmissionServer::create(domain, security);
  MG_RETURN_IF_ERROR(server);
  return std::unique_ptr<SubmissionService>(new SubmissionService(std::move(server).value(), runner, std::move(log)));
}

SubmissionService::SubmissionService(std::unique_ptr<DdsSubmissionServer> server, Runner& runner, Log log)
    : server_(std::move(server)), desk_(runner), log_(std::move(log)), rejections_(log_) {}

Status SubmissionService::serve(std::vector<std::int64_t>& experiments) {
  std::vector<SubmitRequest> submits;
  std::vector<CancelRequest> cancels;
  MG_RETURN_IF_ERROR(server_->take(submits, cancels));
  for (const SubmitRequest& r : submits) {
    const SubmitReply reply = desk_.submit(r);
    const auto id = static_cast<std::int64_t>(reply.experiment);
    if (reply.accepted && std::find(experiments.begin(), experiments.end(), id) == experiments.end()) {
      experiments.push_back(id);
    }
    if (reply.refusal) {
      rejections_.refuse(proto::Incoming::kSubmission, *reply.refusal,
                         r.submitter + " submitted " + r.topology_name + ": " + reply.message);
    } else if (log_) {
      log_(r.submitter + " submitted " + r.topology_name + ": " +
           (reply.accepted ? "experiment " + std::to_string(reply.experiment) : "rejected: " + reply.message));
    }
    MG_RETURN_IF_ERROR(server_->reply(reply));
  }
  for (const CancelRequest& r : cancels) {
    const CancelReply reply = desk_.cancel(r);
    const std::string line = r.submitter + " cancel " + std::to_string(r.experiment) + ": " + reply.message;
    if (reply.refusal) {
      rejections_.refuse(proto::Incoming::kCancel, *reply.refusal, line);
    } else if (log_) {
      log_(line);
    }
    MG_RETURN_IF_ERROR(server_->reply(reply));
  }
  return Status::ok();
}

}  // namespace mg::coordinator
