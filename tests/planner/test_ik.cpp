// Inverse kinematics: the closed form of planar arms against forward
// kinematics, damped least squares on 6R and 7R arms, masks, limits, and
// determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "rsc/common/pose.h"
#include "rsc/model/robot.h"
#include "rsc/motion/ik.h"
#include "test_support.h"

namespace rsc {
namespace {

RobotModel loadPlannerRobot(const std::string& file) {
  return RobotModel::loadUrdf(test::dataDir() / "planner" / file);
}

// Uniform within the limits; continuous joints in [-pi, pi].
Eigen::VectorXd randomConfig(const RobotModel& robot, std::mt19937& rng, double margin = 0.0) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    double lo = robot.lowerLimits()[i], hi = robot.upperLimits()[i];
    if (!std::isfinite(lo)) lo = -M_PI;
    if (!std::isfinite(hi)) hi = M_PI;
    std::uniform_real_distribution<double> u(lo + margin, hi - margin);
    q[i] = u(rng);
  }
  return q;
}

double positionError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}
// Angle of R_a^T R_b from the rotation vector (rsc::rotationDistance goes
// through acos, which resolves angles only down to about 1e-8).
double rotationError(const Pose& a, const Pose& b) { return poseError(a, b).tail<3>().norm(); }

TEST(PoseError, KnownAnswer) {
  const Pose X_WE = Pose::Identity();
  Pose X_WT = Pose::Identity();
  X_WT.translation() << 0.1, -0.2, 0.3;
  X_WT.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix<double, 6, 1> e = poseError(X_WE, X_WT);
  Eigen::Matrix<double, 6, 1> expected;
  expected << 0.1, -0.2, 0.3, 0, 0, 0.3;
  EXPECT_LT((e - expected).norm(), 1e-12) << e.transpose();

  IkOptions masked;
  masked.weights << 1, 1, 0, 0, 0, 0;  // z and rotation ignored
  Pose X_WT2 = X_WT;
  X_WT2.translation() << 0, 0, 0.3;
  EXPECT_TRUE(poseWithinTolerance(X_WE, X_WT2, masked));
  EXPECT_FALSE(poseWithinTolerance(X_WE, X_WT2, IkOptions{}));
}

TEST(AnalyticPlanarIk, ChosenForPlanar3RAndExactOnRandomTargets) {
  RobotModel robot = loadPlannerRobot("planar3.urdf");
  robot.setEndEffector("tool");
  ASSERT_EQ(robot.dof(), 3);
  const auto solver = makeIkSolver(robot);
  ASSERT_NE(solver, nullptr);
  EXPECT_STREQ(solver->name(), "analytic_planar");
  // The base pose is read at every call, not frozen at construction.
  robot.setBasePose(poseFromXyzRpy({0.3, -0.2, 0.5}, {0, 0, 0.7}));

  const unsigned seed = 1234;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(1);
  int solved = 0;
  const int kTrials = 500;
  for (int t = 0; t < kTrials; ++t) {
    const Eigen::VectorXd q_true = randomConfig(robot, gen);
    const Pose X_WT = robot.endEffectorPose(q_true);
    const Eigen::VectorXd seed_q = randomConfig(robot, gen);
    const auto q = solver->solve(X_WT, seed_q, rng);
    ASSERT_TRUE(q.has_value()) << "seed " << seed << " trial " << t << " q_true "
                               << q_true.transpose();
    ++solved;
    EXPECT_TRUE(robot.withinLimits(*q)) << "seed " << seed << " trial " << t;
    const Pose X_WE = robot.endEffectorPose(*q);
    EXPECT_LT(positionError(X_WE, X_WT), 1e-9) << "seed " << seed << " trial " << t;
    EXPECT_LT(rotationError(X_WE, X_WT), 1e-9) << "seed " << seed << " trial " << t;
  }
  EXPECT_EQ(solved, kTrials);
}

TEST(AnalyticPlanarIk, BothElbowsAndClosestToSeedFirst) {
  RobotModel robot = loadPlannerRobot("planar3.urdf");
  robot.setEndEffector("tool");
  const auto solver = AnalyticPlanarIkSolver::tryCreate(robot);
  ASSERT_NE(solver, nullptr);
  std::mt19937_64 rng(1);
  const Eigen::Vector3d q_true(0.3, 0.8, -0.5);
  const Pose X_WT = robot.endEffectorPose(q_true);
  const auto all = solver->solveAll(X_WT, q_true, rng, 10);
  ASSERT_EQ(all.size(), 2u);
  // The seed is itself a solution, so it comes first.
  EXPECT_LT((all[0] - q_true).norm(), 1e-9);
  // The other elbow: j2 mirrored (the joint angle changes sign about the
  // wrist-shoulder line), and the tool pose is the same.
  EXPECT_GT((all[1] - q_true).norm(), 0.1);
  EXPECT_LT(positionError(robot.endEffectorPose(all[1]), X_WT), 1e-9);
  EXPECT_LT(rotationError(robot.endEffectorPose(all[1]), X_WT), 1e-9);
  // Seeding near the other elbow returns it.
  const auto q = solver->solve(X_WT, all[1], rng);
  ASSERT_TRUE(q);
  EXPECT_LT((*q - all[1]).norm(), 1e-9);
}

TEST(AnalyticPlanarIk, UnreachableTargetsReturnNullopt) {
  RobotModel robot = loadPlannerRobot("planar3.urdf");
  robot.setEndEffector("tool");
  const auto solver = makeIkSolver(robot);
  ASSERT_STREQ(solver->name(), "analytic_planar");
  std::mt19937_64 rng(1);
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(3);
  // Beyond reach (0.4 + 0.3 + 0.2 = 0.9 m).
  EXPECT_FALSE(solver->solve(poseFromXyzRpy({1.0, 0.0, 0.1}, {0, 0, 0}), seed, rng));
  // Reachable in the plane, but 5 cm above it.
  EXPECT_FALSE(solver->solve(poseFromXyzRpy({0.5, 0.2, 0.15}, {0, 0, 0.3}), seed, rng));
  // Reachable position and yaw, but tilted out of the plane.
  EXPECT_FALSE(solver->solve(poseFromXyzRpy({0.5, 0.2, 0.1}, {0.2, 0, 0.3}), seed, rng));
  // Sanity: the same target in the plane is reachable.
  EXPECT_TRUE(solver->solve(poseFromXyzRpy({0.5, 0.2, 0.1}, {0, 0, 0.3}), seed, rng));
}

TEST(AnalyticPlanarIk, JointLimitsRespected) {
  RobotModel robot = loadPlannerRobot("planar3.urdf");
  robot.setEndEffector("tool");
  const auto solver = makeIkSolver(robot);
  std::mt19937_64 rng(1);
  // Folded back on itself needs |j2| close to pi, beyond j2's +-2.6 limit:
  // no solution, although the point is within reach.
  const Eigen::Vector3d q_folded(0.0, 3.0, 0.0);
  Pose X_WT = Pose::Identity();
  {
    // Build the pose by hand (FK does not clamp).
    X_WT = robot.endEffectorPose(q_folded);
  }
  const auto all = solver->solveAll(X_WT, Eigen::VectorXd::Zero(3), rng, 10);
  for (const auto& q : all) EXPECT_TRUE(robot.withinLimits(q)) << q.transpose();
  EXPECT_TRUE(all.empty()) << "j2 would need +-3.0 rad";
}

TEST(AnalyticPlanarIk, YawMaskedSolvesPositionOnly) {
  RobotModel robot = loadPlannerRobot("planar3.urdf");
  robot.setEndEffector("tool");
  IkOptions options;
  options.weights << 1, 1, 1, 0, 0, 0;
  const auto solver = makeIkSolver(robot, options);
  ASSERT_STREQ(solver->name(), "analytic_planar");
  const unsigned seed = 99;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> radius(0.15, 0.85), angle(-M_PI, M_PI), yaw(-3, 3);
  std::mt19937_64 rng(1);
  for (int t = 0; t < 200; ++t) {
    const double r = radius(gen), a = angle(gen);
    // Any orientation: masked.
    const Pose X_WT = poseFromXyzRpy({r * std::cos(a), r * std::sin(a), 0.1}, {0, 0, yaw(gen)});
    const auto q = solver->solve(X_WT, randomConfig(robot, gen), rng);
    ASSERT_TRUE(q) << "seed " << seed << " trial " << t << " r " << r;
    EXPECT_TRUE(robot.withinLimits(*q));
    EXPECT_LT(positionError(robot.endEffectorPose(*q), X_WT), 1e-9) << "seed " << seed;
  }
}

TEST(AnalyticPlanarIk, Planar2RSolvesPlaneAndChecksHeight) {
  RobotModel robot = loadPlannerRobot("planar2.urdf");
  robot.setEndEffector("tool");
  ASSERT_EQ(robot.dof(), 2);
  // Two joints cannot reach arbitrary yaw: mask the orientation's z so that
  // random positions in the annulus are reachable.
  IkOptions options;
  options.weights << 1, 1, 1, 1, 1, 0;
  const auto solver = makeIkSolver(robot, options);
  ASSERT_STREQ(solver->name(), "analytic_planar");
  const unsigned seed = 5;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(1);
  for (int t = 0; t < 300; ++t) {
    const Eigen::VectorXd q_true = randomConfig(robot, gen);
    const Pose X_WT = robot.endEffectorPose(q_true);
    const auto q = solver->solve(X_WT, Eigen::VectorXd::Zero(2), rng);
    ASSERT_TRUE(q) << "seed " << seed << " trial " << t;
    EXPECT_LT(positionError(robot.endEffectorPose(*q), X_WT), 1e-9);
  }
  // The tool is 5 cm above the joint plane (0.25): a target at 0.2 is out.
  EXPECT_FALSE(
      solver->solve(poseFromXyzRpy({0.5, 0.1, 0.2}, {0, 0, 0}), Eigen::VectorXd::Zero(2), rng));
  EXPECT_TRUE(
      solver->solve(poseFromXyzRpy({0.5, 0.1, 0.25}, {0, 0, 0}), Eigen::VectorXd::Zero(2), rng));
}

TEST(AnalyticPlanarIk, NotChosenForSpatialArm) {
  RobotModel robot = loadPlannerRobot("arm6r.urdf");
  robot.setEndEffector("tool");
  EXPECT_EQ(AnalyticPlanarIkSolver::tryCreate(robot), nullptr);
  // Its wrist axes meet in a point: the closed-form spherical-wrist solver
  // (ik_puma.cpp) takes it, never the planar one.
  EXPECT_STRNE(makeIkSolver(robot)->name(), "analytic_planar");
}

TEST(AnalyticPlanarIk, PlanarIiwaFixture) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const auto urdf =
      fixtures / "robots/planar_iiwa/urdf/planar_iiwa14_spheres_dense_elbow_collision.urdf";
  if (!std::filesystem::exists(urdf)) GTEST_SKIP() << urdf << " absent";
  RobotModel robot = RobotModel::loadUrdf(urdf);
  ASSERT_EQ(robot.dof(), 3) << "planar iiwa: joints 2, 4, 6";
  const auto solver = makeIkSolver(robot);
  ASSERT_STREQ(solver->name(), "analytic_planar");
  const unsigned seed = 77;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(1);
  for (int t = 0; t < 300; ++t) {
    const Eigen::VectorXd q_true = randomConfig(robot, gen);
    const Pose X_WT = robot.endEffectorPose(q_true);
    const auto q = solver->solve(X_WT, Eigen::VectorXd::Zero(3), rng);
    ASSERT_TRUE(q) << "seed " << seed << " trial " << t << " q_true " << q_true.transpose();
    EXPECT_TRUE(robot.withinLimits(*q));
    EXPECT_LT(positionError(robot.endEffectorPose(*q), X_WT), 1e-9);
    EXPECT_LT(rotationError(robot.endEffectorPose(*q), X_WT), 1e-9);
  }
}

// The fraction of random reachable targets that DLS reaches, checking each
// solution's limits and pose.
double dlsSuccessRate(const RobotModel& robot, const IkSolver& solver, unsigned seed, int trials) {
  std::mt19937 gen(seed);
  std::mt19937_64 rng(seed);
  const IkOptions tol;
  int ok = 0;
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q_true = randomConfig(robot, gen, 0.05);
    const Pose X_WT = robot.endEffectorPose(q_true);
    const auto q = solver.solve(X_WT, Eigen::VectorXd::Zero(robot.dof()), rng);
    if (!q) continue;
    EXPECT_TRUE(robot.withinLimits(*q)) << "seed " << seed << " trial " << t;
    const Pose X_WE = robot.endEffectorPose(*q);
    EXPECT_LE(positionError(X_WE, X_WT), tol.position_tolerance * 1.0001) << "seed " << seed;
    EXPECT_LE(rotationError(X_WE, X_WT), tol.orientation_tolerance * 1.0001) << "seed " << seed;
    ++ok;
  }
  return static_cast<double>(ok) / trials;
}

TEST(DlsIk, Reaches95PercentOn6R) {
  RobotModel robot = loadPlannerRobot("arm6r.urdf");
  robot.setEndEffector("tool");
  ASSERT_EQ(robot.dof(), 6);
  robot.setBasePose(poseFromXyzRpy({0.5, 0.1, 0.0}, {0, 0, 1.0}));
  const DlsIkSolver solver(robot);
  const double rate = dlsSuccessRate(robot, solver, 2024, 200);
  EXPECT_GE(rate, 0.95) << "seed 2024";
}

TEST(DlsIk, UnreachableTargetFails) {
  RobotModel robot = loadPlannerRobot("arm6r.urdf");
  robot.setEndEffector("tool");
  IkOptions options;
  options.restarts = 3;
  const DlsIkSolver solver(robot, options);
  std::mt19937_64 rng(3);
  EXPECT_FALSE(
      solver.solve(poseFromXyzRpy({3.0, 0, 0.5}, {0, 0, 0}), Eigen::VectorXd::Zero(6), rng));
}

// A descent that starts with a joint at its limit, the direct step pushing it
// further, still converges: that joint leaves the step and the others take up
// the motion (a straight lift from a grasp where one joint is at its stop, as
// the PR2's are).
TEST(DlsIk, DescentFromAJointAtItsLimitConverges) {
  RobotModel robot = loadPlannerRobot("arm6r.urdf");
  robot.setEndEffector("tool");
  IkOptions options;
  options.max_iterations = 50;
  options.restarts = 0;
  options.weights << 1, 1, 1, 0, 0, 0;  // position only: three joints to spare
  const DlsIkSolver solver(robot, options);
  const Eigen::VectorXd upper = robot.upperLimits();
  std::mt19937 gen(5);
  int converged = 0, trials = 0;
  for (int t = 0; t < 40; ++t) {
    Eigen::VectorXd q = randomConfig(robot, gen, 0.3);
    const int j = t % 3;  // one of the first three joints at its upper limit
    q[j] = upper[j];
    // The target needs that joint a little beyond its limit (or the others).
    Eigen::VectorXd beyond = q;
    beyond[j] += 0.05;
    const Pose X_WT = robot.endEffectorPose(beyond);
    ++trials;
    const auto r = solver.descend(X_WT, q);
    if (!r) continue;
    ++converged;
    EXPECT_TRUE(robot.withinLimits(*r, 1e-9)) << "trial " << t;
    EXPECT_LT((robot.endEffectorPose(*r).translation() - X_WT.translation()).norm(), 1e-4);
  }
  EXPECT_GE(converged, trials * 3 / 4) << converged << " of " << trials << " descents converged";
}

TEST(DlsIk, DeterministicForAGivenRngState) {
  RobotModel robot = loadPlannerRobot("arm6r.urdf");
  robot.setEndEffector("tool");
  const DlsIkSolver solver(robot);
  std::mt19937 gen(11);
  for (int t = 0; t < 20; ++t) {
    const Pose X_WT = robot.endEffectorPose(randomConfig(robot, gen, 0.05));
    // A seed far from the solution so that restarts are used.
    const Eigen::VectorXd seed = randomConfig(robot, gen);
    std::mt19937_64 a(500 + t), b(500 + t);
    const auto qa = solver.solve(X_WT, seed, a);
    const auto qb = solver.solve(X_WT, seed, b);
    ASSERT_EQ(qa.has_value(), qb.has_value());
    if (qa) {
      ASSERT_EQ(qa->size(), qb->size());
      for (int i = 0; i < qa->size(); ++i) EXPECT_EQ((*qa)[i], (*qb)[i]) << "trial " << t;
    }
    EXPECT_EQ(a(), b()) << "rng advanced differently, trial " << t;
  }
}

TEST(DlsIk, SolveAllReturnsDistinctSolutions) {
  RobotModel robot = loadPlannerRobot("arm6r.urdf");
  robot.setEndEffector("tool");
  const DlsIkSolver solver(robot);
  std::mt19937_64 rng(8);
  const Eigen::VectorXd q_true = (Eigen::VectorXd(6) << 0.3, 0.5, 0.9, -0.4, 0.7, 0.2).finished();
  const Pose X_WT = robot.endEffectorPose(q_true);
  const auto all = solver.solveAll(X_WT, q_true, rng, 8);
  // The seed converges immediately; a 6R arm has several IK branches.
  ASSERT_GE(all.size(), 2u);
  EXPECT_LT((all[0] - q_true).norm(), 1e-6);
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_TRUE(robot.withinLimits(all[i]));
    EXPECT_TRUE(poseWithinTolerance(robot.endEffectorPose(all[i]), X_WT, IkOptions{}));
    for (size_t j = 0; j < i; ++j) {
      EXPECT_GT((all[i] - all[j]).cwiseAbs().maxCoeff(), IkOptions{}.distinct_tolerance);
    }
  }
}

// firstAccepted visits solveAll's solutions in its order and stops at the
// one the caller takes: the restarts for later solutions are never run
// (the rng is not drawn for them).
TEST(DlsIk, FirstAcceptedStopsAtTheAcceptedSolutionInSolveAllsOrder) {
  RobotModel robot = loadPlannerRobot("arm6r.urdf");
  robot.setEndEffector("tool");
  const DlsIkSolver solver(robot);
  const Eigen::VectorXd q_true = (Eigen::VectorXd(6) << 0.3, 0.5, 0.9, -0.4, 0.7, 0.2).finished();
  const Pose X_WT = robot.endEffectorPose(q_true);
  std::mt19937_64 rng_all(8);
  const auto all = solver.solveAll(X_WT, q_true, rng_all, 3);
  ASSERT_GE(all.size(), 2u);
  // Rejecting everything visits exactly solveAll's solutions, and draws as much.
  std::mt19937_64 rng(8);
  std::vector<Eigen::VectorXd> seen;
  EXPECT_FALSE(solver
                   .firstAccepted(X_WT, q_true, rng, 3,
                                  [&](const Eigen::VectorXd& q) {
                                    seen.push_back(q);
                                    return false;
                                  })
                   .has_value());
  ASSERT_EQ(seen.size(), all.size());
  for (size_t i = 0; i < all.size(); ++i) EXPECT_TRUE(seen[i] == all[i]) << i;
  EXPECT_EQ(rng(), rng_all());
  // Taking the first (the seed's own descent) draws nothing from the rng.
  std::mt19937_64 rng_first(8), fresh(8);
  const auto first =
      solver.firstAccepted(X_WT, q_true, rng_first, 3, [](const Eigen::VectorXd&) { return true; });
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(*first == all[0]);
  EXPECT_EQ(rng_first(), fresh());
  // Taking the second stops there.
  std::mt19937_64 rng_second(8);
  int calls = 0;
  const auto second = solver.firstAccepted(X_WT, q_true, rng_second, 3,
                                           [&](const Eigen::VectorXd&) { return ++calls == 2; });
  ASSERT_TRUE(second.has_value());
  EXPECT_TRUE(*second == all[1]);
  EXPECT_EQ(calls, 2);
}

TEST(DlsIk, MaskedPlanarTaskMatchesClosedForm) {
  // DLS with the planar task mask (x, y, yaw) on the planar arm reaches the
  // same poses the closed form does.
  RobotModel robot = loadPlannerRobot("planar3.urdf");
  robot.setEndEffector("tool");
  IkOptions options;
  options.weights << 1, 1, 0, 0, 0, 1;
  const DlsIkSolver dls(robot, options);
  const unsigned seed = 31;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(seed);
  int ok = 0;
  const int kTrials = 100;
  for (int t = 0; t < kTrials; ++t) {
    const Pose X_WT = robot.endEffectorPose(randomConfig(robot, gen, 0.05));
    const auto q = dls.solve(X_WT, Eigen::VectorXd::Zero(3), rng);
    if (!q) continue;
    ++ok;
    EXPECT_TRUE(robot.withinLimits(*q));
    EXPECT_LT(positionError(robot.endEffectorPose(*q), X_WT), 1e-5 * 1.0001) << "seed " << seed;
    EXPECT_LT(rotationError(robot.endEffectorPose(*q), X_WT), 1e-4 * 1.0001) << "seed " << seed;
  }
  EXPECT_GE(ok, 95) << "seed " << seed;
}

TEST(DlsIk, PandaFixture) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const auto urdf = fixtures / "robots/panda_description/urdf/panda.urdf";
  if (!std::filesystem::exists(urdf)) GTEST_SKIP() << urdf << " absent";
  RobotModel robot = RobotModel::loadUrdf(urdf);
  robot.setEndEffector(robot.linkIndex("panda_hand") >= 0 ? "panda_hand" : "panda_link8");
  ASSERT_EQ(robot.dof(), 7);
  const auto solver = makeIkSolver(robot);
  ASSERT_STREQ(solver->name(), "dls");
  const double rate = dlsSuccessRate(robot, *solver, 4242, 100);
  EXPECT_GE(rate, 0.95) << "seed 4242";
}

}  // namespace
}  // namespace rsc
