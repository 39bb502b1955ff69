// unroll(): part counts and per-part fields counted by hand on small graphs.
#include "proto/genome/unroll.h"

#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace mg::proto {
namespace {

// A genome of `limits.size()` nodes with the given recursion limits and no
// links; brains are irrelevant to unrolling.
Genome nodes_with_limits(const std::vector<int>& limits) {
  Genome g;
  for (int limit : limits) {
    Node n;
    n.recursion_limit = limit;
    g.nodes.push_back(n);
  }
  return g;
}

Link& add_link(Genome& g, int from, int to) {
  Link l;
  l.child = static_cast<std::uint16_t>(to);
  auto& links = g.nodes[static_cast<std::size_t>(from)].links;
  links.push_back(l);
  return links.back();
}

std::vector<int> node_sequence(const std::vector<UnrolledPart>& parts) {
  std::vector<int> out;
  for (const auto& p : parts) out.push_back(p.node);
  return out;
}
std::vector<int> parent_sequence(const std::vector<UnrolledPart>& parts) {
  std::vector<int> out;
  for (const auto& p : parts) out.push_back(p.parent);
  return out;
}

TEST(Unroll, SingleNodeIsOneRootPart) {
  Genome g = nodes_with_limits({1});
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 1u);
  EXPECT_EQ((*r)[0].node, 0);
  EXPECT_EQ((*r)[0].parent, -1);
  EXPECT_EQ((*r)[0].parent_link, -1);
  EXPECT_FALSE((*r)[0].mirrored);
  EXPECT_EQ((*r)[0].scale, 1.0);
  EXPECT_EQ((*r)[0].depth, 0);
}

TEST(Unroll, RootSelfLoopWithLimitThreeGivesChainOfThree) {
  Genome g = nodes_with_limits({3});
  add_link(g, 0, 0);
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  // root (count 1) -> copy (2) -> copy (3); a fourth would exceed the limit.
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(parent_sequence(*r), (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ((*r)[2].depth, 2);
  EXPECT_EQ((*r)[2].parent_link, 0);
}

TEST(Unroll, SegmentChainGrowsTerminalFootOnlyOnLastSegment) {
  // node 0 body (limit 1) -> node 1 segment (limit 4, self-loop, then a
  // terminal-only link to node 2 foot).
  Genome g = nodes_with_limits({1, 4, 1});
  add_link(g, 0, 1);
  add_link(g, 1, 1);
  add_link(g, 1, 2).terminal_only = true;
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  // body, seg(1), seg(2), seg(3), seg(4) - only seg(4) has count == limit,
  // so only it grows the foot: 1 + 4 + 1 = 6 parts.
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 1, 1, 1, 1, 2}));
  EXPECT_EQ(parent_sequence(*r), (std::vector<int>{-1, 0, 1, 2, 3, 4}));
  EXPECT_EQ((*r)[5].parent_link, 1);
}

TEST(Unroll, TerminalOnlyLinkOfAnUnrepeatedNodeNeedsCountEqualToLimit) {
  // Root limit 3 but nothing repeats it: its count stays 1 != 3, so its
  // terminal-only link is never followed; the ordinary link is.
  Genome g = nodes_with_limits({3, 1, 1});
  add_link(g, 0, 1).terminal_only = true;
  add_link(g, 0, 2);
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 2}));
  EXPECT_EQ((*r)[1].parent_link, 1);

  // With limit 1 every part of the node is its last repetition.
  g.nodes[0].recursion_limit = 1;
  r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 1, 2}));
}

TEST(Unroll, TerminalOnlySelfLoopIsNeverFollowed) {
  // At the last repetition the self-loop's child is at its limit already.
  Genome g = nodes_with_limits({2});
  add_link(g, 0, 0).terminal_only = true;
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size(), 1u);
}

TEST(Unroll, TwoLinksToTheSameNodeGrowTwoSubtrees) {
  // root -> A twice; A (limit 2) has a self-loop: each branch is A, A.
  Genome g = nodes_with_limits({1, 2});
  add_link(g, 0, 1);
  add_link(g, 0, 1);
  add_link(g, 1, 1);
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  // Pre-order: root, A, A (first branch), A, A (second branch).
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 1, 1, 1, 1}));
  EXPECT_EQ(parent_sequence(*r), (std::vector<int>{-1, 0, 1, 0, 3}));
  EXPECT_EQ((*r)[1].parent_link, 0);
  EXPECT_EQ((*r)[3].parent_link, 1);
}

TEST(Unroll, TwoNodesPointingAtEachOtherAlternateUntilALimit) {
  // A (limit 2) <-> B (limit 3): A B A B, then A is at its limit.
  Genome g = nodes_with_limits({2, 3});
  add_link(g, 0, 1);
  add_link(g, 1, 0);
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 1, 0, 1}));
  EXPECT_EQ(parent_sequence(*r), (std::vector<int>{-1, 0, 1, 2}));
}

TEST(Unroll, MutualRecursionWithSelfLoopCountedByHand) {
  // A (limit 2): links [A, B]; B (limit 2): links [A].
  // A1 -> A2 (a=2) -> B (b=1) -> A? a=2, no.
  // A1 -> B (b=1) -> A (a=2) -> A? no; -> B (b=2) -> A? a=2, no.
  Genome g = nodes_with_limits({2, 2});
  add_link(g, 0, 0);
  add_link(g, 0, 1);
  add_link(g, 1, 0);
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 0, 1, 1, 0, 1}));
  EXPECT_EQ(parent_sequence(*r), (std::vector<int>{-1, 0, 1, 0, 3, 4}));
  EXPECT_EQ((*r)[5].depth, 3);
}

TEST(Unroll, CountsArePerPathNotGlobal) {
  // root (limit 1) -> A (limit 1) through three links: three sibling As,
  // although A may appear only once on any one path.
  Genome g = nodes_with_limits({1, 1});
  for (int i = 0; i < 3; ++i) add_link(g, 0, 1);
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(node_sequence(*r), (std::vector<int>{0, 1, 1, 1}));
}

TEST(Unroll, MirroredIsParityOfReflectingLinksOnThePath) {
  // root -r-> A -r-> B -> C ; A -> D ; root -> E
  Genome g = nodes_with_limits({1, 1, 1, 1, 1, 1});
  add_link(g, 0, 1).reflect = true;
  add_link(g, 0, 5);
  add_link(g, 1, 2).reflect = true;
  add_link(g, 1, 4);
  add_link(g, 2, 3);
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  // Pre-order: root, A, B, C, D, E.
  ASSERT_EQ(node_sequence(*r), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_FALSE((*r)[0].mirrored);
  EXPECT_TRUE((*r)[1].mirrored);   // one reflection (its own link)
  EXPECT_FALSE((*r)[2].mirrored);  // two
  EXPECT_FALSE((*r)[3].mirrored);  // two (C's link does not reflect)
  EXPECT_TRUE((*r)[4].mirrored);   // one (inherited from A)
  EXPECT_FALSE((*r)[5].mirrored);  // none
}

TEST(Unroll, ScaleIsTheProductAlongThePath) {
  // root -0.5-> A -0.5-> B -2-> C, root -1.5-> D
  Genome g = nodes_with_limits({1, 1, 1, 1, 1});
  add_link(g, 0, 1).scale = 0.5;
  add_link(g, 0, 4).scale = 1.5;
  add_link(g, 1, 2).scale = 0.5;
  add_link(g, 2, 3).scale = 2.0;
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(node_sequence(*r), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ((*r)[1].scale, 0.5);
  EXPECT_DOUBLE_EQ((*r)[2].scale, 0.25);
  EXPECT_DOUBLE_EQ((*r)[3].scale, 0.5);
  EXPECT_DOUBLE_EQ((*r)[4].scale, 1.5);
}

TEST(Unroll, SelfLoopScaleCompounds) {
  Genome g = nodes_with_limits({4});
  add_link(g, 0, 0).scale = 0.5;
  auto r = unroll(g, 32);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 4u);
  EXPECT_DOUBLE_EQ((*r)[3].scale, 0.125);  // 0.5^3
}

TEST(Unroll, ExactBudgetPassesOneLessFails) {
  // root (limit 3) with two self-loops: 1 + 2 + 4 = 7 parts.
  Genome g = nodes_with_limits({3});
  add_link(g, 0, 0);
  add_link(g, 0, 0);
  auto r = unroll(g, 7);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size(), 7u);
  r = unroll(g, 6);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kOverBudget);
  EXPECT_NE(r.status().message().find("max_parts"), std::string::npos);
  EXPECT_NE(r.status().message().find("6"), std::string::npos);
}

TEST(Unroll, ExponentialGraphAbortsWithinBudget) {
  // 12 nodes, each with a huge recursion limit and six links to every node
  // in turn: the full tree would have more parts than atoms in the universe.
  // Unrolling must stop as soon as the budget is passed.
  Genome g = nodes_with_limits(std::vector<int>(12, 1'000'000));
  for (int n = 0; n < 12; ++n) {
    for (int k = 0; k < 6; ++k) add_link(g, n, (n + k) % 12);
  }
  auto r = unroll(g, 32);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kOverBudget);
  // A large budget is still bounded by the budget, not the graph.
  r = unroll(g, 200'000);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kOverBudget);
}

TEST(Unroll, HugeBudgetOnSmallGraphCostsOnlyTheParts) {
  Genome g = nodes_with_limits({2});
  add_link(g, 0, 0);
  auto r = unroll(g, std::numeric_limits<int>::max());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->size(), 2u);
}

TEST(Unroll, NonPositiveBudgetIsOverBudget) {
  Genome g = nodes_with_limits({1});
  auto r = unroll(g, 0);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kOverBudget);
}

TEST(Unroll, ParentsPrecedeChildrenAndDepthIsParentDepthPlusOne) {
  Genome g = nodes_with_limits({2, 3, 1});
  add_link(g, 0, 1);
  add_link(g, 0, 0);
  add_link(g, 1, 2);
  add_link(g, 1, 1);
  add_link(g, 2, 0);
  auto r = unroll(g, 1000);
  ASSERT_TRUE(r.ok());
  for (std::size_t i = 1; i < r->size(); ++i) {
    const auto& p = (*r)[i];
    ASSERT_GE(p.parent, 0);
    ASSERT_LT(p.parent, static_cast<int>(i));
    const auto& parent = (*r)[static_cast<std::size_t>(p.parent)];
    EXPECT_EQ(p.depth, parent.depth + 1);
    const auto& link = g.nodes[static_cast<std::size_t>(parent.node)]
                           .links[static_cast<std::size_t>(p.parent_link)];
    EXPECT_EQ(link.child, p.node);
  }
  // Same genome, same parts.
  auto again = unroll(g, 1000);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(node_sequence(*again), node_sequence(*r));
  EXPECT_EQ(parent_sequence(*again), parent_sequence(*r));
}

}  // namespace
}  // namespace mg::proto
