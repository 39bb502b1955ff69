// Mating operators of Tier-1 evolution (docs/model.md, "Operators"; after
// Sims 1994).
//
// crossover(a, b): the two parents' node lists are aligned by index; one or
// two crossover points in [1, max(|a|, |b|) - 1] switch the source parent,
// starting with `a` (so nodes[0], the root, always comes from `a`). Node i
// of the child is node i of the current source, with its links and
// subnetwork; the child ends where the current source has no node i. The
// global subnetwork comes from either parent with equal odds. Links to
// nodes past the child's end are retargeted to a random node; unreachable
// nodes are removed; stale neural references are repaired.
//
// graft(a, b): `b`'s node graph is appended to `a`'s; one random link of
// `a` (a new random link from a random node of `a` when `a` has none) is
// redirected to a random node of `b`'s copy; vision neurons of `b`'s root
// (allowed only in the root node) are removed from its copy; unreachable
// nodes are removed; the global subnetwork is `a`'s; stale references are
// repaired.
//
// Both return a genome with coherent references whose root is `a`'s root;
// the result may exceed a budget (node count, unrolled parts): the caller
// validates and retries (offspring.h).
#pragma once

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/rng.h"

namespace mg::coordinator {

// REQUIRES: both parents pass validate_genome(parent, budget).
proto::Genome crossover(const proto::Genome& a, const proto::Genome& b, Rng& rng,
                        const proto::GenomeBudget& budget);
proto::Genome graft(const proto::Genome& a, const proto::Genome& b, Rng& rng,
                    const proto::GenomeBudget& budget);

}  // namespace mg::coordinator
