// The work a coordinator process starts with, shared by `morphogrid run`
// and `morphogrid coordinator`: its topology files, each submitted as a
// new experiment or, when the database already holds an experiment with
// the same name and topology text, attached again (resumed when it is
// still running, reported when it has ended), so that running the same
// command after a crash or a stop continues where the last commit left
// off.
//
// Thread rules: the thread that owns the Runner and the Store.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "coordinator/experiment/runner.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "proto/status.h"

namespace mg::coordinator {

// Reads and validates every file, in order. Errors: the first file that
// cannot be read or is not a valid topology, its message
// "file:line:column: key.path: message" (load_topology_file); nothing is
// opened or written.
Result<std::vector<Topology>> load_topologies(const std::vector<std::string>& paths);

// How an experiment came to be attached.
enum class Attached : std::uint8_t {
  kSubmitted,  // a new experiment of one of the topologies
  kResumed,    // stored and still running
  kEnded,      // stored and already finished or failed (attached, nothing to do)
};

struct AttachedExperiment {
  std::int64_t id = 0;
  std::string name;
  Attached how = Attached::kSubmitted;
  bool from_topology = true;  // false: a running experiment of the database no topology named
};

enum class AttachScope : std::uint8_t {
  kTopologies,             // only the given topologies (`run`)
  kTopologiesAndRunning,   // and then every other stored experiment still running (`coordinator`)
};

// Attaches the topologies (and, by `scope`, the other running experiments)
// to `runner`; `on_attached` (may be empty) hears of each right after it
// is attached. Returns the experiment ids in that order. Errors: the
// store's and the runner's (submit, attach); those attached before stay
// attached.
Result<std::vector<std::int64_t>> attach_experiments(
    Store& store, Runner& runner, const std::vector<Topology>& topologies, AttachScope scope,
    const std::function<void(const AttachedExperiment&)>& on_attached);

}  // namespace mg::coordinator
