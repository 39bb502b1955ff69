#include "worker/service/process_pool.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <span>

#include "worker/eval/evaluate.h"

namespace mg::worker {
namespace {

// The body of an evaluator process; never returns.
[[noreturn]] void serve(int fd, const EvalFunction& fn) {
  for (;;) {
    auto frame = read_frame(fd);
    if (!frame.ok()) _exit(frame.status().code() == Status::Code::kNotFound ? 0 : 3);
    auto job = decode_job(*frame);
    proto::EvalResult r;
    if (job.ok()) {
      r = fn(*job);
    } else {
      r.failure = proto::Failure::kInvalidGenome;
      r.detail = job.status().message();
    }
    if (!write_frame(fd, encode_eval_result(r)).is_ok()) _exit(4);
  }
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + strsignal(WTERMSIG(status));
  return "ended (status " + std::to_string(status) + ")";
}

}  // namespace

proto::EvalResult evaluate_job(const EvalJob& job) {
  return evaluate_encoded(std::span<const std::uint8_t>(job.genome), job.settings.task,
                          job.settings.physics, job.env_seed, job.settings.budget);
}

Result<std::unique_ptr<ProcessPool>> ProcessPool::start(int processes, EvalFunction fn) {
  if (processes < 1) return Status::invalid_argument("processes: must be at least 1, got " + std::to_string(processes));
  std::unique_ptr<ProcessPool> pool(new ProcessPool());
  const pid_t parent = getpid();
  for (int i = 0; i < processes; ++i) {
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
      return Status::internal(std::string("socketpair: ") + std::strerror(errno));
    }
    const pid_t pid = fork();
    if (pid < 0) {
      close(sv[0]);
      close(sv[1]);
      return Status::internal(std::string("fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
      // Child: die with the parent; keep only its own socket.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(0);
      close(sv[0]);
      for (const Proc& p : pool->procs_) close(p.fd);
      serve(sv[1], fn);
    }
    close(sv[1]);
    pool->procs_.push_back({pid, sv[0], false});
  }
  return pool;
}

ProcessPool::~ProcessPool() {
  for (Proc& p : procs_) {
    if (p.fd >= 0) close(p.fd);  // the child sees end of stream and exits
    p.fd = -1;
  }
  for (Proc& p : procs_) {
    if (p.pid <= 0) continue;
    // A child busy with a long evaluation would finish it first: do not wait.
    kill(p.pid, SIGKILL);
    int status = 0;
    while (waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
    }
    p.pid = -1;
  }
}

int ProcessPool::alive() const {
  int n = 0;
  for (const Proc& p : procs_) n += p.fd >= 0 ? 1 : 0;
  return n;
}

std::string ProcessPool::bury(int i) {
  Proc& p = procs_[index(i)];
  if (p.fd >= 0) close(p.fd);
  p.fd = -1;
  p.busy = false;
  std::string how = "gone";
  if (p.pid > 0) {
    kill(p.pid, SIGKILL);  // no-op if it already ended
    int status = 0;
    while (waitpid(p.pid, &status, 0) < 0 && errno == EINTR) {
    }
    how = describe_exit(status);
    p.pid = -1;
  }
  return how;
}

Status ProcessPool::submit(int i, const EvalJob& job) {
  MG_ASSERT(is_alive(i) && !is_busy(i), "ProcessPool::submit: process not idle");
  const Status s = write_frame(procs_[index(i)].fd, encode_job(job));
  if (!s.is_ok()) {
    const pid_t pid = procs_[index(i)].pid;
    const std::string how = bury(i);
    return Status::internal("evaluator process " + std::to_string(pid) + " " + how + " (" + s.message() + ")");
  }
  procs_[index(i)].busy = true;
  return Status::ok();
}

Result<proto::EvalResult> ProcessPool::collect(int i) {
  MG_ASSERT(is_alive(i) && is_busy(i), "ProcessPool::collect: process not busy");
  Proc& p = procs_[index(i)];
  auto frame = read_frame(p.fd);
  Status problem;
  if (frame.ok()) {
    auto r = decode_eval_result(*frame);
    if (r.ok()) {
      p.busy = false;
      return r;
    }
    problem = r.status();
  } else {
    problem = frame.status();
  }
  const pid_t pid = p.pid;
  const std::string how = bury(i);
  return Status::internal("evaluator process " + std::to_string(pid) + " " + how + " while evaluating (" +
                          problem.message() + ")");
}

}  // namespace mg::worker
