// A scene from real third-party meshes (../shared/fixtures): the YCB power
// drill, hammer and cracker box on the Gazebo cafe table (COLLADA), planned
// with the shipped mobile PUMA, and the same scene with the arm swapped for
// the open-handed Panda (the robot section and the grasps, computed from the
// meshes for each gripper, change). The planner must not depend on the look of
// our own generated meshes. Skipped without the fixtures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rsc/cache/artifacts.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/planner/rsc.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/scenegen/top_grasps.h"
#include "rsc/validate/validator.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace rsc {
namespace {

struct Layout {
  double table_top = 0.0;
  // Object origins at rest on the table top (the YCB meshes' own frames).
  double drill_z = 0.0, hammer_z = 0.0, box_z = 0.0;
};

double minZ(const TriangleMesh& m) {
  double z = 1e9;
  for (const auto& v : m.vertices) z = std::min(z, v.z());
  return z;
}
double maxZ(const TriangleMesh& m) {
  double z = -1e9;
  for (const auto& v : m.vertices) z = std::max(z, v.z());
  return z;
}

// Top-down grasps computed from the mesh (tools/top_grasps.h) so that the
// open gripper straddles the object: the object's surface in the slab the
// fingers sweep lies 5 mm inside each finger's inner face, the palm stays 5 mm
// above the object's top and the fingertips 1.5 cm above the table.
// `support_z` is the table top in the object frame.
std::string topGrasps(const TriangleMesh& mesh, double support_z,
                      const shapes::JawGripper& gripper) {
  shapes::TopGraspParams p;
  p.support_z = support_z;
  const std::vector<Pose> grasps = shapes::topDownGrasps(mesh, gripper, p);
  EXPECT_FALSE(grasps.empty());
  std::ostringstream s;
  s.precision(6);
  for (const Pose& X_OT : grasps) {
    const Eigen::Vector3d t = X_OT.translation(), rpy = rpyFromRotation(X_OT.linear());
    s << "      - {xyz: [" << t.x() << ", " << t.y() << ", " << t.z() << "], rpy: [" << rpy.x()
      << ", " << rpy.y() << ", " << rpy.z() << "]}\n";
  }
  return s.str();
}

struct Objects {
  TriangleMesh drill, hammer, box;
};

std::string sceneYaml(const fs::path& fx, const std::string& robot_block, const Layout& L,
                      const Objects& o, const shapes::JawGripper& gripper) {
  const fs::path ycb = fx / "objects/ycb/ycb";
  std::ostringstream s;
  s << "name: real_meshes\n" << robot_block;
  s << "static:\n  - {name: cafe_table, mesh: "
    << (fx / "objects/gazebo_models/cafe_table/meshes/cafe_table.dae").string()
    << ", pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n";
  s << "movable:\n";
  s << "  - name: drill\n    mesh: " << (ycb / "035_power_drill/google_16k/textured.obj").string()
    << "\n    pose: {xyz: [0.15, 0.1, " << L.drill_z << "], rpy: [0, 0, 0]}\n    grasps:\n"
    << topGrasps(o.drill, L.table_top - L.drill_z, gripper);
  s << "  - name: hammer\n    mesh: " << (ycb / "048_hammer/google_16k/textured.obj").string()
    << "\n    pose: {xyz: [-0.2, -0.05, " << L.hammer_z << "], rpy: [0, 0, 0.4]}\n    grasps:\n"
    << topGrasps(o.hammer, L.table_top - L.hammer_z, gripper);
  s << "  - name: cracker_box\n    mesh: "
    << (ycb / "003_cracker_box/google_16k/textured_vhacd.stl").string()
    << "\n    pose: {xyz: [0.15, -0.25, " << L.box_z << "], rpy: [0, 0, 0.2]}\n    grasps:\n"
    << topGrasps(o.box, L.table_top - L.box_z, gripper);
  s << "goal:\n  object: drill\n  pose: {xyz: [-0.1, 0.25, " << L.drill_z << "], rpy: [0, 0, 0]}\n";
  return s.str();
}

class RealMeshes : public ::testing::Test {
 protected:
  void SetUp() override {
    RSC_REQUIRE_FIXTURES(fixtures);
    fx_ = fixtures;
    const fs::path ycb = fx_ / "objects/ycb/ycb";
    const TriangleMesh table =
        loadMesh(fx_ / "objects/gazebo_models/cafe_table/meshes/cafe_table.dae");
    o_.drill = loadMesh(ycb / "035_power_drill/google_16k/textured.obj");
    o_.hammer = loadMesh(ycb / "048_hammer/google_16k/textured.obj");
    o_.box = loadMesh(ycb / "003_cracker_box/google_16k/textured_vhacd.stl");
    L_.table_top = maxZ(table);
    ASSERT_NEAR(L_.table_top, 0.775, 0.01)
        << "the cafe table's top (model.sdf: surface at 0.755 + 0.02)";
    // Resting 2 mm above the top.
    L_.drill_z = L_.table_top + 0.002 - minZ(o_.drill);
    L_.hammer_z = L_.table_top + 0.002 - minZ(o_.hammer);
    L_.box_z = L_.table_top + 0.002 - minZ(o_.box);
  }

  // Sampling rounds per run of the RSC rounds (PlannerOptions::max_rounds).
  static constexpr int kRoundBudget = 60;

  // Writes the scene with `robot_block`, preprocesses it and plans seeds
  // 1..n; returns how many solved and validated.
  int solveAndValidate(const std::string& name, const std::string& robot_block,
                       const shapes::JawGripper& gripper, int n) {
    const fs::path dir = test::tempDir("real_" + name);
    std::ofstream(dir / "scene.yaml") << sceneYaml(fx_, robot_block, L_, o_, gripper);
    const Scene scene = loadScene(dir);
    PreprocessParams params;
    params.placements_per_object = 60;
    const SceneArtifacts art = preprocessScene(scene, params);
    int ok = 0;
    for (int seed = 1; seed <= n; ++seed) {
      // Bounded by effort, not by the clock (the time limit is a safety
      // net): whether a seed solves does not depend on the machine's load.
      PlannerOptions opt;
      opt.seed = seed;
      opt.max_rounds = kRoundBudget;
      opt.time_limit = 3600.0;
      const PlanResult r = planRsc(scene, art, opt);
      if (r.status != PlanStatus::Solved) {
        std::printf("  %s seed %d: %s\n", name.c_str(), seed, r.message.c_str());
        continue;
      }
      const ValidationResult v = validatePlan(scene, r.plan);
      for (const auto& violation : v.violations)
        ADD_FAILURE() << name << " seed " << seed << ": " << describe(violation, r.plan);
      if (v.valid) ++ok;
      std::printf("  %s seed %d: solved in %.3f s, %d round(s), moved %zu, %s\n", name.c_str(),
                  seed, r.plan.stats.t_total, r.plan.stats.rounds, r.plan.objects_moved.size(),
                  v.valid ? "valid" : "INVALID");
    }
    if (ok == n) fs::remove_all(dir);
    return ok;
  }

  fs::path fx_;
  Objects o_;
  Layout L_;
};

std::string pumaBlock(const fs::path& scenes) {
  return "robot:\n  urdf: " + (scenes / "common/puma_mobile/urdf/puma_mobile.urdf").string() +
         "\n  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n"
         "  start: [-1.1, 0, 0, 0, 0, 0, 0, 0]\n"
         "  end_effector: tool0\n"
         "  gripper_links: [gripper, tool0, finger_l, finger_r]\n"
         "  approach: {axis: [0, 0, 1], length: 0.06, width: 0.03, height: 0.03}\n";
}

TEST_F(RealMeshes, MobilePumaSolvesAndValidatesNineOfTenSeeds) {
  EXPECT_GE(solveAndValidate("puma", pumaBlock(test::scenesDir()), shapes::pumaMobileGripper(), 10),
            9);
}

// The same objects and goal with the arm swapped for the shipped Panda: the
// robot section changes, and the grasps are computed for the Panda's hand
// (fingers open to 4 cm each through joint_values; a tool frame so that the
// grasps, given for a tool z-axis approach with the jaws along x, fit it). Its
// fingers are shorter than the PUMA's (8.8 mm past the tool frame), so it
// holds the objects higher.
TEST_F(RealMeshes, PandaWithOpenHandSolvesAndValidatesTwoOfThreeSeeds) {
  const std::string panda =
      "robot:\n  urdf: " +
      (test::scenesDir() / "common/panda_description/urdf/panda.urdf").string() +
      "\n  base_pose: {xyz: [-0.62, 0, 0.55], rpy: [0, 0, 0]}\n"
      "  start: [0, -0.3, 0, -2.2, 0, 2.0, 0.785]\n"
      "  end_effector: panda_hand\n"
      "  tool_frame: {xyz: [0, 0, 0.1034], rpy: [0, 0, 1.5707963]}\n"
      "  gripper_links: [panda_hand, panda_leftfinger, panda_rightfinger, rsc_tool_frame]\n"
      "  joint_values: {panda_finger_joint1: 0.04}\n"
      "  approach: {axis: [0, 0, 1], length: 0.06, width: 0.03, height: 0.03}\n";
  EXPECT_GE(solveAndValidate("panda", panda, shapes::pandaGripper(0.04), 3), 2);
}

}  // namespace
}  // namespace rsc
