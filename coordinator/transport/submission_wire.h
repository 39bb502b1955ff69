// The submission topics' samples (proto/idl/submission.idl) as the plain
// requests and replies of coordinator/experiment/submissions.h: what
// DdsSubmissionServer makes of a received request and request_submit /
// request_cancel of a received reply. A sample from any writer converts
// without a crash; a null string reads as empty (what the SubmissionDesk
// then refuses or answers is its business).
#pragma once

#include "coordinator/experiment/submissions.h"
#include "proto/idl/submission.h"

namespace mg::coordinator::submission_wire {

SubmitRequest from_wire(const mg_idl_Submission& s);
CancelRequest from_wire(const mg_idl_CancelRequest& s);
SubmitReply from_wire(const mg_idl_SubmissionReply& s);
CancelReply from_wire(const mg_idl_CancelReply& s);

}  // namespace mg::coordinator::submission_wire
