// Rng: an explicit, counter-based random stream.
//
// Every random draw in morphogrid comes from an Rng object passed by the
// caller; there is no global generator and nothing is seeded from time.
// A stream is identified by a 64-bit key, usually derived from the
// (experiment seed, ground, round, purpose) tuple with Rng::derive(); its
// whole state is (key, counter), so it can be stored and resumed exactly.
//
// Output n of a stream is SplitMix64's finaliser applied to key + n * gamma:
// a pure function of (key, n), identical on every platform and build. The
// distributions below are implemented here (not std::*_distribution, whose
// output is implementation-defined) so that a stream gives the same numbers
// everywhere.
//
// Thread rules: an Rng is a plain value; do not share one between threads.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string_view>

namespace mg {

struct RngState {
  std::uint64_t key = 0;
  std::uint64_t counter = 0;
  friend bool operator==(const RngState&, const RngState&) = default;
};

class Rng {
 public:
  explicit Rng(std::uint64_t key) : state_{key, 0} {}
  explicit Rng(RngState state) : state_(state) {}

  // A key derived from a parent key and a list of integer parts, e.g.
  // Rng::derive(experiment_seed, {ground, round, kPurposeTournaments}).
  static std::uint64_t derive(std::uint64_t parent, std::initializer_list<std::uint64_t> parts);
  // A key for a named purpose, so call sites read as words, not numbers.
  static std::uint64_t derive(std::uint64_t parent, std::string_view purpose,
                              std::initializer_list<std::uint64_t> parts = {});

  // A child stream: independent of this one, does not advance it.
  Rng child(std::string_view purpose, std::initializer_list<std::uint64_t> parts = {}) const {
    return Rng(derive(state_.key, purpose, parts));
  }

  // (Inline: the GA draws millions per run, most through bernoulli().)
  std::uint64_t next_u64() {
    const std::uint64_t n = state_.counter++;
    return mix64(state_.key + (n + 1) * kGamma);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi). REQUIRES: lo <= hi.
  double uniform(double lo, double hi);
  // Uniform integer in [0, n). REQUIRES: n > 0. Unbiased (rejection sampling).
  std::uint64_t below(std::uint64_t n);
  // Uniform integer in [lo, hi] inclusive. REQUIRES: lo <= hi.
  int range(int lo, int hi);
  // Standard normal deviate (Box-Muller; draws two uniforms per call).
  double normal();
  // True with probability p (p outside [0,1] is clamped).
  bool bernoulli(double p) {
    if (p <= 0.0) return false;
    if (p >= 1.0) return true;
    return uniform() < p;
  }

  const RngState& state() const { return state_; }

  // SplitMix64's finaliser and its increment.
  static constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;
  static constexpr std::uint64_t mix64(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  RngState state_;
};

}  // namespace mg
