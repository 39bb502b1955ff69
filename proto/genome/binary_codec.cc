#include "proto/genome/binary_codec.h"

#include <bit>
#include <cstddef>
#include <cstring>
#include <string>
#include <utility>

#include "proto/genome/names_internal.h"
#include "proto/genome/validate.h"

namespace mg::proto {
namespace {

constexpr std::uint8_t kMagic[3] = {'M', 'G', 'G'};

// --- encoding -------------------------------------------------------------------

// The encoder first computes the exact size (encoded_size), allocates the
// output once, then stores every field at a moving pointer: no per-byte
// vector growth. The byte layout is the one the decoder reads.
constexpr std::size_t kNeuronBytes = 1 + 4 * 8;               // kind, bias, frequency, phase, amplitude
constexpr std::size_t kNeuralLinkBytes = 1 + 2 + 2 + 2 + 8;   // scope, index, neuron, target, weight
constexpr std::size_t kLinkBytes = 2 + 1 + 6 * 8 + 1 + 1;     // child, face, u..scale, reflect, terminal_only
constexpr std::size_t kNodeFixedBytes = 3 * 8 + 1 + 3 * 8 + 4;  // size, joint, recursion_limit
constexpr std::size_t kHeaderBytes = sizeof kMagic + 1;

std::size_t subnetwork_size(const Subnetwork& net) {
  return 2 + net.neurons.size() * kNeuronBytes + 2 + net.links.size() * kNeuralLinkBytes;
}

std::size_t encoded_size(const Genome& genome) {
  std::size_t n = kHeaderBytes + 2;
  for (const Node& node : genome.nodes) {
    n += kNodeFixedBytes + 2 + node.links.size() * kLinkBytes + subnetwork_size(node.brain);
  }
  return n + subnetwork_size(genome.global);
}

class Writer {
 public:
  explicit Writer(std::uint8_t* out) : p_(out) {}
  void u8(std::uint8_t v) { *p_++ = v; }
  void u16(std::uint16_t v) { store(v); }
  void i32(std::int32_t v) { store(static_cast<std::uint32_t>(v)); }
  void f64(double v) { store(std::bit_cast<std::uint64_t>(v)); }
  void count(std::size_t n) {
    MG_ASSERT(n <= kMaxWireCount, "encode_genome: a count exceeds kMaxWireCount");
    u16(static_cast<std::uint16_t>(n));
  }
  const std::uint8_t* position() const { return p_; }

 private:
  // Little-endian whatever the host: a plain copy on little-endian hosts.
  template <typename U>
  void store(U v) {
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(p_, &v, sizeof v);
    } else {
      for (std::size_t i = 0; i < sizeof v; ++i) p_[i] = static_cast<std::uint8_t>(v >> (8 * i));
    }
    p_ += sizeof v;
  }
  std::uint8_t* p_;
};

void write_subnetwork(Writer& w, const Subnetwork& net) {
  w.count(net.neurons.size());
  for (const Neuron& n : net.neurons) {
    w.u8(static_cast<std::uint8_t>(n.kind));
    w.f64(n.bias);
    w.f64(n.frequency);
    w.f64(n.phase);
    w.f64(n.amplitude);
  }
  w.count(net.links.size());
  for (const NeuralLink& l : net.links) {
    w.u8(static_cast<std::uint8_t>(l.source.scope));
    w.u16(l.source.index);
    w.u16(l.source.neuron);
    w.u16(l.target);
    w.f64(l.weight);
  }
}

void write_node(Writer& w, const Node& n) {
  for (double s : n.size) w.f64(s);
  w.u8(static_cast<std::uint8_t>(n.joint.axis));
  w.f64(n.joint.limit_lo);
  w.f64(n.joint.limit_hi);
  w.f64(n.joint.strength);
  w.i32(n.recursion_limit);
  w.count(n.links.size());
  for (const Link& l : n.links) {
    w.u16(l.child);
    w.u8(static_cast<std::uint8_t>(l.face));
    w.f64(l.u);
    w.f64(l.v);
    w.f64(l.roll);
    w.f64(l.pitch);
    w.f64(l.yaw);
    w.f64(l.scale);
    w.u8(l.reflect ? 1 : 0);
    w.u8(l.terminal_only ? 1 : 0);
  }
  write_subnetwork(w, n.brain);
}

// --- decoding -------------------------------------------------------------------

// Reads fixed-width little-endian fields. A field is named by its owner's
// path (`prefix`, "nodes[2].links[0]", empty at the top level) and its name
// (`field`, "scale"); the full path is formatted only for an error. Once a
// read fails the reader keeps its first error and every later read returns
// zero, so decode loops check ok() and the caller checks status() once.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  std::uint8_t u8(const std::string& prefix, const char* field) {
    return static_cast<std::uint8_t>(uint(1, prefix, field));
  }
  std::uint16_t u16(const std::string& prefix, const char* field) {
    return static_cast<std::uint16_t>(uint(2, prefix, field));
  }
  std::int32_t i32(const std::string& prefix, const char* field) {
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(uint(4, prefix, field)));
  }
  double f64(const std::string& prefix, const char* field) {
    return std::bit_cast<double>(uint(8, prefix, field));
  }

  // An enum (or flag) stored as u8 with values 0 .. count-1.
  template <typename Enum>
  Enum enum8(const std::string& prefix, const char* field, int count) {
    const std::size_t at = pos_;
    const std::uint8_t raw = u8(prefix, field);
    if (ok() && raw >= count) {
      fail("bad value " + std::to_string(raw) + " at offset " + std::to_string(at) + " for " +
           path(prefix, field) + " (0.." + std::to_string(count - 1) + ")");
    }
    return static_cast<Enum>(ok() ? raw : 0);
  }
  bool flag(const std::string& prefix, const char* field) {
    return enum8<std::uint8_t>(prefix, field, 2) != 0;
  }
  // A u16 element count, at most kMaxWireCount.
  std::size_t count(const std::string& prefix, const char* field) {
    const std::size_t at = pos_;
    const std::uint16_t n = u16(prefix, field);
    if (ok() && n > kMaxWireCount) {
      fail("count " + std::to_string(n) + " at offset " + std::to_string(at) + " for " +
           path(prefix, field) + " exceeds " + std::to_string(kMaxWireCount));
    }
    return ok() ? n : 0;
  }
  void expect_end() {
    if (ok() && pos_ != bytes_.size()) {
      fail(std::to_string(bytes_.size() - pos_) + " trailing bytes at offset " +
           std::to_string(pos_));
    }
  }

  bool ok() const { return status_.is_ok(); }
  const Status& status() const { return status_; }
  void fail(const std::string& msg) {
    if (ok()) status_ = Status::corruption("genome bytes: " + msg);
  }

 private:
  static std::string path(const std::string& prefix, const char* field) {
    return prefix.empty() ? std::string(field) : prefix + "." + field;
  }

  std::uint64_t uint(int width, const std::string& prefix, const char* field) {
    if (!ok()) return 0;
    const auto n = static_cast<std::size_t>(width);
    if (bytes_.size() - pos_ < n) {
      fail("truncated at offset " + std::to_string(pos_) + " reading " + path(prefix, field));
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  Status status_;
};

std::string element(const std::string& prefix, const char* field, std::size_t i) {
  return (prefix.empty() ? std::string(field) : prefix + "." + field) + "[" + std::to_string(i) + "]";
}

void read_subnetwork(Reader& r, const std::string& path, Subnetwork& net) {
  const std::size_t neurons = r.count(path, "neurons");
  for (std::size_t i = 0; i < neurons && r.ok(); ++i) {
    const std::string p = element(path, "neurons", i);
    Neuron n;
    n.kind = r.enum8<NeuronKind>(p, "kind", kNeuronKindCount);
    n.bias = r.f64(p, "bias");
    n.frequency = r.f64(p, "frequency");
    n.phase = r.f64(p, "phase");
    n.amplitude = r.f64(p, "amplitude");
    net.neurons.push_back(n);
  }
  const std::size_t links = r.count(path, "links");
  for (std::size_t i = 0; i < links && r.ok(); ++i) {
    const std::string p = element(path, "links", i);
    NeuralLink l;
    l.source.scope = r.enum8<Scope>(p, "source.scope", internal::kScopeCount);
    l.source.index = r.u16(p, "source.index");
    l.source.neuron = r.u16(p, "source.neuron");
    l.target = r.u16(p, "target");
    l.weight = r.f64(p, "weight");
    net.links.push_back(l);
  }
}

void read_node(Reader& r, const std::string& path, Node& n) {
  constexpr const char* kSize[3] = {"size[0]", "size[1]", "size[2]"};
  for (std::size_t k = 0; k < 3; ++k) n.size[k] = r.f64(path, kSize[k]);
  n.joint.axis = r.enum8<Axis>(path, "joint.axis", internal::kAxisCount);
  n.joint.limit_lo = r.f64(path, "joint.limit_lo");
  n.joint.limit_hi = r.f64(path, "joint.limit_hi");
  n.joint.strength = r.f64(path, "joint.strength");
  n.recursion_limit = r.i32(path, "recursion_limit");
  const std::size_t links = r.count(path, "links");
  for (std::size_t i = 0; i < links && r.ok(); ++i) {
    const std::string p = element(path, "links", i);
    Link l;
    l.child = r.u16(p, "child");
    l.face = r.enum8<Face>(p, "face", internal::kFaceCount);
    l.u = r.f64(p, "u");
    l.v = r.f64(p, "v");
    l.roll = r.f64(p, "roll");
    l.pitch = r.f64(p, "pitch");
    l.yaw = r.f64(p, "yaw");
    l.scale = r.f64(p, "scale");
    l.reflect = r.flag(p, "reflect");
    l.terminal_only = r.flag(p, "terminal_only");
    n.links.push_back(l);
  }
  read_subnetwork(r, path + ".brain", n.brain);
}

}  // namespace

std::vector<std::uint8_t> encode_genome(const Genome& genome) {
  std::vector<std::uint8_t> out(encoded_size(genome));
  Writer w(out.data());
  for (std::uint8_t c : kMagic) w.u8(c);
  w.u8(kGenomeFormatVersion);
  w.count(genome.nodes.size());
  for (const Node& n : genome.nodes) write_node(w, n);
  write_subnetwork(w, genome.global);
  MG_ASSERT(w.position() == out.data() + out.size(), "encode_genome: size and layout disagree");
  return out;
}

Result<Genome> decode_genome(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  const std::string top;
  for (std::uint8_t c : kMagic) {
    if (r.u8(top, "magic") != c && r.ok()) r.fail("bad magic (expected \"MGG\")");
  }
  const std::uint8_t version = r.u8(top, "version");
  if (r.ok() && version != kGenomeFormatVersion) {
    r.fail("unsupported format version " + std::to_string(version) + " (expected " +
                  std::to_string(kGenomeFormatVersion) + ")");
  }
  Genome g;
  const std::size_t nodes = r.count(top, "nodes");
  for (std::size_t i = 0; i < nodes && r.ok(); ++i) {
    Node n;
    read_node(r, element(top, "nodes", i), n);
    g.nodes.push_back(std::move(n));
  }
  read_subnetwork(r, "global", g.global);
  r.expect_end();
  if (!r.ok()) return r.status();
  return g;
}

Result<Genome> decode_and_validate_genome(std::span<const std::uint8_t> bytes,
                                          const GenomeBudget& budget) {
  Result<Genome> g = decode_genome(bytes);
  if (!g.ok()) return g;
  MG_RETURN_IF_ERROR(validate_genome(*g, budget));
  return g;
}

}  // namespace mg::proto
