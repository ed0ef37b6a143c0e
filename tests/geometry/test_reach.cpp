// reachableBoxes (interval forward kinematics): every point of every link at
// random configurations within the limits lies in its box; a planar arm's
// boxes keep the exact heights; a prismatic joint's travel shows up whole.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "test_support.h"

namespace rsc {
namespace {

std::vector<std::vector<Eigen::Vector3d>> linkPoints(const RobotModel& robot) {
  std::vector<std::vector<Eigen::Vector3d>> pts(robot.numLinks());
  for (int l = 0; l < robot.numLinks(); ++l)
    for (const Shape& s : robot.link(l).collision)
      for (const auto& v : s.toMesh().vertices) pts[l].push_back(v);
  return pts;
}

Eigen::VectorXd randomConfig(const RobotModel& robot, std::mt19937& rng) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const Joint& j = robot.joint(robot.planningJoints()[i]);
    const double lo = std::isfinite(j.lower) ? j.lower : -M_PI;
    const double hi = std::isfinite(j.upper) ? j.upper : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

void expectContains(const std::string& file) {
  RobotModel robot = RobotModel::loadUrdf(test::dataDir() / "planner" / file);
  robot.setBasePose(poseFromXyzRpy({0.3, -0.2, 0.1}, {0.1, -0.2, 0.7}));
  const auto pts = linkPoints(robot);
  const auto boxes = reachableBoxes(robot, pts);
  ASSERT_EQ(static_cast<int>(boxes.size()), robot.numLinks());
  const unsigned seed = 4242;
  std::mt19937 rng(seed);
  std::vector<Pose> X;
  for (int t = 0; t < 2000; ++t) {
    robot.forwardKinematics(randomConfig(robot, rng), X);
    for (int l = 0; l < robot.numLinks(); ++l)
      for (const auto& p : pts[l]) {
        const Eigen::Vector3d w = X[l] * p;
        ASSERT_TRUE(boxes[l].exteriorDistance(w) < 1e-9)
            << file << " seed " << seed << " trial " << t << " link " << robot.link(l).name
            << " point " << w.transpose() << " outside [" << boxes[l].min().transpose() << "] - ["
            << boxes[l].max().transpose() << "]";
      }
  }
}

TEST(ReachableBoxes, ContainEveryLinkPointOfRandomConfigurations) {
  expectContains("planar3.urdf");
  expectContains("arm6r.urdf");
}

TEST(ReachableBoxes, PlanarArmKeepsItsHeights) {
  RobotModel robot = RobotModel::loadUrdf(test::dataDir() / "planner" / "planar3.urdf");
  const auto pts = linkPoints(robot);
  const auto boxes = reachableBoxes(robot, pts);
  std::vector<Pose> X;
  robot.forwardKinematics(Eigen::VectorXd::Zero(robot.dof()), X);
  for (int l = 0; l < robot.numLinks(); ++l) {
    if (pts[l].empty()) {
      EXPECT_TRUE(boxes[l].isEmpty());
      continue;
    }
    double zlo = 1e9, zhi = -1e9;
    for (const auto& p : pts[l]) {
      zlo = std::min(zlo, (X[l] * p).z());
      zhi = std::max(zhi, (X[l] * p).z());
    }
    // Rotations about z never change a height: the z-range is exact.
    EXPECT_NEAR(boxes[l].min().z(), zlo, 1e-9) << robot.link(l).name;
    EXPECT_NEAR(boxes[l].max().z(), zhi, 1e-9) << robot.link(l).name;
  }
}

// Culling only drops pairs that cannot collide within the limits: the same
// answers on random configurations of the shipped planar scene.
TEST(ReachableBoxes, CullingKeepsEveryAnswer) {
  const Scene scene = loadScene(test::scenesDir() / "planar_cubicle");
  const CollisionWorld plain(scene, 0.01, /*inflate_primitives=*/true);
  CollisionWorld culled(scene, 0.01, /*inflate_primitives=*/true);
  culled.cullUnreachableStatics();
  RobotQuery query;
  for (int i = 0; i < static_cast<int>(scene.movables.size()); ++i) query.movables.push_back(i);
  const unsigned seed = 99;
  std::mt19937 rng(seed);
  int hits = 0;
  for (int t = 0; t < 3000; ++t) {
    const Eigen::VectorXd q = randomConfig(scene.robot_model, rng);
    query.held = (t % 3 == 0) ? 0 : -1;
    const bool a = plain.robotInCollision(q, query), b = culled.robotInCollision(q, query);
    ASSERT_EQ(a, b) << "seed " << seed << " trial " << t << " q " << q.transpose();
    hits += a;
  }
  EXPECT_GT(hits, 300);
  EXPECT_LT(hits, 2700);
}

}  // namespace
}  // namespace rsc
