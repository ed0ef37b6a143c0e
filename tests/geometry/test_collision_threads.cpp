// One CollisionWorld queried from several threads at once gives exactly the
// answers (and reports, and sphere-filter counts) of the same queries run one
// after another: a query writes nothing another query reads (collision.h).
// The threaded world is fresh, so that its lazily built parts (sphere models,
// filter boxes, static solids, BVH trees) are first built under contention.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "test_support.h"

namespace rsc {
namespace {

constexpr int kStates = 10000;
constexpr int kThreads = 4;

// One random query: a configuration within the limits, maybe a held object,
// maybe an allowed contact depth with every static (so that depths are
// measured on exact solids), and an object placed at a random pose.
struct Case {
  Eigen::VectorXd q;
  int held = -1;
  Pose X_EO = Pose::Identity();
  bool depths = false;
  int object = -1;
  Pose X_WO = Pose::Identity();
};

struct Answer {
  bool robot = false, object = false;
  CollisionReport robot_report, object_report;
};

bool sameDepth(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;  // NaN where none was measured
}

bool same(const CollisionReport& a, const CollisionReport& b) {
  if (a.pairs.size() != b.pairs.size() || a.depths.size() != b.depths.size()) return false;
  for (std::size_t i = 0; i < a.pairs.size(); ++i)
    if (!(a.pairs[i].first == b.pairs[i].first) || !(a.pairs[i].second == b.pairs[i].second))
      return false;
  for (std::size_t i = 0; i < a.depths.size(); ++i)
    if (!sameDepth(a.depths[i], b.depths[i])) return false;
  return true;
}

std::vector<Case> randomCases(const Scene& scene, std::uint64_t seed) {
  const RobotModel& robot = scene.robot_model;
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = static_cast<int>(scene.movables.size());
  Eigen::AlignedBox3d box;  // where the objects stand, grown by 20 cm
  for (const auto& m : scene.movables) box.extend(m.X_WO.translation());
  box.min().array() -= 0.2;
  box.max().array() += 0.2;
  std::vector<Case> cases(kStates);
  for (Case& c : cases) {
    c.q.resize(robot.dof());
    for (int j = 0; j < robot.dof(); ++j) {
      const double a = std::isfinite(lo[j]) ? lo[j] : -M_PI;
      const double b = std::isfinite(hi[j]) ? hi[j] : M_PI;
      c.q[j] = a + (b - a) * unit(rng);
    }
    if (n > 0 && unit(rng) < 0.3) {
      c.held = static_cast<int>(rng() % n);
      c.X_EO.translation() = Eigen::Vector3d(0.0, 0.0, 0.05 + 0.1 * unit(rng));
    }
    c.depths = unit(rng) < 0.3;
    if (n > 0) {
      c.object = static_cast<int>(rng() % n);
      c.X_WO = scene.movables[c.object].X_WO;
      c.X_WO.translation() =
          box.min() +
          (box.max() - box.min()).cwiseProduct(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    }
  }
  return cases;
}

Answer ask(const CollisionWorld& world, const AllowedCollisions& depth_acm, const Case& c) {
  const Scene& scene = world.scene();
  Answer a;
  RobotQuery rq;
  for (int m = 0; m < static_cast<int>(scene.movables.size()); ++m) rq.movables.push_back(m);
  rq.held = c.held;
  rq.X_EO = c.X_EO;
  rq.all_contacts = true;
  if (c.depths) rq.allowed = &depth_acm;
  a.robot = world.robotInCollision(c.q, rq, &a.robot_report);
  if (c.object >= 0) {
    ObjectQuery oq;
    oq.movables = rq.movables;
    oq.all_contacts = true;
    if (c.depths) oq.allowed = &depth_acm;
    a.object = world.objectInCollision(c.object, c.X_WO, oq, &a.object_report);
  }
  return a;
}

// Every link may touch every static up to 2 mm: those pairs are measured.
AllowedCollisions depthMatrix(const CollisionWorld& world) {
  AllowedCollisions acm = world.allowed();
  const Scene& scene = world.scene();
  for (int i = 0; i < scene.robot_model.numLinks(); ++i)
    for (int s = 0; s < static_cast<int>(scene.statics.size()); ++s) {
      const BodyRef link{BodyRef::Kind::RobotLink, i}, stat{BodyRef::Kind::Static, s};
      if (!AllowedCollisions::ignored(acm.get(link, stat)))
        acm.set(link, stat, static_cast<float>(AllowedCollisions::kContactDepth));
    }
  return acm;
}

struct World {
  double padding;
  bool inflate;
};

class CollisionThreads : public ::testing::TestWithParam<std::string> {};

TEST_P(CollisionThreads, ConcurrentQueriesAnswerAsSequentialOnes) {
  const Scene scene = loadScene(test::scenesDir() / GetParam());
  const std::vector<Case> cases = randomCases(scene, 20261222);
  // As the planner builds them (padded, inflated primitives) and as a
  // validator does (exact).
  for (const World& config : {World{0.01, true}, World{0.0, false}}) {
    SCOPED_TRACE("padding " + std::to_string(config.padding));
    const CollisionWorld sequential(scene, config.padding, config.inflate);
    const AllowedCollisions acm = depthMatrix(sequential);
    std::vector<Answer> expected;
    expected.reserve(cases.size());
    int hits = 0;
    for (const Case& c : cases) {
      expected.push_back(ask(sequential, acm, c));
      hits += expected.back().robot;
    }
    // Both answers occur (the test would prove little otherwise).
    EXPECT_GT(hits, kStates / 20);
    EXPECT_LT(hits, kStates - kStates / 20);

    const CollisionWorld shared(scene, config.padding, config.inflate);
    std::vector<int> wrong(kThreads, 0), first_wrong(kThreads, -1);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        // Each thread runs every case, starting at a different one.
        for (int k = 0; k < kStates; ++k) {
          const int i = (k + t * kStates / kThreads) % kStates;
          const Answer a = ask(shared, acm, cases[i]);
          const Answer& e = expected[i];
          if (a.robot != e.robot || a.object != e.object || !same(a.robot_report, e.robot_report) ||
              !same(a.object_report, e.object_report)) {
            if (wrong[t]++ == 0) first_wrong[t] = i;
          }
        }
      });
    }
    for (auto& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t)
      EXPECT_EQ(wrong[t], 0) << "thread " << t << ": first differing case " << first_wrong[t];
    // The filter's counts add up over the threads: each ran every case once.
    const auto [asked, cleared] = sequential.sphereFilterCounts();
    const auto [asked4, cleared4] = shared.sphereFilterCounts();
    EXPECT_EQ(asked4, kThreads * asked);
    EXPECT_EQ(cleared4, kThreads * cleared);
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, CollisionThreads,
                         ::testing::Values("panda_table", "tools", "planar_cubicle"));

}  // namespace
}  // namespace rsc
