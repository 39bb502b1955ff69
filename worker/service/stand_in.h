// BENCHMARK MODE ONLY. The stand-in evaluation of `morphogrid worker
// --bench-stand-in`: no phenotype, no physics; a fitness that is a pure
// function of (genome bytes, environment seed), returned at once, so a
// benchmark measures the coordinator and the transport alone. Results are
// marked stand_in on the wire and a coordinator accepts them only in its
// own benchmark mode (coordinator/scheduler/scheduler.h), so stand-in
// fitness never mixes with real fitness.
#pragma once

#include <cstdint>
#include <span>

#include "proto/eval_result.h"

namespace mg::worker {

// valid; fitness in [0, 1) from an XXH3 digest of the bytes and the seed;
// steps 0; detail "stand-in".
proto::EvalResult stand_in_result(std::span<const std::uint8_t> genome, std::uint64_t env_seed);

}  // namespace mg::worker
