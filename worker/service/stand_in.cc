#include "worker/service/stand_in.h"

#include "proto/digest.h"

namespace mg::worker {

proto::EvalResult stand_in_result(std::span<const std::uint8_t> genome, std::uint64_t env_seed) {
  Digest d;
  d.str("stand-in").bytes(genome).u64(env_seed);
  const Digest128 h = d.finish();
  proto::EvalResult r;
  r.valid = true;
  r.failure = proto::Failure::kNone;
  r.fitness = static_cast<double>(h.high >> 11) * 0x1.0p-53;
  r.detail = "stand-in";
  r.state_digest = h;
  return r;
}

}  // namespace mg::worker
