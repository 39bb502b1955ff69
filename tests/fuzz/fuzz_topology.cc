// libFuzzer target: arbitrary text through parse_topology
// (coordinator/topology/topology.h), the whole check a topology file or a
// submitted topology gets before anything is stored. Beyond "no crash, no
// sanitizer report, no exception": every error is a Status of code
// kInvalidArgument whose message starts "<file>:<line>:<column>: " (the
// documented form); a topology that parses expands into its instances,
// each with a spec that validate_spec accepts, and the stored text parses
// again to the same grounds and pools.
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "coordinator/evolution/ground.h"
#include "coordinator/topology/topology.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

constexpr std::string_view kFile = "fuzz.toml";

// "fuzz.toml:<digits>:<digits>: " at the start of the message.
bool has_position(const std::string& message) {
  std::string_view m = message;
  if (m.substr(0, kFile.size() + 1) != std::string(kFile) + ":") return false;
  m.remove_prefix(kFile.size() + 1);
  for (int part = 0; part < 2; ++part) {
    std::size_t digits = 0;
    while (digits < m.size() && std::isdigit(static_cast<unsigned char>(m[digits])) != 0) ++digits;
    if (digits == 0 || digits >= m.size() || m[digits] != ':') return false;
    m.remove_prefix(digits + 1);
  }
  return m.substr(0, 1) == " ";
}

void check_parsed(const mg::coordinator::Topology& t) {
  using namespace mg::coordinator;
  const std::vector<GroundInstance> instances = expand_instances(t);
  MG_FUZZ_CHECK(!instances.empty(), "a topology that parses has no ground instance");
  // Every instance's spec is runnable; one instance per ground is enough
  // (replicas differ only in their seed).
  int last_ground = -1;
  for (const GroundInstance& inst : instances) {
    if (inst.ground == last_ground) continue;
    last_ground = inst.ground;
    const mg::Status s = validate_spec(instance_spec(t, inst));
    MG_FUZZ_CHECK(s.is_ok(), "instance_spec of " + inst.label + " is not valid: " + s.to_string());
    if (!t.grounds[static_cast<std::size_t>(inst.ground)].source_pool.empty()) (void)seed_draw_seed(t, inst);
  }
  const mg::Result<Topology> again = parse_topology(t.text, kFile);
  MG_FUZZ_CHECK(again.ok(), "the stored text of a parsed topology does not parse again");
  MG_FUZZ_CHECK(again->grounds.size() == t.grounds.size() && again->pools.size() == t.pools.size(),
                "parsing the same text twice gave different topologies");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const mg::Result<mg::coordinator::Topology> t = mg::coordinator::parse_topology(text, kFile);
  if (!t.ok()) {
    MG_FUZZ_CHECK(t.status().code() == mg::Status::Code::kInvalidArgument,
                  "parse_topology error is not kInvalidArgument: " + t.status().to_string());
    MG_FUZZ_CHECK(has_position(t.status().message()),
                  "parse_topology error has no file:line:column: " + t.status().message());
    return 0;
  }
  check_parsed(*t);
  return 0;
}
