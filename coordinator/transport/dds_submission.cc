#include "coordinator/transport/dds_submission.h"

#include <chrono>
#include <optional>
#include <string>
#include <thread>

#include "proto/idl/dds_handle.h"
#include "proto/idl/dds_security.h"
#include "coordinator/transport/submission_wire.h"
#include "proto/idl/submission.h"

namespace mg::coordinator {

namespace dds = proto::dds;

namespace {

std::string text(const char* s) { return s != nullptr ? std::string(s) : std::string(); }
using submission_wire::from_wire;
char* chars(const std::string& s) { return const_cast<char*>(s.c_str()); }

void set_request_qos(const dds::Qos& qos) {
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
}

// A participant with one request topic and one reply topic.
struct Endpoints {
  dds::Entity participant;
  dds_entity_t request_topic = 0;
  dds_entity_t reply_topic = 0;

  Status open(std::uint32_t domain, const std::string& security, const dds_topic_descriptor_t* request,
              const char* request_name, const dds_topic_descriptor_t* reply, const char* reply_name) {
    auto p = dds::create_participant(domain, security);
    if (!p.ok()) return p.status();
    participant = std::move(p).value();
    request_topic = dds_create_topic(participant.get(), request, request_name, nullptr, nullptr);
    MG_RETURN_IF_ERROR(dds::check(request_topic, std::string("dds_create_topic ") + request_name));
    reply_topic = dds_create_topic(participant.get(), reply, reply_name, nullptr, nullptr);
    return dds::check(reply_topic, std::string("dds_create_topic ") + reply_name);
  }
};

// Writes `request` once both directions have matched, then waits for the
// reply with its id.
template <typename RequestWire, typename ReplyWire, typename Reply>
Result<Reply> request_reply(std::uint32_t domain, const std::string& security, const dds_topic_descriptor_t* request_desc,
                            const char* request_name, const dds_topic_descriptor_t* reply_desc,
                            const char* reply_name, const RequestWire& sample, const std::string& request_id,
                            double timeout_s) {
  Endpoints e;
  MG_RETURN_IF_ERROR(e.open(domain, security, request_desc, request_name, reply_desc, reply_name));
  dds::Qos qos;
  set_request_qos(qos);
  const dds_entity_t reader = dds_create_reader(e.participant.get(), e.reply_topic, qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(reader, std::string("dds_create_reader ") + reply_name));
  const dds_entity_t writer = dds_create_writer(e.participant.get(), e.request_topic, qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(writer, std::string("dds_create_writer ") + request_name));

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  auto wait = [] { std::this_thread::sleep_for(std::chrono::milliseconds(10)); };
  for (;;) {
    dds_publication_matched_status_t pub;
    dds_subscription_matched_status_t sub;
    MG_RETURN_IF_ERROR(dds::check(dds_get_publication_matched_status(writer, &pub), "dds_get_publication_matched_status"));
    MG_RETURN_IF_ERROR(dds::check(dds_get_subscription_matched_status(reader, &sub), "dds_get_subscription_matched_status"));
    if (pub.current_count > 0 && sub.current_count > 0) break;
    if (std::chrono::steady_clock::now() > deadline) {
      return Status::not_found("no coordinator on this DDS domain answered within " + std::to_string(timeout_s) +
                               " s (is `morphogrid coordinator --serve` running?)");
    }
    wait();
  }
  MG_RETURN_IF_ERROR(dds::check(dds_write(writer, &sample), std::string("dds_write ") + request_name));
  for (;;) {
    std::optional<Reply> got;
    MG_RETURN_IF_ERROR(dds::take_all<ReplyWire>(reader, "dds_take reply", [&](const ReplyWire& r, const dds_sample_info_t& info) {
      if (info.valid_data && text(r.request_id) == request_id) got = from_wire(r);
    }));
    if (got) return std::move(*got);
    if (std::chrono::steady_clock::now() > deadline) {
      return Status::not_found("the coordinator did not reply within " + std::to_string(timeout_s) + " s");
    }
    wait();
  }
}

}  // namespace

struct DdsSubmissionServer::Impl {
  dds::EventFd notify;
  Endpoints submit;                 // its participant also holds the cancel topics
  dds_entity_t cancel_topic = 0;
  dds_entity_t cancel_reply_topic = 0;
  dds_entity_t submit_reader = 0;
  dds_entity_t submit_writer = 0;
  dds_entity_t cancel_reader = 0;
  dds_entity_t cancel_writer = 0;

  Status start(std::uint32_t domain, const std::string& security) {
    if (!notify.ok()) return Status::internal("eventfd: cannot create");
    MG_RETURN_IF_ERROR(submit.open(domain, security, &mg_idl_Submission_desc, kSubmissionTopic, &mg_idl_SubmissionReply_desc,
                                   kSubmissionReplyTopic));
    cancel_topic = dds_create_topic(submit.participant.get(), &mg_idl_CancelRequest_desc, kCancelTopic, nullptr,
                                    nullptr);
    MG_RETURN_IF_ERROR(dds::check(cancel_topic, std::string("dds_create_topic ") + kCancelTopic));
    cancel_reply_topic = dds_create_topic(submit.participant.get(), &mg_idl_CancelReply_desc, kCancelReplyTopic,
                                          nullptr, nullptr);
    MG_RETURN_IF_ERROR(dds::check(cancel_reply_topic, std::string("dds_create_topic ") + kCancelReplyTopic));
    dds::Qos qos;
    set_request_qos(qos);
    dds::Listener listener(&notify);
    dds_lset_data_available(listener.get(), dds::EventFd::on_data_available);
    const dds_entity_t pp = submit.participant.get();
    submit_reader = dds_create_reader(pp, submit.request_topic, qos.get(), listener.get());
    MG_RETURN_IF_ERROR(dds::check(submit_reader, std::string("dds_create_reader ") + kSubmissionTopic));
    cancel_reader = dds_create_reader(pp, cancel_topic, qos.get(), listener.get());
    MG_RETURN_IF_ERROR(dds::check(cancel_reader, std::string("dds_create_reader ") + kCancelTopic));
    submit_writer = dds_create_writer(pp, submit.reply_topic, qos.get(), nullptr);
    MG_RETURN_IF_ERROR(dds::check(submit_writer, std::string("dds_create_writer ") + kSubmissionReplyTopic));
    cancel_writer = dds_create_writer(pp, cancel_reply_topic, qos.get(), nullptr);
    return dds::check(cancel_writer, std::string("dds_create_writer ") + kCancelReplyTopic);
  }
};

DdsSubmissionServer::DdsSubmissionServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsSubmissionServer::~DdsSubmissionServer() = default;

Result<std::unique_ptr<DdsSubmissionServer>> DdsSubmissionServer::create(std::uint32_t domain,
                                                                         const std::string& security) {
  auto impl = std::make_unique<Impl>();
  MG_RETURN_IF_ERROR(impl->start(domain, security));
  return std::unique_ptr<DdsSubmissionServer>(new DdsSubmissionServer(std::move(impl)));
}

int DdsSubmissionServer::notify_fd() const { return impl_->notify.fd(); }

Status DdsSubmissionServer::take(std::vector<SubmitRequest>& submits, std::vector<CancelRequest>& cancels) {
  impl_->notify.drain();
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_Submission>(impl_->submit_reader, "dds_take mg_submission",
                                                 [&](const mg_idl_Submission& s, const dds_sample_info_t& info) {
                                                   if (info.valid_data) submits.push_back(from_wire(s));
                                                 }));
  return dds::take_all<mg_idl_CancelRequest>(impl_->cancel_reader, "dds_take mg_cancel",
                                        [&](const mg_idl_CancelRequest& s, const dds_sample_info_t& info) {
                                          if (info.valid_data) cancels.push_back(from_wire(s));
                                        });
}

Status DdsSubmissionServer::reply(const SubmitReply& reply) {
  std::vector<char*> grounds;
  for (const std::string& g : reply.grounds) grounds.push_back(chars(g));
  mg_idl_SubmissionReply sample{};
  sample.request_id = chars(reply.request_id);
  sample.accepted = reply.accepted;
  sample.message = chars(reply.message);
  sample.experiment = reply.experiment;
  sample.grounds._length = static_cast<std::uint32_t>(grounds.size());
  sample.grounds._maximum = sample.grounds._length;
  sample.grounds._buffer = grounds.data();
  sample.grounds._release = false;
  return dds::check(dds_write(impl_->submit_writer, &sample), std::string("dds_write ") + kSubmissionReplyTopic);
}

Status DdsSubmissionServer::reply(const CancelReply& reply) {
  mg_idl_CancelReply sample{};
  sample.request_id = chars(reply.request_id);
  sample.accepted = reply.accepted;
  sample.message = chars(reply.message);
  return dds::check(dds_write(impl_->cancel_writer, &sample), std::string("dds_write ") + kCancelReplyTopic);
}

Result<SubmitReply> request_submit(const SubmitRequest& request, std::uint32_t domain, const std::string& security,
                                   double timeout_s) {
  mg_idl_Submission sample{};
  sample.request_id = chars(request.request_id);
  sample.submitter = chars(request.submitter);
  sample.topology_name = chars(request.topology_name);
  sample.topology = chars(request.topology);
  return request_reply<mg_idl_Submission, mg_idl_SubmissionReply, SubmitReply>(
      domain, security, &mg_idl_Submission_desc, kSubmissionTopic, &mg_idl_SubmissionReply_desc, kSubmissionReplyTopic,
      sample, request.request_id, timeout_s);
}

Result<CancelReply> request_cancel(const CancelRequest& request, std::uint32_t domain, const std::string& security,
                                   double timeout_s) {
  mg_idl_CancelRequest sample{};
  sample.request_id = chars(request.request_id);
  sample.submitter = chars(request.submitter);
  sample.experiment = request.experiment;
  return request_reply<mg_idl_CancelRequest, mg_idl_CancelReply, CancelReply>(
      domain, security, &mg_idl_CancelRequest_desc, kCancelTopic, &mg_idl_CancelReply_desc, kCancelReplyTopic, sample,
      request.request_id, timeout_s);
}

}  // namespace mg::coordinator
