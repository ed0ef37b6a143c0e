// RobotModel: URDF loading (urdfdom), package:// resolution, collision shapes,
// forward kinematics against closed forms and an independent Panda model,
// Jacobian against central finite differences, adjacency, bad input.
#include <console_bridge/console.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/model/robot.h"
#include "test_support.h"

// urdfdom's parseURDF leaks the links it has made when it gives up on a
// joint loop or a link with two parents (its links hold each other by
// shared_ptr); the bad-URDF tests feed it such files on purpose. Only that.
extern "C" const char* __lsan_default_suppressions() { return "leak:urdf::parseURDF\n"; }

namespace rsc {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

fs::path urdfDir() { return test::dataDir() / "urdf"; }

// Uniform within limits; continuous joints in [-pi, pi].
VectorXd randomConfig(const RobotModel& robot, std::mt19937& rng) {
  VectorXd q(robot.dof());
  const VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  for (int i = 0; i < robot.dof(); ++i) {
    const double a = std::isfinite(lo[i]) ? lo[i] : -kPi;
    const double b = std::isfinite(hi[i]) ? hi[i] : kPi;
    q[i] = std::uniform_real_distribution<double>(a, b)(rng);
  }
  return q;
}

Pose randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Quaterniond q(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
  Pose X = Pose::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Vector3d(u(rng), u(rng), u(rng));
  return X;
}

double poseError(const Pose& a, const Pose& b) {
  return std::max((a.translation() - b.translation()).norm(),
                  (a.linear() - b.linear()).cwiseAbs().maxCoeff());
}

// The Jacobian against central differences of endEffectorPose: position
// directly, orientation through the log map of R(q+h) R(q-h)^T.
void checkJacobian(RobotModel& robot, const std::string& label, unsigned seed) {
  SCOPED_TRACE(label + ", seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  constexpr double h = 1e-6;
  for (int sample = 0; sample < 20; ++sample) {
    const VectorXd q = randomConfig(robot, rng);
    const Eigen::MatrixXd J = robot.jacobian(q);
    ASSERT_EQ(J.rows(), 6);
    ASSERT_EQ(J.cols(), robot.dof());
    Eigen::MatrixXd J_fd(6, robot.dof());
    for (int i = 0; i < robot.dof(); ++i) {
      VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Pose Xp = robot.endEffectorPose(qp), Xm = robot.endEffectorPose(qm);
      J_fd.block<3, 1>(0, i) = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::AngleAxisd aa(Matrix3d(Xp.linear() * Xm.linear().transpose()));
      J_fd.block<3, 1>(3, i) = aa.angle() * aa.axis() / (2 * h);
    }
    EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-6)
        << "sample " << sample << " q = [" << q.transpose() << "]\nJ =\n"
        << J << "\nfinite differences =\n"
        << J_fd;
  }
}

// --- planar 3R -----------------------------------------------------------------

TEST(RobotPlanar3, StructureAndLimits) {
  const RobotModel robot = RobotModel::loadUrdf(urdfDir() / "planar3.urdf");
  EXPECT_EQ(robot.name(), "planar3");
  EXPECT_EQ(robot.numLinks(), 5);
  EXPECT_EQ(robot.numJoints(), 4);
  EXPECT_EQ(robot.rootLink(), 0);
  EXPECT_EQ(robot.link(0).name, "base");
  EXPECT_EQ(robot.link(robot.endEffector()).name, "tool");
  EXPECT_EQ(robot.dof(), 3);
  EXPECT_EQ(robot.planningJointNames(), (std::vector<std::string>{"j1", "j2", "j3"}));
  EXPECT_EQ(robot.lowerLimits(), Vector3d(-3.14159, -2.0, -2.5));
  EXPECT_EQ(robot.upperLimits(), Vector3d(3.14159, 2.0, 2.5));
  EXPECT_EQ(robot.joint(robot.jointIndex("j1")).max_velocity, 1.5);
  EXPECT_EQ(robot.joint(robot.jointIndex("tool_joint")).type, JointType::Fixed);
  EXPECT_EQ(robot.linkIndex("nope"), -1);
  EXPECT_EQ(robot.jointIndex("nope"), -1);
  EXPECT_TRUE(robot.visualOnlyLinks().empty());
  // The documented numbering: joint i is the parent joint of link i + 1.
  for (int j = 0; j < robot.numJoints(); ++j) {
    EXPECT_EQ(robot.joint(j).child_link, j + 1);
    EXPECT_LT(robot.joint(j).parent_link, j + 1);
    EXPECT_EQ(robot.link(j + 1).parent_joint, j);
  }
  EXPECT_TRUE(robot.withinLimits(Vector3d(0.1, -1.9, 2.5)));
  EXPECT_FALSE(robot.withinLimits(Vector3d(0.1, -2.1, 0.0)));
  EXPECT_FALSE(robot.withinLimits(Vector3d(0.1, std::nan(""), 0.0)));
  EXPECT_FALSE(robot.withinLimits(Eigen::Vector2d(0.1, 0.2)));
  EXPECT_TRUE(robot.withinLimits(Vector3d(0.1, -2.0 - 1e-10, 0.0)));
  EXPECT_FALSE(robot.withinLimits(Vector3d(0.1, -2.0 - 1e-10, 0.0), 0.0));
}

TEST(RobotPlanar3, ForwardKinematicsMatchesClosedForm) {
  RobotModel robot = RobotModel::loadUrdf(urdfDir() / "planar3.urdf");
  const unsigned seed = 11;
  std::mt19937 rng(seed);
  const double L1 = 0.5, L2 = 0.4, L3 = 0.3, h = 0.1;
  std::vector<Pose> X_WL;
  for (int sample = 0; sample < 50; ++sample) {
    const Pose X_WB = sample % 2 ? randomPose(rng) : Pose::Identity();
    robot.setBasePose(X_WB);
    const VectorXd q = randomConfig(robot, rng);
    const double a1 = q[0], a12 = q[0] + q[1], a123 = q[0] + q[1] + q[2];
    Pose expected = Pose::Identity();
    expected.translation() =
        Vector3d(L1 * std::cos(a1) + L2 * std::cos(a12) + L3 * std::cos(a123),
                 L1 * std::sin(a1) + L2 * std::sin(a12) + L3 * std::sin(a123), h);
    expected.linear() = Eigen::AngleAxisd(a123, Vector3d::UnitZ()).toRotationMatrix();
    expected = X_WB * expected;
    EXPECT_LT(poseError(robot.endEffectorPose(q), expected), 1e-12)
        << "seed " << seed << " sample " << sample << " q = " << q.transpose();
    // Link 2's origin (joint j2) is at the end of link 1.
    robot.forwardKinematics(q, X_WL);
    ASSERT_EQ(X_WL.size(), 5u);
    const Vector3d p2 = X_WB * Vector3d(L1 * std::cos(a1), L1 * std::sin(a1), h);
    EXPECT_LT((X_WL[robot.linkIndex("link2")].translation() - p2).norm(), 1e-12);
    EXPECT_LT(poseError(X_WL[0], X_WB), 1e-15);
    for (int l = 0; l < robot.numLinks(); ++l) {
      EXPECT_LT(poseError(X_WL[l], robot.linkPose(q, l)), 1e-12) << "link " << l;
    }
  }
}

TEST(RobotPlanar3, CollisionShapes) {
  const RobotModel robot = RobotModel::loadUrdf(urdfDir() / "planar3.urdf");
  const Link& base = robot.link(robot.linkIndex("base"));
  ASSERT_EQ(base.collision.size(), 1u);
  EXPECT_EQ(base.collision[0].kind, Shape::Kind::Cylinder);
  EXPECT_EQ(base.collision[0].radius, 0.1);
  EXPECT_EQ(base.collision[0].length, 0.1);

  const Link& link1 = robot.link(robot.linkIndex("link1"));
  ASSERT_EQ(link1.collision.size(), 1u);
  const Shape& box = link1.collision[0];
  EXPECT_EQ(box.kind, Shape::Kind::Box);
  EXPECT_EQ(box.box_size, Vector3d(0.5, 0.05, 0.05));
  EXPECT_LT((box.X_LS.translation() - Vector3d(0.25, 0, 0)).norm(), 1e-15);
  // toMesh is in the link frame: the box spans x in [0, 0.5].
  const Eigen::AlignedBox3d b1 = box.toMesh().bounds();
  EXPECT_NEAR(b1.min().x(), 0.0, 1e-12);
  EXPECT_NEAR(b1.max().x(), 0.5, 1e-12);
  EXPECT_NEAR(b1.max().y(), 0.025, 1e-12);

  // Cylinder turned onto the x axis by its origin rpy.
  const Shape& cyl = robot.link(robot.linkIndex("link3")).collision.at(0);
  const TriangleMesh cm = cyl.toMesh();
  EXPECT_TRUE(cm.isClosed());
  EXPECT_NEAR(cm.bounds().min().x(), 0.0, 1e-9);
  EXPECT_NEAR(cm.bounds().max().x(), 0.3, 1e-9);
  EXPECT_NEAR(cm.bounds().max().y(), 0.02, 1e-3);
  EXPECT_NEAR(cm.bounds().max().z(), 0.02, 1e-3);

  const Shape& sphere = robot.link(robot.linkIndex("tool")).collision.at(0);
  EXPECT_EQ(sphere.kind, Shape::Kind::Sphere);
  EXPECT_EQ(sphere.radius, 0.03);
  const TriangleMesh sm = sphere.toMesh();
  EXPECT_GT(sm.signedVolume(), 0.0);
  EXPECT_LT(sm.signedVolume(), 4.0 / 3.0 * kPi * 0.03 * 0.03 * 0.03);
  for (const Vector3d& v : sm.vertices) EXPECT_NEAR(v.norm(), 0.03, 1e-12);
}

TEST(RobotPlanar3, AdjacencyOfSerialChain) {
  const RobotModel robot = RobotModel::loadUrdf(urdfDir() / "planar3.urdf");
  auto idx = [&](const char* n) { return robot.linkIndex(n); };
  EXPECT_TRUE(robot.adjacent(idx("base"), idx("link1")));
  EXPECT_TRUE(robot.adjacent(idx("link1"), idx("base")));
  EXPECT_TRUE(robot.adjacent(idx("link1"), idx("link1")));
  EXPECT_FALSE(robot.adjacent(idx("base"), idx("link2")));
  EXPECT_TRUE(robot.adjacent(idx("link3"), idx("tool")));
  // tool is welded to link3, which is joined to link2 by one joint.
  EXPECT_TRUE(robot.adjacent(idx("link2"), idx("tool")));
  EXPECT_FALSE(robot.adjacent(idx("link1"), idx("tool")));
}

TEST(RobotPlanar3, JacobianMatchesFiniteDifferences) {
  RobotModel robot = RobotModel::loadUrdf(urdfDir() / "planar3.urdf");
  checkJacobian(robot, "planar3", 101);
  std::mt19937 rng(7);
  robot.setBasePose(randomPose(rng));
  checkJacobian(robot, "planar3 with base pose", 102);
  // Planar about z: no angular velocity about x or y, no z velocity.
  const Eigen::MatrixXd J = robot.jacobian(Vector3d(0.3, -0.2, 0.1));
  const Matrix3d R = robot.basePose().linear();
  const Eigen::MatrixXd Jv_B = R.transpose() * J.topRows(3);
  const Eigen::MatrixXd Jw_B = R.transpose() * J.bottomRows(3);
  EXPECT_LT(Jv_B.row(2).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(Jw_B.topRows(2).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((Jw_B.row(2).transpose() - Vector3d::Ones()).norm(), 1e-12);
}

TEST(RobotModelApi, BadConfigurationSizeAndIndex) {
  const RobotModel robot = RobotModel::loadUrdf(urdfDir() / "planar3.urdf");
  std::vector<Pose> X;
  EXPECT_THROW(robot.forwardKinematics(Eigen::Vector2d::Zero(), X), std::invalid_argument);
  EXPECT_THROW(robot.jacobian(VectorXd::Zero(4)), std::invalid_argument);
  EXPECT_THROW(robot.linkPose(Vector3d::Zero(), 99), std::out_of_range);
  EXPECT_THROW(robot.adjacent(0, -1), std::out_of_range);
}

// --- prismatic + continuous + fixed ----------------------------------------------

TEST(RobotMixed, StructureDefaultsAndDocumentOrder) {
  const RobotModel robot = RobotModel::loadUrdf(urdfDir() / "mixed.urdf");
  EXPECT_EQ(robot.numLinks(), 7);
  EXPECT_EQ(robot.link(robot.rootLink()).name, "world");
  // The first child joint in document order is "rail", though "a_side_joint"
  // sorts first by name.
  const Link& world = robot.link(robot.rootLink());
  ASSERT_EQ(world.child_joints.size(), 2u);
  EXPECT_EQ(robot.joint(world.child_joints[0]).name, "rail");
  EXPECT_EQ(robot.joint(world.child_joints[1]).name, "a_side_joint");
  EXPECT_EQ(robot.link(robot.endEffector()).name, "tool");
  EXPECT_EQ(robot.planningJointNames(), (std::vector<std::string>{"rail", "spin", "elbow"}));

  const Joint& rail = robot.joint(robot.jointIndex("rail"));
  EXPECT_EQ(rail.type, JointType::Prismatic);
  EXPECT_EQ(rail.axis, Vector3d::UnitX());  // normalised from (2, 0, 0)
  EXPECT_EQ(rail.max_velocity, 0.5);
  const Joint& spin = robot.joint(robot.jointIndex("spin"));
  EXPECT_EQ(spin.type, JointType::Continuous);
  EXPECT_EQ(spin.max_velocity, 3.0);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(robot.lowerLimits(), Vector3d(-0.5, -inf, -1.5));
  EXPECT_EQ(robot.upperLimits(), Vector3d(1.0, inf, 1.5));
  EXPECT_TRUE(robot.withinLimits(Vector3d(0.9, 100.0, 1.0)));
  EXPECT_FALSE(robot.withinLimits(Vector3d(1.1, 0.0, 0.0)));
  EXPECT_FALSE(robot.withinLimits(Vector3d(0.0, inf, 0.0)));

  ASSERT_EQ(robot.visualOnlyLinks().size(), 1u);
  EXPECT_EQ(robot.link(robot.visualOnlyLinks()[0]).name, "mount");
  EXPECT_TRUE(robot.link(robot.linkIndex("tool")).collision.empty());
}

TEST(RobotMixed, ForwardKinematicsMatchesClosedForm) {
  RobotModel robot = RobotModel::loadUrdf(urdfDir() / "mixed.urdf");
  const unsigned seed = 23;
  std::mt19937 rng(seed);
  std::vector<Pose> X_WL;
  for (int sample = 0; sample < 50; ++sample) {
    const VectorXd q = randomConfig(robot, rng);
    const double d = q[0], alpha = kPi / 2 + q[1], th = q[2];
    const Vector3d p_tool(d + 0.4 * std::cos(th) * std::cos(alpha),
                          0.1 + 0.4 * std::cos(th) * std::sin(alpha), 0.55 - 0.4 * std::sin(th));
    const Matrix3d R_tool =
        (Eigen::AngleAxisd(alpha, Vector3d::UnitZ()) * Eigen::AngleAxisd(th, Vector3d::UnitY()))
            .toRotationMatrix();
    const Pose X = robot.endEffectorPose(q);
    EXPECT_LT((X.translation() - p_tool).norm(), 1e-12)
        << "seed " << seed << " sample " << sample << " q = " << q.transpose();
    EXPECT_LT((X.linear() - R_tool).cwiseAbs().maxCoeff(), 1e-12);

    // The side branch is off the chain: held at 0 clamped into [0.2, 1.0].
    robot.forwardKinematics(q, X_WL);
    const Pose& X_side = X_WL[robot.linkIndex("side")];
    EXPECT_LT((X_side.translation() - Vector3d(0, 1, 0)).norm(), 1e-15);
    EXPECT_LT((X_side.linear() - Eigen::AngleAxisd(0.2, Vector3d::UnitZ()).toRotationMatrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
    EXPECT_LT((X_WL[robot.linkIndex("cart")].translation() - Vector3d(d, 0, 0.05)).norm(), 1e-15);
  }
}

TEST(RobotMixed, SetEndEffectorChangesChain) {
  RobotModel robot = RobotModel::loadUrdf(urdfDir() / "mixed.urdf");
  robot.setEndEffector("side");
  EXPECT_EQ(robot.dof(), 1);
  EXPECT_EQ(robot.planningJointNames(), std::vector<std::string>{"a_side_joint"});
  const VectorXd q = VectorXd::Constant(1, 0.7);
  const Pose X = robot.endEffectorPose(q);
  EXPECT_LT((X.linear() - Eigen::AngleAxisd(0.7, Vector3d::UnitZ()).toRotationMatrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  // The arm is now off the chain, at rail 0, spin 0, elbow 0.
  EXPECT_LT(
      (robot.linkPose(q, robot.linkIndex("tool")).translation() - Vector3d(0, 0.5, 0.55)).norm(),
      1e-12);
  checkJacobian(robot, "mixed, end effector side", 201);

  robot.setEndEffector("mount");
  EXPECT_EQ(robot.planningJointNames(), std::vector<std::string>{"rail"});
  robot.setEndEffector("world");
  EXPECT_EQ(robot.dof(), 0);
  EXPECT_EQ(robot.jacobian(VectorXd()).cols(), 0);
  EXPECT_THROW_MSG(robot.setEndEffector("gripper"), InputError, "no link named 'gripper'");
}

TEST(RobotMixed, JacobianMatchesFiniteDifferences) {
  RobotModel robot = RobotModel::loadUrdf(urdfDir() / "mixed.urdf");
  checkJacobian(robot, "mixed", 202);
  std::mt19937 rng(3);
  robot.setBasePose(randomPose(rng));
  checkJacobian(robot, "mixed with base pose", 203);
}

TEST(RobotMixed, MeshScaleAndSharing) {
  const RobotModel robot = RobotModel::loadUrdf(urdfDir() / "mixed.urdf");
  const Link& arm = robot.link(robot.linkIndex("arm"));
  ASSERT_EQ(arm.collision.size(), 2u);
  const Shape& s0 = arm.collision[0];
  const Shape& s1 = arm.collision[1];
  ASSERT_EQ(s0.kind, Shape::Kind::Mesh);
  ASSERT_TRUE(s0.mesh);
  const Eigen::AlignedBox3d b = s0.mesh->bounds();
  EXPECT_LT((b.min() - Vector3d(-0.2, -0.05, -0.025)).norm(), 1e-12);
  EXPECT_LT((b.max() - Vector3d(0.2, 0.05, 0.025)).norm(), 1e-12);
  EXPECT_NEAR(s0.mesh->signedVolume(), 0.4 * 0.1 * 0.05, 1e-12);
  // Link frame: offset by the collision origin.
  EXPECT_NEAR(s0.toMesh().bounds().min().x(), 0.0, 1e-12);
  EXPECT_NEAR(s1.toMesh().bounds().max().x(), 0.5, 1e-12);
  // Same file (relative path and relative file:// URI) and scale: one mesh.
  EXPECT_EQ(s0.mesh.get(), s1.mesh.get());
  EXPECT_EQ(fs::path(s0.mesh_file).filename(), "unit_box.obj");
  EXPECT_TRUE(fs::path(s0.mesh_file).is_absolute());

  // Same file, other scale: another mesh.
  const Shape& side = robot.link(robot.linkIndex("side")).collision.at(0);
  EXPECT_NE(side.mesh.get(), s0.mesh.get());
  EXPECT_NEAR(side.mesh->signedVolume(), 1.0, 1e-12);
}

TEST(RobotMixed, AdjacencyWithFixedJoints) {
  const RobotModel robot = RobotModel::loadUrdf(urdfDir() / "mixed.urdf");
  auto adj = [&](const char* a, const char* b) {
    const bool ab = robot.adjacent(robot.linkIndex(a), robot.linkIndex(b));
    EXPECT_EQ(ab, robot.adjacent(robot.linkIndex(b), robot.linkIndex(a))) << a << " " << b;
    return ab;
  };
  // Rigid groups: {world} {cart, mount} {rotor} {arm, tool} {side}.
  EXPECT_TRUE(adj("cart", "mount"));   // fixed joint
  EXPECT_TRUE(adj("arm", "tool"));     // fixed joint
  EXPECT_TRUE(adj("world", "cart"));   // one prismatic joint
  EXPECT_TRUE(adj("world", "mount"));  // mount welded to cart
  EXPECT_TRUE(adj("cart", "rotor"));   // cart's group joined to rotor by spin
  EXPECT_TRUE(adj("rotor", "tool"));   // tool welded to arm, joined to rotor by elbow
  EXPECT_TRUE(adj("world", "side"));
  EXPECT_FALSE(adj("cart", "arm"));  // two joints apart
  EXPECT_FALSE(adj("mount", "tool"));
  EXPECT_FALSE(adj("world", "rotor"));
  EXPECT_FALSE(adj("cart", "side"));  // siblings through world
  EXPECT_FALSE(adj("side", "rotor"));
}

// --- package:// resolution -------------------------------------------------------

TEST(RobotPackages, PackageXmlNameBeatsFolderName) {
  // pkgtest/robot_pkg_dir/package.xml names the package "rsc_test_robot";
  // pkgtest/rsc_test_robot/ is a decoy folder with a 0.6 m cube.
  const RobotModel robot =
      RobotModel::loadUrdf(urdfDir() / "pkgtest/robot_pkg_dir/urdf/by_package_xml.urdf");
  const Shape& s = robot.link(0).collision.at(0);
  EXPECT_EQ(fs::path(s.mesh_file).parent_path().parent_path().filename(), "robot_pkg_dir");
  // 0.2 m cube scaled by (1, 2, 3).
  // (assimp reads single-precision vertices)
  EXPECT_LT((s.mesh->bounds().sizes() - Vector3d(0.2, 0.4, 0.6)).norm(), 1e-6);
}

TEST(RobotPackages, FolderNameFallback) {
  const RobotModel robot =
      RobotModel::loadUrdf(urdfDir() / "pkgtest/robot_pkg_dir/urdf/by_folder_name.urdf");
  const Shape& s = robot.link(0).collision.at(0);
  EXPECT_EQ(fs::path(s.mesh_file).parent_path().parent_path().filename(), "rsc_folder_pkg");
  EXPECT_LT((s.mesh->bounds().sizes() - Vector3d(0.4, 0.4, 0.4)).norm(), 1e-6);
}

// Restores an environment variable on scope exit.
class ScopedEnv {
 public:
  explicit ScopedEnv(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v;
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

void writeText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(RobotPackages, PackagePathFromEnvironmentAndOptions) {
  ScopedEnv restore("RSC_PACKAGE_PATH");
  ::unsetenv("RSC_PACKAGE_PATH");
  const fs::path tmp = test::tempDir("robot_pkgpath");
  // The package is 3 folders deep under store/, out of reach of the search
  // around the URDF (its folder and 3 ancestors, 2 deep each).
  const fs::path pkg = tmp / "store/x/y/some_folder";
  writeText(pkg / "package.xml", "<package><name>rsc_env_pkg</name></package>\n");
  fs::create_directories(pkg / "m");
  fs::copy_file(urdfDir() / "meshes/unit_box.obj", pkg / "m/part.obj");
  const fs::path urdf = tmp / "a/b/c/d/robot.urdf";
  writeText(urdf,
            "<robot name=\"env\"><link name=\"base\"><collision><geometry>"
            "<mesh filename=\"package://rsc_env_pkg/m/part.obj\" scale=\"0.5 0.5 0.5\"/>"
            "</geometry></collision></link></robot>\n");

  EXPECT_THROW_MSG(RobotModel::loadUrdf(urdf), InputError, "package 'rsc_env_pkg' not found");

  ::setenv("RSC_PACKAGE_PATH", ("/nonexistent_rsc_folder::" + (tmp / "store").string()).c_str(), 1);
  const RobotModel from_env = RobotModel::loadUrdf(urdf);
  EXPECT_EQ(fs::path(from_env.link(0).collision.at(0).mesh_file), (pkg / "m/part.obj"));
  EXPECT_NEAR(from_env.link(0).collision.at(0).mesh->signedVolume(), 0.125, 1e-12);

  ::unsetenv("RSC_PACKAGE_PATH");
  UrdfLoadOptions options;
  options.package_path = {tmp / "store"};
  const RobotModel from_options = RobotModel::loadUrdf(urdf, options);
  EXPECT_EQ(fs::path(from_options.link(0).collision.at(0).mesh_file), (pkg / "m/part.obj"));
  fs::remove_all(tmp);
}

TEST(RobotPackages, AbsoluteFileUriWithEscapes) {
  const fs::path tmp = test::tempDir("robot_fileuri");
  const fs::path mesh_dir = tmp / "with space";
  fs::create_directories(mesh_dir);
  fs::copy_file(urdfDir() / "meshes/unit_box.obj", mesh_dir / "box.obj");
  std::string uri = "file://" + (tmp / "with%20space/box.obj").string();
  writeText(tmp / "urdf/robot.urdf",
            "<robot name=\"f\"><link name=\"base\"><collision><geometry><mesh filename=\"" + uri +
                "\"/></geometry></collision></link></robot>\n");
  const RobotModel robot = RobotModel::loadUrdf(tmp / "urdf/robot.urdf");
  EXPECT_EQ(fs::path(robot.link(0).collision.at(0).mesh_file), mesh_dir / "box.obj");
  fs::remove_all(tmp);
}

// --- bad input ---------------------------------------------------------------------

fs::path bad(const char* name) { return urdfDir() / "bad" / name; }

TEST(RobotBadInput, EachFileHasItsOwnMessage) {
  using R = RobotModel;
  EXPECT_THROW_MSG(R::loadUrdf(bad("does_not_exist.urdf")), InputError,
                   "does_not_exist.urdf: URDF file does not exist");
  EXPECT_THROW_MSG(R::loadUrdf(urdfDir() / "bad"), InputError, "is a directory");
  // Not well-formed: tinyxml2's error and line (urdfdom's tinyxml would say
  // "Error reading end tag" or "Error parsing Element." without a line).
  EXPECT_THROW_MSG(R::loadUrdf(bad("malformed.urdf")), InputError,
                   "malformed.urdf:8: malformed XML: Error=XML_ERROR_MISMATCHED_ELEMENT");
  EXPECT_THROW_MSG(R::loadUrdf(bad("unquoted_attribute.urdf")), InputError,
                   "unquoted_attribute.urdf:4: malformed XML: Error=XML_ERROR_PARSING_ATTRIBUTE");
  EXPECT_THROW_MSG(R::loadUrdf(bad("empty.urdf")), InputError,
                   "empty.urdf: the URDF file is empty");
  EXPECT_THROW_MSG(R::loadUrdf(bad("not_a_robot.urdf")), InputError,
                   "Could not find the 'robot' element");
  // urdfdom's own text, with the joint's line and name recovered.
  EXPECT_THROW_MSG(R::loadUrdf(bad("unknown_joint_type.urdf")), InputError,
                   "unknown_joint_type.urdf:5: joint 'banana_joint': invalid URDF: Joint "
                   "[banana_joint] has no known type [banana]");
  EXPECT_THROW_MSG(R::loadUrdf(bad("spherical_joint.urdf")), InputError,
                   "Joint [ball_joint] has no known type [spherical]");
  EXPECT_THROW_MSG(R::loadUrdf(bad("floating_joint.urdf")), InputError,
                   "floating_joint.urdf:6: joint 'free_joint': joint type 'floating' is not "
                   "supported (supported: revolute, continuous, prismatic, fixed)");
  EXPECT_THROW_MSG(R::loadUrdf(bad("planar_joint.urdf")), InputError,
                   "joint 'slide_plane': joint type 'planar' is not supported");
  EXPECT_THROW_MSG(R::loadUrdf(bad("missing_limits.urdf")), InputError,
                   "Joint [unlimited] is of type REVOLUTE but it does not specify limits");
  EXPECT_THROW_MSG(R::loadUrdf(bad("inverted_limits.urdf")), InputError,
                   "joint 'backwards': invalid <limit>: lower 0.5, upper -0.5");
  EXPECT_THROW_MSG(R::loadUrdf(bad("zero_axis.urdf")), InputError,
                   "zero_axis.urdf:5: joint 'no_axis': zero or non-finite <axis>");
  EXPECT_THROW_MSG(R::loadUrdf(bad("two_roots.urdf")), InputError,
                   "Two root links found: [a] and [b]");
  EXPECT_THROW_MSG(R::loadUrdf(bad("capsule_collision.urdf")), InputError,
                   "Unknown geometry type 'capsule'");
  EXPECT_THROW_MSG(R::loadUrdf(bad("missing_mesh.urdf")), InputError,
                   "missing_mesh.urdf:3: link 'base': collision mesh 'meshes/does_not_exist.stl' "
                   "not found: ");
  EXPECT_THROW_MSG(R::loadUrdf(bad("missing_mesh.urdf")), InputError,
                   (urdfDir() / "bad/meshes/does_not_exist.stl").string() + " does not exist");
  EXPECT_THROW_MSG(R::loadUrdf(bad("unknown_package.urdf")), InputError,
                   "link 'base': collision mesh "
                   "'package://rsc_no_such_package_xyz/meshes/base.stl': package "
                   "'rsc_no_such_package_xyz' not found");
  EXPECT_THROW_MSG(R::loadUrdf(bad("malformed_package_uri.urdf")), InputError,
                   "malformed package URI");
  EXPECT_THROW_MSG(R::loadUrdf(bad("unsupported_scheme.urdf")), InputError,
                   "unsupported URI scheme");
  // The mesh loader's own message is kept.
  EXPECT_THROW_MSG(R::loadUrdf(bad("bad_mesh.urdf")), InputError,
                   "link 'base': cannot load collision mesh 'not_a_mesh.stl': ");
  EXPECT_THROW_MSG(R::loadUrdf(bad("bad_mesh.urdf")), InputError, "not_a_mesh.stl:");
}

TEST(RobotBadInput, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: file permissions are not enforced";
  const fs::path tmp = test::tempDir("robot_unreadable");
  const fs::path p = tmp / "secret.urdf";
  writeText(p, "<robot name=\"x\"><link name=\"a\"/></robot>\n");
  fs::permissions(p, fs::perms::none);
  EXPECT_THROW_MSG(RobotModel::loadUrdf(p), InputError, "URDF file cannot be opened");
  fs::permissions(p, fs::perms::owner_all);
  fs::remove_all(tmp);
}

// Records what reaches console_bridge.
class RecordingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    messages.push_back(text);
  }
  std::vector<std::string> messages;
};

TEST(RobotBadInput, UrdfdomOutputIsCapturedAndHandlerRestored) {
  RecordingHandler handler;
  console_bridge::useOutputHandler(&handler);
  testing::internal::CaptureStderr();
  EXPECT_THROW(RobotModel::loadUrdf(bad("unknown_joint_type.urdf")), InputError);
  EXPECT_THROW(RobotModel::loadUrdf(bad("malformed.urdf")), InputError);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "");
  EXPECT_TRUE(handler.messages.empty()) << handler.messages.front();
  // Our handler is back in place afterwards.
  CONSOLE_BRIDGE_logError("after load");
  ASSERT_EQ(handler.messages.size(), 1u);
  EXPECT_EQ(handler.messages[0], "after load");
  console_bridge::restorePreviousOutputHandler();
}

// --- Panda (third-party fixture) ------------------------------------------------

// Independent Panda model 1: Franka's published modified-DH parameters (Craig
// convention, T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d)), flange d = 0.107.
Matrix4d pandaDh(const VectorXd& q) {
  const double a[8] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[8] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double alpha[8] = {0, -kPi / 2, kPi / 2, kPi / 2, -kPi / 2, kPi / 2, kPi / 2, 0};
  Matrix4d T = Matrix4d::Identity();
  for (int i = 0; i < 8; ++i) {
    const double th = i < 7 ? q[i] : 0.0;
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    const double ct = std::cos(th), st = std::sin(th);
    Matrix4d Ti;
    Ti << ct, -st, 0, a[i], st * ca, ct * ca, -sa, -d[i] * sa, st * sa, ct * sa, ca, d[i] * ca, 0,
        0, 0, 1;
    T = T * Ti;
  }
  return T;
}

// Independent Panda model 2: the URDF's joint origins, read by hand, as
// products of 4x4 homogeneous transforms Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll) Rz(q).
Matrix4d homogeneous(double x, double y, double z, double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Matrix4d Rx, Ry, Rz, T;
  Rx << 1, 0, 0, 0, 0, cr, -sr, 0, 0, sr, cr, 0, 0, 0, 0, 1;
  Ry << cp, 0, sp, 0, 0, 1, 0, 0, -sp, 0, cp, 0, 0, 0, 0, 1;
  Rz << cy, -sy, 0, 0, sy, cy, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
  T = Matrix4d::Identity();
  T(0, 3) = x;
  T(1, 3) = y;
  T(2, 3) = z;
  return T * Rz * Ry * Rx;
}
Matrix4d rotZ(double q) { return homogeneous(0, 0, 0, 0, 0, q); }

Matrix4d pandaUrdfByHand(const VectorXd& q, bool hand) {
  const double h = 1.57079632679;  // as written in panda.urdf
  Matrix4d T =
      homogeneous(0, 0, 0.333, 0, 0, 0) * rotZ(q[0]) * homogeneous(0, 0, 0, -h, 0, 0) * rotZ(q[1]) *
      homogeneous(0, -0.316, 0, h, 0, 0) * rotZ(q[2]) * homogeneous(0.0825, 0, 0, h, 0, 0) *
      rotZ(q[3]) * homogeneous(-0.0825, 0.384, 0, -h, 0, 0) * rotZ(q[4]) *
      homogeneous(0, 0, 0, h, 0, 0) * rotZ(q[5]) * homogeneous(0.088, 0, 0, h, 0, 0) * rotZ(q[6]) *
      homogeneous(0, 0, 0.107, 0, 0, 0);  // panda_joint8 (fixed) -> panda_link8
  if (hand) T = T * homogeneous(0, 0, 0, 0, 0, -0.785398163397);  // panda_hand_joint
  return T;
}

double poseError(const Pose& a, const Matrix4d& b) { return poseError(a, Pose(b)); }

std::optional<fs::path> pandaUrdf() {
  const auto fixtures = test::fixturesDir();
  if (!fixtures) return std::nullopt;
  const fs::path p = *fixtures / "robots/panda_description/urdf/panda.urdf";
  if (!fs::exists(p)) return std::nullopt;
  return p;
}

TEST(RobotPanda, LoadsWithPackageMeshes) {
  const auto urdf = pandaUrdf();
  if (!urdf) GTEST_SKIP() << "panda fixture absent; skipping";
  const RobotModel robot = RobotModel::loadUrdf(*urdf);
  EXPECT_EQ(robot.name(), "panda");
  EXPECT_EQ(robot.numLinks(), 12);  // link0..link8, hand, two fingers
  EXPECT_EQ(robot.numJoints(), 11);
  EXPECT_EQ(robot.link(robot.rootLink()).name, "panda_link0");
  // Default: follow first children down: ... panda_hand -> panda_finger_joint1.
  EXPECT_EQ(robot.link(robot.endEffector()).name, "panda_leftfinger");
  EXPECT_EQ(robot.dof(), 8);
  EXPECT_TRUE(robot.visualOnlyLinks().empty());
  for (int l = 0; l < robot.numLinks(); ++l) {
    const Link& link = robot.link(l);
    if (link.name == "panda_link8") {
      EXPECT_TRUE(link.collision.empty());
      continue;
    }
    ASSERT_EQ(link.collision.size(), 1u) << link.name;
    const Shape& s = link.collision[0];
    EXPECT_EQ(s.kind, Shape::Kind::Mesh);
    ASSERT_TRUE(s.mesh) << link.name;
    EXPECT_GE(s.mesh->triangles.size(), 20u) << link.name;
    EXPECT_TRUE(s.mesh->isClosed()) << link.name;
    EXPECT_EQ(fs::path(s.mesh_file).parent_path().filename(), "collision") << link.name;
    EXPECT_EQ(fs::path(s.mesh_file).extension(), ".stl") << link.name;
  }
  const Shape& left = robot.link(robot.linkIndex("panda_leftfinger")).collision[0];
  const Shape& right = robot.link(robot.linkIndex("panda_rightfinger")).collision[0];
  EXPECT_EQ(left.mesh.get(), right.mesh.get());
  EXPECT_LT(poseError(right.X_LS, Pose(Eigen::AngleAxisd(3.14159265359, Vector3d::UnitZ()))),
            1e-12);
  // Link meshes are in metres: the link0 base is roughly 0.2 m across.
  const Eigen::Vector3d size = robot.link(0).collision[0].mesh->bounds().sizes();
  EXPECT_GT(size.maxCoeff(), 0.1);
  EXPECT_LT(size.maxCoeff(), 0.5);

  const Joint& f2 = robot.joint(robot.jointIndex("panda_finger_joint2"));
  EXPECT_EQ(f2.type, JointType::Prismatic);
  EXPECT_EQ(f2.axis, Vector3d(0, -1, 0));
  EXPECT_EQ(f2.upper, 0.04);
}

TEST(RobotPanda, ForwardKinematicsMatchesHandDerivedModels) {
  const auto urdf = pandaUrdf();
  if (!urdf) GTEST_SKIP() << "panda fixture absent; skipping";
  RobotModel robot = RobotModel::loadUrdf(*urdf);
  robot.setEndEffector("panda_link8");
  ASSERT_EQ(robot.dof(), 7);
  EXPECT_EQ(
      robot.planningJointNames(),
      (std::vector<std::string>{"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                                "panda_joint5", "panda_joint6", "panda_joint7"}));
  const int link8 = robot.linkIndex("panda_link8");
  const int hand = robot.linkIndex("panda_hand");

  // Zero configuration, worked out from the origins: the flange is at
  // x = 0.0825 - 0.0825 + 0.088, z = 0.333 + 0.316 + 0.384 - 0.107, pointing down.
  const VectorXd zero = VectorXd::Zero(7);
  Pose X8 = Pose::Identity();
  X8.translation() = Vector3d(0.088, 0, 0.926);
  X8.linear() = Vector3d(1, -1, -1).asDiagonal();
  EXPECT_LT(poseError(robot.linkPose(zero, link8), X8), 1e-9);

  std::vector<VectorXd> configs;
  configs.push_back(zero);
  VectorXd ready(7);
  ready << 0, -kPi / 4, 0, -3 * kPi / 4, 0, kPi / 2, kPi / 4;  // MoveIt's "ready" pose
  configs.push_back(ready);
  VectorXd other(7);
  other << 0.3, 0.5, -0.7, -1.9, 0.8, 2.1, -1.2;
  configs.push_back(other);
  std::mt19937 rng(31);
  for (int i = 0; i < 10; ++i) configs.push_back(randomConfig(robot, rng));

  std::vector<Pose> X_WL;
  for (const VectorXd& q : configs) {
    SCOPED_TRACE(testing::Message() << "q = " << q.transpose());
    const Matrix4d dh = pandaDh(q);
    const Matrix4d by_hand = pandaUrdfByHand(q, false);
    EXPECT_LT(poseError(Pose(dh), by_hand), 1e-9);  // the two references agree
    EXPECT_LT(poseError(robot.linkPose(q, link8), dh), 1e-9);
    EXPECT_LT(poseError(robot.linkPose(q, link8), by_hand), 1e-12);
    EXPECT_LT(poseError(robot.linkPose(q, hand), pandaUrdfByHand(q, true)), 1e-12);
    robot.forwardKinematics(q, X_WL);
    EXPECT_LT(poseError(X_WL[hand], pandaUrdfByHand(q, true)), 1e-12);
  }
  // With a base pose, everything moves with it.
  const Pose X_WB = randomPose(rng);
  robot.setBasePose(X_WB);
  EXPECT_LT(
      poseError(robot.linkPose(other, hand), Pose(X_WB.matrix() * pandaUrdfByHand(other, true))),
      1e-12);
}

TEST(RobotPanda, AdjacencyAndJacobian) {
  const auto urdf = pandaUrdf();
  if (!urdf) GTEST_SKIP() << "panda fixture absent; skipping";
  RobotModel robot = RobotModel::loadUrdf(*urdf);
  auto adj = [&](const char* a, const char* b) {
    return robot.adjacent(robot.linkIndex(a), robot.linkIndex(b));
  };
  EXPECT_TRUE(adj("panda_link7", "panda_hand"));  // two fixed joints
  EXPECT_TRUE(adj("panda_link6", "panda_hand"));  // joint7 then welded
  EXPECT_TRUE(adj("panda_leftfinger", "panda_link8"));
  EXPECT_FALSE(adj("panda_link5", "panda_hand"));
  EXPECT_FALSE(adj("panda_leftfinger", "panda_rightfinger"));
  EXPECT_FALSE(adj("panda_link0", "panda_link2"));

  checkJacobian(robot, "panda, end effector panda_leftfinger (8 dof)", 301);
  robot.setEndEffector("panda_hand");
  checkJacobian(robot, "panda, end effector panda_hand", 302);
  std::mt19937 rng(5);
  robot.setBasePose(randomPose(rng));
  checkJacobian(robot, "panda with base pose", 303);
}

// --- other fixture robots ------------------------------------------------------------

TEST(RobotFixtures, Puma560VisualOnly) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path urdf = fixtures / "robots/puma560_description/urdf/puma560_robot.urdf";
  if (!fs::exists(urdf)) GTEST_SKIP() << "puma560 fixture absent; skipping";
  RobotModel robot = RobotModel::loadUrdf(urdf);
  EXPECT_EQ(robot.numLinks(), 7);
  EXPECT_EQ(robot.dof(), 6);
  EXPECT_EQ(robot.link(robot.endEffector()).name, "link7");
  // Its meshes are <visual> only: no collision shapes, every link listed.
  EXPECT_EQ(robot.visualOnlyLinks().size(), 7u);
  for (int l = 0; l < robot.numLinks(); ++l) EXPECT_TRUE(robot.link(l).collision.empty());
  checkJacobian(robot, "puma560", 401);
}

TEST(RobotFixtures, PlanarIiwaSpheres) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path urdf =
      fixtures / "robots/planar_iiwa/urdf/planar_iiwa14_spheres_dense_elbow_collision.urdf";
  if (!fs::exists(urdf)) GTEST_SKIP() << "planar_iiwa fixture absent; skipping";
  RobotModel robot = RobotModel::loadUrdf(urdf);
  EXPECT_EQ(robot.dof(), 3);
  EXPECT_EQ(robot.planningJointNames(),
            (std::vector<std::string>{"iiwa_joint_2", "iiwa_joint_4", "iiwa_joint_6"}));
  // First child of iiwa_link_7 in document order.
  EXPECT_EQ(robot.link(robot.endEffector()).name, "iiwa_link_ee_kuka");
  int spheres = 0;
  for (int l = 0; l < robot.numLinks(); ++l) {
    for (const Shape& s : robot.link(l).collision) spheres += s.kind == Shape::Kind::Sphere;
  }
  EXPECT_GT(spheres, 10);
  // Planar: every joint axis is parallel in the world at any configuration.
  std::mt19937 rng(41);
  const Eigen::MatrixXd J = robot.jacobian(randomConfig(robot, rng));
  const Vector3d axis0 = J.col(0).tail(3);
  for (int i = 1; i < 3; ++i) EXPECT_LT(Vector3d(J.col(i).tail(3)).cross(axis0).norm(), 1e-9);
  checkJacobian(robot, "planar_iiwa", 501);
  robot.setEndEffector("iiwa_link_ee");
  checkJacobian(robot, "planar_iiwa, end effector iiwa_link_ee", 502);
}

// --- joint values off the chain, mimic joints, movedByPlanning ----------------------

Pose translation(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Vector3d(x, y, z);
  return X;
}
Pose rotation(const Vector3d& axis, double angle) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return X;
}

// pedestal_mimic.urdf composed by hand from its text (no RobotModel code).
struct PedestalReference {
  Pose base, pedestal, sensor, link1, flap, link2, link3, tool, finger_a, finger_b;
};
PedestalReference pedestalByHand(const Pose& X_WB, double q1, double q2, double slide, double pan) {
  PedestalReference r;
  r.base = X_WB;
  r.pedestal = r.base * translation(0, 0, 0.3);
  r.sensor = r.pedestal * translation(0.15, 0, 0.2) * rotation(Vector3d::UnitZ(), pan);
  r.link1 = r.pedestal * translation(0, 0, 0.25) * rotation(Vector3d::UnitZ(), q1);
  r.flap = r.link1 * translation(0.05, 0, 0.1) * rotation(Vector3d::UnitX(), 2 * q1 - 0.2);
  r.link2 = r.link1 * translation(0, 0, 0.3) * rotation(Vector3d::UnitY(), q2);
  r.link3 = r.link2 * translation(0.4, 0, 0) * rotation(Vector3d(0, 0.6, 0.8), 0.5 * q2 + 0.1);
  r.tool = r.link3 * translation(0.2, 0, 0);
  r.finger_a = r.link3 * translation(0.2, slide, 0);
  r.finger_b = r.link3 * translation(0.2, -slide + 0.01, 0);
  return r;
}

RobotModel pedestalRobot() {
  RobotModel robot = RobotModel::loadUrdf(urdfDir() / "pedestal_mimic.urdf");
  robot.setEndEffector("tool");
  return robot;
}

TEST(RobotMimic, MimicJointsAreNotPlanningJoints) {
  const RobotModel robot = pedestalRobot();
  EXPECT_EQ(robot.planningJointNames(), (std::vector<std::string>{"j1", "j2"}));
  const Joint& j3 = robot.joint(robot.jointIndex("j3"));
  EXPECT_EQ(j3.mimic_joint, robot.jointIndex("j2"));
  EXPECT_DOUBLE_EQ(j3.mimic_multiplier, 0.5);
  EXPECT_DOUBLE_EQ(j3.mimic_offset, 0.1);
  const Joint& b = robot.joint(robot.jointIndex("finger_b_joint"));
  EXPECT_EQ(b.mimic_joint, robot.jointIndex("slide"));
  EXPECT_DOUBLE_EQ(b.mimic_multiplier, -1.0);
  EXPECT_EQ(robot.joint(robot.jointIndex("slide")).mimic_joint, -1);
}

TEST(RobotMimic, ForwardKinematicsFollowsMastersAndFixedValues) {
  RobotModel robot = pedestalRobot();
  robot.setBasePose(poseFromXyzRpy({0.3, -0.2, 0.1}, {0.1, 0, 0.7}));
  std::mt19937 rng(601);
  std::vector<Pose> X_WL;
  for (int pass = 0; pass < 2; ++pass) {
    // Second pass: the gripper opened and the sensor panned off the chain.
    const double slide = pass == 0 ? 0.0 : 0.04;
    const double pan = pass == 0 ? 0.0 : 0.5;
    if (pass == 1) {
      robot.setJointValue(robot.jointIndex("slide"), slide);
      robot.setJointValue(robot.jointIndex("pan"), pan);
    }
    for (int sample = 0; sample < 10; ++sample) {
      const VectorXd q = randomConfig(robot, rng);
      const PedestalReference ref = pedestalByHand(robot.basePose(), q[0], q[1], slide, pan);
      robot.forwardKinematics(q, X_WL);
      const std::vector<std::pair<const char*, const Pose*>> expected = {
          {"base", &ref.base},        {"pedestal", &ref.pedestal}, {"sensor", &ref.sensor},
          {"link1", &ref.link1},      {"flap", &ref.flap},         {"link2", &ref.link2},
          {"link3", &ref.link3},      {"tool", &ref.tool},         {"finger_a", &ref.finger_a},
          {"finger_b", &ref.finger_b}};
      for (const auto& [name, X] : expected) {
        const int l = robot.linkIndex(name);
        EXPECT_LT(poseError(X_WL[l], *X), 1e-12)
            << name << " pass " << pass << " q = " << q.transpose();
        EXPECT_LT(poseError(robot.linkPose(q, l), *X), 1e-12) << name << " pass " << pass;
      }
    }
  }
  // Opening the gripper moved finger_a 0.04 along link3's y, finger_b (the mirror) 0.04 back.
  const VectorXd q = VectorXd::Constant(2, 0.3);
  robot.forwardKinematics(q, X_WL);
  const Vector3d y_W = X_WL[robot.linkIndex("link3")].linear().col(1);
  const Vector3d tool = X_WL[robot.linkIndex("tool")].translation();
  EXPECT_TRUE((X_WL[robot.linkIndex("finger_a")].translation() - tool).isApprox(0.04 * y_W, 1e-12));
  EXPECT_TRUE(
      (X_WL[robot.linkIndex("finger_b")].translation() - tool).isApprox(-0.03 * y_W, 1e-12));
  EXPECT_DOUBLE_EQ(robot.fixedJointValue(robot.jointIndex("finger_b_joint")), -0.03);
}

TEST(RobotMimic, JacobianWithAMimicOnTheChain) {
  RobotModel robot = pedestalRobot();
  robot.setBasePose(poseFromXyzRpy({0.1, 0.2, 0.3}, {0.2, -0.1, 0.4}));
  // j3 (0.5 * j2 + 0.1) lies between j2 and the tool.
  checkJacobian(robot, "pedestal_mimic, end effector tool", 602);
  robot.setEndEffector("flap");  // flap_joint = 2 * j1 - 0.2 on the chain
  EXPECT_EQ(robot.planningJointNames(), (std::vector<std::string>{"j1"}));
  checkJacobian(robot, "pedestal_mimic, end effector flap", 603);
  robot.setEndEffector("finger_b");  // finger_b_joint mimics slide, a planning joint now
  EXPECT_EQ(robot.planningJointNames(), (std::vector<std::string>{"j1", "j2"}));
  checkJacobian(robot, "pedestal_mimic, end effector finger_b", 604);
  robot.setEndEffector("finger_a");
  EXPECT_EQ(robot.planningJointNames(), (std::vector<std::string>{"j1", "j2", "slide"}));
  checkJacobian(robot, "pedestal_mimic, end effector finger_a", 605);
}

TEST(RobotMimic, SetJointValueRejectsWhatIsNotAFreeJoint) {
  RobotModel robot = pedestalRobot();
  const auto set = [&](const char* joint, double v) {
    robot.setJointValue(robot.jointIndex(joint), v);
  };
  EXPECT_THROW_MSG(set("j1", 0.1), InputError,
                   "pedestal_mimic.urdf: joint 'j1': joint 'j1' is a planning joint");
  EXPECT_THROW_MSG(set("finger_b_joint", 0.01), InputError,
                   "joint 'finger_b_joint' mimics 'slide' and follows it; set 'slide' instead");
  EXPECT_THROW_MSG(set("j3", 0.1), InputError, "joint 'j3' mimics 'j2'");
  EXPECT_THROW_MSG(set("weld", 0.0), InputError, "joint 'weld' is a fixed joint");
  EXPECT_THROW_MSG(set("slide", 0.05), InputError,
                   "joint 'slide' value 0.05 is outside its limits [0, 0.04]");
  EXPECT_THROW_MSG(set("slide", std::nan("")), InputError, "is outside its limits");
  EXPECT_THROW(robot.setJointValue(99, 0.0), std::out_of_range);
  // Nothing was changed by the failures.
  EXPECT_DOUBLE_EQ(robot.fixedJointValue(robot.jointIndex("slide")), 0.0);
}

TEST(RobotMimic, ValuesSurviveEndEffectorAndToolFrameChanges) {
  RobotModel robot = pedestalRobot();
  const int slide = robot.jointIndex("slide");
  robot.setJointValue(slide, 0.03);
  robot.addFixedFrame("tcp", "tool", translation(0, 0, 0.1));
  EXPECT_DOUBLE_EQ(robot.fixedJointValue(slide), 0.03);
  EXPECT_DOUBLE_EQ(robot.fixedJointValue(robot.jointIndex("finger_b_joint")), -0.02);
  // slide on the chain moves with q; off it again, it holds its value.
  robot.setEndEffector("finger_a");
  EXPECT_EQ(robot.dof(), 3);
  robot.setEndEffector("tcp");
  const VectorXd q = VectorXd::Zero(2);
  const Pose X_a = robot.linkPose(q, robot.linkIndex("finger_a"));
  const Pose X_3 = robot.linkPose(q, robot.linkIndex("link3"));
  EXPECT_TRUE((X_3.inverse() * X_a).translation().isApprox(Vector3d(0.2, 0.03, 0), 1e-12));
}

TEST(RobotMimic, JointValueRanges) {
  RobotModel robot = pedestalRobot();
  using Range = std::pair<double, double>;
  EXPECT_EQ(robot.jointValueRange(robot.jointIndex("j1")), Range(-3, 3));
  EXPECT_EQ(robot.jointValueRange(robot.jointIndex("flap_joint")), Range(-6.2, 5.8));
  EXPECT_EQ(robot.jointValueRange(robot.jointIndex("j3")), Range(-0.9, 1.1));
  EXPECT_EQ(robot.jointValueRange(robot.jointIndex("weld")), Range(0, 0));
  robot.setJointValue(robot.jointIndex("slide"), 0.02);
  EXPECT_EQ(robot.jointValueRange(robot.jointIndex("slide")), Range(0.02, 0.02));
  EXPECT_EQ(robot.jointValueRange(robot.jointIndex("finger_b_joint")), Range(-0.01, -0.01));
  // reachableBoxes uses them: finger_a's box is the single point where it stands.
  const std::vector<std::vector<Vector3d>> points(robot.numLinks(), {Vector3d::Zero()});
  robot.setEndEffector("pedestal");  // nothing moves: every box is a point
  const auto boxes = reachableBoxes(robot, points);
  std::vector<Pose> X_WL;
  robot.forwardKinematics(VectorXd::Zero(0), X_WL);
  for (int l = 0; l < robot.numLinks(); ++l) {
    EXPECT_LT((boxes[l].max() - boxes[l].min()).norm(), 1e-9) << robot.link(l).name;
    EXPECT_LT((boxes[l].center() - X_WL[l].translation()).norm(), 1e-9) << robot.link(l).name;
  }
}

TEST(RobotMimic, MovedByPlanning) {
  RobotModel robot = pedestalRobot();
  const auto moved = [&](const char* link) { return robot.movedByPlanning(robot.linkIndex(link)); };
  // The base, the welded pedestal and the sensor (its pan joint is off the chain) never move.
  EXPECT_FALSE(moved("base"));
  EXPECT_FALSE(moved("pedestal"));
  EXPECT_FALSE(moved("sensor"));
  for (const char* link : {"link1", "flap", "link2", "link3", "tool", "finger_a", "finger_b"}) {
    EXPECT_TRUE(moved(link)) << link;
  }
  // Planning the sensor alone: the arm, its flap mimic included, stands still.
  robot.setEndEffector("sensor");
  EXPECT_EQ(robot.planningJointNames(), (std::vector<std::string>{"pan"}));
  EXPECT_TRUE(moved("sensor"));
  for (const char* link : {"base", "pedestal", "link1", "flap", "link2", "tool", "finger_b"}) {
    EXPECT_FALSE(moved(link)) << link;
  }
  // A tool frame on a fixed link does not move either.
  robot.addFixedFrame("camera", "pedestal", translation(0, 0, 1));
  EXPECT_FALSE(moved("camera"));
}

TEST(RobotMimic, ShippedPandaOpensBothFingers) {
  // scenes/common/panda_description: no visual meshes shipped, package:// resolved
  // through its package.xml.
  RobotModel robot =
      RobotModel::loadUrdf(test::scenesDir() / "common/panda_description/urdf/panda.urdf");
  robot.setEndEffector("panda_hand");
  ASSERT_EQ(robot.dof(), 7);
  const int left = robot.linkIndex("panda_leftfinger"),
            right = robot.linkIndex("panda_rightfinger");
  const int hand = robot.linkIndex("panda_hand");
  std::mt19937 rng(606);
  const VectorXd q = randomConfig(robot, rng);
  std::vector<Pose> closed, open;
  robot.forwardKinematics(q, closed);
  robot.setJointValue(robot.jointIndex("panda_finger_joint1"), 0.04);
  robot.forwardKinematics(q, open);
  const Vector3d y_W = closed[hand].linear().col(1);
  EXPECT_TRUE((open[left].translation() - closed[left].translation()).isApprox(0.04 * y_W, 1e-12));
  EXPECT_TRUE(
      (open[right].translation() - closed[right].translation()).isApprox(-0.04 * y_W, 1e-12));
  EXPECT_LT(poseError(open[hand], closed[hand]), 1e-15);
  EXPECT_FALSE(robot.movedByPlanning(robot.linkIndex("panda_link0")));
  EXPECT_TRUE(robot.movedByPlanning(robot.linkIndex("panda_link1")));
  EXPECT_TRUE(robot.movedByPlanning(right));
  EXPECT_THROW_MSG(robot.setJointValue(robot.jointIndex("panda_finger_joint2"), 0.01), InputError,
                   "mimics 'panda_finger_joint1'");
}

TEST(RobotBadInput, MimicAndTreeErrors) {
  using R = RobotModel;
  EXPECT_THROW_MSG(R::loadUrdf(bad("mimic_missing.urdf")), InputError,
                   "mimic_missing.urdf:10: joint 'jb': <mimic joint=\"no_such_joint\">: no joint "
                   "named 'no_such_joint'");
  EXPECT_THROW_MSG(R::loadUrdf(bad("mimic_cycle.urdf")), InputError,
                   "<mimic> joints form a cycle through 'ja'");
  EXPECT_THROW_MSG(R::loadUrdf(bad("two_parents.urdf")), InputError,
                   "two_parents.urdf:11: joint 'jc_from_b': link 'c' has two parent joints, "
                   "'jc_from_a' and 'jc_from_b'");
  EXPECT_THROW_MSG(R::loadUrdf(bad("root_cycle.urdf")), InputError,
                   "link 'a' has two parent joints, 'j0' and 'ba'");
  EXPECT_THROW_MSG(R::loadUrdf(bad("joint_cycle.urdf")), InputError,
                   "links 'a', 'b' are not below the root link 'base' (a joint cycle)");
}

}  // namespace
}  // namespace rsc
