// The MoveIt problem reader (MotionBenchMaker as VAMP ships it) and
// rsc-bench --motion's two planners on one problem.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "rsc/bench/bench.h"
#include "rsc/bench/motion_bench.h"
#include "rsc/common/error.h"
#include "rsc/model/moveit_scene.h"
#include "rsc/surfaces/hull.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(RSC_TEST_DATA_DIR) / "motion_bench";
const fs::path kPanda = fs::path(RSC_SCENES_DIR) / "common/panda_description/urdf/panda.urdf";

RobotModel panda() {
  RobotModel robot = RobotModel::loadUrdf(kPanda);
  robot.setEndEffector("panda_hand");
  return robot;
}

const WorldPrimitive& byName(const std::vector<WorldPrimitive>& v, const std::string& name) {
  for (const auto& p : v)
    if (p.name == name) return p;
  ADD_FAILURE() << "no primitive " << name;
  return v.front();
}

TEST(MoveItSceneReader, PlanningSceneOfTheBoxProblem) {
  const PlanningSceneFile ps = readPlanningScene(kData / "box_panda/scene0001.yaml");
  ASSERT_EQ(ps.primitives.size(), 7u);
  const WorldPrimitive& base = byName(ps.primitives, "base");
  EXPECT_EQ(base.kind, WorldPrimitive::Kind::Box);
  EXPECT_TRUE(base.box_size.isApprox(Eigen::Vector3d(0.7, 0.7, 0.04)));
  EXPECT_NEAR(base.X_WP.translation().x(), 0.5699634262116842, 1e-15);
  EXPECT_NEAR(base.X_WP.translation().y(), 0.1630262043531711, 1e-15);
  EXPECT_NEAR(base.X_WP.translation().z(), -0.4862264457751538, 1e-15);
  // orientation [x y z w] = [0 0 0.0741 0.9973]: a turn about z.
  const Eigen::Quaterniond q(0.9972531602635496, 0, 0, 0.07406844364750123);
  EXPECT_TRUE(base.X_WP.linear().isApprox(q.normalized().toRotationMatrix(), 1e-12));
  const WorldPrimitive& cap = byName(ps.primitives, "side_cap");
  const Eigen::Quaterniond qc(0.9212477548743235, -0.0283616206065852, 0.3818591884381666,
                              0.06842333535374601);
  EXPECT_TRUE(cap.X_WP.linear().isApprox(qc.normalized().toRotationMatrix(), 1e-12));
  // Cylinder dimensions are [height, radius].
  const WorldPrimitive& can = byName(ps.primitives, "Can1");
  EXPECT_EQ(can.kind, WorldPrimitive::Kind::Cylinder);
  EXPECT_DOUBLE_EQ(can.length, 0.14);
  EXPECT_DOUBLE_EQ(can.radius, 0.03);
  // The matrix's true entries above the diagonal.
  EXPECT_EQ(ps.allowed_pairs.size(), 34u);
  EXPECT_EQ(ps.allowed_pairs.front(),
            std::make_pair(std::string("panda_hand"), std::string("panda_leftfinger")));
}

TEST(MoveItSceneReader, RequestStartAndGoal) {
  const MotionPlanRequestFile req = readMotionPlanRequest(kData / "box_panda/request0001.yaml");
  EXPECT_EQ(req.group, "panda_arm");
  EXPECT_EQ(req.start.size(), 9u);
  EXPECT_EQ(req.goal.size(), 7u);
  const RobotModel robot = panda();
  const MotionProblem p = makeMotionProblem(readPlanningScene(kData / "box_panda/scene0001.yaml"),
                                            req, robot, kPanda, "box/0001");
  Eigen::VectorXd start(7), goal(7);
  start << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  goal << 0.4534448383669427, 1.7628, 0.1941262264518609, -0.8667848896139277, -0.3798524112731043,
      2.606927984171601, -0.1898611792470702;
  EXPECT_EQ(p.start, start);
  EXPECT_EQ(p.goal, goal);
  EXPECT_EQ(p.scene.robot.start, start);
  EXPECT_EQ(p.scene.statics.size(), 7u);
  EXPECT_EQ(p.scene.robot.disable_collisions.size(), 34u);
  // The fingers' 0.065 is beyond the URDF's 0.04: the problems' own hand
  // state, kept (the limit widened), and said so.
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_NE(p.notes[0].find("panda_finger_joint1"), std::string::npos);
  const RobotModel& m = p.scene.robot_model;
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("panda_finger_joint1")), 0.065);
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("panda_finger_joint2")), 0.065);  // its mimic
  // The finger sits 0.065 off the hand's axis.
  const Pose X_HF = m.linkPose(start, m.linkIndex("panda_hand")).inverse() *
                    m.linkPose(start, m.linkIndex("panda_leftfinger"));
  EXPECT_NEAR(X_HF.translation().y(), 0.065, 1e-12);
}

TEST(MoveItSceneReader, StaticMeshesContainTheirPrimitives) {
  const RobotModel robot = panda();
  const MotionProblem p =
      makeMotionProblem(readPlanningScene(kData / "box_panda/scene0001.yaml"),
                        readMotionPlanRequest(kData / "box_panda/request0001.yaml"), robot, kPanda);
  for (std::size_t i = 0; i < p.primitives.size(); ++i) {
    const WorldPrimitive& w = p.primitives[i];
    const StaticObject& s = p.scene.statics[i];
    EXPECT_EQ(s.name, w.name);
    EXPECT_TRUE(s.X_WO.isApprox(w.X_WP));
    const TriangleMesh hull = convexHull(s.mesh);
    // Points on the primitive's boundary, in its frame.
    std::vector<Eigen::Vector3d> pts;
    if (w.kind == WorldPrimitive::Kind::Box) {
      for (int c = 0; c < 8; ++c)
        pts.push_back(0.5 * w.box_size.cwiseProduct(
                                Eigen::Vector3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1)));
    } else {
      for (int k = 0; k < 360; ++k) {
        const double a = 2 * M_PI * (k + 0.5) / 360;
        for (double z : {-0.5 * w.length, 0.5 * w.length})
          pts.emplace_back(w.radius * std::cos(a), w.radius * std::sin(a), z);
      }
    }
    for (const auto& x : pts)
      EXPECT_TRUE(hullContains(hull, x, 1e-12)) << w.name << " " << x.transpose();
    // Tight: the mesh reaches no further than the circumscribed polygon.
    const double r_max = w.kind == WorldPrimitive::Kind::Cylinder
                             ? w.radius / std::cos(M_PI / kCylinderSegments)
                             : 0;
    if (w.kind == WorldPrimitive::Kind::Cylinder) {
      for (const auto& v : s.mesh.vertices) EXPECT_LE(v.head<2>().norm(), r_max + 1e-12);
    }
  }
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(MoveItSceneReader, BadInputNamesFileAndKey) {
  const fs::path dir = fs::temp_directory_path() / "rsc_test_moveit_scene";
  fs::create_directories(dir);
  const fs::path f = dir / "scene.yaml";
  writeText(f,
            "world:\n  collision_objects:\n    - id: a\n      primitives:\n        - type: cone\n"
            "          dimensions: [1, 2]\n      primitive_poses:\n        - position: [0, 0, 0]\n"
            "          orientation: [0, 0, 0, 1]\n");
  try {
    readPlanningScene(f);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), f.string());
    EXPECT_EQ(e.element(), "world.collision_objects[0].primitives[0].type");
    EXPECT_NE(e.reason().find("cone"), std::string::npos);
    EXPECT_EQ(e.line(), 5);
  }
  writeText(
      f,
      "world:\n  collision_objects:\n    - id: a\n      primitives:\n        - type: box\n"
      "          dimensions: [1, 2, 0]\n      primitive_poses:\n        - position: [0, 0, 0]\n"
      "          orientation: [0, 0, 0, 1]\n");
  EXPECT_THROW(readPlanningScene(f), InputError);
  writeText(
      f,
      "world:\n  collision_objects:\n    - id: a\n      primitives:\n        - type: box\n"
      "          dimensions: [1, 2, 3]\n      primitive_poses:\n        - position: [0, 0, 0]\n"
      "          orientation: [0, 0, 0, 0]\n");
  EXPECT_THROW(readPlanningScene(f), InputError);
  writeText(f, "world: {collision_objects: [\n");
  EXPECT_THROW(readPlanningScene(f), InputError);
  const fs::path r = dir / "request.yaml";
  writeText(
      r,
      "start_state:\n  joint_state:\n    name: [a, b]\n    position: [1]\ngoal_constraints: []\n");
  try {
    readMotionPlanRequest(r);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.element(), "start_state.joint_state.position");
  }
  // A request whose goal misses a planning joint.
  writeText(r,
            "start_state:\n  joint_state:\n    name: [panda_joint1]\n    position: [0]\n"
            "goal_constraints:\n  - joint_constraints:\n      - {joint_name: panda_joint1, "
            "position: 0}\n");
  const RobotModel robot = panda();
  EXPECT_THROW(makeMotionProblem(readPlanningScene(kData / "box_panda/scene0001.yaml"),
                                 readMotionPlanRequest(r), robot, kPanda),
               InputError);
  fs::remove_all(dir);
}

TEST(MotionBench, FindsProblemsInVampOrder) {
  const auto files = bench::findMotionProblems(kData, {}, 0);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].scenario, "table_pick");
  EXPECT_EQ(files[1].scenario, "box");
  EXPECT_EQ(files[1].index, 1);
  EXPECT_EQ(bench::findMotionProblems(kData, {"box_panda"}, 0).size(), 1u);
  EXPECT_THROW(bench::findMotionProblems(kData, {"kitchen"}, 0), bench::BenchInputError);
}

// The replay finds a collision that a coarse check would step over: a path
// whose ends are valid but whose middle goes through the box's wall.
TEST(MotionBench, ReplayRejectsAPathThroughAWall) {
  const RobotModel robot = panda();
  const MotionProblem p =
      makeMotionProblem(readPlanningScene(kData / "box_panda/scene0001.yaml"),
                        readMotionPlanRequest(kData / "box_panda/request0001.yaml"), robot, kPanda);
  bench::FclChecker checker(p);
  ASSERT_TRUE(checker.valid(p.start));
  ASSERT_TRUE(checker.valid(p.goal));
  const Eigen::VectorXd w = bench::leverWeights(robot);
  // The straight line start -> goal: the hand passes the box's side
  // (the problem is not solved by the direct connection).
  EXPECT_LT(bench::replayPath({p.start, p.goal}, checker, w, 0.001), 0);
  EXPECT_GT(bench::replayPath({p.start, p.start}, checker, w, 0.001), 0);
}

TEST(MotionBench, BothPlannersSolveOneProblem) {
  const RobotModel robot = panda();
  const MotionProblem p = makeMotionProblem(
      readPlanningScene(kData / "table_pick_panda/scene0001.yaml"),
      readMotionPlanRequest(kData / "table_pick_panda/request0001.yaml"), robot, kPanda);
  bench::MotionBenchConfig cfg;
  cfg.check_samples = 50;
  const Eigen::VectorXd w = bench::leverWeights(robot);
  bench::CheckSample sample;
  const bench::MotionRecord rec =
      bench::runMotionProblem(p, cfg, w, bench::omplResolution(robot, cfg, w), &sample);
  EXPECT_TRUE(rec.rsc.solved) << rec.rsc.failure;
  EXPECT_TRUE(rec.rsc.valid) << rec.rsc.failure;
  EXPECT_TRUE(rec.ompl.solved) << rec.ompl.failure;
  EXPECT_TRUE(rec.ompl.valid) << rec.ompl.failure;
  EXPECT_GT(rec.rsc.checks, 0);
  EXPECT_GT(rec.ompl.checks, 0);
  EXPECT_GT(rec.rsc.replay_states, 0);
  EXPECT_EQ(sample.states, 50);
  // Boxes are exact in both; cylinders differ by a fraction of a millimetre.
  EXPECT_EQ(sample.disagreements, 0);
}

// The whole shipped set, when the fixtures are present: every problem reads.
TEST(MotionBench, EveryFixtureProblemReads) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path archive = fixtures / "benchmarks/motion_bench_maker_panda/problems.tar.bz2";
  if (!fs::exists(archive)) GTEST_SKIP() << archive << " is absent; skipping";
  const fs::path dir = fs::temp_directory_path() / "rsc_test_mbm_unpack";
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(std::system(("tar -xjf '" + archive.string() + "' -C '" + dir.string() + "'").c_str()),
            0);
  const auto files = bench::findMotionProblems(dir / "problems", {}, 0);
  EXPECT_EQ(files.size(), 700u);
  const RobotModel robot = panda();
  std::size_t primitives = 0;
  for (const auto& f : files) {
    const MotionProblem p = makeMotionProblem(readPlanningScene(f.scene),
                                              readMotionPlanRequest(f.request), robot, kPanda);
    primitives += p.primitives.size();
    EXPECT_FALSE(p.primitives.empty()) << f.scene;
  }
  EXPECT_GT(primitives, 700u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rsc
