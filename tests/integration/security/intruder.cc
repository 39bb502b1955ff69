// mg_test_intruder DOMAIN SECONDS [TOPOLOGY]: a participant without an
// identity that tries everything a stranger on the domain could do, for
// SECONDS: it announces itself as a worker, publishes results for batch
// ids 1-64 of every attempt, submits TOPOLOGY (when given), cancels
// experiment 1 and writes a batch into every worker's partition
// ("mg.worker.*" matches them all). It writes whether or not anything
// matched, every 50 ms, and ends with one line of how many readers each
// writer matched: "matched status=N result=N submission=N cancel=N batch=N".
//
// It runs only with CYCLONEDDS_URI set (the tests give it the loopback
// configuration), never with Cyclone's default one.
//
// The security tests run it against a secured coordinator (everything
// must be refused) and against an unsecured one (it must take effect, so
// the secured case is known to test something).
//
// mg_test_intruder --impersonate IDENTITY DOMAIN SECONDS: a participant
// WITH an identity that may read worker statuses and publish results (a
// coordinator's) waits for a worker's status and the coordinator's
// session, then for SECONDS publishes results in that worker's name for
// batch ids 1-64 of that session, every 20 ms, and ends with "impersonated
// <worker id>: N results written".
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <dds/dds.h>

#include "proto/idl/batch.h"
#include "proto/idl/coordinator.h"
#include "proto/idl/dds_handle.h"
#include "proto/idl/dds_security.h"
#include "proto/idl/messages.h"
#include "proto/idl/submission.h"
#include "proto/idl/wire.h"
#include "proto/idl/worker.h"

namespace {

namespace dds = mg::proto::dds;

constexpr const char* kWorkerId = "intruder.nowhere.1.00000000000000ff";

dds_entity_t writer(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* name, const char* partition) {
  const dds_entity_t topic = dds_create_topic(pp, desc, name, nullptr, nullptr);
  dds_entity_t parent = pp;
  if (partition != nullptr) {
    dds::Qos pub_qos;
    dds_qset_partition1(pub_qos.get(), partition);
    parent = dds_create_publisher(pp, pub_qos.get(), nullptr);
  }
  dds::Qos qos;
  if (std::string(name) == mg::proto::kWorkerStatusTopic) {
    dds::set_status_qos(qos);
  } else {
    dds::set_event_qos(qos);
  }
  return topic < 0 || parent < 0 ? -1 : dds_create_writer(parent, topic, qos.get(), nullptr);
}

std::uint32_t matched(dds_entity_t w) {
  dds_publication_matched_status_t s{};
  return dds_get_publication_matched_status(w, &s) == DDS_RETCODE_OK ? s.total_count : 0;
}

mg::proto::BatchAssignment forged_batch() {
  mg::proto::BatchAssignment b;
  b.worker_id = "mg.worker.*";
  b.session = 1;
  b.batch_id = 1;
  b.attempt = 1;
  b.tournaments.push_back({0, 7, {{0, std::vector<std::uint8_t>(16, 0)}}});
  return b;
}

// Waits up to 60 s for `reader` to hold a sample, calling keep(sample)
// for each one that carries data (while it is still on loan).
template <typename Sample, typename Keep>
bool wait_for_sample(dds_entity_t reader, Keep&& keep) {
  for (int i = 0; i < 600; ++i) {
    bool got = false;
    (void)dds::take_all<Sample>(reader, "take", [&](const Sample& s, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      keep(s);
      got = true;
    });
    if (got) return true;
    const timespec pause{0, 100'000'000};
    nanosleep(&pause, nullptr);
  }
  return false;
}

int impersonate(const std::string& identity, dds_domainid_t domain, double seconds) {
  auto pp = dds::create_participant(domain, identity);
  if (!pp.ok()) {
    std::fprintf(stderr, "%s\n", pp.status().message().c_str());
    return 1;
  }
  const dds_entity_t p = pp->get();
  dds::Qos status_qos;
  dds::set_status_qos(status_qos);
  const dds_entity_t ws_topic = dds_create_topic(p, &mg_idl_WorkerStatus_desc, mg::proto::kWorkerStatusTopic, nullptr, nullptr);
  const dds_entity_t cs_topic =
      dds_create_topic(p, &mg_idl_CoordinatorStatus_desc, mg::proto::kCoordinatorStatusTopic, nullptr, nullptr);
  const dds_entity_t ws_reader = dds_create_reader(p, ws_topic, status_qos.get(), nullptr);
  const dds_entity_t cs_reader = dds_create_reader(p, cs_topic, status_qos.get(), nullptr);
  const dds_entity_t result = writer(p, &mg_idl_BatchResult_desc, mg::proto::kBatchResultTopic, nullptr);
  if (ws_reader < 0 || cs_reader < 0 || result < 0) {
    std::fprintf(stderr, "cannot create the readers and the writer\n");
    return 1;
  }
  // A sample's strings go with its loan: copied while it is lent.
  std::string victim;
  std::uint64_t session = 0;
  if (!wait_for_sample<mg_idl_WorkerStatus>(ws_reader, [&](const mg_idl_WorkerStatus& w) {
        victim = w.worker_id != nullptr ? w.worker_id : "";
      })) {
    std::fprintf(stderr, "no worker status heard\n");
    return 1;
  }
  if (!wait_for_sample<mg_idl_CoordinatorStatus>(cs_reader, [&](const mg_idl_CoordinatorStatus& c) {
        session = c.session;
      })) {
    std::fprintf(stderr, "no coordinator status heard\n");
    return 1;
  }
  std::uint64_t written = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (std::uint64_t n = 0; std::chrono::steady_clock::now() < end; ++n) {
    mg::proto::BatchResult r;
    r.worker_id = victim;
    r.session = session;
    r.batch_id = 1 + n % 64;
    r.attempt = 1;
    r.ok = true;
    const mg::proto::wire::BatchResultView view(r);
    if (dds_write(result, view.sample()) == DDS_RETCODE_OK) ++written;
    const timespec pause{0, 20'000'000};
    nanosleep(&pause, nullptr);
  }
  std::printf("impersonated %s: %llu results written\n", victim.c_str(), static_cast<unsigned long long>(written));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Never Cyclone's default configuration, which multicasts on the machine's network.
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri == nullptr || *uri == '\0') {
    std::fprintf(stderr, "mg_test_intruder: CYCLONEDDS_URI is not set; refusing Cyclone's default (multicast) configuration\n");
    return 2;
  }
  if (argc == 5 && std::string(argv[1]) == "--impersonate") {
    return impersonate(argv[2], static_cast<dds_domainid_t>(std::strtoul(argv[3], nullptr, 10)),
                       std::strtod(argv[4], nullptr));
  }
  if (argc < 3) {
    std::fprintf(stderr, "usage: mg_test_intruder DOMAIN SECONDS [TOPOLOGY]\n");
    return 2;
  }
  const auto domain = static_cast<dds_domainid_t>(std::strtoul(argv[1], nullptr, 10));
  const double seconds = std::strtod(argv[2], nullptr);
  std::string topology;
  if (argc > 3) {
    std::ifstream in(argv[3]);
    std::stringstream text;
    text << in.rdbuf();
    topology = text.str();
  }
  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(pp));
    return 1;
  }
  const dds_entity_t status = writer(pp, &mg_idl_WorkerStatus_desc, mg::proto::kWorkerStatusTopic, nullptr);
  const dds_entity_t result = writer(pp, &mg_idl_BatchResult_desc, mg::proto::kBatchResultTopic, nullptr);
  const dds_entity_t submit = writer(pp, &mg_idl_Submission_desc, "mg_submission", nullptr);
  const dds_entity_t cancel = writer(pp, &mg_idl_CancelRequest_desc, "mg_cancel", nullptr);
  const dds_entity_t batch = writer(pp, &mg_idl_Batch_desc, mg::proto::kBatchTopic, "mg.worker.*");
  if (status < 0 || result < 0 || submit < 0 || cancel < 0 || batch < 0) {
    std::fprintf(stderr, "cannot create the writers\n");
    return 1;
  }
  mg::proto::WorkerStatus ws;
  ws.worker_id = kWorkerId;
  ws.name = "intruder";
  ws.host = "nowhere";
  ws.pid = 1;
  ws.version = "0";
  ws.processes = 64;
  ws.capacity = 64;
  ws.free_capacity = 64;
  const mg::proto::wire::WorkerStatusView status_view(ws);
  const mg::proto::BatchAssignment forged = forged_batch();
  const mg::proto::wire::BatchView batch_view(forged);

  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (std::uint64_t n = 0; std::chrono::steady_clock::now() < end; ++n) {
    (void)dds_write(status, status_view.sample());
    mg::proto::BatchResult r;
    r.worker_id = kWorkerId;
    r.batch_id = 1 + n % 64;
    r.attempt = 1 + static_cast<std::uint32_t>(n / 64 % 3);
    r.ok = true;
    const mg::proto::wire::BatchResultView result_view(r);
    (void)dds_write(result, result_view.sample());
    const std::string id = "intruder:" + std::to_string(n);
    if (!topology.empty()) {
      mg_idl_Submission s{};
      s.request_id = const_cast<char*>(id.c_str());
      s.submitter = const_cast<char*>("intruder@nowhere");
      s.topology_name = const_cast<char*>("stolen.toml");
      s.topology = const_cast<char*>(topology.c_str());
      (void)dds_write(submit, &s);
    }
    mg_idl_CancelRequest c{};
    c.request_id = const_cast<char*>(id.c_str());
    c.submitter = const_cast<char*>("intruder@nowhere");
    c.experiment = 1;
    (void)dds_write(cancel, &c);
    (void)dds_write(batch, batch_view.sample());
    const timespec pause{0, 50'000'000};
    nanosleep(&pause, nullptr);
  }
  std::printf("matched status=%u result=%u submission=%u cancel=%u batch=%u\n", matched(status), matched(result),
              matched(submit), matched(cancel), matched(batch));
  (void)dds_delete(pp);
  return 0;
}
