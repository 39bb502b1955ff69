// Worker names and ids, checked wherever one enters a process.
//
// A worker's name (`morphogrid worker --name`) and its id ("<name>.<host>.
// <pid>.<nonce>", worker/service/service.h make_worker_id) travel in
// WorkerStatus.name, WorkerStatus.worker_id and BatchResult.worker_id
// (proto/idl/messages.h), name the worker's DDS partition and are stored in
// the coordinator's database, where a list of them is one column
// (docs/schema.md, rounds.worker). So neither may hold a character that
// separates list items (',' ';'), a space, a control character (below 0x20,
// or 0x7F) or a DDS partition pattern character ('*' '?' '\'). A name is 1
// to kMaxWorkerNameBytes bytes, an id 1 to kMaxWorkerIdBytes.
//
// Thread rules: pure functions.
#pragma once

#include <cstddef>
#include <string_view>

#include "proto/status.h"

namespace mg::proto {

inline constexpr std::size_t kMaxWorkerNameBytes = 64;
inline constexpr std::size_t kMaxWorkerIdBytes = 256;

// OK, or kInvalidArgument naming `field`, the value (its control characters
// shown as \xNN) and the first offending character with its byte offset:
// "--name: 'a,b': ',' at byte 1 (a worker name may not contain control
// characters, spaces or any of , ; * ? \)".
Status check_worker_name(std::string_view field, std::string_view name);
Status check_worker_id(std::string_view field, std::string_view id);

}  // namespace mg::proto
