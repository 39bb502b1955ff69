#include "coordinator/transport/submission_wire.h"

#include <string>

namespace mg::coordinator::submission_wire {
namespace {

std::string text(const char* s) { return s != nullptr ? std::string(s) : std::string(); }

}  // namespace

SubmitRequest from_wire(const mg_idl_Submission& s) {
  return {text(s.request_id), text(s.submitter), text(s.topology_name), text(s.topology)};
}

CancelRequest from_wire(const mg_idl_CancelRequest& s) { return {text(s.request_id), text(s.submitter), s.experiment}; }

SubmitReply from_wire(const mg_idl_SubmissionReply& s) {
  SubmitReply r;
  r.request_id = text(s.request_id);
  r.accepted = s.accepted;
  r.message = text(s.message);
  r.experiment = s.experiment;
  if (s.grounds._buffer == nullptr) return r;
  r.grounds.reserve(s.grounds._length);
  for (std::uint32_t i = 0; i < s.grounds._length; ++i) r.grounds.push_back(text(s.grounds._buffer[i]));
  return r;
}

CancelReply from_wire(const mg_idl_CancelReply& s) {
  CancelReply r;
  r.request_id = text(s.request_id);
  r.accepted = s.accepted;
  r.message = text(s.message);
  return r;
}

}  // namespace mg::coordinator::submission_wire
