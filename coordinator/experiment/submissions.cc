#include "coordinator/experiment/submissions.h"

#include "coordinator/topology/topology.h"

namespace mg::coordinator {
namespace {

template <typename Reply>
const Reply* find(const std::deque<Reply>& replies, const std::string& id) {
  for (const Reply& r : replies) {
    if (r.request_id == id) return &r;
  }
  return nullptr;
}

template <typename Reply>
void remember(std::deque<Reply>& replies, const Reply& r) {
  replies.push_back(r);
  if (replies.size() > kRememberedReplies) replies.pop_front();
}

}  // namespace

SubmitReply SubmissionDesk::submit(const SubmitRequest& request) {
  if (const SubmitReply* seen = find(submitted_, request.request_id)) return *seen;
  SubmitReply reply;
  reply.request_id = request.request_id;
  const std::string name = request.topology_name.empty() ? "submitted topology" : request.topology_name;
  if (request.request_id.empty()) {
    reply.message = "request_id: empty";
    reply.refusal = proto::Refusal::kNoRequestId;
    return reply;
  }
  if (request.topology.size() > kMaxTopologyBytes) {
    reply.message = name + ": " + std::to_string(request.topology.size()) + " bytes, more than the " +
                    std::to_string(kMaxTopologyBytes) + " a topology may have";
    reply.refusal = proto::Refusal::kOversized;
  } else if (auto topology = parse_topology(request.topology, name); !topology.ok()) {
    reply.message = topology.status().message();
    reply.refusal = proto::Refusal::kInvalidTopology;
  } else if (auto id = runner_.submit(*topology); !id.ok()) {
    reply.message = id.status().message();
  } else {
    reply.accepted = true;
    reply.experiment = static_cast<std::uint64_t>(*id);
    for (const GroundInstance& g : expand_instances(*topology)) reply.grounds.push_back(g.label);
  }
  remember(submitted_, reply);
  return reply;
}

CancelReply SubmissionDesk::cancel(const CancelRequest& request) {
  if (const CancelReply* seen = find(cancelled_, request.request_id)) return *seen;
  CancelReply reply;
  reply.request_id = request.request_id;
  if (request.request_id.empty()) {
    reply.message = "request_id: empty";
    reply.refusal = proto::Refusal::kNoRequestId;
    return reply;
  }
  const Status s = runner_.cancel(static_cast<std::int64_t>(request.experiment));
  reply.accepted = s.is_ok();
  reply.message = s.is_ok() ? "cancelled experiment " + std::to_string(request.experiment) : s.message();
  if (s.code() == Status::Code::kNotFound) reply.refusal = proto::Refusal::kUnknownExperiment;
  remember(cancelled_, reply);
  return reply;
}

}  // namespace mg::coordinator
