// Topology cross-references (names, pools, tiers, cycles) and the expansion
// of grounds into seeded instances.
#include <algorithm>
#include <map>
#include <string>

#include "coordinator/evolution/vision_infusion.h"
#include "coordinator/topology/toml_reader.h"
#include "coordinator/topology/topology.h"
#include "coordinator/topology/topology_internal.h"
#include "proto/assert.h"
#include "proto/rng.h"

namespace mg::coordinator {
namespace {

using toml_reader::error_at;
using topology_internal::Positions;

std::string ground_path(int i) { return "grounds[" + std::to_string(i) + "]"; }

// Depth-first search over ground -> (promotion pool) -> grounds drawing on
// it; returns the first cycle found as a list of ground indices.
class CycleFinder {
 public:
  explicit CycleFinder(const Topology& t) : t_(t), colour_(t.grounds.size(), 0) {}

  std::vector<int> find() {
    for (std::size_t g = 0; g < t_.grounds.size(); ++g) {
      if (colour_[g] == 0 && visit(static_cast<int>(g))) return cycle_;
    }
    return {};
  }

 private:
  bool visit(int g) {
    colour_[static_cast<std::size_t>(g)] = 1;
    stack_.push_back(g);
    const std::string& pool = t_.grounds[static_cast<std::size_t>(g)].promotion.pool;
    if (!pool.empty()) {
      for (const GroundDef& next : t_.grounds) {
        if (next.source_pool != pool) continue;
        const int c = colour_[static_cast<std::size_t>(next.index)];
        if (c == 1) {
          auto it = std::find(stack_.begin(), stack_.end(), next.index);
          cycle_.assign(it, stack_.end());
          return true;
        }
        if (c == 0 && visit(next.index)) return true;
      }
    }
    stack_.pop_back();
    colour_[static_cast<std::size_t>(g)] = 2;
    return false;
  }

  const Topology& t_;
  std::vector<int> colour_;  // 0 unvisited, 1 on the stack, 2 done
  std::vector<int> stack_;
  std::vector<int> cycle_;
};

std::string declared_pools(const Topology& t) {
  std::string list;
  for (const PoolDef& p : t.pools) list += (list.empty() ? "" : ", ") + p.name;
  return list.empty() ? "none declared" : "declared: " + list;
}

}  // namespace

namespace topology_internal {

Status check_references(const Topology& t, const Positions& pos) {
  const std::string& file = t.file;
  std::map<std::string, int> pools;
  for (std::size_t i = 0; i < t.pools.size(); ++i) {
    if (!pools.emplace(t.pools[i].name, static_cast<int>(i)).second) {
      return error_at(file, pos.pool_names[i], "pools[" + std::to_string(i) + "].name",
                      "pool \"" + t.pools[i].name + "\" is declared twice");
    }
  }
  std::map<std::string, int> names;
  std::vector<int> fillers(t.pools.size(), 0);
  long long instances = 0;
  for (const GroundDef& g : t.grounds) {
    const auto& gp = pos.grounds[static_cast<std::size_t>(g.index)];
    const std::string path = ground_path(g.index);
    if (!names.emplace(g.name, g.index).second) {
      return error_at(file, gp.name, path + ".name", "ground \"" + g.name + "\" is declared twice");
    }
    if (g.tier == 1 && !g.source_pool.empty()) {
      return error_at(file, gp.source, path + ".source.pool",
                      "a tier-1 ground starts from random genotypes; use tier = 2 to draw from pool \"" +
                          g.source_pool + "\"");
    }
    if (g.tier == 2 && g.source_pool.empty()) {
      return error_at(file, gp.source, path + ".source",
                      "a tier-2 ground needs a source pool: source = { pool = \"name\" }");
    }
    if (!g.source_pool.empty() && pools.count(g.source_pool) == 0) {
      return error_at(file, gp.source, path + ".source.pool",
                      "no pool named \"" + g.source_pool + "\" (" + declared_pools(t) + ")");
    }
    if (!g.promotion.pool.empty()) {
      auto it = pools.find(g.promotion.pool);
      if (it == pools.end()) {
        return error_at(file, gp.promotion_pool, path + ".promotion.pool",
                        "no pool named \"" + g.promotion.pool + "\" (" + declared_pools(t) + ")");
      }
      ++fillers[static_cast<std::size_t>(it->second)];
    }
    instances += g.replicas;
    if (instances > kMaxGroundInstances) {
      return error_at(file, gp.table, path + ".replicas",
                      "the topology has more than " + std::to_string(kMaxGroundInstances) + " ground instances");
    }
    GroundSpec spec = g.spec;
    spec.experiment_seed = instance_seed(t.seed, g.index, 0);
    spec.ground = static_cast<std::uint64_t>(g.index);
    const Status s = validate_spec(spec);
    if (!s.is_ok()) return error_at(file, gp.table, path, s.message());
  }
  for (std::size_t i = 0; i < t.pools.size(); ++i) {
    if (fillers[i] == 0) {
      return error_at(file, pos.pool_names[i], "pools[" + std::to_string(i) + "].name",
                      "no ground promotes into pool \"" + t.pools[i].name + "\"");
    }
  }
  const std::vector<int> cycle = CycleFinder(t).find();
  if (!cycle.empty()) {
    std::string text;
    for (int g : cycle) {
      const GroundDef& d = t.grounds[static_cast<std::size_t>(g)];
      text += d.name + " -> pool " + d.promotion.pool + " -> ";
    }
    text += t.grounds[static_cast<std::size_t>(cycle.front())].name;
    const int first = cycle.front();
    return error_at(file, pos.grounds[static_cast<std::size_t>(first)].source, ground_path(first) + ".source.pool",
                    "cycle: " + text);
  }
  return Status::ok();
}

}  // namespace topology_internal

std::uint64_t instance_seed(std::uint64_t experiment_seed, int ground, int replica) {
  return Rng::derive(experiment_seed, "replica",
                     {static_cast<std::uint64_t>(ground), static_cast<std::uint64_t>(replica)});
}

std::uint64_t seed_choice_key(std::uint64_t seed) { return Rng::derive(seed, "seed-choice"); }

std::uint64_t seed_draw_seed(const Topology& topology, const GroundInstance& instance) {
  const GroundDef& def = topology.grounds[static_cast<std::size_t>(instance.ground)];
  if (!def.paired) return instance.seed;
  for (std::size_t p = 0; p < topology.pools.size(); ++p) {
    if (topology.pools[p].name == def.source_pool) {
      return Rng::derive(topology.seed, "paired-seed", {p, static_cast<std::uint64_t>(instance.replica)});
    }
  }
  MG_ASSERT(false, "seed_draw_seed: the ground has no source pool of this topology");
  return 0;
}

std::vector<GroundInstance> expand_instances(const Topology& topology) {
  std::vector<GroundInstance> out;
  for (const GroundDef& g : topology.grounds) {
    for (int r = 0; r < g.replicas; ++r) {
      GroundInstance inst;
      inst.ground = g.index;
      inst.replica = r;
      inst.seed = instance_seed(topology.seed, g.index, r);
      inst.label = g.replicas == 1 ? g.name : g.name + "#" + std::to_string(r);
      out.push_back(std::move(inst));
    }
  }
  return out;
}

GroundSpec instance_spec(const Topology& topology, const GroundInstance& instance) {
  MG_ASSERT(instance.ground >= 0 && static_cast<std::size_t>(instance.ground) < topology.grounds.size(),
            "instance of another topology");
  const GroundDef& def = topology.grounds[static_cast<std::size_t>(instance.ground)];
  GroundSpec spec = def.spec;
  // Tier-2 clones fit the topology's budget before infusion and its
  // allowance after (docs/topology.md, "budget").
  if (def.tier == 2) spec.budget = with_vision_allowance(spec.budget, spec.vision.size());
  spec.experiment_seed = instance.seed;
  spec.ground = static_cast<std::uint64_t>(instance.ground);
  return spec;
}

}  // namespace mg::coordinator
