// The mobile PUMA 560 of scenes/common/puma_mobile and its closed-form IK
// (MobileSphericalWristIkSolver): the URDF against the standard DH model,
// structure detection (and its refusal for other arms), FK(IK(X)) = X on
// random reachable targets, all eight branches, limits, determinism, fast
// rejection of unreachable targets, the Jacobian, and loading through a scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/motion/ik.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

fs::path pumaUrdf() { return test::scenesDir() / "common/puma_mobile/urdf/puma_mobile.urdf"; }

RobotModel loadPuma() {
  RobotModel robot = RobotModel::loadUrdf(pumaUrdf());
  robot.setEndEffector("tool0");
  return robot;
}

RobotModel loadDhPuma() {
  RobotModel robot = RobotModel::loadUrdf(test::dataDir() / "puma_ik/puma560_dh.urdf");
  robot.setEndEffector("tool");
  return robot;
}

// Uniform within the limits shrunk by `margin`; continuous joints in [-pi, pi].
VectorXd randomConfig(const RobotModel& robot, std::mt19937& rng, double margin = 0.0) {
  VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    double lo = robot.lowerLimits()[i], hi = robot.upperLimits()[i];
    if (!std::isfinite(lo)) lo = -kPi;
    if (!std::isfinite(hi)) hi = kPi;
    q[i] = std::uniform_real_distribution<double>(lo + margin, hi - margin)(rng);
  }
  return q;
}

double positionError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}
// From the rotation vector: rotationDistance's acos resolves only ~1e-8.
double rotationError(const Pose& a, const Pose& b) { return poseError(a, b).tail<3>().norm(); }

std::string str(const VectorXd& q) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << q.transpose() << "]";
  return s.str();
}

// Standard-DH PUMA 560 (Corke and Armstrong-Helouvry 1994; Corke's Robotics
// Toolbox): rows d, a, alpha. An independent forward kinematics to check the
// URDF against.
Matrix4d dhPuma560(const VectorXd& theta) {
  const double d[6] = {0, 0, 0.15005, 0.4318, 0, 0};
  const double a[6] = {0, 0.4318, 0.0203, 0, 0, 0};
  const double alpha[6] = {kPi / 2, 0, -kPi / 2, kPi / 2, -kPi / 2, 0};
  Matrix4d T = Matrix4d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(theta[i]), st = std::sin(theta[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Matrix4d A;
    A << ct, -st * ca, st * sa, a[i] * ct,  //
        st, ct * ca, -ct * sa, a[i] * st,   //
        0, sa, ca, d[i],                    //
        0, 0, 0, 1;
    T = T * A;
  }
  return T;
}

// --- the URDF -------------------------------------------------------------------

TEST(PumaMobileUrdf, ChainLimitsAndFrames) {
  const RobotModel robot = loadPuma();
  EXPECT_EQ(robot.name(), "puma_mobile");
  const std::vector<std::string> names = {"base_x", "base_y", "j1", "j2", "j3", "j4", "j5", "j6"};
  EXPECT_EQ(robot.planningJointNames(), names);
  ASSERT_EQ(robot.dof(), 8);
  EXPECT_EQ(robot.joint(robot.planningJoints()[0]).type, JointType::Prismatic);
  EXPECT_EQ(robot.joint(robot.planningJoints()[1]).type, JointType::Prismatic);
  // Corke's PUMA 560 ranges (degrees) behind +-4 m of base travel.
  const double lo[8] = {-4,          -4,          -160 * kDeg, -45 * kDeg,
                        -225 * kDeg, -110 * kDeg, -100 * kDeg, -266 * kDeg};
  const double hi[8] = {4,         4,          160 * kDeg, 225 * kDeg,
                        45 * kDeg, 170 * kDeg, 100 * kDeg, 266 * kDeg};
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(robot.lowerLimits()[i], lo[i], 1e-6) << names[i];
    EXPECT_NEAR(robot.upperLimits()[i], hi[i], 1e-6) << names[i];
  }
  for (const char* l : {"odom", "base_link", "link1", "link2", "link3", "link4", "link5", "link6",
                        "gripper", "tool0", "finger_l", "finger_r"}) {
    EXPECT_GE(robot.linkIndex(l), 0) << l;
  }
  // The platform: one 0.6 x 0.6 x 0.35 box standing on the floor.
  const Link& base = robot.link(robot.linkIndex("base_link"));
  ASSERT_FALSE(base.collision.empty());
  EXPECT_EQ(base.collision[0].kind, Shape::Kind::Box);
  EXPECT_LT((base.collision[0].box_size - Vector3d(0.6, 0.6, 0.35)).norm(), 1e-12);
  EXPECT_NEAR(base.collision[0].X_LS.translation().z(), 0.175, 1e-12);

  // q = 0: shoulder at 0.90 m, wrist centre at (a2 + a3, -d3, 0.90 + d4),
  // tool0 0.131 m above it with +z (the approach) pointing up.
  const VectorXd q0 = VectorXd::Zero(8);
  EXPECT_NEAR(robot.linkPose(q0, robot.linkIndex("link2")).translation().z(), 0.90, 1e-12);
  const Pose X_WE = robot.endEffectorPose(q0);
  EXPECT_LT((X_WE.translation() - Vector3d(0.4521, -0.15005, 0.90 + 0.4318 + 0.131)).norm(), 1e-12);
  EXPECT_LT((X_WE.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // The fingers' inner faces are 0.08 m apart, centred on tool0's z axis,
  // and reach 0.035 m past the grasp centre.
  const Pose X_EW = X_WE.inverse();
  double inner[2];
  int f = 0;
  for (const char* name : {"finger_l", "finger_r"}) {
    const int li = robot.linkIndex(name);
    ASSERT_EQ(robot.link(li).collision.size(), 1u) << name;
    const Shape& s = robot.link(li).collision[0];
    const Pose X_ES = X_EW * robot.linkPose(q0, li) * s.X_LS;
    const double x = X_ES.translation().x();
    inner[f++] = x - std::copysign(0.5 * s.box_size.x(), x);
    EXPECT_NEAR(X_ES.translation().z() + 0.5 * s.box_size.z(), 0.035, 1e-12) << name;
  }
  EXPECT_NEAR(std::abs(inner[0] - inner[1]), 0.08, 1e-12);
  EXPECT_NEAR(inner[0] + inner[1], 0.0, 1e-12);
}

TEST(PumaMobileUrdf, MatchesStandardDhPuma560) {
  const RobotModel robot = loadPuma();
  const unsigned seed = 5601;
  std::mt19937 gen(seed);
  for (int t = 0; t < 300; ++t) {
    const VectorXd q = randomConfig(robot, gen);
    // Base translation, shoulder height, DH chain, tool0 0.131 m along z_6.
    Matrix4d T = Matrix4d::Identity();
    T.block<3, 1>(0, 3) = Vector3d(q[0], q[1], 0.90);
    T = T * dhPuma560(q.tail<6>());
    Matrix4d T_tool = Matrix4d::Identity();
    T_tool(2, 3) = 0.131;
    T = T * T_tool;
    const Matrix4d X = robot.endEffectorPose(q).matrix();
    EXPECT_LT((X - T).cwiseAbs().maxCoeff(), 1e-12) << "seed " << seed << " q " << str(q);
  }
}

// The Jacobian against central differences of endEffectorPose (position
// directly, orientation through the log map of R(q+h) R(q-h)^T).
TEST(PumaMobileUrdf, JacobianMatchesFiniteDifferences) {
  const RobotModel robot = loadPuma();
  const unsigned seed = 99;
  std::mt19937 gen(seed);
  constexpr double h = 1e-6;
  for (int sample = 0; sample < 30; ++sample) {
    const VectorXd q = randomConfig(robot, gen);
    const Eigen::MatrixXd J = robot.jacobian(q);
    ASSERT_EQ(J.rows(), 6);
    ASSERT_EQ(J.cols(), 8);
    Eigen::MatrixXd J_fd(6, 8);
    for (int i = 0; i < 8; ++i) {
      VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Pose Xp = robot.endEffectorPose(qp), Xm = robot.endEffectorPose(qm);
      J_fd.block<3, 1>(0, i) = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::AngleAxisd aa(Eigen::Matrix3d(Xp.linear() * Xm.linear().transpose()));
      J_fd.block<3, 1>(3, i) = aa.angle() * aa.axis() / (2 * h);
    }
    EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-6)
        << "seed " << seed << " sample " << sample << " q = " << str(q) << "\nJ =\n"
        << J << "\nfinite differences =\n"
        << J_fd;
    // The base joints translate along world x and y and do not rotate.
    EXPECT_LT((J.col(0) - (Eigen::Matrix<double, 6, 1>() << 1, 0, 0, 0, 0, 0).finished()).norm(),
              1e-12);
    EXPECT_LT((J.col(1) - (Eigen::Matrix<double, 6, 1>() << 0, 1, 0, 0, 0, 0).finished()).norm(),
              1e-12);
  }
}

// A scene two folders deep refers to the shared robot as ../common/...; the
// package is copied next to it in a temporary tree.
TEST(PumaMobileUrdf, LoadsFromSceneYamlThroughRelativePath) {
  const fs::path root = test::tempDir("puma_scene");
  fs::create_directories(root / "scenes/common");
  fs::copy(test::scenesDir() / "common/puma_mobile", root / "scenes/common/puma_mobile",
           fs::copy_options::recursive);
  const fs::path dir = root / "scenes/mini";
  fs::create_directories(dir / "meshes");
  {
    // A 0.1 m cube, centred at the origin.
    std::ofstream obj(dir / "meshes/cube.obj");
    obj << "v -0.05 -0.05 -0.05\nv 0.05 -0.05 -0.05\nv 0.05 0.05 -0.05\nv -0.05 0.05 -0.05\n"
           "v -0.05 -0.05 0.05\nv 0.05 -0.05 0.05\nv 0.05 0.05 0.05\nv -0.05 0.05 0.05\n"
           "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
           "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  }
  {
    std::ofstream yaml(dir / "scene.yaml");
    yaml << "name: mini\n"
            "robot:\n"
            "  urdf: ../common/puma_mobile/urdf/puma_mobile.urdf\n"
            "  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n"
            "  start: [0, 0, 0, 1.5708, -1.5708, 0, 0, 0]\n"
            "  end_effector: tool0\n"
            "  gripper_links: [gripper, tool0, finger_l, finger_r]\n"
            "static:\n"
            "  - {name: table, mesh: meshes/cube.obj, pose: {xyz: [1, 0, 0.05]}}\n"
            "movable:\n"
            "  - name: block\n"
            "    mesh: meshes/cube.obj\n"
            "    pose: {xyz: [1, 0, 0.15], rpy: [0, 0, 0]}\n"
            "    grasps:\n"
            "      - {xyz: [0, 0, 0.02], rpy: [3.14159265, 0, 0]}\n"
            "goal:\n"
            "  object: block\n"
            "  pose: {xyz: [1, 0.3, 0.15], rpy: [0, 0, 0]}\n";
  }
  const Scene scene = loadScene(dir);
  EXPECT_EQ(scene.robot_model.name(), "puma_mobile");
  EXPECT_EQ(scene.robot_model.dof(), 8);
  EXPECT_EQ(scene.robot_model.link(scene.robot_model.endEffector()).name, "tool0");
  EXPECT_EQ(scene.robot.urdf,
            fs::weakly_canonical(root / "scenes/common/puma_mobile/urdf/puma_mobile.urdf"));
  EXPECT_STREQ(makeIkSolver(scene.robot_model)->name(), "mobile_spherical_wrist");
  fs::remove_all(root);
}

// --- structure detection ----------------------------------------------------------

TEST(MobileSphericalWristIk, DetectedForThePumaMobile) {
  const RobotModel robot = loadPuma();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  ASSERT_NE(solver, nullptr);
  EXPECT_EQ(solver->numBaseJoints(), 2);
  EXPECT_LT((solver->wristCentreInEndEffector() - Vector3d(0, 0, -0.131)).norm(), 1e-12);
  EXPECT_STREQ(makeIkSolver(robot)->name(), "mobile_spherical_wrist");
  // Masked task components need the general solver.
  IkOptions masked;
  masked.weights << 1, 1, 1, 0, 0, 1;
  EXPECT_EQ(MobileSphericalWristIkSolver::tryCreate(robot, masked), nullptr);
  EXPECT_STREQ(makeIkSolver(robot, masked)->name(), "dls");
}

TEST(MobileSphericalWristIk, NotDetectedWhenTheArmIsNotPumaLike) {
  RobotModel robot = loadPuma();
  // Ending at link5 leaves five revolute joints.
  robot.setEndEffector("link5");
  EXPECT_EQ(MobileSphericalWristIkSolver::tryCreate(robot), nullptr);
  // The planar 3R arm.
  RobotModel planar = RobotModel::loadUrdf(test::dataDir() / "planner/planar3.urdf");
  planar.setEndEffector("tool");
  EXPECT_EQ(MobileSphericalWristIkSolver::tryCreate(planar), nullptr);
  EXPECT_STREQ(makeIkSolver(planar)->name(), "analytic_planar");
}

TEST(MobileSphericalWristIk, PandaIsNotDetectedAndFallsBackToDls) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const auto urdf = fixtures / "robots/panda_description/urdf/panda.urdf";
  if (!fs::exists(urdf)) GTEST_SKIP() << urdf << " absent";
  RobotModel robot = RobotModel::loadUrdf(urdf);
  robot.setEndEffector(robot.linkIndex("panda_hand") >= 0 ? "panda_hand" : "panda_link8");
  ASSERT_EQ(robot.dof(), 7);
  EXPECT_EQ(MobileSphericalWristIkSolver::tryCreate(robot), nullptr);
  EXPECT_STREQ(makeIkSolver(robot)->name(), "dls");
}

// --- FK(IK(X)) = X ------------------------------------------------------------------

// Checks one solution: within the limits, at the target within the default
// tolerances (with a little slack for the polish's own test).
void expectSolves(const RobotModel& robot, const VectorXd& q, const Pose& X_WT,
                  const std::string& what) {
  const IkOptions tol;
  EXPECT_TRUE(robot.withinLimits(q)) << what << " q " << str(q);
  const Pose X_WE = robot.endEffectorPose(q);
  EXPECT_LE(positionError(X_WE, X_WT), tol.position_tolerance * 1.0001) << what << " q " << str(q);
  EXPECT_LE(rotationError(X_WE, X_WT), tol.orientation_tolerance * 1.0001)
      << what << " q " << str(q);
}

// Seeds on the target's base position: the closed form alone must reproduce
// every target (no base sampling, the rng untouched, the base kept).
TEST(MobileSphericalWristIk, RoundTrip1000TargetsFromTheSeedsBase) {
  RobotModel robot = loadPuma();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  ASSERT_NE(solver, nullptr);
  // The base pose is read at every call, not frozen at construction.
  robot.setBasePose(poseFromXyzRpy({0.4, -1.0, 0.02}, {0, 0, 0.8}));
  const unsigned seed = 31337;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(seed);
  int exact = 0;
  const int kTrials = 1000;
  for (int t = 0; t < kTrials; ++t) {
    const VectorXd q_true = randomConfig(robot, gen);
    const Pose X_WT = robot.endEffectorPose(q_true);
    VectorXd seed_q = randomConfig(robot, gen);
    seed_q.head<2>() = q_true.head<2>();
    std::mt19937_64 before = rng;
    const auto q = solver->solve(X_WT, seed_q, rng);
    const std::string what = "seed " + std::to_string(seed) + " trial " + std::to_string(t) +
                             " q_true " + str(q_true) + " seed_q " + str(seed_q);
    ASSERT_TRUE(q) << what;
    EXPECT_LT((q->head<2>() - q_true.head<2>()).norm(), 1e-12) << what;
    EXPECT_EQ(before(), rng()) << "rng advanced, " << what;
    expectSolves(robot, *q, X_WT, what);
    // The closed form is exact, not merely within tolerance.
    if (positionError(robot.endEffectorPose(*q), X_WT) < 1e-9 &&
        rotationError(robot.endEffectorPose(*q), X_WT) < 1e-9)
      ++exact;
  }
  EXPECT_GE(exact, kTrials * 99 / 100) << "seed " << seed;
}

// Seeds anywhere: the base must be found by sampling. Targets near the edge
// of the feasible set (a wrist at its +-100 deg stop with the base near its
// travel limit) leave only a sliver of base positions, so a few per mille may
// be missed; every answer given must be exact.
TEST(MobileSphericalWristIk, RoundTrip1000TargetsFromRandomSeeds) {
  RobotModel robot = loadPuma();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  ASSERT_NE(solver, nullptr);
  robot.setBasePose(poseFromXyzRpy({-0.3, 0.6, 0.0}, {0, 0, -2.0}));
  const unsigned seed = 20240605;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(seed);
  int solved = 0;
  const int kTrials = 1000;
  for (int t = 0; t < kTrials; ++t) {
    const VectorXd q_true = randomConfig(robot, gen);
    const Pose X_WT = robot.endEffectorPose(q_true);
    const VectorXd seed_q = randomConfig(robot, gen);
    const auto q = solver->solve(X_WT, seed_q, rng);
    if (!q) continue;
    ++solved;
    expectSolves(robot, *q, X_WT,
                 "seed " + std::to_string(seed) + " trial " + std::to_string(t) + " q_true " +
                     str(q_true) + " seed_q " + str(seed_q));
  }
  EXPECT_GE(solved, 997) << "seed " << seed;
}

// Counts distinct (shoulder, elbow, wrist) branches of the PUMA solutions
// through the geometry: shoulder = side of the wrist centre relative to the
// j1-j2 plane, elbow = sign of the elbow bend, wrist = sign of theta5.
std::set<int> branches(const std::vector<VectorXd>& sols, int k) {
  std::set<int> out;
  for (const VectorXd& q : sols) {
    // Standard DH: the elbow is straight at theta3 = -pi/2 (the forearm in
    // line with the upper arm, up to the small a3).
    const double elbow = std::sin(q[k + 2] + kPi / 2);
    // Shoulder side: reach along the arm's plane, positive in front.
    const double t2 = q[k + 1], t23 = q[k + 1] + q[k + 2];
    const double reach = 0.4318 * std::cos(t2) + 0.0203 * std::cos(t23) - 0.4318 * std::sin(t23);
    out.insert((reach > 0 ? 4 : 0) + (elbow > 0 ? 2 : 0) + (q[k + 4] > 0 ? 1 : 0));
  }
  return out;
}

TEST(MobileSphericalWristIk, AllEightBranchesAtAFixedBase) {
  const RobotModel robot = loadPuma();
  MobileBaseSampling fixed;
  fixed.base_samples = 0;            // the seed's base position only
  fixed.max_solutions_per_base = 8;  // all of them
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot, IkOptions{}, fixed);
  ASSERT_NE(solver, nullptr);
  // A generic pose in front of the robot, away from every singularity and
  // with all eight branches inside the PUMA's ranges.
  const VectorXd q_true = (VectorXd(8) << 0.7, -0.3, 0.5, 1.9, -1.0, 2.8, -0.8, -2.5).finished();
  const Pose X_WT = robot.endEffectorPose(q_true);
  std::mt19937_64 rng(1);
  const auto all = solver->solveAll(X_WT, q_true, rng, 16);
  ASSERT_EQ(all.size(), 8u);
  EXPECT_LT((all[0] - q_true).cwiseAbs().maxCoeff(), 1e-9) << "the seed's own branch first";
  for (size_t i = 0; i < all.size(); ++i) {
    expectSolves(robot, all[i], X_WT, "solution " + std::to_string(i));
    EXPECT_LT((all[i].head<2>() - q_true.head<2>()).norm(), 1e-15) << "the base stays";
    if (i > 0) {
      EXPECT_LE((all[i - 1] - q_true).norm(), (all[i] - q_true).norm()) << "sorted";
    }
    for (size_t j = 0; j < i; ++j) {
      EXPECT_GT((all[i] - all[j]).cwiseAbs().maxCoeff(), 0.01) << i << " vs " << j;
    }
  }
  EXPECT_EQ(branches(all, 2).size(), 8u);
  // armSolutions gives the same set for the same base.
  EXPECT_EQ(solver->armSolutions(X_WT, q_true.head<2>(), q_true).size(), 8u);
  // solve() returns the seed's branch.
  const auto q = solver->solve(X_WT, q_true, rng);
  ASSERT_TRUE(q);
  EXPECT_LT((*q - q_true).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(MobileSphericalWristIk, SolveAllGathersFromSeveralBasesClosestFirst) {
  const RobotModel robot = loadPuma();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  std::mt19937 gen(4);
  std::mt19937_64 rng(4);
  const VectorXd q_true = randomConfig(robot, gen, 0.2);
  const Pose X_WT = robot.endEffectorPose(q_true);
  // A seed 3 m away from the target's base: nothing from the seed's base.
  VectorXd seed_q = VectorXd::Zero(8);
  seed_q[0] = q_true[0] > 0 ? q_true[0] - 3.0 : q_true[0] + 3.0;
  const auto all = solver->solveAll(X_WT, seed_q, rng, 30);
  ASSERT_GE(all.size(), 20u);
  std::set<std::pair<double, double>> bases;
  for (size_t i = 0; i < all.size(); ++i) {
    expectSolves(robot, all[i], X_WT, "solution " + std::to_string(i));
    if (i > 0) {
      EXPECT_LE((all[i - 1] - seed_q).norm(), (all[i] - seed_q).norm());
    }
    bases.insert({all[i][0], all[i][1]});
  }
  // One solution per base position (MobileBaseSampling's default).
  EXPECT_EQ(bases.size(), all.size());
}

// Repeated calls with the same seed configuration but a running rng give
// different goal sets once sampling is needed (a planner that retries must
// not see the same colliding solutions forever), and the first solution is
// the same every time when the seed's base reaches.
TEST(MobileSphericalWristIk, SolveAllVariesWithTheRngWhenSampling) {
  const RobotModel robot = loadPuma();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  std::mt19937 gen(8);
  std::mt19937_64 rng(8);
  const VectorXd q_true = randomConfig(robot, gen, 0.2);
  const Pose X_WT = robot.endEffectorPose(q_true);
  VectorXd far = VectorXd::Zero(8);
  far[1] = q_true[1] > 0 ? q_true[1] - 3.0 : q_true[1] + 3.0;
  const auto a = solver->solveAll(X_WT, far, rng, 8);
  const auto b = solver->solveAll(X_WT, far, rng, 8);
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), 8u);
  int common = 0;
  for (const auto& x : a)
    for (const auto& y : b) common += (x - y).cwiseAbs().maxCoeff() < 1e-9;
  EXPECT_LT(common, 8);
}

TEST(MobileSphericalWristIk, DeterministicForAGivenRngState) {
  const RobotModel robot = loadPuma();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  std::mt19937 gen(12);
  for (int t = 0; t < 50; ++t) {
    const Pose X_WT = robot.endEffectorPose(randomConfig(robot, gen));
    const VectorXd seed_q = randomConfig(robot, gen);
    std::mt19937_64 a(700 + t), b(700 + t);
    const auto qa = solver->solve(X_WT, seed_q, a);
    const auto qb = solver->solve(X_WT, seed_q, b);
    ASSERT_EQ(qa.has_value(), qb.has_value());
    if (qa) {
      for (int i = 0; i < 8; ++i) EXPECT_EQ((*qa)[i], (*qb)[i]) << "trial " << t;
    }
    EXPECT_EQ(a(), b()) << "rng advanced differently, trial " << t;
    const auto sa = solver->solveAll(X_WT, seed_q, a, 6);
    const auto sb = solver->solveAll(X_WT, seed_q, b, 6);
    ASSERT_EQ(sa.size(), sb.size());
    for (size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i], sb[i]) << "trial " << t;
    EXPECT_EQ(a(), b()) << "rng advanced differently, trial " << t;
  }
}

TEST(MobileSphericalWristIk, RejectsUnreachableTargetsFast) {
  const RobotModel robot = loadPuma();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  std::mt19937_64 rng(5);
  const VectorXd seed_q = VectorXd::Zero(8);
  const std::vector<Pose> targets = {
      poseFromXyzRpy({0.5, 0.0, 3.0}, {0, 0, 0}),     // 1.6 m above the shoulder's reach
      poseFromXyzRpy({0.5, 0.0, -1.5}, {0, 0, 0}),    // below the floor
      poseFromXyzRpy({30.0, 0.0, 1.0}, {0, 0, 0}),    // beyond the base's +-4 m travel
      poseFromXyzRpy({-6.0, 5.5, 1.0}, {kPi, 0, 0}),  // just beyond it, diagonally
  };
  const auto start = std::chrono::steady_clock::now();
  constexpr int kRepeats = 20;
  for (int r = 0; r < kRepeats; ++r) {
    for (size_t i = 0; i < targets.size(); ++i) {
      EXPECT_FALSE(solver->solve(targets[i], seed_q, rng)) << "target " << i;
      EXPECT_TRUE(solver->solveAll(targets[i], seed_q, rng, 4).empty()) << "target " << i;
    }
  }
  const double per_call_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      (2.0 * kRepeats * static_cast<double>(targets.size()));
  // Microseconds in a release build; the bound leaves room for sanitizers.
  EXPECT_LT(per_call_ms, 2.0);
}

// --- fixed-base PUMA ----------------------------------------------------------------

TEST(MobileSphericalWristIk, FixedBaseDhPuma) {
  RobotModel robot = loadDhPuma();
  ASSERT_EQ(robot.dof(), 6);
  robot.setBasePose(poseFromXyzRpy({1.0, 0.5, 0.2}, {0.1, -0.2, 2.0}));
  MobileBaseSampling all_branches;
  all_branches.max_solutions_per_base = 8;
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot, IkOptions{}, all_branches);
  ASSERT_NE(solver, nullptr);
  EXPECT_EQ(solver->numBaseJoints(), 0);
  EXPECT_STREQ(makeIkSolver(robot)->name(), "mobile_spherical_wrist");
  // The tool is 0.2 m beyond the wrist centre.
  EXPECT_LT((solver->wristCentreInEndEffector() - Vector3d(0, 0, -0.2)).norm(), 1e-12);

  const unsigned seed = 606;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(seed);
  for (int t = 0; t < 500; ++t) {
    const VectorXd q_true = randomConfig(robot, gen);
    const Pose X_WT = robot.endEffectorPose(q_true);
    const auto q = solver->solve(X_WT, randomConfig(robot, gen), rng);
    const std::string what =
        "seed " + std::to_string(seed) + " trial " + std::to_string(t) + " q_true " + str(q_true);
    ASSERT_TRUE(q) << what;
    expectSolves(robot, *q, X_WT, what);
  }
  // The 8 branches of a generic pose, every one reproducing the target.
  const VectorXd q_true = (VectorXd(6) << 0.5, 1.9, -1.0, 2.8, -0.8, -2.5).finished();
  const Pose X_WT = robot.endEffectorPose(q_true);
  const auto all = solver->solveAll(X_WT, q_true, rng, 16);
  ASSERT_EQ(all.size(), 8u);
  EXPECT_EQ(branches(all, 0).size(), 8u);
  for (size_t i = 0; i < all.size(); ++i) expectSolves(robot, all[i], X_WT, std::to_string(i));
  // Same kinematics as the mobile robot's arm: same joint values for the same
  // target relative to the shoulder.
  const RobotModel mobile = loadPuma();
  VectorXd qm(8);
  qm << 0, 0, q_true;
  Pose X_shoulder = Pose::Identity();
  X_shoulder.translation() = Vector3d(0, 0, 0.90 - 0.6718);
  const Pose X_rel = robot.basePose().inverse() * X_WT;
  const Pose X_mobile_wrist = mobile.linkPose(qm, mobile.linkIndex("link6"));
  const Pose X_dh_wrist = X_shoulder * X_rel * Eigen::Translation3d(0, 0, -0.2) *
                          Eigen::AngleAxisd(-0.4, Vector3d::UnitZ());
  EXPECT_LT((X_mobile_wrist.matrix() - X_dh_wrist.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

// The PUMA 560 URDF of Corke's toolbox (its own frames and a 0.4331 m
// forearm), when the fixtures are present.
TEST(MobileSphericalWristIk, Puma560DescriptionFixture) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const auto urdf = fixtures / "robots/puma560_description/urdf/puma560_robot.urdf";
  if (!fs::exists(urdf)) GTEST_SKIP() << urdf << " absent";
  RobotModel robot = RobotModel::loadUrdf(urdf);
  ASSERT_EQ(robot.dof(), 6);
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  ASSERT_NE(solver, nullptr);
  const unsigned seed = 560;
  std::mt19937 gen(seed);
  std::mt19937_64 rng(seed);
  for (int t = 0; t < 300; ++t) {
    const VectorXd q_true = randomConfig(robot, gen);
    const Pose X_WT = robot.endEffectorPose(q_true);
    const auto q = solver->solve(X_WT, VectorXd::Zero(6), rng);
    const std::string what =
        "seed " + std::to_string(seed) + " trial " + std::to_string(t) + " q_true " + str(q_true);
    ASSERT_TRUE(q) << what;
    expectSolves(robot, *q, X_WT, what);
  }
}

}  // namespace
}  // namespace rsc
