// Multi-goal RRT-Connect in point worlds with disc obstacles: validity of the
// returned path (re-checked independently), bit-exact determinism, multi-goal
// behaviour, failure reporting, iteration limits and constrained planning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "rsc/motion/motion_planner.h"

namespace rsc {
namespace {

struct Disc {
  Eigen::Vector2d c;
  double r;
};

// Free space of the unit square minus discs; `shrink` makes the obstacles
// smaller (for the fine independent check below).
struct DiscWorld {
  std::vector<Disc> discs;
  // Annulus obstacles: r_in < |x - c| < r_out is blocked.
  std::vector<std::pair<Disc, double>> rings;

  bool free(const Eigen::VectorXd& q, double shrink = 0.0) const {
    const Eigen::Vector2d p(q[0], q[1]);
    for (const Disc& d : discs) {
      if ((p - d.c).norm() < d.r - shrink) return false;
    }
    for (const auto& [d, r_out] : rings) {
      const double r = (p - d.c).norm();
      if (r > d.r + shrink && r < r_out - shrink) return false;
    }
    return true;
  }
};

Eigen::VectorXd v2(double x, double y) { return (Eigen::VectorXd(2) << x, y).finished(); }

DiscWorld clutteredWorld() {
  DiscWorld w;
  w.discs = {{{0.5, 0.5}, 0.25}, {{0.2, 0.75}, 0.12}, {{0.78, 0.22}, 0.12}, {{0.85, 0.7}, 0.08}};
  return w;
}

MotionRequest pointRequest(const DiscWorld& world) {
  MotionRequest r;
  r.start = v2(0.05, 0.05);
  r.goals = {v2(0.95, 0.95)};
  r.lower = v2(0, 0);
  r.upper = v2(1, 1);
  r.resolution = 0.01;
  r.is_valid = [world](const Eigen::VectorXd& q) { return world.free(q); };
  return r;
}

bool bitwiseEqual(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    if (std::memcmp(a[i].data(), b[i].data(), sizeof(double) * a[i].size()) != 0) return false;
  }
  return true;
}

// The planner's contract re-implemented here: states a + (b - a) k / n,
// n = ceil(|b - a| / resolution), all valid.
void expectPathValid(const std::vector<Eigen::VectorXd>& path, const MotionRequest& r,
                     const std::string& context) {
  ASSERT_GE(path.size(), 2u) << context;
  for (size_t i = 0; i < path.size(); ++i) {
    EXPECT_TRUE(r.is_valid(path[i])) << context << " waypoint " << i;
    for (int j = 0; j < path[i].size(); ++j) {
      EXPECT_GE(path[i][j], r.lower[j]) << context;
      EXPECT_LE(path[i][j], r.upper[j]) << context;
    }
  }
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / r.resolution)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::VectorXd x = path[i] + d * (static_cast<double>(k) / n);
      if (!r.is_valid(x)) {
        ADD_FAILURE() << context << " segment " << i << " invalid at k=" << k << "/" << n
                      << " x=" << x.transpose();
        return;
      }
    }
  }
}

// Denser than the planner (resolution / 10) against discs shrunk by more
// than the chord sagitta a check spacing h allows (r - sqrt(r^2 - h^2/4)).
void expectPathClearFine(const std::vector<Eigen::VectorXd>& path, const DiscWorld& world,
                         double resolution, const std::string& context) {
  const double shrink = 1e-3;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / (resolution / 10))));
    for (int k = 0; k <= n; ++k) {
      const Eigen::VectorXd x = path[i] + d * (static_cast<double>(k) / n);
      if (!world.free(x, shrink)) {
        ADD_FAILURE() << context << " segment " << i << " penetrates an obstacle at "
                      << x.transpose();
        return;
      }
    }
  }
}

TEST(CheckMotion, ChecksEveryStateAtResolution) {
  std::vector<Eigen::VectorXd> seen;
  const StateValidityFn record = [&](const Eigen::VectorXd& q) {
    seen.push_back(q);
    return true;
  };
  const Eigen::VectorXd a = v2(0, 0), b = v2(0.3, 0.4);  // length 0.5
  EXPECT_TRUE(checkMotion(a, b, record, 0.1));
  // n = 5 sub-segments: 6 states, both ends included.
  ASSERT_EQ(seen.size(), 6u);
  std::vector<double> ts;
  for (const auto& q : seen) ts.push_back(q[0] / 0.3);
  std::sort(ts.begin(), ts.end());
  for (int k = 0; k <= 5; ++k) EXPECT_NEAR(ts[k], k / 5.0, 1e-12);

  // A wall thicker than the resolution is always hit.
  const StateValidityFn wall = [](const Eigen::VectorXd& q) {
    return !(q[0] > 0.5 && q[0] < 0.52);
  };
  EXPECT_FALSE(checkMotion(v2(0, 0), v2(1, 0.3), wall, 0.02));
  EXPECT_TRUE(checkMotion(v2(0, 0), v2(0.45, 0.3), wall, 0.02));
  // Invalid end states are reported even for a zero-length motion.
  EXPECT_FALSE(checkMotion(v2(0.51, 0), v2(0.51, 0), wall, 0.02));

  // Weighted metric: joint 1 counts 10x, so 0.1 in joint 1 needs 10 steps at 0.1.
  seen.clear();
  const Eigen::VectorXd w = v2(1.0, 10.0);
  EXPECT_TRUE(checkMotion(v2(0, 0), v2(0, 0.1), record, 0.1, &w));
  EXPECT_EQ(seen.size(), 11u);
}

TEST(MotionPlanner, FindsValidPathInClutter) {
  const DiscWorld world = clutteredWorld();
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    MotionRequest r = pointRequest(world);
    std::mt19937_64 rng(seed);
    const MotionResult res = planMotion(r, rng);
    const std::string ctx = "seed " + std::to_string(seed);
    ASSERT_TRUE(res.solved) << ctx << ": " << res.failure;
    EXPECT_TRUE(res.failure.empty());
    EXPECT_EQ(res.goal_index, 0);
    EXPECT_GT(res.iterations, 0) << "the straight line is blocked";
    EXPECT_LE(res.iterations, r.max_iterations);
    EXPECT_GT(res.validity_checks, res.iterations);
    ASSERT_GE(res.path.size(), 3u) << ctx << ": a detour needs a via point";
    EXPECT_TRUE(bitwiseEqual({res.path.front()}, {r.start})) << ctx;
    EXPECT_TRUE(bitwiseEqual({res.path.back()}, {r.goals[0]})) << ctx;
    expectPathValid(res.path, r, ctx);
    expectPathClearFine(res.path, world, r.resolution, ctx);
    EXPECT_EQ(firstInvalidSegment(res.path, r.is_valid, r.resolution), -1) << ctx;
  }
}

TEST(MotionPlanner, SameSeedSamePathBitwiseDifferentSeedDifferentPath) {
  const DiscWorld world = clutteredWorld();
  for (bool simplify : {true, false}) {
    MotionRequest r = pointRequest(world);
    r.simplify = simplify;
    std::mt19937_64 rng_a(42);
    const MotionResult a = planMotion(r, rng_a);
    // Unrelated planning in between must not matter (no hidden global RNG).
    std::mt19937_64 other(7);
    const MotionResult c = planMotion(r, other);
    std::mt19937_64 rng_b(42);
    const MotionResult b = planMotion(r, rng_b);
    ASSERT_TRUE(a.solved && b.solved && c.solved) << a.failure << b.failure << c.failure;
    EXPECT_TRUE(bitwiseEqual(a.path, b.path)) << "simplify " << simplify;
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_FALSE(bitwiseEqual(a.path, c.path)) << "simplify " << simplify;
    // Both calls advanced the caller's rng identically.
    EXPECT_EQ(rng_a(), rng_b());
  }
}

// Edge checks in batches (MotionRequest::batch_valid): the same states in the
// same order as one by one (an edge's end, then bisection order), so the
// same paths and check counts; several states per call, the coarsest first.
TEST(MotionPlanner, BatchedEdgeChecksVisitTheSameStatesInTheSameOrder) {
  const DiscWorld world = clutteredWorld();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::vector<Eigen::VectorXd> single, batched;
    MotionRequest r = pointRequest(world);
    r.is_valid = [&](const Eigen::VectorXd& q) {
      single.push_back(q);
      return world.free(q);
    };
    std::mt19937_64 rng_a(seed);
    const MotionResult a = planMotion(r, rng_a);

    MotionRequest rb = pointRequest(world);
    rb.is_valid = [&](const Eigen::VectorXd& q) {
      batched.push_back(q);
      return world.free(q);
    };
    std::size_t calls = 0, largest = 0;
    rb.batch_valid = [&](const Eigen::VectorXd* states, std::size_t count) {
      ++calls;
      largest = std::max(largest, count);
      for (std::size_t i = 0; i < count; ++i) {
        batched.push_back(states[i]);
        if (!world.free(states[i])) return i;
      }
      return count;
    };
    std::mt19937_64 rng_b(seed);
    const MotionResult b = planMotion(rb, rng_b);
    ASSERT_TRUE(a.solved && b.solved) << a.failure << b.failure;
    EXPECT_TRUE(bitwiseEqual(a.path, b.path)) << "seed " << seed;
    EXPECT_EQ(a.validity_checks, b.validity_checks) << "seed " << seed;
    EXPECT_TRUE(bitwiseEqual(single, batched)) << "seed " << seed;
    EXPECT_GT(calls, 0u);
    EXPECT_GT(largest, 1u);
  }
}

TEST(MotionPlanner, SimplifiedPathIsNotLonger) {
  const DiscWorld world = clutteredWorld();
  auto length = [](const std::vector<Eigen::VectorXd>& p) {
    double L = 0;
    for (size_t i = 0; i + 1 < p.size(); ++i) L += (p[i + 1] - p[i]).norm();
    return L;
  };
  double raw_total = 0, simple_total = 0;
  for (unsigned seed = 10; seed < 20; ++seed) {
    MotionRequest r = pointRequest(world);
    r.simplify = false;
    std::mt19937_64 rng1(seed), rng2(seed);
    const MotionResult raw = planMotion(r, rng1);
    r.simplify = true;
    const MotionResult simple = planMotion(r, rng2);
    ASSERT_TRUE(raw.solved && simple.solved) << "seed " << seed;
    // Same RRT (same sampler seed), then shortcuts only remove length.
    EXPECT_LE(length(simple.path), length(raw.path) + 1e-9) << "seed " << seed;
    raw_total += length(raw.path);
    simple_total += length(simple.path);
    expectPathValid(simple.path, r, "seed " + std::to_string(seed));
  }
  EXPECT_LT(simple_total, raw_total);
  // The straight-line distance is 1.27; a shortest detour is below 1.45.
  EXPECT_LT(simple_total / 10, 1.6);
}

TEST(MotionPlanner, DirectConnectionWhenFree) {
  DiscWorld empty;
  MotionRequest r = pointRequest(empty);
  std::mt19937_64 rng(1);
  const MotionResult res = planMotion(r, rng);
  ASSERT_TRUE(res.solved);
  EXPECT_EQ(res.iterations, 0);
  ASSERT_EQ(res.path.size(), 2u);
  // Without the shortcut the RRT runs, and still ends where asked.
  r.try_direct = false;
  const MotionResult res2 = planMotion(r, rng);
  ASSERT_TRUE(res2.solved);
  EXPECT_GE(res2.iterations, 1);
  EXPECT_TRUE(bitwiseEqual({res2.path.back()}, {r.goals[0]}));
}

// Goal 0 sits inside a closed ring (reachable only from inside), goal 1 is
// in the open.
DiscWorld ringWorld() {
  DiscWorld w = clutteredWorld();
  w.discs.pop_back();
  w.rings.push_back({{{0.85, 0.85}, 0.06}, 0.12});
  return w;
}

TEST(MotionPlanner, MultiGoalReachesTheReachableGoal) {
  const DiscWorld world = ringWorld();
  for (unsigned seed : {1u, 2u, 3u}) {
    for (bool reachable_first : {false, true}) {
      MotionRequest r = pointRequest(world);
      const Eigen::VectorXd trapped = v2(0.85, 0.85);
      const Eigen::VectorXd open = v2(0.95, 0.3);
      r.goals = reachable_first ? std::vector<Eigen::VectorXd>{open, trapped}
                                : std::vector<Eigen::VectorXd>{trapped, open};
      std::mt19937_64 rng(seed);
      const MotionResult res = planMotion(r, rng);
      const std::string ctx = "seed " + std::to_string(seed);
      ASSERT_TRUE(res.solved) << ctx << ": " << res.failure;
      EXPECT_EQ(res.goal_index, reachable_first ? 0 : 1) << ctx;
      EXPECT_TRUE(res.invalid_goals.empty());
      EXPECT_TRUE(bitwiseEqual({res.path.back()}, {r.goals[res.goal_index]}));
      expectPathValid(res.path, r, ctx);
    }
  }
}

TEST(MotionPlanner, MultiGoalPicksAmongSeveralAndDropsInvalidOnes) {
  const DiscWorld world = clutteredWorld();
  MotionRequest r = pointRequest(world);
  // Goal 1 is inside the big disc, goal 3 out of bounds.
  r.goals = {v2(0.95, 0.95), v2(0.5, 0.5), v2(0.05, 0.95), v2(1.5, 0.5)};
  std::mt19937_64 rng(3);
  const MotionResult res = planMotion(r, rng);
  ASSERT_TRUE(res.solved) << res.failure;
  EXPECT_EQ(res.invalid_goals, (std::vector<int>{1, 3}));
  EXPECT_TRUE(res.goal_index == 0 || res.goal_index == 2) << res.goal_index;
  EXPECT_TRUE(bitwiseEqual({res.path.back()}, {r.goals[res.goal_index]}));
  expectPathValid(res.path, r, "multi-goal");
}

TEST(MotionPlanner, ReportsInvalidStartAndGoals) {
  const DiscWorld world = clutteredWorld();
  std::mt19937_64 rng(1);
  {
    MotionRequest r = pointRequest(world);
    r.goals = {v2(0.5, 0.5), v2(0.45, 0.55)};
    const MotionResult res = planMotion(r, rng);
    EXPECT_FALSE(res.solved);
    EXPECT_EQ(res.failure, "all goals invalid");
    EXPECT_EQ(res.invalid_goals, (std::vector<int>{0, 1}));
    EXPECT_TRUE(res.path.empty());
    EXPECT_EQ(res.goal_index, -1);
  }
  {
    MotionRequest r = pointRequest(world);
    r.start = v2(0.5, 0.5);
    const MotionResult res = planMotion(r, rng);
    EXPECT_FALSE(res.solved);
    EXPECT_EQ(res.failure, "start invalid");
  }
  {
    MotionRequest r = pointRequest(world);
    r.start = v2(-0.1, 0.5);  // out of bounds
    EXPECT_EQ(planMotion(r, rng).failure, "start invalid");
  }
  {
    MotionRequest r = pointRequest(world);
    r.goals.clear();
    EXPECT_EQ(planMotion(r, rng).failure, "no goals");
  }
}

TEST(MotionPlanner, IterationLimitRespectedAndReported) {
  const DiscWorld world = ringWorld();
  MotionRequest r = pointRequest(world);
  r.goals = {v2(0.85, 0.85)};  // enclosed
  r.max_iterations = 300;
  r.time_limit = 60.0;
  std::mt19937_64 rng(5);
  const MotionResult res = planMotion(r, rng);
  EXPECT_FALSE(res.solved);
  EXPECT_EQ(res.iterations, 300);
  EXPECT_EQ(res.failure, "iteration limit 300 reached");
  EXPECT_TRUE(res.path.empty());
  // Deterministic failure too.
  std::mt19937_64 rng2(5);
  EXPECT_EQ(planMotion(r, rng2).iterations, 300);
}

TEST(MotionPlanner, EveryIterationOfTheBudgetGrowsTheTrees) {
  // From three dimensions on, OMPL's setup draws 100 states through the same
  // sampler (to size its default projection); they once used up the budget,
  // so that 50 iterations planned nothing. Each iteration checks at least
  // one state. A 3-D box with the goal walled in.
  MotionRequest r;
  r.start = Eigen::VectorXd::Constant(3, 0.1);
  r.goals = {Eigen::VectorXd::Constant(3, 0.9)};
  r.lower = Eigen::VectorXd::Zero(3);
  r.upper = Eigen::VectorXd::Ones(3);
  r.is_valid = [](const Eigen::VectorXd& q) {
    const double d = (q - Eigen::VectorXd::Constant(3, 0.9)).norm();
    return d < 0.05 || d > 0.2;  // a shell around the goal
  };
  r.max_iterations = 0;
  std::mt19937_64 rng(5);
  const MotionResult none = planMotion(r, rng);
  EXPECT_EQ(none.iterations, 0);
  r.max_iterations = 50;
  rng.seed(5);
  const MotionResult some = planMotion(r, rng);
  EXPECT_FALSE(some.solved);
  EXPECT_EQ(some.iterations, 50);
  EXPECT_EQ(some.failure, "iteration limit 50 reached");
  EXPECT_GE(some.validity_checks - none.validity_checks, 50);
}

TEST(MotionPlanner, TimeLimitIsASafetyNet) {
  const DiscWorld world = ringWorld();
  MotionRequest r = pointRequest(world);
  r.goals = {v2(0.85, 0.85)};
  r.max_iterations = 1000000000;
  r.time_limit = 0.2;
  std::mt19937_64 rng(5);
  const MotionResult res = planMotion(r, rng);
  EXPECT_FALSE(res.solved);
  EXPECT_EQ(res.failure.rfind("time limit 0.2 s reached", 0), 0u) << res.failure;
  EXPECT_LT(res.seconds, 5.0);
}

TEST(MotionPlanner, SixDimensionalSpheres) {
  // Hyperspheres in [0, 1]^6 between two corners.
  const int dim = 6;
  std::vector<std::pair<Eigen::VectorXd, double>> spheres;
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> u(0.2, 0.8);
  for (int i = 0; i < 12; ++i) {
    Eigen::VectorXd c(dim);
    for (int j = 0; j < dim; ++j) c[j] = u(gen);
    spheres.emplace_back(c, 0.2);
  }
  spheres.emplace_back(Eigen::VectorXd::Constant(dim, 0.5), 0.3);  // blocks the diagonal
  MotionRequest r;
  r.start = Eigen::VectorXd::Constant(dim, 0.05);
  r.goals = {Eigen::VectorXd::Constant(dim, 0.95)};
  r.lower = Eigen::VectorXd::Zero(dim);
  r.upper = Eigen::VectorXd::Ones(dim);
  r.resolution = 0.02;
  r.joint_weights = (Eigen::VectorXd(dim) << 1, 1, 1, 2, 2, 2).finished();
  r.is_valid = [spheres](const Eigen::VectorXd& q) {
    for (const auto& [c, rad] : spheres) {
      if ((q - c).norm() < rad) return false;
    }
    return true;
  };
  ASSERT_TRUE(r.is_valid(r.start) && r.is_valid(r.goals[0]));
  std::mt19937_64 rng(9);
  const MotionResult res = planMotion(r, rng);
  ASSERT_TRUE(res.solved) << res.failure;
  EXPECT_EQ(firstInvalidSegment(res.path, r.is_valid, r.resolution, &*r.joint_weights), -1);
  std::mt19937_64 rng2(9);
  EXPECT_TRUE(bitwiseEqual(res.path, planMotion(r, rng2).path));
}

TEST(MotionPlanner, ConstrainedToCircleByRetraction) {
  // States on the unit circle (retraction = normalisation); a disc blocks the
  // top of the circle, so the path from (1, 0) to (-1, 0) goes round the bottom.
  MotionRequest r;
  r.start = v2(1, 0);
  r.goals = {v2(-1, 0)};
  r.lower = v2(-1.5, -1.5);
  r.upper = v2(1.5, 1.5);
  r.resolution = 0.02;
  const Eigen::Vector2d block(0, 1);
  r.is_valid = [block](const Eigen::VectorXd& q) {
    return (Eigen::Vector2d(q[0], q[1]) - block).norm() >= 0.3;
  };
  r.project = [](Eigen::VectorXd& q) {
    const double n = q.norm();
    if (n < 1e-6) return false;
    q /= n;
    return true;
  };
  for (unsigned seed : {1u, 2u}) {
    std::mt19937_64 rng(seed);
    const MotionResult res = planMotion(r, rng);
    ASSERT_TRUE(res.solved) << res.failure;
    ASSERT_GE(res.path.size(), 10u) << "densified";
    double min_y = 1;
    for (size_t i = 0; i < res.path.size(); ++i) {
      EXPECT_NEAR(res.path[i].norm(), 1.0, 1e-12) << "waypoint " << i << " off the circle";
      min_y = std::min(min_y, res.path[i][1]);
    }
    EXPECT_LT(min_y, -0.9) << "went round the bottom";
    for (size_t i = 0; i + 1 < res.path.size(); ++i) {
      EXPECT_LE((res.path[i + 1] - res.path[i]).norm(), 2 * r.resolution * 1.0001)
          << "segment " << i;
    }
    EXPECT_EQ(firstInvalidSegment(res.path, r.is_valid, r.resolution), -1);
    std::mt19937_64 rng2(seed);
    EXPECT_TRUE(bitwiseEqual(res.path, planMotion(r, rng2).path));
  }
}

// A joint that is heavy in the metric (joint_weights: a mobile base) costs
// more: of two goals, the direct try takes the one reached by the lighter
// joint, and an RRT path is shortcut towards moving it less. Checked states
// stay spaced by spacing_weights: a joint made light in the metric is not
// checked more coarsely, so a thin wall across it is still seen.
TEST(MotionPlanner, JointWeightsAreTheCostSpacingWeightsTheChecks) {
  // Binary fractions, so that the segment counts are exact.
  DiscWorld empty;
  MotionRequest r = pointRequest(empty);
  r.start = v2(0.125, 0.125);
  // x ("the base") 0.375 away, y ("the arm") 0.625 away.
  r.goals = {v2(0.5, 0.125), v2(0.125, 0.75)};
  r.l1_spacing = true;
  r.resolution = 0.0625;
  std::mt19937_64 rng(1);
  r.joint_weights = v2(1, 1);
  EXPECT_EQ(planMotion(r, rng).goal_index, 0);
  // Base weight 2: the x goal is 0.75 away in the metric, the y goal 0.625.
  r.joint_weights = v2(2, 1);
  r.spacing_weights = v2(1, 1);
  const MotionResult heavy = planMotion(r, rng);
  ASSERT_TRUE(heavy.solved);
  EXPECT_EQ(heavy.goal_index, 1);
  EXPECT_EQ(heavy.iterations, 0);
  // Spaced by the spacing weights: 10 segments of 0.0625 (the start, both
  // goals, then the goal again and 9 states in between, and the start once
  // more when the path is completed), not 20 as the metric would space them.
  EXPECT_EQ(heavy.validity_checks, 1 + 2 + 1 + 9 + 1);

  // A wall across x from 0.45 to 0.55: with x light in the metric (0.01)
  // it is still checked every 0.0625 of its spacing weight.
  MotionRequest w = pointRequest(empty);
  w.start = v2(0.125, 0.5);
  w.goals = {v2(0.875, 0.5)};
  w.is_valid = [](const Eigen::VectorXd& q) { return !(q[0] > 0.45 && q[0] < 0.55); };
  w.l1_spacing = true;
  w.resolution = 0.0625;
  w.max_iterations = 200;
  w.joint_weights = v2(0.01, 1);
  std::mt19937_64 rng2(1);
  // Without spacing weights the metric spaces the checks: 0.75 of x is
  // 0.0075 < resolution, one segment, and the wall is jumped.
  EXPECT_TRUE(planMotion(w, rng2).solved);
  w.spacing_weights = v2(1, 1);
  const MotionResult blocked = planMotion(w, rng2);
  EXPECT_FALSE(blocked.solved);
  EXPECT_NE(blocked.failure.find("iteration limit"), std::string::npos) << blocked.failure;
}

TEST(MotionPlanner, MalformedRequestsThrow) {
  const DiscWorld world = clutteredWorld();
  std::mt19937_64 rng(1);
  {
    MotionRequest r = pointRequest(world);
    r.goals = {Eigen::VectorXd::Zero(3)};
    EXPECT_THROW(planMotion(r, rng), std::invalid_argument);
  }
  {
    MotionRequest r = pointRequest(world);
    r.upper[0] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(planMotion(r, rng), std::invalid_argument);
  }
  {
    MotionRequest r = pointRequest(world);
    r.resolution = 0;
    EXPECT_THROW(planMotion(r, rng), std::invalid_argument);
  }
  {
    MotionRequest r = pointRequest(world);
    r.is_valid = nullptr;
    EXPECT_THROW(planMotion(r, rng), std::invalid_argument);
  }
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    MotionRequest r = pointRequest(world);
    r.spacing_weights = v2(1, bad);
    EXPECT_THROW(planMotion(r, rng), std::invalid_argument) << bad;
  }
  {
    MotionRequest r = pointRequest(world);
    r.spacing_weights = Eigen::VectorXd::Ones(3);
    EXPECT_THROW(planMotion(r, rng), std::invalid_argument);
  }
}

}  // namespace
}  // namespace rsc
