// A random 64-bit number naming one process's session: the scheduler's
// session (batch ids of a coordinator run), a local run's DDS domain and
// discovery tag (local_workers.h), a request id of `submit`/`cancel`.
// Drawn from std::random_device, never from the clock; it decides nothing
// about the evolution (the database digest does not depend on it).
//
// Thread rules: any thread.
#pragma once

#include <cstdint>

namespace mg::coordinator {

std::uint64_t random_session_id();

}  // namespace mg::coordinator
