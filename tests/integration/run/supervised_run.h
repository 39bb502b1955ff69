// What the tests of a supervised `morphogrid run` (run_supervise_test.cc,
// foreign_client_test.cc) share: a longer smoke topology and the digest
// of its undisturbed run, the process tree from /proc (the test's child
// is the supervisor, its only child the coordinator, whose children are
// the local workers), and small helpers on databases and output.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tests/support/process.h"

namespace mg::testing {

// experiments/smoke.toml with `tournaments` tournaments per Tier-1 ground
// instead of 24 (48: about 3 s of work instead of 1.5), so that a run is
// still going while a test acts on it. Written once per value and test
// process.
const std::string& long_smoke(int tournaments);

// The digest of an undisturbed run of `topology` (in-process evaluation:
// the same digest as with workers), computed once per topology and test
// process.
const std::string& undisturbed_digest(const std::string& topology);

// `morphogrid digest --db DB`, run in `dir`.
std::string digest_of(const std::string& db, const std::string& dir);

// Rows of the rounds table (0 while the database does not exist).
std::int64_t rounds_in(const std::string& db);

// Live (not zombie) processes whose parent is `parent`, from /proc.
std::vector<pid_t> children_of(pid_t parent);

// The coordinator process of a supervised run: the supervisor's only child.
std::optional<pid_t> coordinator_of(const Process& run);

// Threads of process `pid`, and its open sockets (DDS needs some), from /proc.
std::size_t thread_count(pid_t pid);
std::size_t socket_count(pid_t pid);

// How often `needle` occurs in `text`.
std::size_t count_of(const std::string& text, const std::string& needle);

// No core files from the crashes the tests cause (children inherit it).
void no_core_files();

}  // namespace mg::testing
