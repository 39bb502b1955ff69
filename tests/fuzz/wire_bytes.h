// Fuzz bytes <-> the idlc-generated DDS samples (proto/idl/*.idl), so that
// a fuzz target hands from_wire() the C struct a DDS reader would, with
// every length, sequence and string taken from the input.
//
// The byte form, field by field in IDL order (visit() below; all integers
// little-endian):
//   integers, enumerations (uint8), doubles: their width (doubles as
//   IEEE-754 bits); boolean: one byte, its low bit;
//   string: u16 length, then that many bytes (a NUL inside ends the
//   string, as a C string does);
//   sequence<octet>: u32 length, then the bytes;
//   other sequences: u16 count, then the elements.
// SampleReader never reads past its input: a length is cut to the bytes
// left, a sequence's count to the elements the bytes left can hold at the
// element's smallest size, and fields past the end read as zero, so no
// sequence is longer than the bytes behind it. Strings and buffers are
// owned by the reader and live as long as it does. SampleWriter writes
// the same form from a sample (the seed corpus).
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "proto/idl/batch.h"
#include "proto/idl/coordinator.h"
#include "proto/idl/ground.h"
#include "proto/idl/submission.h"
#include "proto/idl/worker.h"

namespace mg::fuzz {

// The smallest number of bytes an element takes in the byte form.
class MinSize {
 public:
  template <typename T>
    requires std::is_arithmetic_v<T>
  void field(T&) { n += std::is_same_v<T, bool> ? 1 : sizeof(T); }
  void field(char*&) { n += 2; }
  template <typename Seq, typename Visit>
  void sequence(Seq&, Visit) { n += 2; }
  void octets(dds_sequence_octet&) { n += 4; }
  std::size_t n = 0;
};

template <typename T, typename Visit>
std::size_t min_size(Visit visit) {
  MinSize m;
  T element{};
  visit(m, element);
  return std::max<std::size_t>(m.n, 1);
}

class SampleReader {
 public:
  explicit SampleReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
  SampleReader(const SampleReader&) = delete;
  SampleReader& operator=(const SampleReader&) = delete;

  std::size_t left() const { return bytes_.size() - pos_; }

  template <typename T>
    requires std::is_arithmetic_v<T>
  void field(T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      v = (uint(1) & 1U) != 0;
    } else if constexpr (std::is_floating_point_v<T>) {
      v = std::bit_cast<T>(uint(sizeof(T)));
    } else {
      v = static_cast<T>(uint(sizeof(T)));
    }
  }
  void field(char*& s) {
    const std::size_t n = std::min<std::size_t>(uint(2), left());
    std::string& owned = strings_.emplace_back(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    s = owned.data();
  }
  template <typename Seq, typename Visit>
  void sequence(Seq& seq, Visit visit) {
    using T = std::remove_pointer_t<decltype(seq._buffer)>;
    std::size_t n = uint(2);
    n = std::min(n, left() / min_size<T>(visit));
    seq._length = seq._maximum = static_cast<std::uint32_t>(n);
    seq._release = false;
    seq._buffer = nullptr;
    if (n == 0) return;
    auto elements = std::make_shared<std::vector<T>>(n);  // zero-initialised C structs
    owned_.push_back(elements);
    seq._buffer = elements->data();
    for (T& e : *elements) visit(*this, e);
  }
  void octets(dds_sequence_octet& seq) {
    const std::size_t n = std::min<std::size_t>(uint(4), left());
    auto buffer = std::make_shared<std::vector<std::uint8_t>>(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                                              bytes_.begin() + static_cast<std::ptrdiff_t>(pos_ + n));
    pos_ += n;
    owned_.push_back(buffer);
    seq._length = seq._maximum = static_cast<std::uint32_t>(n);
    seq._buffer = n > 0 ? buffer->data() : nullptr;
    seq._release = false;
  }

 private:
  std::uint64_t uint(std::size_t width) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < width && pos_ < bytes_.size(); ++i) {
      v |= static_cast<std::uint64_t>(bytes_[pos_++]) << (8 * i);
    }
    return v;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  std::deque<std::string> strings_;
  std::vector<std::shared_ptr<void>> owned_;
};

class SampleWriter {
 public:
  template <typename T>
    requires std::is_arithmetic_v<T>
  void field(T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      uint(v ? 1 : 0, 1);
    } else if constexpr (std::is_same_v<T, double>) {
      uint(std::bit_cast<std::uint64_t>(v), 8);
    } else {
      uint(static_cast<std::uint64_t>(v), sizeof(T));
    }
  }
  void field(char*& s) {
    const std::size_t n = std::min<std::size_t>(s != nullptr ? std::strlen(s) : 0, 0xFFFF);
    uint(n, 2);
    out.insert(out.end(), s, s + n);
  }
  template <typename Seq, typename Visit>
  void sequence(Seq& seq, Visit visit) {
    const std::size_t n = std::min<std::size_t>(seq._length, 0xFFFF);
    uint(n, 2);
    for (std::size_t i = 0; i < n; ++i) visit(*this, seq._buffer[i]);
  }
  void octets(dds_sequence_octet& seq) {
    uint(seq._length, 4);
    out.insert(out.end(), seq._buffer, seq._buffer + seq._length);
  }

  std::vector<std::uint8_t> out;

 private:
  void uint(std::uint64_t v, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
};

// --- the samples, field by field in IDL order ---------------------------------

// A field added to an .idl file must be added to its visit() below, or the
// fuzzer never sets it: these sizes make the build say so (as wire.cc does
// for the settings structs).
static_assert(sizeof(mg_idl_WorkerStatus) == 104, "mg_idl_WorkerStatus changed: update its visit()");
static_assert(sizeof(mg_idl_TaskSpec) == 96, "mg_idl_TaskSpec changed: update its visit()");
static_assert(sizeof(mg_idl_PhysicsSettings) == 120, "mg_idl_PhysicsSettings changed: update its visit()");
static_assert(sizeof(mg_idl_GenomeBudget) == 32, "mg_idl_GenomeBudget changed: update its visit()");
static_assert(sizeof(mg_idl_Creature) == 32, "mg_idl_Creature changed: update its visit()");
static_assert(sizeof(mg_idl_Tournament) == 40, "mg_idl_Tournament changed: update its visit()");
static_assert(sizeof(mg_idl_Batch) == 344, "mg_idl_Batch changed: update its visit()");
static_assert(sizeof(mg_idl_CreatureResult) == 72, "mg_idl_CreatureResult changed: update its visit()");
static_assert(sizeof(mg_idl_BatchResult) == 96, "mg_idl_BatchResult changed: update its visit()");
static_assert(sizeof(mg_idl_GroundStatus) == 80, "mg_idl_GroundStatus changed: update its visit()");
static_assert(sizeof(mg_idl_PromotedCreature) == 40, "mg_idl_PromotedCreature changed: update its visit()");
static_assert(sizeof(mg_idl_PromotionEvent) == 48, "mg_idl_PromotionEvent changed: update its visit()");
static_assert(sizeof(mg_idl_RejectionCount) == 24, "mg_idl_RejectionCount changed: update its visit()");
static_assert(sizeof(mg_idl_CoordinatorStatus) == 160, "mg_idl_CoordinatorStatus changed: update its visit()");
static_assert(sizeof(mg_idl_Submission) == 32, "mg_idl_Submission changed: update its visit()");
static_assert(sizeof(mg_idl_SubmissionReply) == 56, "mg_idl_SubmissionReply changed: update its visit()");
static_assert(sizeof(mg_idl_CancelRequest) == 24, "mg_idl_CancelRequest changed: update its visit()");
static_assert(sizeof(mg_idl_CancelReply) == 24, "mg_idl_CancelReply changed: update its visit()");
static_assert(sizeof(mg_idl_LightOptions) == 8, "mg_idl_LightOptions changed: update its visit()");

inline constexpr auto kScalar = [](auto& io, auto& v) { io.field(v); };

template <typename IO>
void visit(IO& io, mg_idl_WorkerStatus& s) {
  io.field(s.worker_id);
  io.field(s.name);
  io.field(s.host);
  io.field(s.pid);
  io.field(s.version);
  io.field(s.protocol);
  io.field(s.state);
  io.field(s.stand_in);
  io.field(s.processes);
  io.field(s.capacity);
  io.field(s.free_capacity);
  io.sequence(s.in_hand, kScalar);
  io.field(s.batches_done);
  io.field(s.creatures_done);
}

template <typename IO>
void visit(IO& io, mg_idl_TaskSpec& t) {
  io.field(t.kind);
  io.field(t.eval_seconds);
  for (double* d : {&t.settle.min_s, &t.settle.max_s, &t.settle.rest_speed, &t.settle.rest_angular_speed,
                    &t.settle.rest_time_s, &t.light.start_distance_m, &t.light.height_m,
                    &t.light.sensing_radius_m}) {
    io.field(*d);
  }
  io.field(t.light.angles_beyond_radius);
  io.field(t.light.relocation_period_s);
}

template <typename IO>
void visit(IO& io, mg_idl_PhysicsSettings& p) {
  io.field(p.dt_s);
  io.field(p.control_period_steps);
  for (double* d : {&p.gravity, &p.density, &p.friction, &p.max_motor_speed, &p.torque_scale}) io.field(*d);
  io.field(p.stepper);
  io.field(p.auto_quickstep_bodies);
  io.field(p.quickstep_iterations);
  for (double* d : {&p.erp, &p.cfm, &p.spawn_clearance_m, &p.max_body_speed, &p.max_body_angular_speed,
                    &p.max_anchor_separation_m}) {
    io.field(*d);
  }
}

template <typename IO>
void visit(IO& io, mg_idl_GenomeBudget& b) {
  for (std::int32_t* v : {&b.max_nodes, &b.max_links_per_node, &b.max_recursion, &b.max_parts,
                          &b.max_neurons_per_node, &b.max_global_neurons, &b.max_links_per_subnetwork,
                          &b.max_total_neurons}) {
    io.field(*v);
  }
}

template <typename IO>
void visit(IO& io, mg_idl_Batch& b) {
  io.field(b.worker_id);
  io.field(b.protocol);
  io.field(b.session);
  io.field(b.batch_id);
  io.field(b.attempt);
  io.field(b.ground);
  io.field(b.round);
  io.field(b.census);
  io.field(b.stand_in);
  visit(io, b.task);
  visit(io, b.physics);
  visit(io, b.budget);
  io.sequence(b.tournaments, [](auto& tio, mg_idl_Tournament& t) {
    tio.field(t.index);
    tio.field(t.env_seed);
    tio.sequence(t.creatures, [](auto& cio, mg_idl_Creature& c) {
      cio.field(c.item);
      cio.octets(c.genome);
    });
  });
  io.field(b.light_options.trials);
  io.field(b.light_options.distance);
  io.field(b.light_options.alpha_range);
  io.field(b.light_options.beta_signed);
}

template <typename IO>
void visit(IO& io, mg_idl_BatchResult& r) {
  io.field(r.worker_id);
  io.field(r.protocol);
  io.field(r.session);
  io.field(r.batch_id);
  io.field(r.attempt);
  io.field(r.ok);
  io.field(r.error);
  io.field(r.stand_in);
  io.sequence(r.creatures, [](auto& cio, mg_idl_CreatureResult& c) {
    cio.field(c.item);
    cio.field(c.fitness);
    cio.field(c.valid);
    cio.field(c.failure);
    cio.field(c.detail);
    cio.field(c.steps);
    cio.field(c.settle_steps);
    cio.field(c.bodies);
    cio.field(c.state_digest_high);
    cio.field(c.state_digest_low);
  });
  io.field(r.wall_ns);
  io.field(r.eval_ns);
}

template <typename IO>
void visit(IO& io, mg_idl_GroundStatus& g) {
  io.field(g.experiment);
  io.field(g.ground);
  io.field(g.experiment_name);
  io.field(g.state);
  io.field(g.tournaments);
  io.field(g.tournaments_total);
  io.field(g.evaluated);
  io.field(g.valid);
  io.field(g.best);
  io.field(g.mean);
  io.field(g.message);
}

template <typename IO>
void visit(IO& io, mg_idl_PromotionEvent& e) {
  io.field(e.experiment);
  io.field(e.pool);
  io.field(e.ground);
  io.sequence(e.creatures, [](auto& cio, mg_idl_PromotedCreature& c) {
    cio.field(c.id);
    cio.field(c.fitness);
    cio.octets(c.genome);
  });
}

template <typename IO>
void visit(IO& io, mg_idl_CoordinatorStatus& c) {
  io.field(c.session);
  io.field(c.host);
  io.field(c.pid);
  io.field(c.version);
  io.field(c.protocol);
  io.field(c.secured);
  for (std::uint64_t* v : {&c.participants_refused, &c.workers_seen, &c.workers_lost, &c.batches_created,
                           &c.batches_completed, &c.batches_reissued, &c.results_foreign, &c.results_duplicate,
                           &c.results_late, &c.results_malformed, &c.transport_problems, &c.evaluations}) {
    io.field(*v);
  }
  io.sequence(c.rejected, [](auto& rio, mg_idl_RejectionCount& r) {
    rio.field(r.message);
    rio.field(r.kind);
    rio.field(r.count);
  });
}

template <typename IO>
void visit(IO& io, mg_idl_Submission& s) {
  io.field(s.request_id);
  io.field(s.submitter);
  io.field(s.topology_name);
  io.field(s.topology);
}

template <typename IO>
void visit(IO& io, mg_idl_SubmissionReply& r) {
  io.field(r.request_id);
  io.field(r.accepted);
  io.field(r.message);
  io.field(r.experiment);
  io.sequence(r.grounds, kScalar);
}

template <typename IO>
void visit(IO& io, mg_idl_CancelRequest& c) {
  io.field(c.request_id);
  io.field(c.submitter);
  io.field(c.experiment);
}

template <typename IO>
void visit(IO& io, mg_idl_CancelReply& r) {
  io.field(r.request_id);
  io.field(r.accepted);
  io.field(r.message);
}

}  // namespace mg::fuzz
