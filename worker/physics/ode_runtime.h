// The process's ODE runtime: one-time initialisation and the error
// handlers. Internal to worker/physics (World is the public face).
//
// ODE ends the process after its error and debug handlers return (dError,
// dDebug: failed argument checks and internal assertions). The handlers
// installed here format the message and throw OdeError instead, so a call
// into ODE that fails unwinds back to the World method that made it, which
// turns it into a Status; the process survives. ODE's informational
// messages (dMessage, e.g. "LCP internal error") are recorded into the
// OdeMessageLog of the World currently calling ODE on this thread, never
// printed.
//
// Thread rules: ensure_ode_ready() may be called from any thread; it
// initialises ODE once per process (std::call_once) and allocates ODE's
// per-thread data once per calling thread. A MessageCapture is scoped to one
// thread.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mg::worker::physics_detail {

// Thrown by the installed handlers out of a failing ODE call.
class OdeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What ODE said through dMessage while a World was calling it.
struct OdeMessageLog {
  static constexpr std::size_t kMaxKept = 8;
  std::vector<std::string> first;  // the first kMaxKept messages
  std::int64_t count = 0;          // all messages, kept or not
};

// Initialises ODE for the process and allocates ODE's data for this thread.
// Cheap after the first call on a thread. False if ODE could not allocate
// its per-thread data.
bool ensure_ode_ready();

// While alive, ODE messages on this thread go to `log`. Nests: the
// innermost capture receives.
class MessageCapture {
 public:
  explicit MessageCapture(OdeMessageLog& log);
  ~MessageCapture();
  MessageCapture(const MessageCapture&) = delete;
  MessageCapture& operator=(const MessageCapture&) = delete;

 private:
  OdeMessageLog* previous_;
};

}  // namespace mg::worker::physics_detail
