// `morphogrid submit TOPOLOGY [--domain ID] [--timeout S]` hands a topology
// to a running coordinator (`morphogrid coordinator --serve`) over DDS and
// prints the new experiment's id; `morphogrid cancel ID [--domain ID]
// [--timeout S]` stops one (coordinator/transport/dds_submission.h).
//
// submit validates the file here first (a bad topology never leaves this
// process); the coordinator validates it again before storing anything.
// Exit: 0 accepted; 1 no coordinator answered in time, or DDS failed;
// 2 a bad topology, an unknown or already ended experiment.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/security_option.h"
#include "coordinator/service/session_id.h"
#include "coordinator/topology/topology.h"
#include "coordinator/transport/dds_submission.h"

namespace mg::cli {
namespace {

struct RequestOptions {
  std::string topology;
  std::int64_t experiment = 0;
  std::int64_t domain = -1;
  double timeout_s = 10.0;
  std::string security;  // --security; after check_common(): the absolute directory or ""
};

std::string submitter() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  const char* user = std::getenv("USER");
  return std::string(user != nullptr ? user : "unknown") + "@" + (host[0] != '\0' ? host : "localhost");
}

// Unique per request: who, which process, and a random part.
std::string request_id() {
  return submitter() + ":" + std::to_string(getpid()) + ":" + std::to_string(coordinator::random_session_id());
}

Status check_common(RequestOptions& o) {
  auto security = security_dir(o.security);
  MG_RETURN_IF_ERROR(security);
  o.security = *security;
  if (o.domain < -1 || o.domain > 230) {
    return Status::invalid_argument("--domain: must be in [0, 230], got " + std::to_string(o.domain));
  }
  if (!(o.timeout_s > 0.0 && o.timeout_s <= 3600.0)) {
    return Status::invalid_argument("--timeout: must be in (0, 3600] seconds");
  }
  return Status::ok();
}

std::uint32_t domain_of(const RequestOptions& o) {
  return o.domain < 0 ? 0xFFFFFFFFu : static_cast<std::uint32_t>(o.domain);
}

int run_submit(RequestOptions o) {
  if (const Status s = check_common(o); !s.is_ok()) {
    print_error("submit", s.message());
    return kExitBadInput;
  }
  auto text = read_text_file(o.topology);
  if (!text.ok()) {
    print_error("submit", text.status().message());
    return kExitBadInput;
  }
  if (auto parsed = coordinator::parse_topology(*text, o.topology); !parsed.ok()) {
    std::cerr << parsed.status().message() << "\n";
    return kExitBadInput;
  }
  const coordinator::SubmitRequest request{request_id(), submitter(), o.topology, *text};
  auto reply = coordinator::request_submit(request, domain_of(o), o.security, o.timeout_s);
  if (!reply.ok()) {
    print_error("submit", reply.status().message());
    return kExitFailure;
  }
  if (!reply->accepted) {
    std::cerr << reply->message << "\n";
    return kExitBadInput;
  }
  std::cout << reply->experiment << "\n";
  return kExitOk;
}

int run_cancel(RequestOptions o) {
  if (const Status s = check_common(o); !s.is_ok()) {
    print_error("cancel", s.message());
    return kExitBadInput;
  }
  const coordinator::CancelRequest request{request_id(), submitter(), static_cast<std::uint64_t>(o.experiment)};
  auto reply = coordinator::request_cancel(request, domain_of(o), o.security, o.timeout_s);
  if (!reply.ok()) {
    print_error("cancel", reply.status().message());
    return kExitFailure;
  }
  if (!reply->accepted) {
    print_error("cancel", reply->message);
    return kExitBadInput;
  }
  std::cout << reply->message << "\n";
  return kExitOk;
}

void add_common(CLI::App* sub, RequestOptions& o) {
  sub->add_option("--domain", o.domain, "DDS domain id (default: the configuration's)");
  sub->add_option("--timeout", o.timeout_s, "Seconds to wait for a coordinator and its reply")->capture_default_str();
  add_security_option(sub, o.security);
}

}  // namespace

void add_submit_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<RequestOptions>();
  CLI::App* sub = app.add_subcommand("submit", "Hand a topology to a running coordinator; prints the experiment id");
  sub->add_option("topology", opts->topology, "Topology file (TOML, docs/topology.md)")->required();
  add_common(sub, *opts);
  commands.push_back({sub, [opts]() { return run_submit(*opts); }});
}

void add_cancel_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<RequestOptions>();
  CLI::App* sub = app.add_subcommand("cancel", "Stop an experiment of a running coordinator");
  sub->add_option("experiment", opts->experiment, "Experiment id")->required()->check(CLI::PositiveNumber);
  add_common(sub, *opts);
  commands.push_back({sub, [opts]() { return run_cancel(*opts); }});
}

}  // namespace mg::cli
