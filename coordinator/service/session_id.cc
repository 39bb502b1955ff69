#include "coordinator/service/session_id.h"

#include <random>

namespace mg::coordinator {

std::uint64_t random_session_id() {
  std::random_device source;
  return (static_cast<std::uint64_t>(source()) << 32) ^ source();
}

}  // namespace mg::coordinator
