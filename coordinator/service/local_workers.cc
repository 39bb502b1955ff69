#include "coordinator/service/local_workers.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "coordinator/service/supervisor.h"
#include "proto/assert.h"

extern char** environ;

namespace mg::coordinator {
namespace {

// deploy/dds/loopback.xml without its comments; the file documents the
// choices (tests/integration/run checks that the two agree).
constexpr const char* kLoopbackHead = R"(<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
)";
constexpr const char* kLoopbackTail = R"(      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2s</LeaseDuration>
      <SPDPInterval>0.5s</SPDPInterval>
    </Discovery>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
)";

}  // namespace

std::string loopback_dds_config(std::string_view discovery_tag) {
  MG_ASSERT(discovery_tag.find_first_of("<>&") == std::string_view::npos, "a discovery tag is plain text");
  if (discovery_tag.empty()) return std::string(kLoopbackHead) + kLoopbackTail;
  return std::string(kLoopbackHead) + "      <Tag>" + std::string(discovery_tag) + "</Tag>\n" + kLoopbackTail;
}

LocalSession make_local_session(std::uint64_t session) {
  LocalSession s;
  s.session = session;
  s.domain = kRunFirstDomain + static_cast<std::uint32_t>(session % kRunDomainCount);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(session));
  s.tag = std::string("mg-run-") + hex;
  s.config = loopback_dds_config(s.tag);
  return s;
}

LocalWorkers::LocalWorkers(const LocalSession& session, LocalWorkerOptions options)
    : options_(std::move(options)), domain_(session.domain), parent_(getpid()) {
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    if (std::strncmp(*e, "CYCLONEDDS_URI=", 15) != 0) env_.emplace_back(*e);
  }
  env_.push_back("CYCLONEDDS_URI=" + session.config);
}

Result<std::unique_ptr<LocalWorkers>> LocalWorkers::start(const LocalSession& session, LocalWorkerOptions options) {
  MG_ASSERT(options.count >= 1, "at least one local worker");
  std::unique_ptr<LocalWorkers> w(new LocalWorkers(session, std::move(options)));
  w->workers_.resize(static_cast<std::size_t>(w->options_.count));
  for (std::size_t i = 0; i < w->workers_.size(); ++i) {
    w->workers_[i].name = "local-" + std::to_string(i + 1);
    MG_RETURN_IF_ERROR(w->spawn(w->workers_[i]));  // the destructor stops those started
  }
  return w;
}

LocalWorkers::~LocalWorkers() { stop(); }

Status LocalWorkers::spawn(Worker& w) {
  // Everything the child needs is built before fork: between fork and exec
  // only async-signal-safe calls.
  const std::string domain = std::to_string(domain_);
  std::vector<std::string> args = {"morphogrid", "worker",           "--procs", "1",      "--name",
                                   w.name,       "--domain",         domain,    "--quiet", "--drain-timeout",
                                   "0"};
  if (!options_.security.empty()) {
    args.emplace_back("--security");
    args.push_back(options_.security);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (std::string& e : env_) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t group = group_;
  const pid_t parent = parent_;
  const char* exe = options_.exe.c_str();

  const pid_t pid = fork();
  if (pid < 0) return Status::internal(std::string("fork (local worker): ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, group);  // 0: a new group led by this first worker
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);  // the worker sets up its own signal handling
    execve(exe, argv.data(), envp.data());
    _exit(127);
  }
  setpgid(pid, group == 0 ? pid : group);  // also here, so there is no window
  if (group_ == 0) group_ = pid;
  w.pid = pid;
  return Status::ok();
}

Status LocalWorkers::ended(Worker& w, int wait_status) {
  w.pid = -1;
  const bool restart = w.restarts < options_.max_restarts;
  if (restart) ++w.restarts;
  if (options_.on_death) options_.on_death(w.name, wait_status, w.restarts, restart);
  if (!restart) {
    return Status::internal("local worker " + w.name + " ended (" + death_text(wait_status) + ") after " +
                            std::to_string(w.restarts) + " restarts");
  }
  ++restarts_;
  const double doubled = options_.first_backoff_s * static_cast<double>(1 << std::min(w.restarts - 1, 20));
  w.pending = true;
  w.restart_at = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                        std::chrono::duration<double>(std::min(options_.max_backoff_s, doubled)));
  return Status::ok();
}

Status LocalWorkers::check() {
  const auto now = std::chrono::steady_clock::now();
  for (Worker& w : workers_) {
    if (w.pid > 0) {
      int status = 0;
      if (waitpid(w.pid, &status, WNOHANG) == w.pid) MG_RETURN_IF_ERROR(ended(w, status));
    }
    if (!w.pending || now < w.restart_at) continue;
    w.pending = false;
    // The group may be gone with its leader; a worker then leads a new one.
    if (group_ > 0 && kill(-group_, 0) != 0) group_ = 0;
    MG_RETURN_IF_ERROR(spawn(w));
  }
  return Status::ok();
}

std::vector<pid_t> LocalWorkers::pids() const {
  std::vector<pid_t> out;
  for (const Worker& w : workers_) {
    if (w.pid > 0) out.push_back(w.pid);
  }
  return out;
}

void LocalWorkers::stop() {
  for (Worker& w : workers_) w.pending = false;
  for (const Worker& w : workers_) {
    if (w.pid > 0) kill(w.pid, SIGTERM);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.grace_s);
  for (;;) {
    bool running = false;
    for (Worker& w : workers_) {
      if (w.pid <= 0) continue;
      int status = 0;
      if (waitpid(w.pid, &status, WNOHANG) == w.pid) {
        w.pid = -1;
      } else {
        running = true;
      }
    }
    if (!running || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (Worker& w : workers_) {
    if (w.pid <= 0) continue;
    kill(w.pid, SIGKILL);
    int status = 0;
    waitpid(w.pid, &status, 0);
    w.pid = -1;
  }
  // Evaluator processes of the workers are in the group too; they also
  // die with their worker (PR_SET_PDEATHSIG), this only makes it prompt.
  if (group_ > 0) kill(-group_, SIGKILL);
  group_ = 0;
}

}  // namespace mg::coordinator
