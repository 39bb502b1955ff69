#include "proto/genome/json_codec.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "proto/genome/names_internal.h"
#include "proto/genome/validate.h"

namespace mg::proto {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

constexpr std::string_view kFormat = "morphogrid-genome/1";

// --- encoding -------------------------------------------------------------------
// Optional keys are written only when their value differs (bit for bit) from
// the default, so the output is short and decodes to the identical genome.

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void put_double(OrderedJson& obj, const char* key, double v, double default_value) {
  if (!same_bits(v, default_value)) obj[key] = v;
}

// An enum by name; a value outside the enum (which no valid genome holds) as
// its raw integer, which decoding rejects.
template <typename Enum>
OrderedJson enum_json(Enum value, std::string_view name) {
  if (name.empty()) return static_cast<unsigned>(value);
  return std::string(name);
}

OrderedJson subnetwork_json(const Subnetwork& net) {
  const Neuron dn;
  OrderedJson neurons = OrderedJson::array();
  for (const Neuron& n : net.neurons) {
    OrderedJson j = OrderedJson::object();
    j["kind"] = enum_json(n.kind, internal::kind_name(n.kind));
    put_double(j, "bias", n.bias, dn.bias);
    put_double(j, "frequency", n.frequency, dn.frequency);
    put_double(j, "phase", n.phase, dn.phase);
    put_double(j, "amplitude", n.amplitude, dn.amplitude);
    neurons.push_back(std::move(j));
  }
  OrderedJson links = OrderedJson::array();
  for (const NeuralLink& l : net.links) {
    OrderedJson src = OrderedJson::object();
    src["scope"] = enum_json(l.source.scope, internal::scope_name(l.source.scope));
    if (l.source.index != 0 || l.source.scope == Scope::kChild || l.source.scope == Scope::kNode) {
      src["index"] = l.source.index;
    }
    src["neuron"] = l.source.neuron;
    OrderedJson j = OrderedJson::object();
    j["source"] = std::move(src);
    j["target"] = l.target;
    j["weight"] = l.weight;
    links.push_back(std::move(j));
  }
  OrderedJson j = OrderedJson::object();
  j["neurons"] = std::move(neurons);
  if (!links.empty()) j["links"] = std::move(links);
  return j;
}

OrderedJson link_json(const Link& l) {
  const Link dl;
  OrderedJson j = OrderedJson::object();
  j["child"] = l.child;
  j["face"] = enum_json(l.face, internal::face_name(l.face));
  put_double(j, "u", l.u, dl.u);
  put_double(j, "v", l.v, dl.v);
  put_double(j, "roll", l.roll, dl.roll);
  put_double(j, "pitch", l.pitch, dl.pitch);
  put_double(j, "yaw", l.yaw, dl.yaw);
  put_double(j, "scale", l.scale, dl.scale);
  if (l.reflect) j["reflect"] = true;
  if (l.terminal_only) j["terminal_only"] = true;
  return j;
}

OrderedJson node_json(const Node& n) {
  const Node dn;
  OrderedJson j = OrderedJson::object();
  j["size"] = OrderedJson::array({n.size[0], n.size[1], n.size[2]});
  OrderedJson joint = OrderedJson::object();
  if (n.joint.axis != dn.joint.axis) joint["axis"] = enum_json(n.joint.axis, internal::axis_name(n.joint.axis));
  put_double(joint, "limit_lo", n.joint.limit_lo, dn.joint.limit_lo);
  put_double(joint, "limit_hi", n.joint.limit_hi, dn.joint.limit_hi);
  put_double(joint, "strength", n.joint.strength, dn.joint.strength);
  if (!joint.empty()) j["joint"] = std::move(joint);
  if (n.recursion_limit != dn.recursion_limit) j["recursion_limit"] = n.recursion_limit;
  if (!n.links.empty()) {
    OrderedJson links = OrderedJson::array();
    for (const Link& l : n.links) links.push_back(link_json(l));
    j["links"] = std::move(links);
  }
  j["brain"] = subnetwork_json(n.brain);
  return j;
}

// --- decoding -------------------------------------------------------------------

std::string child(const std::string& path, std::string_view key) {
  return path + "." + std::string(key);
}
std::string element(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

Status type_error(const std::string& path, std::string_view expected, const Json& v) {
  return Status::invalid_argument(path + ": must be " + std::string(expected) + ", got " +
                                  std::string(v.type_name()));
}

// Checks that `j` is an object whose keys are all in `allowed` and that every
// key in `required` is present.
Status expect_object(const Json& j, const std::string& path,
                     std::initializer_list<std::string_view> required,
                     std::initializer_list<std::string_view> optional) {
  if (!j.is_object()) return type_error(path, "an object", j);
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const auto known = [&key](std::initializer_list<std::string_view> keys) {
      return std::find(keys.begin(), keys.end(), key) != keys.end();
    };
    if (!known(required) && !known(optional)) {
      return Status::invalid_argument(path + ": unknown key \"" + key + "\"");
    }
  }
  for (std::string_view key : required) {
    if (!j.contains(key)) {
      return Status::invalid_argument(path + ": missing key \"" + std::string(key) + "\"");
    }
  }
  return Status::ok();
}

Status read_double(const Json& v, const std::string& path, double& out) {
  if (!v.is_number()) return type_error(path, "a number", v);
  out = v.get<double>();
  return Status::ok();
}

// An integer literal in [lo, hi].
Status read_integer(const Json& v, const std::string& path, std::int64_t lo, std::int64_t hi,
                    std::int64_t& out) {
  if (!v.is_number_integer()) return type_error(path, "an integer", v);
  bool in_range = false;
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    in_range = u <= static_cast<std::uint64_t>(hi);
    out = in_range ? static_cast<std::int64_t>(u) : 0;
  } else {
    out = v.get<std::int64_t>();
    in_range = out >= lo && out <= hi;
  }
  if (!in_range) {
    return Status::invalid_argument(path + ": must be an integer in [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "], got " + v.dump());
  }
  return Status::ok();
}

Status read_u16(const Json& v, const std::string& path, std::uint16_t& out) {
  std::int64_t x = 0;
  MG_RETURN_IF_ERROR(read_integer(v, path, 0, std::numeric_limits<std::uint16_t>::max(), x));
  out = static_cast<std::uint16_t>(x);
  return Status::ok();
}

Status read_bool(const Json& v, const std::string& path, bool& out) {
  if (!v.is_boolean()) return type_error(path, "true or false", v);
  out = v.get<bool>();
  return Status::ok();
}

template <typename Enum, typename Parse>
Status read_enum(const Json& v, const std::string& path, std::string_view what, Parse parse,
                 Enum& out) {
  if (!v.is_string()) return type_error(path, "a string", v);
  const auto& s = v.get_ref<const std::string&>();
  const auto parsed = parse(s);
  if (!parsed) return Status::invalid_argument(path + ": unknown " + std::string(what) + " \"" + s + "\"");
  out = *parsed;
  return Status::ok();
}

// Reads j[key] with `read` when the key is present (optional keys keep their default).
template <typename T, typename Read>
Status read_key(const Json& j, const std::string& path, std::string_view key, Read read, T& out) {
  const auto it = j.find(key);
  if (it == j.end()) return Status::ok();
  return read(*it, child(path, key), out);
}

template <typename T, typename ReadElement>
Status read_array(const Json& v, const std::string& path, ReadElement read, std::vector<T>& out) {
  if (!v.is_array()) return type_error(path, "an array", v);
  out.clear();
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    T value{};
    MG_RETURN_IF_ERROR(read(v[i], element(path, i), value));
    out.push_back(std::move(value));
  }
  return Status::ok();
}

Status read_neuron(const Json& j, const std::string& path, Neuron& n) {
  MG_RETURN_IF_ERROR(expect_object(j, path, {"kind"}, {"bias", "frequency", "phase", "amplitude"}));
  MG_RETURN_IF_ERROR(read_enum(j["kind"], child(path, "kind"), "neuron kind", internal::parse_kind, n.kind));
  MG_RETURN_IF_ERROR(read_key(j, path, "bias", read_double, n.bias));
  MG_RETURN_IF_ERROR(read_key(j, path, "frequency", read_double, n.frequency));
  MG_RETURN_IF_ERROR(read_key(j, path, "phase", read_double, n.phase));
  return read_key(j, path, "amplitude", read_double, n.amplitude);
}

Status read_source(const Json& j, const std::string& path, NeuronRef& r) {
  MG_RETURN_IF_ERROR(expect_object(j, path, {"scope", "neuron"}, {"index"}));
  MG_RETURN_IF_ERROR(read_enum(j["scope"], child(path, "scope"), "scope", internal::parse_scope, r.scope));
  MG_RETURN_IF_ERROR(read_key(j, path, "index", read_u16, r.index));
  return read_u16(j["neuron"], child(path, "neuron"), r.neuron);
}

Status read_neural_link(const Json& j, const std::string& path, NeuralLink& l) {
  MG_RETURN_IF_ERROR(expect_object(j, path, {"source", "target", "weight"}, {}));
  MG_RETURN_IF_ERROR(read_source(j["source"], child(path, "source"), l.source));
  MG_RETURN_IF_ERROR(read_u16(j["target"], child(path, "target"), l.target));
  return read_double(j["weight"], child(path, "weight"), l.weight);
}

Status read_subnetwork(const Json& j, const std::string& path, Subnetwork& net) {
  MG_RETURN_IF_ERROR(expect_object(j, path, {"neurons"}, {"links"}));
  MG_RETURN_IF_ERROR(read_array(j["neurons"], child(path, "neurons"), read_neuron, net.neurons));
  const auto read_links = [](const Json& v, const std::string& p, std::vector<NeuralLink>& out) {
    return read_array(v, p, read_neural_link, out);
  };
  return read_key(j, path, "links", read_links, net.links);
}

Status read_joint(const Json& j, const std::string& path, Joint& joint) {
  MG_RETURN_IF_ERROR(expect_object(j, path, {}, {"axis", "limit_lo", "limit_hi", "strength"}));
  const auto read_axis = [](const Json& v, const std::string& p, Axis& out) {
    return read_enum(v, p, "axis", internal::parse_axis, out);
  };
  MG_RETURN_IF_ERROR(read_key(j, path, "axis", read_axis, joint.axis));
  MG_RETURN_IF_ERROR(read_key(j, path, "limit_lo", read_double, joint.limit_lo));
  MG_RETURN_IF_ERROR(read_key(j, path, "limit_hi", read_double, joint.limit_hi));
  return read_key(j, path, "strength", read_double, joint.strength);
}

Status read_link(const Json& j, const std::string& path, Link& l) {
  MG_RETURN_IF_ERROR(expect_object(j, path, {"child", "face"},
                                   {"u", "v", "roll", "pitch", "yaw", "scale", "reflect",
                                    "terminal_only"}));
  MG_RETURN_IF_ERROR(read_u16(j["child"], child(path, "child"), l.child));
  MG_RETURN_IF_ERROR(read_enum(j["face"], child(path, "face"), "face", internal::parse_face, l.face));
  MG_RETURN_IF_ERROR(read_key(j, path, "u", read_double, l.u));
  MG_RETURN_IF_ERROR(read_key(j, path, "v", read_double, l.v));
  MG_RETURN_IF_ERROR(read_key(j, path, "roll", read_double, l.roll));
  MG_RETURN_IF_ERROR(read_key(j, path, "pitch", read_double, l.pitch));
  MG_RETURN_IF_ERROR(read_key(j, path, "yaw", read_double, l.yaw));
  MG_RETURN_IF_ERROR(read_key(j, path, "scale", read_double, l.scale));
  MG_RETURN_IF_ERROR(read_key(j, path, "reflect", read_bool, l.reflect));
  return read_key(j, path, "terminal_only", read_bool, l.terminal_only);
}

Status read_node(const Json& j, const std::string& path, Node& n) {
  MG_RETURN_IF_ERROR(expect_object(j, path, {"size", "brain"}, {"joint", "recursion_limit", "links"}));
  const Json& size = j["size"];
  if (!size.is_array() || size.size() != 3) {
    return Status::invalid_argument(child(path, "size") + ": must be an array of 3 numbers, got " +
                                    (size.is_array() ? std::to_string(size.size()) + " elements"
                                                     : std::string(size.type_name())));
  }
  for (std::size_t k = 0; k < 3; ++k) {
    MG_RETURN_IF_ERROR(read_double(size[k], element(child(path, "size"), k), n.size[k]));
  }
  MG_RETURN_IF_ERROR(read_key(j, path, "joint", read_joint, n.joint));
  const auto read_recursion = [](const Json& v, const std::string& p, int& out) {
    std::int64_t x = 0;
    MG_RETURN_IF_ERROR(read_integer(v, p, std::numeric_limits<int>::min(),
                                    std::numeric_limits<int>::max(), x));
    out = static_cast<int>(x);
    return Status::ok();
  };
  MG_RETURN_IF_ERROR(read_key(j, path, "recursion_limit", read_recursion, n.recursion_limit));
  const auto read_links = [](const Json& v, const std::string& p, std::vector<Link>& out) {
    return read_array(v, p, read_link, out);
  };
  MG_RETURN_IF_ERROR(read_key(j, path, "links", read_links, n.links));
  return read_subnetwork(j["brain"], child(path, "brain"), n.brain);
}

Status read_genome(const Json& j, Genome& g) {
  if (!j.is_object()) return type_error("genome", "an object", j);
  const auto format = j.find("format");
  if (format == j.end()) return Status::invalid_argument("genome: missing key \"format\"");
  if (!format->is_string()) return type_error("format", "a string", *format);
  if (format->get_ref<const std::string&>() != kFormat) {
    return Status::invalid_argument("format: unsupported format \"" +
                                    format->get_ref<const std::string&>() + "\" (expected \"" +
                                    std::string(kFormat) + "\")");
  }
  MG_RETURN_IF_ERROR(expect_object(j, "genome", {"format", "nodes"}, {"global"}));
  // Array paths are "nodes[i]" and "global", without a "genome." prefix.
  if (!j["nodes"].is_array()) return type_error("nodes", "an array", j["nodes"]);
  g.nodes.clear();
  for (std::size_t i = 0; i < j["nodes"].size(); ++i) {
    Node n;
    MG_RETURN_IF_ERROR(read_node(j["nodes"][i], element("nodes", i), n));
    g.nodes.push_back(std::move(n));
  }
  const auto global = j.find("global");
  if (global != j.end()) MG_RETURN_IF_ERROR(read_subnetwork(*global, "global", g.global));
  return Status::ok();
}

// nlohmann keeps the last of duplicate keys; a genome file with two values
// for one field is a mistake, so parsing records the first duplicate.
Result<Json> parse_strict(std::string_view text) {
  std::vector<std::set<std::string>> open_objects;
  std::string duplicate;
  const Json::parser_callback_t callback = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start: open_objects.emplace_back(); break;
      case Json::parse_event_t::object_end:
        if (!open_objects.empty()) open_objects.pop_back();
        break;
      case Json::parse_event_t::key:
        if (!open_objects.empty() && !open_objects.back().insert(parsed.get<std::string>()).second &&
            duplicate.empty()) {
          duplicate = parsed.get<std::string>();
        }
        break;
      default: break;
    }
    return true;
  };
  try {
    Json j = Json::parse(text.begin(), text.end(), callback);
    if (!duplicate.empty()) {
      return Status::invalid_argument("genome JSON: duplicate key \"" + duplicate + "\"");
    }
    return j;
  } catch (const Json::exception& e) {
    // e.what() is "[json.exception.<kind>.<id>] <message>"; keep the message.
    std::string what = e.what();
    const auto end = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && end != std::string::npos) what.erase(0, end + 2);
    return Status::invalid_argument("genome JSON: " + what);
  }
}

}  // namespace

std::string genome_to_json(const Genome& genome, int indent) {
  OrderedJson j = OrderedJson::object();
  j["format"] = std::string(kFormat);
  OrderedJson nodes = OrderedJson::array();
  for (const Node& n : genome.nodes) nodes.push_back(node_json(n));
  j["nodes"] = std::move(nodes);
  if (!genome.global.neurons.empty() || !genome.global.links.empty()) {
    j["global"] = subnetwork_json(genome.global);
  }
  return j.dump(indent < 0 ? -1 : indent);
}

Result<Genome> genome_from_json(std::string_view text) {
  Result<Json> parsed = parse_strict(text);
  if (!parsed.ok()) return parsed.status();
  Genome g;
  MG_RETURN_IF_ERROR(read_genome(*parsed, g));
  return g;
}

Result<Genome> parse_genome_json(std::string_view text, const GenomeBudget& budget) {
  Result<Genome> g = genome_from_json(text);
  if (!g.ok()) return g;
  MG_RETURN_IF_ERROR(validate_genome(*g, budget));
  return g;
}

}  // namespace mg::proto
