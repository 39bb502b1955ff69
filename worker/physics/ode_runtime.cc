#include "worker/physics/ode_runtime.h"

#include <cstdarg>
#include <cstdio>
#include <mutex>

#include <ode/ode.h>

namespace mg::worker::physics_detail {
namespace {

// The capture receiving this thread's ODE messages (nullptr: dropped).
// Thread-local by necessity: ODE's message handler is a process-wide C
// callback without a user pointer.
thread_local OdeMessageLog* t_capture = nullptr;

std::string format_ode_message(int errnum, const char* msg, va_list ap) {
  char buf[512];
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
  const int n = std::vsnprintf(buf, sizeof buf, msg != nullptr ? msg : "(no message)", ap);
#pragma GCC diagnostic pop
  std::string text = n < 0 ? std::string("(unformattable message)") : std::string(buf);
  return "ODE " + std::to_string(errnum) + ": " + text;
}

[[noreturn]] void throw_handler(int errnum, const char* msg, va_list ap) {
  throw OdeError(format_ode_message(errnum, msg, ap));
}

void record_handler(int errnum, const char* msg, va_list ap) {
  OdeMessageLog* log = t_capture;
  if (log == nullptr) return;
  ++log->count;
  if (log->first.size() < OdeMessageLog::kMaxKept) {
    log->first.push_back(format_ode_message(errnum, msg, ap));
  }
}

void initialise_process() {
  dInitODE2(0);
  dSetErrorHandler(&throw_handler);
  dSetDebugHandler(&throw_handler);
  dSetMessageHandler(&record_handler);
}

}  // namespace

bool ensure_ode_ready() {
  static std::once_flag once;
  std::call_once(once, &initialise_process);
  // ODE's per-thread data (collision caches), allocated once per thread.
  thread_local const bool thread_ready = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  return thread_ready;
}

MessageCapture::MessageCapture(OdeMessageLog& log) : previous_(t_capture) { t_capture = &log; }

MessageCapture::~MessageCapture() { t_capture = previous_; }

}  // namespace mg::worker::physics_detail
