// TOML -> Topology: the per-table reads (keys, types, ranges). The
// cross-references are checked in topology_check.cc.
#include <fstream>
#include <limits>
#include <sstream>

#include "coordinator/evolution/vision_list.h"
#include "coordinator/topology/toml_reader.h"
#include "coordinator/topology/topology.h"
#include "coordinator/topology/topology_internal.h"

namespace mg::coordinator {
namespace {

using toml_reader::TableReader;
using topology_internal::GroundPositions;
using topology_internal::Positions;

constexpr double kBig = 1e9;

Status read_experiment(const TableReader& t, Topology& out) {
  MG_RETURN_IF_ERROR(t.only_keys({"name", "seed", "description"}));
  MG_RETURN_IF_ERROR(t.read_name("name", out.name, true));
  std::int64_t seed = 0;
  MG_RETURN_IF_ERROR(t.read_int("seed", std::int64_t{0}, std::numeric_limits<std::int64_t>::max(), seed, true));
  out.seed = static_cast<std::uint64_t>(seed);
  return t.read_string("description", out.description);
}

Status read_pool(const TableReader& t, PoolDef& out) {
  MG_RETURN_IF_ERROR(t.only_keys({"name", "min_members"}));
  MG_RETURN_IF_ERROR(t.read_name("name", out.name, true));
  MG_RETURN_IF_ERROR(t.read_int("min_members", 1, 1000000, out.min_members));
  out.pos = t.pos();
  return Status::ok();
}

Status read_vision(const TableReader& t, VisionList& out) {
  const toml::node* n = t.find("vision");
  if (n == nullptr) return Status::ok();
  const toml::array* a = n->as_array();
  if (a == nullptr) {
    return t.error("vision", "must be an array of \"sva\", \"svd\", \"svaz\", got " +
                                 std::string(toml_reader::type_name(n->type())));
  }
  VisionList list;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& item = *a->get(i);
    const std::string path = t.path_of("vision") + "[" + std::to_string(i) + "]";
    const SourcePos pos = toml_reader::pos_of(item.source());
    const auto* s = item.as_string();
    if (s == nullptr) return toml_reader::error_at(t.file(), pos, path, "must be a string");
    const std::string& name = s->get();
    const std::optional<VisionNeuron> v = vision_neuron_from_name(name);
    if (!v) {
      return toml_reader::error_at(t.file(), pos, path,
                                   "unknown vision neuron \"" + name + "\" (sva, svd or svaz)");
    }
    if (!add_vision_neuron(list, *v).is_ok()) {
      return toml_reader::error_at(t.file(), pos, path, "\"" + name + "\" given twice");
    }
  }
  out = std::move(list);
  return Status::ok();
}

Status read_operators(const TableReader& t, int tier, OperatorSettings& op) {
  if (tier == 2) {
    MG_RETURN_IF_ERROR(t.only_keys({"weight_probability", "weight_sigma"}));
  } else {
    MG_RETURN_IF_ERROR(t.only_keys({"mutation", "crossover", "graft", "mating_mutation_scale",
                                    "mutations_per_genome", "structural_share", "weight_probability",
                                    "weight_sigma", "max_attempts"}));
  }
  MG_RETURN_IF_ERROR(t.read_double("mutation", 0.0, 1.0, op.p_mutation));
  MG_RETURN_IF_ERROR(t.read_double("crossover", 0.0, 1.0, op.p_crossover));
  MG_RETURN_IF_ERROR(t.read_double("graft", 0.0, 1.0, op.p_graft));
  if (!(op.p_mutation + op.p_crossover + op.p_graft > 0.0)) {
    return t.error("", "mutation + crossover + graft must be positive");
  }
  MG_RETURN_IF_ERROR(t.read_double("mating_mutation_scale", 0.0, 10.0, op.mating_mutation_scale));
  MG_RETURN_IF_ERROR(t.read_double("mutations_per_genome", 0.0, 100.0, op.mutation.mutations_per_genome));
  MG_RETURN_IF_ERROR(t.read_double("structural_share", 0.0, 1.0, op.mutation.structural_share));
  MG_RETURN_IF_ERROR(t.read_double("weight_probability", 0.0, 1.0, op.weights.probability));
  MG_RETURN_IF_ERROR(t.read_double("weight_sigma", 0.0, 10.0, op.weights.sigma));
  return t.read_int("max_attempts", 1, 1000, op.max_attempts);
}

// A string key whose value must be one of two names; `parse` maps a name
// to its value. Absent: `out` unchanged (the default).
template <typename T, typename Parse>
Status read_choice(const TableReader& t, std::string_view key, const char* first, const char* second, Parse parse,
                   T& out) {
  if (t.find(key) == nullptr) return Status::ok();
  std::string name;
  MG_RETURN_IF_ERROR(t.read_string(key, name));
  const std::optional<T> v = parse(name);
  if (!v) {
    return t.error(key, std::string("must be \"") + first + "\" or \"" + second + "\", got \"" + name + "\"");
  }
  out = *v;
  return Status::ok();
}

// The vision readings of the light (docs/model.md, "Vision").
Status read_light_readings(const TableReader& t, proto::LightSpec& light) {
  MG_RETURN_IF_ERROR(read_choice(t, "distance", "log", "inverse", proto::parse_distance_reading, light.distance));
  MG_RETURN_IF_ERROR(read_choice(t, "alpha_range", "half", "full", proto::parse_alpha_range, light.alpha_range));
  return t.read_bool("beta_signed", light.beta_signed);
}

Status read_light(const TableReader& t, proto::LightSpec& light) {
  MG_RETURN_IF_ERROR(t.only_keys({"start_distance", "height", "sensing_radius", "angles_beyond_radius",
                                  "relocation_period", "trials", "distance", "alpha_range", "beta_signed"}));
  MG_RETURN_IF_ERROR(t.read_double("start_distance", 0.0, 1e4, light.start_distance_m, true));
  MG_RETURN_IF_ERROR(t.read_double("height", 0.0, 1e3, light.height_m));
  MG_RETURN_IF_ERROR(t.read_double("sensing_radius", 1.0, 1e5, light.sensing_radius_m, true));
  MG_RETURN_IF_ERROR(t.read_bool("angles_beyond_radius", light.angles_beyond_radius));
  MG_RETURN_IF_ERROR(t.read_double("relocation_period", 0.0, 3600.0, light.relocation_period_s));
  MG_RETURN_IF_ERROR(t.read_int("trials", 1, proto::kMaxLightTrials, light.trials));
  return read_light_readings(t, light);
}

Status read_settle(const TableReader& t, proto::SettleSpec& s) {
  MG_RETURN_IF_ERROR(t.only_keys({"min_seconds", "max_seconds", "rest_speed", "rest_angular_speed",
                                  "rest_seconds"}));
  MG_RETURN_IF_ERROR(t.read_double("min_seconds", 0.0, 60.0, s.min_s));
  MG_RETURN_IF_ERROR(t.read_double("max_seconds", 0.0, 60.0, s.max_s));
  if (s.max_s < s.min_s) {
    return t.error(t.find("max_seconds") ? "max_seconds" : "min_seconds",
                   "max_seconds (" + toml_reader::format_double(s.max_s) + ") below min_seconds (" +
                       toml_reader::format_double(s.min_s) + ")");
  }
  MG_RETURN_IF_ERROR(t.read_double("rest_speed", 0.0, 100.0, s.rest_speed));
  MG_RETURN_IF_ERROR(t.read_double("rest_angular_speed", 0.0, 1000.0, s.rest_angular_speed));
  return t.read_double("rest_seconds", 0.0, 60.0, s.rest_time_s);
}

Status read_census(const TableReader& t, CensusSettings& c) {
  MG_RETURN_IF_ERROR(t.only_keys({"moving_threshold", "min_moving_fraction", "max_topup_passes"}));
  MG_RETURN_IF_ERROR(t.read_double("moving_threshold", -kBig, kBig, c.moving_threshold));
  MG_RETURN_IF_ERROR(t.read_double("min_moving_fraction", 0.0, 1.0, c.min_moving_fraction));
  return t.read_int("max_topup_passes", 0, 100, c.max_topup_passes);
}

Status read_budget(const TableReader& t, proto::GenomeBudget& b) {
  MG_RETURN_IF_ERROR(t.only_keys({"max_nodes", "max_links_per_node", "max_recursion", "max_parts",
                                  "max_neurons_per_node", "max_global_neurons", "max_links_per_subnetwork",
                                  "max_total_neurons"}));
  MG_RETURN_IF_ERROR(t.read_int("max_nodes", 1, 64, b.max_nodes));
  MG_RETURN_IF_ERROR(t.read_int("max_links_per_node", 1, 32, b.max_links_per_node));
  MG_RETURN_IF_ERROR(t.read_int("max_recursion", 1, 16, b.max_recursion));
  MG_RETURN_IF_ERROR(t.read_int("max_parts", 1, 1024, b.max_parts));
  MG_RETURN_IF_ERROR(t.read_int("max_neurons_per_node", 2, 64, b.max_neurons_per_node));
  MG_RETURN_IF_ERROR(t.read_int("max_global_neurons", 0, 64, b.max_global_neurons));
  MG_RETURN_IF_ERROR(t.read_int("max_links_per_subnetwork", 0, 256, b.max_links_per_subnetwork));
  return t.read_int("max_total_neurons", 1, 4096, b.max_total_neurons);
}

Status read_source(const TableReader& t, GroundDef& g, GroundPositions& pos) {
  const toml::node* n = t.find("source");
  pos.source = t.pos_of_key("source");
  if (n == nullptr) return Status::ok();
  if (const auto* s = n->as_string()) {
    if (s->get() != "random") {
      return t.error("source", "must be \"random\" or a table { pool = \"name\" }, got \"" + s->get() + "\"");
    }
    return Status::ok();
  }
  Result<std::optional<TableReader>> sub = t.sub_table("source");
  if (!sub.ok()) return t.error("source", "must be \"random\" or a table { pool = \"name\" }");
  const TableReader& s = **sub;
  MG_RETURN_IF_ERROR(s.only_keys({"pool", "paired"}));
  MG_RETURN_IF_ERROR(s.read_name("pool", g.source_pool, true));
  MG_RETURN_IF_ERROR(s.read_bool("paired", g.paired));
  pos.source = s.pos_of_key("pool");
  return Status::ok();
}

Status read_promotion(const TableReader& t, GroundDef& g, GroundPositions& pos) {
  MG_RETURN_IF_ERROR(t.only_keys({"pool", "best", "threshold"}));
  MG_RETURN_IF_ERROR(t.read_name("pool", g.promotion.pool, true));
  pos.promotion_pool = t.pos_of_key("pool");
  if (t.find("best") != nullptr) {
    int best = 1;
    MG_RETURN_IF_ERROR(t.read_int("best", 1, 100000, best));
    g.promotion.best = best;
  }
  if (t.find("threshold") != nullptr) {
    double threshold = 0.0;
    MG_RETURN_IF_ERROR(t.read_double("threshold", -kBig, kBig, threshold));
    g.promotion.threshold = threshold;
  }
  if (!g.promotion.best && !g.promotion.threshold) {
    return t.error("", "needs best = K, threshold = X or both");
  }
  return Status::ok();
}

Status read_ground(const TableReader& t, int index, GroundDef& g, GroundPositions& pos) {
  MG_RETURN_IF_ERROR(t.only_keys({"name", "tier", "task", "population", "tournaments", "tournament_size",
                                  "round_size", "eval_seconds", "vision", "replicas", "source", "promotion",
                                  "operators", "light", "settle", "census", "budget", "infusion"}));
  g.index = index;
  g.pos = t.pos();
  pos.table = t.pos();
  pos.source = t.pos();
  pos.promotion_pool = t.pos();
  MG_RETURN_IF_ERROR(t.read_name("name", g.name, true));
  pos.name = t.pos_of_key("name");
  MG_RETURN_IF_ERROR(t.read_int("tier", 1, 2, g.tier, true));

  std::string task;
  MG_RETURN_IF_ERROR(t.read_string("task", task, true));
  const auto kind = proto::parse_task(task);
  if (!kind) return t.error("task", "unknown task \"" + task + "\" (walk, jump or light)");
  GroundSpec& spec = g.spec;
  spec.task.kind = *kind;

  MG_RETURN_IF_ERROR(t.read_int("tournament_size", 2, 1000, spec.tournament_size));
  MG_RETURN_IF_ERROR(t.read_int("population", 2, 100000, spec.population));
  if (spec.population < spec.tournament_size) {
    return t.error(t.find("population") ? "population" : "tournament_size",
                   "population (" + std::to_string(spec.population) + ") must be at least tournament_size (" +
                       std::to_string(spec.tournament_size) + ")");
  }
  MG_RETURN_IF_ERROR(t.read_int("tournaments", std::int64_t{0}, kMaxTournaments, spec.tournaments));
  MG_RETURN_IF_ERROR(t.read_int("round_size", 0, 100000, spec.round_size));
  const long long needed = static_cast<long long>(effective_round_size(spec)) * spec.tournament_size;
  if (needed > spec.population) {
    return t.error("round_size", std::to_string(effective_round_size(spec)) + " disjoint tournaments of " +
                                     std::to_string(spec.tournament_size) + " need " + std::to_string(needed) +
                                     " individuals, population is " + std::to_string(spec.population));
  }
  MG_RETURN_IF_ERROR(t.read_double("eval_seconds", 0.0, 3600.0, spec.task.eval_seconds, true));
  MG_RETURN_IF_ERROR(t.read_int("replicas", 1, kMaxReplicas, g.replicas));
  MG_RETURN_IF_ERROR(read_vision(t, spec.vision));
  MG_RETURN_IF_ERROR(read_source(t, g, pos));

  auto promotion = t.sub_table("promotion");
  MG_RETURN_IF_ERROR(promotion);
  if (*promotion) MG_RETURN_IF_ERROR(read_promotion(**promotion, g, pos));
  auto operators = t.sub_table("operators");
  MG_RETURN_IF_ERROR(operators);
  if (*operators) MG_RETURN_IF_ERROR(read_operators(**operators, g.tier, spec.operators));
  if (g.tier == 2) spec.operators.weights_only = true;

  auto light = t.sub_table("light");
  MG_RETURN_IF_ERROR(light);
  if (*light) {
    if (spec.task.kind != proto::TaskKind::kLight) {
      return t.error("light", "only a light task has a light (task is \"" + task + "\")");
    }
    MG_RETURN_IF_ERROR(read_light(**light, spec.task.light));
  } else if (spec.task.kind == proto::TaskKind::kLight) {
    return t.missing("light");
  }
  auto settle = t.sub_table("settle");
  MG_RETURN_IF_ERROR(settle);
  if (*settle) MG_RETURN_IF_ERROR(read_settle(**settle, spec.task.settle));
  auto census = t.sub_table("census");
  MG_RETURN_IF_ERROR(census);
  if (*census) MG_RETURN_IF_ERROR(read_census(**census, spec.census));
  auto budget = t.sub_table("budget");
  MG_RETURN_IF_ERROR(budget);
  if (*budget) MG_RETURN_IF_ERROR(read_budget(**budget, spec.budget));
  auto infusion = t.sub_table("infusion");
  MG_RETURN_IF_ERROR(infusion);
  if (*infusion) {
    MG_RETURN_IF_ERROR((*infusion)->only_keys({"weight_range"}));
    MG_RETURN_IF_ERROR((*infusion)->read_double("weight_range", 0.0, proto::kMaxWeight,
                                                spec.infusion.weight_range, true));
  }
  return Status::ok();
}

// An array of tables under `key` of the root; each element read by `read`.
template <typename Read>
Status read_table_array(const TableReader& root, std::string_view key, bool required, Read read) {
  const toml::node* n = root.find(key);
  if (n == nullptr) return required ? root.missing(key) : Status::ok();
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    return root.error(key, "must be an array of tables ([[" + std::string(key) + "]])");
  }
  if (required && a->empty()) return root.error(key, "must not be empty");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const TableReader t(root.file(), *a->get(i)->as_table(),
                        std::string(key) + "[" + std::to_string(i) + "]");
    MG_RETURN_IF_ERROR(read(t, static_cast<int>(i)));
  }
  return Status::ok();
}

}  // namespace

const PoolDef* Topology::find_pool(std::string_view pool) const {
  for (const PoolDef& p : pools) {
    if (p.name == pool) return &p;
  }
  return nullptr;
}

Result<Topology> parse_topology(std::string_view text, std::string_view file) {
  Topology out;
  out.file = std::string(file);
  out.text = std::string(text);
  toml::table root_table;
  try {
    root_table = toml::parse(text, out.file);
  } catch (const toml::parse_error& e) {
    return toml_reader::error_at(out.file, toml_reader::pos_of(e.source()), "toml", e.description());
  }
  const TableReader root(out.file, root_table, "");
  MG_RETURN_IF_ERROR(root.only_keys({"experiment", "pools", "grounds"}));
  auto experiment = root.sub_table("experiment");
  MG_RETURN_IF_ERROR(experiment);
  if (!*experiment) return root.missing("experiment");
  MG_RETURN_IF_ERROR(read_experiment(**experiment, out));

  Positions positions;
  auto read_one_pool = [&](const TableReader& t, int) {
    PoolDef p;
    MG_RETURN_IF_ERROR(read_pool(t, p));
    positions.pool_names.push_back(t.pos_of_key("name"));
    out.pools.push_back(std::move(p));
    return Status::ok();
  };
  auto read_one_ground = [&](const TableReader& t, int i) {
    GroundDef g;
    GroundPositions pos;
    MG_RETURN_IF_ERROR(read_ground(t, i, g, pos));
    positions.grounds.push_back(pos);
    out.grounds.push_back(std::move(g));
    return Status::ok();
  };
  MG_RETURN_IF_ERROR(read_table_array(root, "pools", false, read_one_pool));
  MG_RETURN_IF_ERROR(read_table_array(root, "grounds", true, read_one_ground));
  MG_RETURN_IF_ERROR(topology_internal::check_references(out, positions));
  return out;
}

Result<Topology> load_topology_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::io_error(path + ": cannot open the topology file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::io_error(path + ": read error");
  return parse_topology(text.str(), path);
}

}  // namespace mg::coordinator
