// Planning groups, held joints and mobile bases from a MoveIt SRDF (issue 27):
// robot.group (subgroups, chains, joints, links), the end effector from the
// SRDF's end_effector, hold_states, a planar virtual joint with base_bounds and
// robot.base_joint, on a toy robot the test writes itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/model/srdf.h"
#include "rsc/motion/ik.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

std::string boxLink(const std::string& name, double sx, double sy, double sz, double z) {
  return "  <link name=\"" + name + "\"><collision><origin xyz=\"0 0 " + std::to_string(z) +
         "\"/><geometry><box size=\"" + std::to_string(sx) + " " + std::to_string(sy) + " " +
         std::to_string(sz) + "\"/></geometry></collision></link>\n";
}

// base_footprint -> torso (prismatic z, [0.1, 0.5]) -> shoulder (z) -> elbow
// (y) -> wrist (y) -> hand -> finger (prismatic); torso -> head_pan (z) -> head.
const char* kToyUrdf = R"(<?xml version="1.0"?>
<robot name="toy">
@LINKS@
  <joint name="torso_joint" type="prismatic"><parent link="base_footprint"/><child link="torso"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="0.1" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="shoulder" type="revolute"><parent link="torso"/><child link="upper"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="wrist" type="revolute"><parent link="fore"/><child link="hand"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="finger_joint" type="prismatic"><parent link="hand"/><child link="finger"/>
    <origin xyz="0.1 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="head_pan" type="revolute"><parent link="torso"/><child link="head"/>
    <origin xyz="-0.2 0 0.6"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
)";

const char* kToySrdf = R"(<?xml version="1.0"?>
<robot name="toy">
  <virtual_joint name="world_joint" type="planar" parent_frame="odom" child_link="base_footprint"/>
  <group name="arm"><chain base_link="torso" tip_link="hand"/></group>
  <group name="arm_torso"><group name="arm"/><joint name="torso_joint"/></group>
  <group name="base"><joint name="world_joint"/></group>
  <group name="gripper"><link name="finger"/></group>
  <group name="head"><joint name="head_pan"/></group>
  <group name="arm_and_head"><group name="arm"/><group name="head"/></group>
  <group name="loop_a"><group name="loop_b"/></group>
  <group name="loop_b"><group name="loop_a"/></group>
  <group_state name="head_left" group="head"><joint name="head_pan" value="0.5"/></group_state>
  <group_state name="torso_up" group="arm_torso">
    <joint name="torso_joint" value="0.2"/><joint name="elbow" value="1.0"/>
  </group_state>
  <group_state name="head_far" group="head"><joint name="head_pan" value="2"/></group_state>
  <end_effector name="hand_ee" parent_link="hand" group="gripper"/>
</robot>
)";

class RobotGroups : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp_ = test::tempDir("robot_groups");
    std::string links;
    links += boxLink("base_footprint", 0.5, 0.5, 0.2, 0.1);
    links += boxLink("torso", 0.2, 0.2, 0.4, 0.2);
    links += boxLink("upper", 0.4, 0.06, 0.06, 0.0);
    links += boxLink("fore", 0.3, 0.05, 0.05, 0.0);
    links += boxLink("hand", 0.08, 0.08, 0.04, 0.0);
    links += boxLink("finger", 0.02, 0.01, 0.04, 0.0);
    links += boxLink("head", 0.1, 0.1, 0.1, 0.0);
    std::string urdf = kToyUrdf;
    urdf.replace(urdf.find("@LINKS@"), 7, links);
    writeText(tmp_ / "toy.urdf", urdf);
    writeText(tmp_ / "toy.srdf", kToySrdf);
    writeText(tmp_ / "box.obj",
              "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  }
  void TearDown() override { fs::remove_all(tmp_); }

  // A scene whose robot section is `robot` (lines from 3 on).
  fs::path write(const std::string& robot) {
    const std::string text =
        "name: toy\n"
        "robot:\n"
        "  urdf: toy.urdf\n"
        "  srdf: toy.srdf\n" +
        robot +
        "static:\n"
        "  - {name: floor_box, mesh: box.obj, pose: {xyz: [3, 3, 0]}}\n"
        "movable:\n"
        "  - name: block\n"
        "    mesh: box.obj\n"
        "    pose: {xyz: [2, 2, 0]}\n"
        "    grasps: [{xyz: [0, 0, 0.1]}]\n"
        "goal: {object: block, pose: {xyz: [2.5, 2, 0]}}\n";
    writeText(tmp_ / "scene.yaml", text);
    return tmp_ / "scene.yaml";
  }
  Scene load(const std::string& robot) { return loadScene(write(robot)); }
  void expectError(const std::string& robot, const std::string& where, const std::string& reason) {
    const fs::path file = write(robot);
    EXPECT_THROW_MSG(loadScene(file), InputError, "scene.yaml:" + where);
    EXPECT_THROW_MSG(loadScene(file), InputError, reason);
  }
  fs::path tmp_;
};

TEST_F(RobotGroups, GroupWithSubgroupPlansItsJointsAndTakesTheSrdfEndEffector) {
  const Scene s = load("  group: arm_torso\n  start: [0.2, 0, 0, 0]\n");
  const RobotModel& m = s.robot_model;
  // The subgroup's chain (torso -> hand: shoulder, elbow, wrist; not the
  // parent joint of the base link) and the group's own joint, in chain order.
  EXPECT_EQ(m.planningJointNames(),
            (std::vector<std::string>{"torso_joint", "shoulder", "elbow", "wrist"}));
  EXPECT_EQ(s.robot.group, (std::vector<std::string>{"arm_torso"}));
  // end_effector hand_ee: its parent_link, gripper links from its group.
  EXPECT_EQ(s.robot.end_effector, "hand");
  EXPECT_EQ(m.link(m.endEffector()).name, "hand");
  EXPECT_EQ(s.robot.gripper_links, (std::vector<std::string>{"hand", "finger"}));
  // Same as the whole chain spelled out with end_effector.
  const Scene chain = load("  end_effector: hand\n  start: [0.2, 0, 0, 0]\n");
  EXPECT_EQ(chain.robot_model.planningJointNames(), m.planningJointNames());
  // A list of groups is their union.
  const Scene united = load("  group: [arm, arm_torso]\n  start: [0.2, 0, 0, 0]\n");
  EXPECT_EQ(united.robot_model.planningJointNames(), m.planningJointNames());
}

TEST_F(RobotGroups, JointsOutsideTheGroupAreHeld) {
  // Group arm: torso_joint lies on the chain but is held, at 0 clamped into
  // its limits [0.1, 0.5], unless joint_values gives it.
  const Scene s = load("  group: arm\n  start: [0, 0, 0]\n");
  const RobotModel& m = s.robot_model;
  ASSERT_EQ(m.planningJointNames(), (std::vector<std::string>{"shoulder", "elbow", "wrist"}));
  const int torso = m.jointIndex("torso_joint");
  EXPECT_DOUBLE_EQ(m.fixedJointValue(torso), 0.1);
  const int hand = m.linkIndex("hand");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  EXPECT_NEAR(m.linkPose(q, hand).translation().z(), 0.3 + 0.1 + 0.4, 1e-12);

  const Scene held = load("  group: arm\n  start: [0, 0, 0]\n  joint_values: {torso_joint: 0.3}\n");
  const RobotModel& h = held.robot_model;
  EXPECT_DOUBLE_EQ(h.fixedJointValue(torso), 0.3);
  EXPECT_NEAR(h.linkPose(q, hand).translation().z(), 0.3 + 0.3 + 0.4, 1e-12);
  // The Jacobian has the planned joints only: no z column from the torso.
  const Eigen::MatrixXd J = h.jacobian(q);
  ASSERT_EQ(J.cols(), 3);
  // The held joint cannot be set through start, a planned one not through joint_values.
  expectError("  group: arm\n  start: [0, 0, 0]\n  joint_values: {elbow: 0.3}\n",
              "7: robot.joint_values.elbow: ", "joint 'elbow' is a planning joint");
  expectError("  group: arm\n  start: [0, 0, 0, 0]\n", "6: robot.start: ",
              "expected 3 values, one per planning joint (shoulder, elbow, wrist), got 4");
}

TEST_F(RobotGroups, HoldStatesSetTheHeldJoints) {
  const Scene s = load("  group: arm\n  start: [0, 0, 0]\n  hold_states: [torso_up, head_left]\n");
  const RobotModel& m = s.robot_model;
  EXPECT_EQ(s.robot.hold_states, (std::vector<std::string>{"torso_up", "head_left"}));
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("torso_joint")), 0.2);
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("head_pan")), 0.5);
  // torso_up's elbow is a planning joint: robot.start decides it.
  EXPECT_EQ(s.robot.joint_values,
            (std::map<std::string, double>{{"head_pan", 0.5}, {"torso_joint", 0.2}}));
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  const Pose X_head = m.linkPose(q, m.linkIndex("head"));
  EXPECT_NEAR(Eigen::AngleAxisd(X_head.linear()).angle(), 0.5, 1e-12);
  // joint_values win over a state; a single name is accepted.
  const Scene over = load(
      "  group: arm\n  start: [0, 0, 0]\n  hold_states: head_left\n  joint_values: {head_pan: "
      "-0.25}\n");
  EXPECT_DOUBLE_EQ(over.robot_model.fixedJointValue(m.jointIndex("head_pan")), -0.25);
}

TEST_F(RobotGroups, GroupAndStateErrorsNameTheFileAndTheGroup) {
  const std::string srdf = (tmp_ / "toy.srdf").string();
  expectError("  group: legs\n  start: [0]\n", "5: robot.group: ",
              "group 'legs': " + srdf +
                  ": no group 'legs' in this SRDF (groups: arm, arm_torso, base, gripper, head, "
                  "arm_and_head, loop_a, loop_b)");
  expectError("  group: [arm, legs]\n  start: [0]\n", "5: robot.group: ", "no group 'legs'");
  expectError("  group: arm_and_head\n  start: [0, 0, 0, 0]\n", "5: robot.group: ",
              "group 'arm_and_head' of the SRDF " + srdf +
                  ": joint 'head_pan' is not between the root link 'base_footprint' and the end "
                  "effector 'hand' (the planner needs a serial chain to the end effector)");
  expectError("  group: loop_a\n  start: [0]\n",
              "5: robot.group: ", "group 'loop_a' contains itself through its subgroups");
  expectError("  group: head\n  start: [0]\n",
              "5: robot.group: ", "group 'head' of the SRDF " + srdf + " has no end_effector");
  expectError("  group: base\n  start: [0]\n", "5: robot.group: ",
              "includes the planar virtual joint 'world_joint': give robot.base_bounds");
  expectError("  group: arm\n  start: [0, 0, 0]\n  hold_states: [head_left, sitting]\n",
              "7: robot.hold_states: ",
              "no group_state 'sitting' in the SRDF " + srdf +
                  " (group states: head_left, torso_up, head_far)");
  expectError("  group: arm\n  start: [0, 0, 0]\n  hold_states: [head_far]\n",
              "7: robot.hold_states: ",
              "group_state 'head_far' of the SRDF " + srdf +
                  " (line 16): joint 'head_pan' value 2 is outside its limits [-1, 1]");
  // Without an SRDF.
  writeText(tmp_ / "scene.yaml",
            "name: toy\nrobot:\n  urdf: toy.urdf\n  group: arm\n  start: [0, 0, 0]\n"
            "movable:\n  - {name: block, mesh: box.obj, pose: {xyz: [2, 2, 0]}, grasps: [{xyz: [0, "
            "0, 0.1]}]}\n"
            "goal: {object: block, pose: {xyz: [2.5, 2, 0]}}\n");
  EXPECT_THROW_MSG(loadScene(tmp_ / "scene.yaml"), InputError,
                   "robot.group: needs robot.srdf, the SRDF that defines group 'arm'");
}

TEST_F(RobotGroups, PlanarVirtualJointBecomesThreeBoundedBaseJoints) {
  const Scene s = load(
      "  group: [base, arm]\n"
      "  base_bounds: {x: [-1, 2], y: [-0.5, 0.5], theta: [-1, 1]}\n"
      "  start: [1, 0.2, 0.5, 0, 0, 0]\n");
  const RobotModel& m = s.robot_model;
  ASSERT_EQ(m.planningJointNames(),
            (std::vector<std::string>{"world_joint/x", "world_joint/y", "world_joint/theta",
                                      "shoulder", "elbow", "wrist"}));
  EXPECT_EQ(s.robot.base_joints,
            (std::vector<std::string>{"world_joint/x", "world_joint/y", "world_joint/theta"}));
  EXPECT_TRUE(m.lowerLimits().head(3).isApprox(Eigen::Vector3d(-1, -0.5, -1)));
  EXPECT_TRUE(m.upperLimits().head(3).isApprox(Eigen::Vector3d(2, 0.5, 1)));
  // The parent frame is the new root; the URDF's links hang below the base joints.
  EXPECT_EQ(m.link(m.rootLink()).name, "odom");
  const Pose X_base = m.linkPose(s.robot.start, m.linkIndex("base_footprint"));
  EXPECT_TRUE(X_base.translation().isApprox(Eigen::Vector3d(1, 0.2, 0), 1e-12));
  EXPECT_NEAR(Eigen::AngleAxisd(X_base.linear()).angle(), 0.5, 1e-12);
  EXPECT_TRUE(m.movedByPlanning(m.linkIndex("base_footprint")));
  // Forward kinematics of every link agrees with linkPose after the renumbering.
  std::vector<Pose> X_WL;
  m.forwardKinematics(s.robot.start, X_WL);
  for (int l = 0; l < m.numLinks(); ++l) {
    EXPECT_TRUE(X_WL[l].isApprox(m.linkPose(s.robot.start, l), 1e-12)) << m.link(l).name;
  }
  // The base's x column of the Jacobian is the world x axis.
  const Eigen::MatrixXd J = m.jacobian(s.robot.start);
  EXPECT_TRUE(
      J.col(0).isApprox((Eigen::Matrix<double, 6, 1>() << 1, 0, 0, 0, 0, 0).finished(), 1e-12));
  // The old URDF's pairs and links still resolve: the hand is adjacent to its finger.
  EXPECT_TRUE(m.adjacent(m.linkIndex("hand"), m.linkIndex("finger")));

  // Inverse kinematics places the base: a target 1.6 m out along x is out of
  // the arm's reach (0.8 m) from the start base.
  IkOptions options;
  options.weights << 1, 1, 1, 0, 0, 0;
  const auto ik = makeIkSolver(m, options);
  Pose target = Pose::Identity();
  target.translation() = Eigen::Vector3d(1.6 + 0.0, 0.3, 0.8);
  std::mt19937_64 rng(7);
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  const auto q = ik->solve(target, seed, rng);
  ASSERT_TRUE(q.has_value());
  EXPECT_TRUE(m.withinLimits(*q));
  EXPECT_GT((*q)[0], 0.7);  // the base moved towards the target
  EXPECT_LT((m.endEffectorPose(*q).translation() - target.translation()).norm(), 1e-4);

  // Without a group the base joints come first on the whole chain.
  const Scene chain = load(
      "  end_effector: hand\n"
      "  base_bounds: {x: [-1, 2], y: [-0.5, 0.5]}\n"
      "  start: [0, 0, 0, 0.2, 0, 0, 0]\n");
  EXPECT_EQ(chain.robot_model.dof(), 7);
  EXPECT_DOUBLE_EQ(chain.robot_model.lowerLimits()[2], -M_PI);  // theta defaults to [-pi, pi]
  // And without base_bounds the virtual joint stays where base_pose puts the root.
  const Scene fixed_base = load("  group: arm\n  start: [0, 0, 0]\n");
  EXPECT_EQ(fixed_base.robot_model.link(fixed_base.robot_model.rootLink()).name, "base_footprint");
  EXPECT_TRUE(fixed_base.robot.base_joints.empty());
}

// robot.base_weight: the base's factor in the planner's metric, read with a
// mobile base only; with it the IK's descent moves the base less than the arm.
TEST_F(RobotGroups, BaseWeightMakesTheIkDescentMoveTheBaseLess) {
  const std::string base =
      "  group: [base, arm]\n"
      "  base_bounds: {x: [-1, 2], y: [-1, 1], theta: [-3, 3]}\n"
      "  start: [0, 0, 0, 0, 1.0, -1.5]\n";
  EXPECT_DOUBLE_EQ(load(base).robot.base_weight, 3.0);  // the default
  // A tool frame 10 cm out of the hand: the arm alone (shoulder, elbow,
  // wrist) moves it in three directions.
  const Scene s = load(base + "  base_weight: 10\n  tool_frame: {xyz: [0.1, 0, 0]}\n");
  EXPECT_DOUBLE_EQ(s.robot.base_weight, 10.0);
  expectError(base + "  base_weight: 0\n", "8: robot.base_weight: ", "outside [0.001, 1000]");
  expectError(base + "  base_weight: heavy\n", "8: robot.base_weight: ", "expected a number");
  expectError("  group: arm\n  base_weight: 2\n  start: [0, 0, 0]\n",
              "6: robot.base_weight: ", "needs robot.base_bounds");

  const RobotModel& m = s.robot_model;
  IkOptions light;
  light.weights << 1, 1, 1, 0, 0, 0;
  light.restarts = 0;
  IkOptions heavy = light;
  heavy.joint_weights = Eigen::VectorXd::Ones(m.dof());
  heavy.joint_weights.head(3).setConstant(100.0);
  const DlsIkSolver light_ik(m, light), heavy_ik(m, heavy);
  const Eigen::VectorXd seed = s.robot.start;
  const Eigen::Vector3d p0 = m.endEffectorPose(seed).translation();
  double light_base = 0.0, heavy_base = 0.0;
  int solved = 0;
  // Targets 8 cm from the tool frame: the arm alone reaches them within its
  // limits.
  for (int k = 0; k < 8; ++k) {
    Pose target = Pose::Identity();
    const double a = k * M_PI / 4;
    target.translation() = p0 + 0.08 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.3).normalized();
    const auto ql = light_ik.descend(target, seed);
    const auto qh = heavy_ik.descend(target, seed);
    if (!ql || !qh) continue;
    ++solved;
    EXPECT_LT((m.endEffectorPose(*qh).translation() - target.translation()).norm(), 1e-4);
    light_base += (ql->head(2) - seed.head(2)).norm() + std::abs((*ql)[2] - seed[2]);
    heavy_base += (qh->head(2) - seed.head(2)).norm() + std::abs((*qh)[2] - seed[2]);
  }
  EXPECT_GE(solved, 6);
  EXPECT_LT(heavy_base, 0.2 * light_base) << heavy_base << " vs " << light_base;
  // A weight per planning joint, each finite and positive.
  IkOptions bad = light;
  bad.joint_weights = Eigen::VectorXd::Ones(2);
  EXPECT_THROW(DlsIkSolver(m, bad), std::invalid_argument);
  bad.joint_weights = Eigen::VectorXd::Zero(m.dof());
  EXPECT_THROW(DlsIkSolver(m, bad), std::invalid_argument);
}

TEST_F(RobotGroups, BaseBoundsErrors) {
  expectError(
      "  group: [base, arm]\n  base_bounds: {x: [2, 1], y: [0, 1]}\n  start: [0, 0, 0, 0, 0, 0]\n",
      "6: robot.base_bounds.x: ", "lower 2 > upper 1");
  expectError("  group: [base, arm]\n  base_bounds: {x: [0, 1]}\n  start: [0, 0, 0, 0, 0, 0]\n",
              "6: robot.base_bounds.y: ", "required key 'y' is missing");
  expectError(
      "  group: [base, arm]\n  base_bounds: {x: [0, 1], y: [0, 1], z: [0, 1]}\n  start: [0]\n",
      "6: robot.base_bounds: ", "unknown key 'z'");
  expectError("  end_effector: hand\n  base_joint: [torso_joint, shoulder]\n  start: [0]\n",
              "6: robot.base_joint: ", "needs robot.base_bounds");
  // base_joint must name a prismatic x and y (and a revolute theta).
  expectError(
      "  end_effector: hand\n  base_joint: [shoulder, torso_joint]\n"
      "  base_bounds: {x: [0, 1], y: [0, 1]}\n  start: [0]\n",
      "6: robot.base_joint[0]: ", "joint 'shoulder' must be a prismatic joint (the base's x)");
}

// A URDF that models the base as joints (x, y prismatic; theta revolute).
TEST(BaseJoint, UrdfBaseJointsTakeTheBounds) {
  const fs::path tmp = test::tempDir("base_joint");
  writeText(tmp / "mobile.urdf", R"(<?xml version="1.0"?>
<robot name="mobile">
  <link name="world"/><link name="bx"/><link name="by"/>
  <link name="base"><collision><geometry><box size="0.4 0.4 0.2"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.05 0.05"/></geometry></collision></link>
  <joint name="base_x" type="prismatic"><parent link="world"/><child link="bx"/><axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="1" velocity="1"/></joint>
  <joint name="base_y" type="prismatic"><parent link="bx"/><child link="by"/><axis xyz="0 1 0"/>
    <limit lower="-100" upper="100" effort="1" velocity="1"/></joint>
  <joint name="base_theta" type="continuous"><parent link="by"/><child link="base"/><axis xyz="0 0 1"/></joint>
  <joint name="arm_joint" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.2"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
)");
  writeText(tmp / "box.obj",
            "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  writeText(tmp / "scene.yaml",
            "name: mobile\nrobot:\n  urdf: mobile.urdf\n  end_effector: arm\n"
            "  base_joint: [base_x, base_y, base_theta]\n"
            "  base_bounds: {x: [-1, 3], y: [-2, 2], theta: [-3, 3]}\n"
            "  start: [0, 0, 0, 0]\n"
            "movable:\n  - {name: block, mesh: box.obj, pose: {xyz: [2, 2, 0]}, grasps: [{xyz: [0, "
            "0, 0.1]}]}\n"
            "goal: {object: block, pose: {xyz: [2.5, 2, 0]}}\n");
  const Scene s = loadScene(tmp / "scene.yaml");
  EXPECT_EQ(s.robot.base_joints, (std::vector<std::string>{"base_x", "base_y", "base_theta"}));
  EXPECT_TRUE(s.robot_model.lowerLimits().isApprox(Eigen::Vector4d(-1, -2, -3, -1)));
  EXPECT_TRUE(s.robot_model.upperLimits().isApprox(Eigen::Vector4d(3, 2, 3, 1)));
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace rsc
