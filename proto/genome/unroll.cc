#include "proto/genome/unroll.h"

#include <algorithm>
#include <cstddef>
#include <string>

#include "proto/assert.h"

namespace mg::proto {
namespace {

constexpr int kReserveParts = 64;

// One part on the current root-to-part path and the next link to try.
struct Frame {
  int part = 0;
  std::size_t next_link = 0;
};

Status budget_error(int max_parts) {
  return Status::over_budget("genome: unrolls to more than " + std::to_string(max_parts) +
                             " parts (budget max_parts)");
}

}  // namespace

Result<std::vector<UnrolledPart>> unroll(const Genome& genome, int max_parts) {
  MG_ASSERT(!genome.nodes.empty(), "unroll of a genome without nodes");
  if (max_parts < 1) return budget_error(max_parts);

  std::vector<UnrolledPart> parts;
  // The budget may be large while the body is small: reserve a little only.
  parts.reserve(static_cast<std::size_t>(std::min(max_parts, kReserveParts)));
  // on_path[n]: how many parts of node n lie on the path from the root to
  // the part on top of the stack (that part included).
  std::vector<int> on_path(genome.nodes.size(), 0);
  std::vector<Frame> stack;

  parts.push_back(UnrolledPart{});
  on_path[0] = 1;
  stack.push_back(Frame{0, 0});

  // Iterative pre-order walk: every iteration either grows one part or
  // advances past one link, so the work is at most max_parts * links per node.
  while (!stack.empty()) {
    Frame& top = stack.back();
    const UnrolledPart here = parts[static_cast<std::size_t>(top.part)];
    const Node& node = genome.nodes[static_cast<std::size_t>(here.node)];
    if (top.next_link >= node.links.size()) {
      --on_path[static_cast<std::size_t>(here.node)];
      stack.pop_back();
      continue;
    }
    const std::size_t link_index = top.next_link++;
    const Link& link = node.links[link_index];
    MG_ASSERT(link.child < genome.nodes.size(), "link child out of range (validate first)");
    const Node& child = genome.nodes[link.child];
    MG_ASSERT(child.recursion_limit >= 1 && node.recursion_limit >= 1,
              "recursion_limit below 1 (validate first)");

    if (link.terminal_only && on_path[static_cast<std::size_t>(here.node)] != node.recursion_limit) {
      continue;
    }
    if (on_path[link.child] >= child.recursion_limit) continue;

    if (static_cast<int>(parts.size()) >= max_parts) return budget_error(max_parts);
    UnrolledPart grown;
    grown.node = static_cast<int>(link.child);
    grown.parent = top.part;
    grown.parent_link = static_cast<int>(link_index);
    grown.mirrored = here.mirrored != link.reflect;
    grown.scale = here.scale * link.scale;
    grown.depth = here.depth + 1;
    parts.push_back(grown);
    ++on_path[link.child];
    // `top` may dangle after this push; it is not used again in this iteration.
    stack.push_back(Frame{static_cast<int>(parts.size()) - 1, 0});
  }
  return parts;
}

}  // namespace mg::proto
