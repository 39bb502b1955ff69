#include "coordinator/service/stop_signals.h"

#include <poll.h>
#include <sys/signalfd.h>
#include <unistd.h>

namespace mg::coordinator {

StopSignals::StopSignals() {
  sigemptyset(&mask_);
  sigaddset(&mask_, SIGINT);
  sigaddset(&mask_, SIGTERM);
  if (sigprocmask(SIG_BLOCK, &mask_, &old_) == 0) fd_ = signalfd(-1, &mask_, SFD_NONBLOCK | SFD_CLOEXEC);
}

StopSignals::~StopSignals() {
  // A signal still pending (the runtime only polls the descriptor) would
  // take its default action, termination, the moment the mask is restored.
  stop_requested();
  if (fd_ >= 0) ::close(fd_);
  sigprocmask(SIG_SETMASK, &old_, nullptr);
}

bool StopSignals::stop_requested() {
  signalfd_siginfo info{};
  while (fd_ >= 0 && ::read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
    signal_ = static_cast<int>(info.ssi_signo);
  }
  return signal_ != 0;
}

bool StopSignals::wait(int timeout_ms) {
  if (signal_ == 0 && fd_ >= 0) {
    pollfd p{fd_, POLLIN, 0};
    ::poll(&p, 1, timeout_ms);
  }
  return stop_requested();
}

const char* StopSignals::name() const { return signal_ == SIGTERM ? "SIGTERM" : "SIGINT"; }

}  // namespace mg::coordinator
