// The messages between a worker service and its evaluator processes: one
// creature to evaluate, and its result, as length-prefixed frames on a
// stream socket. Both ends are forks of one executable, so the settings
// structs (trivially copyable) travel as their bytes; genome bytes and the
// result's detail text are length-prefixed.
//
// Frame: u32 payload length (host order), payload. A frame over
// kMaxFrameBytes, a short read or a payload that does not parse is an error
// (Status::kCorruption / kIoError); end of stream before a frame starts is
// Status::kNotFound ("closed").
#pragma once

#include <cstdint>
#include <vector>

#include "proto/eval_result.h"
#include "proto/idl/messages.h"
#include "proto/status.h"

namespace mg::worker {

struct EvalJob {
  proto::EvalSettings settings;
  std::uint64_t env_seed = 0;
  std::vector<std::uint8_t> genome;
};

inline constexpr std::uint32_t kMaxFrameBytes = 1u << 20;

std::vector<std::uint8_t> encode_job(const EvalJob& job);
Result<EvalJob> decode_job(const std::vector<std::uint8_t>& payload);
std::vector<std::uint8_t> encode_eval_result(const proto::EvalResult& result);
Result<proto::EvalResult> decode_eval_result(const std::vector<std::uint8_t>& payload);

// Blocking frame I/O on a stream socket; retries on EINTR; never raises
// SIGPIPE (a peer that is gone is an error).
Status write_frame(int fd, const std::vector<std::uint8_t>& payload);
Result<std::vector<std::uint8_t>> read_frame(int fd);

}  // namespace mg::worker
