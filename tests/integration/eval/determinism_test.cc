// Evaluation is a pure function of (genome, task, physics, env seed): for
// 100 random genomes and every task, the same state digest and fitness bits
// twice in this process and in a second process (a fork()ed child that
// evaluates before this process has touched ODE and sends its results
// through a pipe).
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "proto/genome/random_genome.h"
#include "proto/rng.h"
#include "worker/eval/evaluate.h"

namespace mg::worker {
namespace {

constexpr int kGenomes = 100;
constexpr std::uint64_t kSeed = 0x5eed0001;

// What must be bit-identical, packed as plain words for the pipe.
struct Outcome {
  std::uint64_t digest_high = 0, digest_low = 0;
  std::uint64_t fitness_bits = 0;
  std::int64_t steps = 0;
  std::uint64_t valid_and_failure = 0;
  friend bool operator==(const Outcome&, const Outcome&) = default;
};

std::vector<Outcome> evaluate_all() {
  std::vector<Outcome> out;
  proto::TaskSpec task;
  task.eval_seconds = 2.0;
  for (int i = 0; i < kGenomes; ++i) {
    Rng rng(Rng::derive(kSeed, "genome", {static_cast<std::uint64_t>(i)}));
    const proto::Genome g = proto::random_genome(rng);
    for (proto::TaskKind kind : {proto::TaskKind::kWalk, proto::TaskKind::kJump, proto::TaskKind::kLight}) {
      task.kind = kind;
      const std::uint64_t env_seed = Rng::derive(kSeed, "env", {static_cast<std::uint64_t>(i)});
      const proto::EvalResult r = evaluate(g, task, {}, env_seed);
      out.push_back({r.state_digest.high, r.state_digest.low, std::bit_cast<std::uint64_t>(r.fitness), r.steps,
                     (r.valid ? 1u : 0u) | (static_cast<std::uint64_t>(r.failure) << 8)});
    }
  }
  return out;
}

bool write_all(int fd, const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool read_all(int fd, void* data, std::size_t size) {
  auto* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

TEST(EvalDeterminism, SameDigestTwiceInProcessAndInASecondProcess) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0) << std::strerror(errno);
  const pid_t child = fork();
  ASSERT_GE(child, 0) << std::strerror(errno);
  if (child == 0) {
    close(fds[0]);
    const std::vector<Outcome> mine = evaluate_all();
    const bool ok = write_all(fds[1], mine.data(), mine.size() * sizeof(Outcome));
    close(fds[1]);
    _exit(ok ? 0 : 1);
  }
  close(fds[1]);

  const std::vector<Outcome> first = evaluate_all();
  const std::vector<Outcome> second = evaluate_all();
  std::vector<Outcome> theirs(first.size());
  const bool got = read_all(fds[0], theirs.data(), theirs.size() * sizeof(Outcome));
  close(fds[0]);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_TRUE(got);

  ASSERT_EQ(first.size(), static_cast<std::size_t>(3 * kGenomes));
  int valid = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i], second[i]) << "genome " << i / 3 << " task " << i % 3 << " (same process)";
    EXPECT_EQ(first[i], theirs[i]) << "genome " << i / 3 << " task " << i % 3 << " (second process)";
    valid += static_cast<int>(first[i].valid_and_failure & 1u);
  }
  // The comparison is not vacuous: most creatures simulate to the end, and
  // different creatures end in different states. (The three tasks of one
  // random genome share a trajectory: only a creature with vision neurons
  // moves differently when a light is present.)
  EXPECT_GT(valid, 2 * kGenomes);
  std::set<std::pair<std::uint64_t, std::uint64_t>> distinct;
  for (const Outcome& o : first) distinct.insert({o.digest_high, o.digest_low});
  EXPECT_GT(distinct.size(), static_cast<std::size_t>(kGenomes * 9 / 10));
  std::printf("determinism: %zu evaluations, %d valid, identical in both runs and both processes\n",
              first.size(), valid);
}

}  // namespace
}  // namespace mg::worker
