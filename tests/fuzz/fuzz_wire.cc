// libFuzzer target: every incoming DDS message type, from the sample a DDS
// reader would hand over (built from the input by wire_bytes.h) through
// its from_wire() conversion to the receiver that handles it without DDS
// (wire_fixture.h). An input is a series of messages, each a selector
// byte (Message, modulo its count) followed by the sample's bytes, at most
// kMaxMessages of them, all to the same receivers, so sequences (a status,
// then results; a submission, then a cancel) are reached too.
//
//   worker status, batch result -> from_wire -> Runtime::turn (the
//     scheduler: credits, the pending table, result checks); a sample that
//     does not convert becomes a TransportRefusal, as in the DDS transport
//   batch -> from_wire (or batch_header with the problem) -> WorkerService
//   worker status, ground status, promotion, coordinator status ->
//     from_wire -> the StatusBoard of `morphogrid status` / `watch`
//     (DdsStatusReader's), then its report as text and as JSON, the way
//     the command prints it
//   submission, cancel -> submission_wire::from_wire -> SubmissionDesk
//   submission reply, cancel reply -> submission_wire::from_wire (what
//     `morphogrid submit` / `cancel` print)
//
// Properties beyond "no crash, no sanitizer report": a message from_wire
// accepts converts back (the sender's View) into a sample that from_wire
// accepts and that is the same, bit for bit; the worker answers every
// batch exactly once, echoing its ids, with a result that from_wire
// accepts; the round's callback runs at most once, with one finite result
// per creature; a repeated request id gets the same reply.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "coordinator/status/status.h"
#include "coordinator/status/status_text.h"
#include "coordinator/transport/status_board.h"
#include "coordinator/transport/submission_wire.h"
#include "proto/idl/wire.h"
#include "tests/fuzz/fuzz_check.h"
#include "tests/fuzz/wire_bytes.h"
#include "tests/fuzz/wire_fixture.h"

namespace {

using namespace mg;
using namespace mg::fuzz;

constexpr int kMaxMessages = 8;
// The board's clock (nanoseconds since the epoch): fixed, so that an input
// runs the same every time.
constexpr std::int64_t kNowNs = 1'700'000'000'000'000'000;

template <typename Sample>
std::vector<std::uint8_t> bytes_of(const Sample& sample) {
  Sample copy = sample;
  SampleWriter w;
  visit(w, copy);
  return std::move(w.out);
}

// from_wire(View(m)) is accepted and gives the sample back unchanged.
template <typename View, typename Message>
void check_round_trip(const Message& m, const char* what) {
  const View view(m);
  auto back = proto::wire::from_wire(*view.sample());
  MG_FUZZ_CHECK(back.ok(), std::string(what) + ": the View of an accepted message is refused: " +
                               back.status().to_string());
  const View again(*back);
  MG_FUZZ_CHECK(bytes_of(*view.sample()) == bytes_of(*again.sample()),
                std::string(what) + ": from_wire(View(m)) differs from m");
}

class Receivers {
 public:
  explicit Receivers(SampleReader& in) : in_(in) {}

  void handle(Message m) {
    switch (m) {
      case Message::kWorkerStatus: return worker_status();
      case Message::kBatch: return batch();
      case Message::kBatchResult: return batch_result();
      case Message::kGroundStatus: return ground_status();
      case Message::kPromotion: return promotion();
      case Message::kCoordinatorStatus: return coordinator_status();
      case Message::kSubmission: return submission();
      case Message::kCancel: return cancel();
      case Message::kSubmissionReply: return submission_reply();
      case Message::kCancelReply: return cancel_reply();
      case Message::kCount: break;
    }
  }

 private:
  template <typename Sample>
  Sample read() {
    Sample s{};
    visit(in_, s);
    return s;
  }

  CoordinatorFixture& coordinator() {
    if (!coordinator_) coordinator_ = std::make_unique<CoordinatorFixture>();
    return *coordinator_;
  }
  coordinator::SubmissionDesk& desk() {
    if (!desk_) desk_ = std::make_unique<coordinator::SubmissionDesk>(DeskFixture::shared().runner());
    return *desk_;
  }

  // The runtime's view of one event, then the checks on the round.
  void to_coordinator(coordinator::TransportEvent e) {
    CoordinatorFixture& c = coordinator();
    c.transport.push(std::move(e));
    c.turn();
    MG_FUZZ_CHECK(c.outcomes <= 1, "the round's callback ran more than once");
    const coordinator::SchedulerCounters& n = c.runtime.scheduler().counters();
    MG_FUZZ_CHECK(n.rounds_completed + n.rounds_failed <= n.rounds_submitted, "more rounds ended than began");
    MG_FUZZ_CHECK(n.batches_completed <= n.batches_created, "more batches completed than were made");
    if (c.outcome && c.outcome->results.ok()) {
      const std::vector<proto::EvalResult>& results = *c.outcome->results;
      MG_FUZZ_CHECK(results.size() == 6, "a completed round has " + std::to_string(results.size()) + " results");
      for (const proto::EvalResult& r : results) MG_FUZZ_CHECK(std::isfinite(r.fitness), "a non-finite fitness");
    }
  }

  // What `morphogrid status` shows after a status sample: the report as
  // text and as JSON (--json), both of every string a sender chose.
  void show_board() {
    const coordinator::StatusReport report = board_.report(kNowNs);
    (void)coordinator::status_text(report);
    (void)coordinator::status_json(report).dump(2);
  }

  void worker_status() {
    const mg_idl_WorkerStatus sample = read<mg_idl_WorkerStatus>();
    auto status = proto::wire::from_wire(sample);
    if (!status.ok()) {
      board_.rejected();
      return to_coordinator(
          coordinator::wire_refusal(proto::Incoming::kWorkerStatus, proto::kRuntimeProtocol, status.status()));
    }
    check_round_trip<proto::wire::WorkerStatusView>(*status, "worker status");
    board_.worker(*status, 1, kNowNs, kNowNs);
    show_board();
    to_coordinator(std::move(status).value());
  }

  void batch_result() {
    const mg_idl_BatchResult sample = read<mg_idl_BatchResult>();
    auto result = proto::wire::from_wire(sample);
    if (!result.ok()) {
      return to_coordinator(coordinator::wire_refusal(proto::Incoming::kBatchResult, sample.protocol, result.status()));
    }
    check_round_trip<proto::wire::BatchResultView>(*result, "batch result");
    to_coordinator(std::move(result).value());
  }

  void batch() {
    const mg_idl_Batch sample = read<mg_idl_Batch>();
    auto decoded = proto::wire::from_wire(sample);
    worker::IncomingBatch in;
    if (decoded.ok()) {
      check_round_trip<proto::wire::BatchView>(*decoded, "batch");
      in.batch = std::move(decoded).value();
    } else {
      in.batch = proto::wire::batch_header(sample);
      in.problem = decoded.status();
    }
    const proto::BatchAssignment header = in.batch;
    FuzzWorkerTransport transport;
    worker::WorkerService service(transport, nullptr, fixture_worker_settings());
    transport.pending.push_back(std::move(in));
    const Status run = service.run(transport.stop_fd());
    MG_FUZZ_CHECK(run.is_ok(), "WorkerService::run failed: " + run.to_string());
    MG_FUZZ_CHECK(transport.results.size() == 1,
                  "the worker answered a batch " + std::to_string(transport.results.size()) + " times");
    const proto::BatchResult& r = transport.results.front();
    MG_FUZZ_CHECK(r.session == header.session && r.batch_id == header.batch_id && r.attempt == header.attempt,
                  "the worker's answer does not echo the batch's ids");
    const proto::wire::BatchResultView view(r);
    auto back = proto::wire::from_wire(*view.sample());
    MG_FUZZ_CHECK(back.ok(), "the worker's answer is refused by from_wire: " + back.status().to_string());
  }

  void ground_status() {
    auto status = proto::wire::from_wire(read<mg_idl_GroundStatus>());
    if (!status.ok()) return board_.rejected();
    check_round_trip<proto::wire::GroundStatusView>(*status, "ground status");
    board_.ground(std::move(status).value());
    show_board();
  }

  void promotion() {
    auto event = proto::wire::from_wire(read<mg_idl_PromotionEvent>());
    if (!event.ok()) return board_.rejected();
    check_round_trip<proto::wire::PromotionEventView>(*event, "promotion");
    board_.promotion(std::move(event).value());
    show_board();
  }

  void coordinator_status() {
    auto status = proto::wire::from_wire(read<mg_idl_CoordinatorStatus>());
    if (!status.ok()) return board_.rejected();
    auto back = proto::wire::from_wire(*proto::wire::CoordinatorStatusView(*status).sample());
    MG_FUZZ_CHECK(back.ok() && *back == *status, "coordinator status: from_wire(to_wire(s)) differs from s");
    board_.coordinator(std::move(status).value());
    show_board();
  }

  void submission() {
    const coordinator::SubmitRequest request = coordinator::submission_wire::from_wire(read<mg_idl_Submission>());
    coordinator::SubmissionDesk& d = desk();
    const coordinator::SubmitReply first = d.submit(request);
    MG_FUZZ_CHECK(first.request_id == request.request_id, "the reply names another request");
    if (first.accepted) {
      ++DeskFixture::shared().accepted;
      MG_FUZZ_CHECK(first.experiment > 0 && !first.grounds.empty(), "an accepted submission without grounds");
    } else {
      MG_FUZZ_CHECK(!first.message.empty(), "a refused submission without a message");
    }
    if (request.request_id.empty()) return;
    const coordinator::SubmitReply again = d.submit(request);
    MG_FUZZ_CHECK(again.accepted == first.accepted && again.experiment == first.experiment &&
                      again.message == first.message && again.grounds == first.grounds,
                  "a repeated submission got another reply");
  }

  void cancel() {
    const coordinator::CancelRequest request = coordinator::submission_wire::from_wire(read<mg_idl_CancelRequest>());
    coordinator::SubmissionDesk& d = desk();
    const coordinator::CancelReply first = d.cancel(request);
    MG_FUZZ_CHECK(!first.message.empty(), "a cancel reply without a message");
    if (request.request_id.empty()) return;
    const coordinator::CancelReply again = d.cancel(request);
    MG_FUZZ_CHECK(again.accepted == first.accepted && again.message == first.message,
                  "a repeated cancel got another reply");
  }

  void submission_reply() { (void)coordinator::submission_wire::from_wire(read<mg_idl_SubmissionReply>()); }
  void cancel_reply() { (void)coordinator::submission_wire::from_wire(read<mg_idl_CancelReply>()); }

  SampleReader& in_;
  coordinator::StatusBoard board_;
  std::unique_ptr<CoordinatorFixture> coordinator_;
  std::unique_ptr<coordinator::SubmissionDesk> desk_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  DeskFixture::renew_if_full();
  SampleReader in(std::span<const std::uint8_t>(data, size));
  Receivers receivers(in);
  for (int i = 0; i < kMaxMessages && in.left() > 0; ++i) {
    std::uint8_t selector = 0;
    in.field(selector);
    receivers.handle(static_cast<Message>(selector % static_cast<std::uint8_t>(Message::kCount)));
  }
  return 0;
}
