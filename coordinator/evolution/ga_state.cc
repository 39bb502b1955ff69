#include "coordinator/evolution/ga_state.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

#include "proto/genome/binary_codec.h"

namespace mg::coordinator {
namespace {

constexpr char kMagic[4] = {'M', 'G', 'G', 'A'};
constexpr char kSnapshotMagic[4] = {'M', 'G', 'G', 'S'};
constexpr std::size_t kSnapshotHeaderBytes = 4 + 1 + 8 + 1 + 1 + 4 + 8 + 8 + 8 + 4;
constexpr std::size_t kSnapshotSlotBytes = 8 + 1 + 1 + 8 + 8;

class Writer {
 public:
  void reserve(std::size_t n) { out_.reserve(n); }
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void bytes(const std::vector<std::uint8_t>& b) {
    u32(static_cast<std::uint32_t>(b.size()));
    out_.insert(out_.end(), b.begin(), b.end());
  }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}

  Status need(std::size_t n, const char* field) const {
    if (in_.size() - pos_ >= n) return Status::ok();
    return Status::corruption("ga state: truncated at offset " + std::to_string(pos_) + " reading " +
                              field);
  }
  Result<std::uint64_t> uint(int bytes, const char* field) {
    MG_RETURN_IF_ERROR(need(static_cast<std::size_t>(bytes), field));
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(in_[pos_++]) << (8 * i);
    return v;
  }
  Result<double> f64(const char* field) {
    Result<std::uint64_t> v = uint(8, field);
    if (!v.ok()) return v.status();
    return std::bit_cast<double>(*v);
  }
  Result<std::span<const std::uint8_t>> bytes(const char* field) {
    Result<std::uint64_t> n = uint(4, field);
    if (!n.ok()) return n.status();
    MG_RETURN_IF_ERROR(need(static_cast<std::size_t>(*n), field));
    std::span<const std::uint8_t> s = in_.subspan(pos_, static_cast<std::size_t>(*n));
    pos_ += static_cast<std::size_t>(*n);
    return s;
  }
  std::size_t pos() const { return pos_; }
  bool done() const { return pos_ == in_.size(); }
  Status error(const std::string& what) const {
    return Status::corruption("ga state: " + what + " at offset " + std::to_string(pos_));
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

// Reads an unsigned field of `bytes` bytes into `out`, checking an upper bound.
#define MG_READ(out, bytes, max, field)                                          \
  do {                                                                           \
    Result<std::uint64_t> mg_v_ = r.uint(bytes, field);                          \
    if (!mg_v_.ok()) return mg_v_.status();                                      \
    if (*mg_v_ > (max)) return r.error(std::string("bad value of ") + (field));  \
    out = static_cast<decltype(out)>(*mg_v_);                                    \
  } while (false)

// Magic, version, the counters and the population size: the head of both
// encodings.
void write_head(Writer& w, const char (&magic)[4], std::uint8_t version, const GaState& s) {
  for (char c : magic) w.u8(static_cast<std::uint8_t>(c));
  w.u8(version);
  w.u64(s.ground_key);
  w.u8(static_cast<std::uint8_t>(s.tier));
  w.u8(static_cast<std::uint8_t>(s.phase));
  w.u32(static_cast<std::uint32_t>(s.census_passes));
  w.i64(s.rounds);
  w.i64(s.tournaments);
  w.u64(s.next_id);
  w.u32(static_cast<std::uint32_t>(s.population.size()));
}

// Reads what write_head() wrote; returns the population size, bounded by
// the input at `min_slot_bytes` per individual.
Result<std::size_t> read_head(Reader& r, std::span<const std::uint8_t> bytes, const char (&magic)[4],
                              std::uint8_t version, std::size_t min_slot_bytes, GaState& s) {
  MG_RETURN_IF_ERROR(r.need(5, "magic"));
  if (std::memcmp(bytes.data(), magic, 4) != 0) return r.error("bad magic");
  if (bytes[4] != version) {
    return r.error("format version " + std::to_string(bytes[4]) + ", expected " + std::to_string(version));
  }
  (void)r.uint(5, "magic");
  constexpr std::uint64_t kAny = ~std::uint64_t{0};
  MG_READ(s.ground_key, 8, kAny, "ground_key");
  MG_READ(s.tier, 1, 2, "tier");
  if (s.tier < 1) return r.error("bad value of tier");
  MG_READ(s.phase, 1, 1, "phase");
  MG_READ(s.census_passes, 4, 0x7fffffffu, "census_passes");
  MG_READ(s.rounds, 8, kAny >> 1, "rounds");
  MG_READ(s.tournaments, 8, kAny >> 1, "tournaments");
  MG_READ(s.next_id, 8, kAny, "next_id");
  std::size_t count = 0;
  MG_READ(count, 4, 0xffffffffu, "population size");
  if (count > bytes.size() / min_slot_bytes) return r.error("population size larger than the input");
  return count;
}

}  // namespace

std::vector<std::uint8_t> encode_state(const GaState& s) {
  Writer w;
  write_head(w, kMagic, kGaStateFormatVersion, s);
  for (const Individual& ind : s.population) {
    w.u64(ind.id);
    w.bytes(proto::encode_genome(ind.genome));
    w.u8(ind.evaluated ? 1 : 0);
    w.u8(ind.valid ? 1 : 0);
    w.f64(ind.fitness);
    w.i64(ind.evaluated_in);
    w.u64(ind.lineage.parent_a);
    w.u64(ind.lineage.parent_b);
    w.u8(static_cast<std::uint8_t>(ind.lineage.op));
    w.i64(ind.lineage.birth_tournament);
  }
  return w.take();
}

Result<GaState> decode_state(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  GaState s;
  constexpr std::uint64_t kAny = ~std::uint64_t{0};
  // Each individual takes at least 58 bytes: bound the allocation by the input.
  Result<std::size_t> head = read_head(r, bytes, kMagic, kGaStateFormatVersion, 58, s);
  if (!head.ok()) return head.status();
  const std::size_t count = *head;
  s.population.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    Individual ind;
    MG_READ(ind.id, 8, kAny, "id");
    Result<std::span<const std::uint8_t>> g = r.bytes("genome");
    if (!g.ok()) return g.status();
    Result<proto::Genome> genome = proto::decode_genome(*g);
    if (!genome.ok()) {
      return Status::corruption("ga state: population[" + std::to_string(i) + "].genome: " +
                                genome.status().message());
    }
    ind.genome = std::move(genome).value();
    MG_READ(ind.evaluated, 1, 1, "evaluated");
    MG_READ(ind.valid, 1, 1, "valid");
    Result<double> f = r.f64("fitness");
    if (!f.ok()) return f.status();
    ind.fitness = *f;
    MG_READ(ind.evaluated_in, 8, kAny, "evaluated_in");
    MG_READ(ind.lineage.parent_a, 8, kAny, "parent_a");
    MG_READ(ind.lineage.parent_b, 8, kAny, "parent_b");
    MG_READ(ind.lineage.op, 1, static_cast<std::uint64_t>(kOperatorCount - 1), "operator");
    MG_READ(ind.lineage.birth_tournament, 8, kAny, "birth_tournament");
    s.population.push_back(std::move(ind));
  }
  if (!r.done()) return r.error("trailing bytes");
  return s;
}

std::vector<std::uint8_t> encode_snapshot(const GaState& s) {
  Writer w;
  w.reserve(kSnapshotHeaderBytes + s.population.size() * kSnapshotSlotBytes);
  write_head(w, kSnapshotMagic, kGaSnapshotFormatVersion, s);
  for (const Individual& ind : s.population) {
    w.u64(ind.id);
    w.u8(ind.evaluated ? 1 : 0);
    w.u8(ind.valid ? 1 : 0);
    w.f64(ind.fitness);
    w.i64(ind.evaluated_in);
  }
  return w.take();
}

Result<GaState> decode_snapshot(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  GaState s;
  constexpr std::uint64_t kAny = ~std::uint64_t{0};
  Result<std::size_t> head = read_head(r, bytes, kSnapshotMagic, kGaSnapshotFormatVersion, kSnapshotSlotBytes, s);
  if (!head.ok()) return head.status();
  s.population.resize(*head);
  for (Individual& ind : s.population) {
    MG_READ(ind.id, 8, kAny, "id");
    MG_READ(ind.evaluated, 1, 1, "evaluated");
    MG_READ(ind.valid, 1, 1, "valid");
    Result<double> f = r.f64("fitness");
    if (!f.ok()) return f.status();
    ind.fitness = *f;
    MG_READ(ind.evaluated_in, 8, kAny, "evaluated_in");
  }
  if (!r.done()) return r.error("trailing bytes");
  return s;
}

Digest128 population_digest(const GaState& state) {
  std::vector<const Individual*> by_id;
  by_id.reserve(state.population.size());
  for (const Individual& ind : state.population) by_id.push_back(&ind);
  std::sort(by_id.begin(), by_id.end(),
            [](const Individual* a, const Individual* b) { return a->id < b->id; });
  Digest d;
  d.str("morphogrid-population-v1");
  d.u64(by_id.size());
  for (const Individual* ind : by_id) {
    const std::vector<std::uint8_t> g = proto::encode_genome(ind->genome);
    d.u64(ind->id).bytes(g.data(), g.size());
    d.u64(ind->evaluated ? 1 : 0).u64(ind->valid ? 1 : 0).f64(ind->fitness);
  }
  return d.finish();
}

PopulationStats population_stats(const GaState& state) {
  PopulationStats st;
  double sum = 0.0;
  for (const Individual& ind : state.population) {
    if (!ind.evaluated) continue;
    ++st.evaluated;
    if (!ind.valid) continue;
    if (st.valid == 0 || ind.fitness > st.best) st.best = ind.fitness;
    sum += ind.fitness;
    ++st.valid;
  }
  if (st.valid > 0) st.mean = sum / st.valid;
  return st;
}

}  // namespace mg::coordinator
