#pragma once
// The blocking graph of dense clutter (issue 25): for each object, the ways
// to take it (a grasp and an IK solution) and, per way, the objects in the
// way of it, found geometrically (the arm at the grasp and on its straight
// approach, the lifted object, what rests on it) without an RRT. The order
// of removals is searched on this graph, as target-retrieval planners do:
// the smallest set of objects to move before the target can be taken, each
// taken only once the objects in its way are gone. Motion planning then
// follows that order (search.h, rsc_rounds.cpp: the lazy planner).
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace rsc {

struct AccessOption {
  std::vector<int> blockers;  // objects that must be gone first
  int grasp = -1;
  int tag = -1;  // the caller's (an index into its own option records)
};

struct BlockingGraph {
  // Per object, its options; an object without any cannot be taken.
  std::vector<std::vector<AccessOption>> options;
  // Per object: 1 when it may not be moved (moved already, or fixed).
  std::vector<char> fixed;
};

struct RemovalPlan {
  // Objects in the order they are moved, the target last.
  std::vector<int> order;
  // Per entry of `order`, the index of the option it is taken by.
  std::vector<int> option;
};

struct RemovalSearchStats {
  int nodes = 0;
  bool exhausted = false;  // the whole search space was seen (the answer is a minimum)
};

// The smallest set of objects to remove before `target` (found by a
// branch-and-bound depth-first search over the option choices, at most
// `max_nodes` nodes; options with fewer new objects first, ties in a seeded
// random order), ordered so that each object's chosen option has every
// blocker earlier (a topological order, ties by the objects' indices).
// nullopt when no choice of options avoids fixed objects and cycles (two
// objects each in the other's way: monotone removal cannot do it, one of
// them needs a buffer and a second move).
std::optional<RemovalPlan> planRemovals(const BlockingGraph& graph, int target,
                                        std::mt19937_64& rng, int max_nodes = 20000,
                                        RemovalSearchStats* stats = nullptr);

}  // namespace rsc
