// The order of removals on a blocking graph (blocking_graph.h), on toy graphs
// with known answers: a chain, a ring around the target, a cycle that
// monotone removal cannot break (it needs a buffer), fixed objects; and the
// portable seeded shuffle (random.h) that search decisions use.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "rsc/common/random.h"
#include "rsc/search/blocking_graph.h"

namespace rsc {
namespace {

AccessOption way(std::vector<int> blockers) {
  AccessOption a;
  a.blockers = std::move(blockers);
  return a;
}

BlockingGraph graphOf(std::vector<std::vector<AccessOption>> options) {
  BlockingGraph g;
  g.fixed.assign(options.size(), 0);
  g.options = std::move(options);
  return g;
}

// Each object's chosen option has every blocker earlier in the order.
void expectConsistent(const BlockingGraph& g, const RemovalPlan& p, int target) {
  ASSERT_EQ(p.order.size(), p.option.size());
  ASSERT_FALSE(p.order.empty());
  EXPECT_EQ(p.order.back(), target);
  for (std::size_t k = 0; k < p.order.size(); ++k) {
    const int o = p.order[k];
    ASSERT_GE(p.option[k], 0);
    for (int b : g.options[o][p.option[k]].blockers) {
      const auto at = std::find(p.order.begin(), p.order.end(), b);
      ASSERT_NE(at, p.order.end()) << "blocker " << b << " of " << o << " is never moved";
      EXPECT_LT(at - p.order.begin(), static_cast<long>(k))
          << "blocker " << b << " moves after " << o;
    }
  }
}

TEST(BlockingGraph, ChainIsRemovedFromItsFreeEndToTheTarget) {
  // 0 (target) <- 1 <- 2 <- 3 (free); 4 and 5 stand apart.
  const BlockingGraph g =
      graphOf({{way({1})}, {way({2})}, {way({3})}, {way({})}, {way({})}, {way({})}});
  std::mt19937_64 rng(1);
  const auto p = planRemovals(g, 0, rng);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->order, (std::vector<int>{3, 2, 1, 0}));
  expectConsistent(g, *p, 0);
}

TEST(BlockingGraph, RingAroundTheTargetOpensTheCheapestSide) {
  // Target 0 in a ring 1..4; its four side grasps each need one ring
  // object gone, but 1, 2 and 3 are themselves pinned by outer objects
  // (5, 6 + 7, 8) and only 4 is free: the minimum moves 4 alone. The first
  // option in the list is not the cheapest (1 needs 5 too).
  const BlockingGraph g = graphOf({{way({1}), way({2}), way({3}), way({4})},
                                   {way({5})},
                                   {way({6, 7})},
                                   {way({8})},
                                   {way({})},
                                   {way({})},
                                   {way({})},
                                   {way({})},
                                   {way({})}});
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    std::mt19937_64 rng(seed);
    RemovalSearchStats stats;
    const auto p = planRemovals(g, 0, rng, 20000, &stats);
    ASSERT_TRUE(p.has_value()) << "seed " << seed;
    EXPECT_EQ(p->order, (std::vector<int>{4, 0})) << "seed " << seed;
    EXPECT_TRUE(stats.exhausted);
    expectConsistent(g, *p, 0);
  }
}

TEST(BlockingGraph, FewestObjectsOverallNotFewestDirectBlockers) {
  // Option 0 of the target needs 1 object (1) that needs three more
  // (2, 3, 4); option 1 needs two free ones (5, 6): 3 moves beat 5.
  const BlockingGraph g = graphOf({{way({1}), way({5, 6})},
                                   {way({2, 3, 4})},
                                   {way({})},
                                   {way({})},
                                   {way({})},
                                   {way({})},
                                   {way({})}});
  std::mt19937_64 rng(7);
  const auto p = planRemovals(g, 0, rng);
  ASSERT_TRUE(p.has_value());
  ASSERT_EQ(p->order.size(), 3u);
  EXPECT_EQ(p->order.back(), 0);
  expectConsistent(g, *p, 0);
}

TEST(BlockingGraph, CycleThatNeedsABufferHasNoMonotoneOrder) {
  // 0 needs 1 gone; 1 can only be taken once 2 is gone and 2 only once 1
  // is: each must move before the other (one of them would have to be
  // parked and moved twice).
  BlockingGraph g = graphOf({{way({1})}, {way({2})}, {way({1})}});
  std::mt19937_64 rng(1);
  RemovalSearchStats stats;
  EXPECT_FALSE(planRemovals(g, 0, rng, 20000, &stats).has_value());
  EXPECT_TRUE(stats.exhausted);
  // A second way to take 2 (free) breaks the cycle.
  g.options[2].push_back(way({}));
  const auto p = planRemovals(g, 0, rng);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->order, (std::vector<int>{2, 1, 0}));
  EXPECT_EQ(p->option[0], 1);
  expectConsistent(g, *p, 0);
}

TEST(BlockingGraph, FixedObjectsAndObjectsWithoutAWayAreNeverRemoved) {
  // 0's first way needs 1 (fixed), its second 2 (no way to take it), its
  // third 3 then 4.
  BlockingGraph g = graphOf({{way({1}), way({2}), way({3})}, {way({})}, {}, {way({4})}, {way({})}});
  g.fixed[1] = 1;
  std::mt19937_64 rng(1);
  const auto p = planRemovals(g, 0, rng);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->order, (std::vector<int>{4, 3, 0}));
  EXPECT_EQ(p->option.back(), 2);
  // Without the third way there is none.
  g.options[0].pop_back();
  EXPECT_FALSE(planRemovals(g, 0, rng).has_value());
}

TEST(BlockingGraph, SameSeedSameOrderAmongEqualChoices) {
  // Target 0 with five equally cheap ways (each one free object).
  std::vector<std::vector<AccessOption>> opts{{way({1}), way({2}), way({3}), way({4}), way({5})}};
  for (int i = 0; i < 5; ++i) opts.push_back({way({})});
  const BlockingGraph g = graphOf(opts);
  std::vector<int> firsts;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 a(seed), b(seed);
    const auto pa = planRemovals(g, 0, a), pb = planRemovals(g, 0, b);
    ASSERT_TRUE(pa && pb);
    EXPECT_EQ(pa->order, pb->order);
    EXPECT_EQ(pa->order.size(), 2u);
    firsts.push_back(pa->order.front());
  }
  // The tie is broken by the seed, not always the same way.
  std::sort(firsts.begin(), firsts.end());
  EXPECT_GT(std::unique(firsts.begin(), firsts.end()) - firsts.begin(), 1);
}

TEST(SeededRandom, ShuffleIsTheSameOnEveryLibrary) {
  std::vector<int> v(10);
  std::iota(v.begin(), v.end(), 0);
  std::mt19937_64 rng(42);
  shuffleSeeded(v, rng);
  // Fixed by the algorithm (Fisher-Yates over uniformIndex) and the engine
  // (std::mt19937_64 is specified bit for bit), not by the standard library.
  EXPECT_EQ(v, (std::vector<int>{1, 7, 9, 0, 3, 8, 4, 2, 5, 6}));
  std::vector<int> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(sorted[i], i);
}

TEST(SeededRandom, UniformIndexStaysInRangeAndCoversIt) {
  std::mt19937_64 rng(5);
  std::vector<int> seen(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const auto k = uniformIndex(rng, 7);
    ASSERT_LT(k, 7u);
    ++seen[k];
  }
  for (int c : seen) EXPECT_GT(c, 800);  // 1000 expected each
  const double u = uniform01(rng);
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
}

}  // namespace
}  // namespace rsc
