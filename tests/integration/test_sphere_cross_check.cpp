// The two-level collision check (sphere filter, then exact) gives the exact
// check's answers on every shipped scene: 20,000 states per scene (uniform
// and near the obstacles), at the planning padding, the grasp clearance and
// 0, with and without movables and a held object (rsc/bench/sphere_check.h;
// rsc-sphere-check runs the 10^6-state version).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "rsc/bench/motion_bench.h"
#include "rsc/bench/sphere_check.h"
#include "rsc/mesh/sphere_cover.h"
#include "rsc/model/moveit_scene.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/fast_hull.h"
#include "test_support.h"

namespace rsc {
namespace {

class SphereFilterCrossCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(SphereFilterCrossCheck, AgreesWithTheExactCheck) {
  const Scene scene = loadScene(test::scenesDir() / GetParam());
  bench::SphereCheckConfig config;
  config.states = 20000;
  const bench::SphereCheckResult r = bench::crossCheckSpheres(scene, config);
  long long asked = 0, cleared = 0, colliding = 0;
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.disagreements, 0) << row.config << ": " << row.first_disagreement;
    asked += row.filter_asked;
    cleared += row.filter_cleared;
    colliding += row.colliding;
  }
  EXPECT_GE(r.states(), config.states);
  // Not vacuous: both verdicts occur, and the filter decides some pairs.
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, r.states());
  EXPECT_GT(cleared, 0) << "the filter proved no pair apart (" << asked << " asked)";
}

// Covers handed in (as a cache would) are used, and checked: one per link,
// each covering the link's hulls.
TEST(SphereFilterCovers, GivenCoversAreUsedAndChecked) {
  const Scene scene = loadScene(test::scenesDir() / "planar_cubicle");
  const RobotModel& robot = scene.robot_model;
  std::vector<SphereCover> covers(robot.numLinks());
  for (int i = 0; i < robot.numLinks(); ++i)
    for (const Shape& shape : robot.link(i).collision) {
      const TriangleMesh hull = fastConvexHull(shape.toMesh());
      const SphereCover c = coverWithSpheres(hull, hull);
      covers[i].spheres.insert(covers[i].spheres.end(), c.spheres.begin(), c.spheres.end());
    }
  CollisionWorld world(scene, 0.0);
  EXPECT_THROW(world.setLinkHullSpheres(std::vector<SphereCover>(robot.numLinks() + 1)),
               std::invalid_argument);
  world.setLinkHullSpheres(covers);
  RobotQuery query;
  query.self = false;
  std::mt19937_64 rng(3);
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  Eigen::VectorXd q(lo.size());
  for (int k = 0; k < 2000; ++k) {
    for (Eigen::Index i = 0; i < q.size(); ++i)
      q[i] = lo[i] + (hi[i] - lo[i]) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    world.setSphereFilter(false);
    const bool exact = world.robotInCollision(q, query);
    world.setSphereFilter(true);
    ASSERT_EQ(world.robotInCollision(q, query), exact) << k;
  }
  EXPECT_GT(world.sphereFilterCounts().second, 0);
  // A "cover" that misses the hulls is refused when first used.
  std::vector<SphereCover> bad(robot.numLinks());
  for (auto& c : bad) c.spheres.push_back(Sphere{Eigen::Vector3d(100, 100, 100), 0.001});
  CollisionWorld other(scene, 0.0);
  other.setLinkHullSpheres(bad);
  bool refused = false;
  for (int k = 0; k < 200 && !refused; ++k) {
    for (Eigen::Index i = 0; i < q.size(); ++i)
      q[i] = lo[i] + (hi[i] - lo[i]) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    try {
      other.robotInCollision(q, query);
    } catch (const std::invalid_argument&) {
      refused = true;
    }
  }
  EXPECT_TRUE(refused);
}

// The MotionBenchMaker Panda problems (rsc-bench --motion; boxes and
// cylinders around a Panda with mesh links, self pairs from the problem's
// matrix): the first three problems of each of the 7 scenarios, 10,000 states
// each, in every configuration. Skipped without the fixtures.
TEST(SphereFilterCrossCheck, AgreesOnTheMotionBenchMakerProblems) {
  RSC_REQUIRE_FIXTURES(fixtures);
  namespace fs = std::filesystem;
  const fs::path archive = fixtures / "benchmarks/motion_bench_maker_panda/problems.tar.bz2";
  if (!fs::exists(archive)) GTEST_SKIP() << archive << " is absent; skipping";
  const fs::path dir = test::tempDir("mbm_cross_check");
  ASSERT_EQ(std::system(("tar -xjf '" + archive.string() + "' -C '" + dir.string() + "'").c_str()),
            0);
  const fs::path urdf = test::scenesDir() / "common/panda_description/urdf/panda.urdf";
  RobotModel robot = RobotModel::loadUrdf(urdf);
  robot.setEndEffector("panda_hand");
  const auto files = bench::findMotionProblems(dir / "problems", {}, 3);
  ASSERT_EQ(files.size(), 21u);
  long long states = 0, colliding = 0, cleared = 0, self_states = 0;
  for (const auto& f : files) {
    const MotionProblem p = makeMotionProblem(readPlanningScene(f.scene),
                                              readMotionPlanRequest(f.request), robot, urdf);
    bench::SphereCheckConfig config;
    config.states = 10000;
    const bench::SphereCheckResult r = bench::crossCheckSpheres(p.scene, config);
    for (const auto& row : r.rows) {
      EXPECT_EQ(row.disagreements, 0)
          << f.scenario << "/" << f.index << ", " << row.config << ": " << row.first_disagreement;
      states += row.states;
      colliding += row.colliding;
      cleared += row.filter_cleared;
      if (row.config.find("self") != std::string::npos) self_states += row.states;
    }
  }
  fs::remove_all(dir);
  EXPECT_GE(states, 21 * 10000);
  EXPECT_GT(self_states, 0);
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, states);
  EXPECT_GT(cleared, 0);
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, SphereFilterCrossCheck,
                         ::testing::Values("planar_cubicle", "planar_swap", "tools", "workshop",
                                           "panda_table", "panda_rearrange", "pr2_kitchen",
                                           "ur5_shelf", "crowd_k08"));

}  // namespace
}  // namespace rsc
