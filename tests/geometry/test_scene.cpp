// Scene loading: the good fixture scene parses to known values, every file in
// the bad corpus fails with the file, line, key path and reason, and no edit
// of a scene file (truncation, byte mutation) gets anything but InputError out.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "rsc/common/error.h"
#include "rsc/common/pose.h"
#include "rsc/model/scene.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

// assimp reads coordinates in single precision.
constexpr double kMeshTol = 1e-6;

fs::path goodDir() { return test::dataDir() / "scenes" / "good"; }
fs::path badFile(const std::string& name) {
  return test::dataDir() / "scenes" / "bad" / (name + ".yaml");
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t pos = s.find(from); pos != std::string::npos;
       pos = s.find(from, pos + to.size())) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

// The good scene's text with its relative file names made absolute, so that a
// copy can live anywhere.
std::string relocatableGoodScene() {
  std::string text = readText(goodDir() / "scene.yaml");
  const std::string dir = fs::weakly_canonical(goodDir()).string() + "/";
  text = replaceAll(text, "urdf: robot/", "urdf: " + dir + "robot/");
  text = replaceAll(text, "mesh: meshes/", "mesh: " + dir + "meshes/");
  text = replaceAll(text, "mesh: ./meshes/", "mesh: " + dir + "meshes/");
  return text;
}

class GoodScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(loadScene(goodDir())); }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  static const Scene& scene() { return *scene_; }

 private:
  static Scene* scene_;
};
Scene* GoodScene::scene_ = nullptr;

// Independent of rotationFromRpy: URDF's fixed-axis rpy is Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d referenceRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST_F(GoodScene, NameFileAndDirectory) {
  EXPECT_EQ(scene().name, "tiny");
  EXPECT_TRUE(scene().file.is_absolute());
  EXPECT_EQ(scene().file.filename(), "scene.yaml");
  EXPECT_EQ(fs::weakly_canonical(scene().dir), fs::weakly_canonical(goodDir()));
  EXPECT_EQ(scene().file.parent_path(), scene().dir);
}

TEST_F(GoodScene, Robot) {
  const RobotSpec& robot = scene().robot;
  EXPECT_TRUE(robot.urdf.is_absolute());
  EXPECT_EQ(fs::weakly_canonical(robot.urdf), fs::weakly_canonical(goodDir() / "robot/arm.urdf"));

  // base_pose: z up 0.5, yaw 90 degrees (x axis turns into y).
  EXPECT_TRUE(robot.X_WB.translation().isApprox(Eigen::Vector3d(0, 0, 0.5)));
  EXPECT_TRUE(
      (robot.X_WB.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(robot.X_WB.linear().isApprox(referenceRpy(0, 0, M_PI / 2), 1e-12));

  ASSERT_EQ(robot.start.size(), 3);
  EXPECT_DOUBLE_EQ(robot.start[0], 0.1);
  EXPECT_DOUBLE_EQ(robot.start[1], -0.2);
  EXPECT_DOUBLE_EQ(robot.start[2], 0.05);
  EXPECT_EQ(robot.end_effector, "tool");
  EXPECT_EQ(robot.gripper_links, (std::vector<std::string>{"tool", "finger"}));
  ASSERT_EQ(robot.disable_collisions.size(), 1u);
  EXPECT_EQ(robot.disable_collisions[0], std::make_pair(std::string("base"), std::string("link2")));

  // approach: the axis [2, 0, 0] is normalized.
  EXPECT_TRUE(robot.approach_axis.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_DOUBLE_EQ(robot.approach_length, 0.1);
  EXPECT_DOUBLE_EQ(robot.approach_width, 0.05);
  EXPECT_DOUBLE_EQ(robot.approach_height, 0.03);

  // The model is set up as the spec says.
  const RobotModel& model = scene().robot_model;
  EXPECT_EQ(model.dof(), 3);
  EXPECT_EQ(model.planningJointNames(), (std::vector<std::string>{"j1", "j2", "j3"}));
  EXPECT_EQ(model.endEffector(), model.linkIndex("tool"));
  EXPECT_TRUE(model.basePose().isApprox(robot.X_WB));
  EXPECT_TRUE(model.withinLimits(robot.start));
}

TEST_F(GoodScene, StaticObject) {
  ASSERT_EQ(scene().statics.size(), 1u);
  const StaticObject& table = scene().statics[0];
  EXPECT_EQ(table.name, "table");
  EXPECT_EQ(fs::weakly_canonical(table.mesh_path),
            fs::weakly_canonical(goodDir() / "meshes/table.obj"));
  EXPECT_TRUE(table.X_WO.translation().isApprox(Eigen::Vector3d(1, 0, 0.4)));
  EXPECT_TRUE(table.X_WO.linear().isIdentity(1e-15));
  EXPECT_EQ(table.mesh.triangles.size(), 12u);
  EXPECT_TRUE(table.mesh.bounds().min().isApprox(Eigen::Vector3d(-0.5, -0.4, -0.05), kMeshTol));
  EXPECT_TRUE(table.mesh.bounds().max().isApprox(Eigen::Vector3d(0.5, 0.4, 0.05), kMeshTol));
  EXPECT_TRUE(table.mesh_scale.isApprox(Eigen::Vector3d::Ones()));
}

TEST_F(GoodScene, MovableWithRpyPoseAndDefaultCog) {
  ASSERT_EQ(scene().movables.size(), 2u);
  const MovableObject& block = scene().movables[0];
  EXPECT_EQ(block.name, "block");
  EXPECT_TRUE(block.X_WO.translation().isApprox(Eigen::Vector3d(0.9, 0.1, 0.45)));
  EXPECT_TRUE(block.X_WO.linear().isApprox(referenceRpy(0.1, 0.2, 0.3), 1e-12));
  EXPECT_TRUE(block.X_WO.linear().isApprox(rotationFromRpy({0.1, 0.2, 0.3}), 1e-12));

  // No cog given: the volume centroid of the box with corners 0 and (0.2, 0.1, 0.3).
  EXPECT_FALSE(block.cog_given);
  EXPECT_TRUE(block.p_OCog.isApprox(Eigen::Vector3d(0.1, 0.05, 0.15), kMeshTol))
      << block.p_OCog.transpose();
  EXPECT_TRUE(block.p_OCog.isApprox(block.mesh.centroid(), 1e-15));
  EXPECT_NEAR(block.mesh.signedVolume(), 0.2 * 0.1 * 0.3, 1e-9);

  // Two grasps, the same flip about x given as rpy [pi, 0, 0] and as quat [1, 0, 0, 0].
  ASSERT_EQ(block.grasps.size(), 2u);
  const Eigen::Matrix3d flip_x = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (const Pose& X_OG : block.grasps) {
    EXPECT_TRUE(X_OG.translation().isApprox(Eigen::Vector3d(0.1, 0.05, 0.35)));
    EXPECT_TRUE(X_OG.linear().isApprox(flip_x, 1e-12)) << X_OG.linear();
  }
  EXPECT_FALSE(block.motion.has_value());
}

TEST_F(GoodScene, MovableWithQuatPoseScaleCogAndMotion) {
  const MovableObject& lid = scene().movables[1];
  EXPECT_EQ(lid.name, "lid");
  // "./meshes/block.obj" is the same file as the first movable's.
  EXPECT_EQ(fs::weakly_canonical(lid.mesh_path),
            fs::weakly_canonical(goodDir() / "meshes/block.obj"));
  // quat [0, 0, 1, 1] normalized is a 90 degree yaw.
  EXPECT_TRUE(lid.X_WO.linear().isApprox(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_TRUE(lid.X_WO.translation().isApprox(Eigen::Vector3d(1.2, -0.1, 0.45)));

  // scale [2, 1, 1] is applied to the mesh.
  EXPECT_TRUE(lid.mesh_scale.isApprox(Eigen::Vector3d(2, 1, 1)));
  EXPECT_TRUE(lid.mesh.bounds().max().isApprox(Eigen::Vector3d(0.4, 0.1, 0.3), kMeshTol));
  EXPECT_NEAR(lid.mesh.signedVolume(), 2 * 0.2 * 0.1 * 0.3, 1e-9);

  EXPECT_TRUE(lid.cog_given);
  EXPECT_TRUE(lid.p_OCog.isApprox(Eigen::Vector3d(0.2, 0.05, 0.1)));
  ASSERT_EQ(lid.grasps.size(), 1u);
  EXPECT_TRUE(lid.grasps[0].linear().isIdentity(1e-15));  // no rpy/quat: identity

  ASSERT_TRUE(lid.motion.has_value());
  const MotionConstraint& motion = *lid.motion;
  EXPECT_TRUE(motion.X_OF.translation().isApprox(Eigen::Vector3d(0.4, 0, 0)));
  EXPECT_TRUE(motion.X_OF.linear().isIdentity(1e-15));
  EXPECT_EQ(motion.free, (std::array<bool, 6>{false, false, false, false, false, true}));
  Eigen::Matrix<double, 6, 1> lower, upper;
  lower << 0, 0, 0, 0, 0, -0.5;
  upper << 0, 0, 0, 0, 0, 1.6;
  EXPECT_EQ(motion.lower, lower);
  EXPECT_EQ(motion.upper, upper);
}

TEST_F(GoodScene, GoalIndicesAndParams) {
  EXPECT_EQ(scene().goals.front().object, "block");
  EXPECT_EQ(scene().goals.front().object_index, 0);
  EXPECT_TRUE(scene().goals.front().X_WO.isApprox(poseFromXyzRpy({1.1, 0.2, 0.45}, {0, 0, 1.57})));

  EXPECT_EQ(scene().movableIndex("block"), 0);
  EXPECT_EQ(scene().movableIndex("lid"), 1);
  EXPECT_EQ(scene().movableIndex("table"), -1);
  EXPECT_EQ(scene().staticIndex("table"), 0);
  EXPECT_EQ(scene().staticIndex("lid"), -1);

  // preprocess:/planner: maps flattened; x- keys skipped.
  const std::map<std::string, double> expected = {{"planner.padding", 0.01},
                                                  {"preprocess.support.enabled", 1.0},
                                                  {"preprocess.support.normal_tolerance_deg", 5.0}};
  EXPECT_EQ(scene().params, expected);
  EXPECT_DOUBLE_EQ(scene().param("planner.padding", 0.5), 0.01);
  EXPECT_DOUBLE_EQ(scene().param("planner.no_such_key", 0.5), 0.5);
}

TEST_F(GoodScene, OneGoalIsAListOfOne) {
  ASSERT_EQ(scene().goals.size(), 1u);
  EXPECT_EQ(scene().goalOf(scene().movableIndex("block")), 0);
  EXPECT_EQ(scene().goalOf(scene().movableIndex("lid")), -1);
  EXPECT_EQ(scene().goalOf(-1), -1);
}

// `goals:` lists several, kept in file order (not movable order), each with
// its object's index; goalOf maps an object back to its goal.
TEST(Scene, GoalsListParsesInFileOrder) {
  const fs::path tmp = test::tempDir("scene_goals");
  const std::string one =
      "goal:\n  object: block\n  pose: {xyz: [1.1, 0.2, 0.45], rpy: [0, 0, 1.57]}\n";
  std::string text = relocatableGoodScene();
  ASSERT_NE(text.find(one), std::string::npos) << "the good scene's goal changed";
  text = replaceAll(text, one,
                    "goals:\n"
                    "  - {object: lid, pose: {xyz: [1.0, -0.3, 0.5], rpy: [0, 0, 0.5]}}\n"
                    "  - object: block\n"
                    "    pose: {xyz: [1.1, 0.2, 0.45], rpy: [0, 0, 1.57]}\n");
  writeText(tmp / "scene.yaml", text);
  const Scene s = loadScene(tmp);
  ASSERT_EQ(s.goals.size(), 2u);
  EXPECT_EQ(s.goals[0].object, "lid");
  EXPECT_EQ(s.goals[0].object_index, s.movableIndex("lid"));
  EXPECT_TRUE(s.goals[0].X_WO.isApprox(poseFromXyzRpy({1.0, -0.3, 0.5}, {0, 0, 0.5})));
  EXPECT_EQ(s.goals[1].object, "block");
  EXPECT_EQ(s.goals[1].object_index, s.movableIndex("block"));
  EXPECT_TRUE(s.goals[1].X_WO.isApprox(poseFromXyzRpy({1.1, 0.2, 0.45}, {0, 0, 1.57})));
  EXPECT_EQ(s.goalOf(s.movableIndex("lid")), 0);
  EXPECT_EQ(s.goalOf(s.movableIndex("block")), 1);
  // A one-element list is the same as `goal:`.
  writeText(
      tmp / "scene.yaml",
      replaceAll(relocatableGoodScene(), one,
                 "goals: [{object: block, pose: {xyz: [1.1, 0.2, 0.45], rpy: [0, 0, 1.57]}}]\n"));
  const Scene single = loadScene(tmp);
  const Scene good = loadScene(goodDir());
  ASSERT_EQ(single.goals.size(), 1u);
  EXPECT_EQ(single.goals[0].object, good.goals[0].object);
  EXPECT_EQ(single.goals[0].object_index, good.goals[0].object_index);
  EXPECT_TRUE(single.goals[0].X_WO.isApprox(good.goals[0].X_WO));
  fs::remove_all(tmp);
}

TEST_F(GoodScene, InputFiles) {
  std::vector<fs::path> expected;
  for (const char* f : {"scene.yaml", "robot/arm.urdf", "robot/link1.obj", "meshes/table.obj",
                        "meshes/block.obj"}) {
    expected.push_back(fs::weakly_canonical(goodDir() / f));
  }
  std::sort(expected.begin(), expected.end());
  const std::vector<fs::path> files = scene().inputFiles();
  EXPECT_EQ(files, expected);
  for (const auto& f : files) EXPECT_TRUE(f.is_absolute()) << f;
}

TEST(Scene, FilePathAndDirectoryPathAgree) {
  const Scene a = loadScene(goodDir());
  const Scene b = loadScene(goodDir() / "scene.yaml");
  EXPECT_EQ(a.file, b.file);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.inputFiles(), b.inputFiles());
}

TEST(Scene, DefaultNameAndAbsolutePaths) {
  const fs::path tmp = test::tempDir("scene_default_name");
  std::string text = relocatableGoodScene();
  text = replaceAll(text, "name: tiny\n", "");
  fs::create_directories(tmp / "my_cell");
  writeText(tmp / "my_cell" / "scene.yaml", text);
  writeText(tmp / "variant.yaml", text);

  // A directory's scene.yaml is named after the directory, another file after its stem.
  const Scene in_dir = loadScene(tmp / "my_cell");
  EXPECT_EQ(in_dir.name, "my_cell");
  const Scene file = loadScene(tmp / "variant.yaml");
  EXPECT_EQ(file.name, "variant");
  // Absolute mesh/URDF paths are taken as they are.
  EXPECT_EQ(file.movables.size(), 2u);
  EXPECT_EQ(fs::weakly_canonical(file.robot.urdf),
            fs::weakly_canonical(goodDir() / "robot/arm.urdf"));
  fs::remove_all(tmp);
}

TEST(Scene, DefaultsForOptionalRobotKeys) {
  // bad/control.yaml is the base of the bad corpus: no base_pose, gripper_links or approach.
  const Scene s = loadScene(badFile("control"));
  EXPECT_TRUE(s.robot.X_WB.isApprox(Pose::Identity()));
  EXPECT_EQ(s.robot.gripper_links, (std::vector<std::string>{"tool"}));
  const RobotSpec defaults;
  EXPECT_EQ(s.robot.approach_axis, defaults.approach_axis);
  EXPECT_EQ(s.robot.approach_length, defaults.approach_length);
  EXPECT_TRUE(s.statics[0].X_WO.linear().isIdentity(1e-15));  // pose with xyz only
  EXPECT_TRUE(s.params.empty());
  EXPECT_EQ(s.name, "control");
}

TEST(Scene, MissingSceneFile) {
  // A directory without scene.yaml.
  EXPECT_THROW_MSG(loadScene(test::dataDir() / "scenes" / "bad"), InputError,
                   "scenes/bad/scene.yaml: scene file does not exist");
  EXPECT_THROW_MSG(loadScene(test::dataDir() / "scenes" / "no_such.yaml"), InputError,
                   "scenes/no_such.yaml: scene file does not exist");
}

// One bad file: the message is "<file>:<line>: <key path>: <reason>".
struct BadCase {
  const char* name;
  int line;             // -1: no line
  const char* element;  // key path, "" for none
  const char* reason;   // substring of the reason
};

class BadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScene, FailsWithFileLineKeyAndReason) {
  const BadCase& c = GetParam();
  const fs::path file = badFile(c.name);
  ASSERT_TRUE(fs::exists(file)) << file;
  std::string prefix = "scenes/bad/" + std::string(c.name) + ".yaml";
  if (c.line > 0) prefix += ":" + std::to_string(c.line);
  prefix += ": ";
  if (*c.element) prefix += std::string(c.element) + ": ";
  EXPECT_THROW_MSG(loadScene(file), InputError, prefix);
  EXPECT_THROW_MSG(loadScene(file), InputError, c.reason);
  try {
    loadScene(file);
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.element(), c.element) << e.what();
  }
}

const BadCase kBadCases[] = {
    // The bracket opened on line 4; yaml-cpp notices it is unclosed on line 5.
    {"malformed", 5, "", "malformed YAML: end of sequence flow not found"},
    {"no_goal", 2, "goal", "required key 'goal' (or 'goals', a list) is missing"},
    {"start_string", 4, "robot.start", "expected a sequence of 3 numbers"},
    {"xyz_short", 17, "movable[1].pose.xyz", "expected 3 numbers, got 2"},
    {"bad_number", 18, "movable[1].grasps[0].xyz[1]", "expected a number, got 'five'"},
    {"unknown_goal", 20, "goal.object", "unknown object 'hammer' (movable objects: block, box)"},
    {"goal_static", 20, "goal.object", "'table' is a static obstacle"},
    {"goal_and_goals", 23, "goals", "give either 'goal' (one) or 'goals' (a list), not both"},
    {"goals_empty", 19, "goals",
     "expected a non-empty sequence of {object, pose}, got an empty one"},
    {"goals_map", 19, "goals", "expected a non-empty sequence of {object, pose}, got a map"},
    {"goal_twice", 21, "goals[1].object", "'block' has two goals (an object ends at one pose)"},
    {"goals_unknown", 21, "goals[1].object",
     "unknown object 'hammer' (movable objects: block, box)"},
    {"duplicate_name", 15, "movable[1].name",
     "duplicate object name 'table' (first used by static[0], line 8)"},
    {"no_grasps", 18, "movable[1].grasps", "movable object 'box' has no grasps"},
    {"missing_grasps", 15, "movable[1].grasps", "required key 'grasps' is missing"},
    {"start_limits", 4, "robot.start[1]", "joint 'j2' value 2.5 is outside its limits [-2, 2]"},
    {"start_size", 4, "robot.start",
     "expected 3 values, one per planning joint (j1, j2, j3), got 2"},
    {"missing_mesh", 16, "movable[1].mesh",
     "mesh file '../good/meshes/no_such_block.obj' does not exist (resolved to "},
    {"unreadable_mesh", 16, "movable[1].mesh", "cannot load mesh: "},
    {"unknown_link", 6, "robot.disable_collisions[0][1]", "link 'elbow' is not in the URDF"},
    {"unknown_end_effector", 5, "robot.end_effector", "link 'hand' is not in the URDF"},
    {"rpy_and_quat", 17, "movable[1].pose", "give either rpy or quat, not both"},
    {"zero_quat", 17, "movable[1].pose.quat", "quaternion [x, y, z, w] is zero"},
    {"unknown_key", 13, "movable[0]", "unknown key 'grasp' (expected one of: "},
    {"missing_urdf", 3, "robot.urdf", "URDF file '../good/robot/no_such_arm.urdf' does not exist"},
    {"motion_inverted", 19, "movable[1].motion", "coordinate 'yaw': lower 1 > upper -1"},
    {"motion_fixed_range", 19, "movable[1].motion",
     "coordinate 'x' is not free, so its limits must be 0, got [0, 0.2]"},
    {"bad_param", 23, "planner.padding", "expected a finite number or a boolean, got 'small'"},
    {"scale_negative", 17, "movable[1].scale[1]", "expected a positive number, got -1"},
    {"broken_urdf", 3, "robot.urdf", "cannot load robot: "},
    {"unknown_gripper_link", 6, "robot.gripper_links[1]", "link 'thumb' is not in the URDF"},
    {"motion_no_free", 19, "movable[1].motion.free", "no free coordinate"},
    // An alias is its anchor's node: the line is where the anchored map starts.
    {"recursive_alias", 22, "planner.self", "a map that contains itself (recursive alias)"},
    {"empty", -1, "", "the scene file is empty"},
    {"top_list", 2, "", "expected a map, got a sequence"},
    {"duplicate_key", 6, "robot.end_effector", "duplicate key 'end_effector'"},
};

INSTANTIATE_TEST_SUITE_P(Corpus, BadScene, ::testing::ValuesIn(kBadCases),
                         [](const ::testing::TestParamInfo<BadCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(Scene, MeshErrorNamesSceneAndMeshFile) {
  try {
    loadScene(badFile("unreadable_mesh"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("no_faces.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unreadable_mesh.yaml:16: movable[1].mesh: "),
              std::string::npos)
        << e.what();
  }
}

TEST(Scene, UrdfErrorNamesSceneAndUrdfFile) {
  try {
    loadScene(badFile("broken_urdf"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("broken.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("broken_urdf.yaml:3: robot.urdf: "), std::string::npos)
        << e.what();
  }
}

TEST(Scene, MissingMeshNamesResolvedPath) {
  const std::string resolved =
      (fs::weakly_canonical(goodDir() / "meshes") / "no_such_block.obj").string();
  EXPECT_THROW_MSG(loadScene(badFile("missing_mesh")), InputError,
                   "(resolved to " + resolved + ")");
}

// Whatever is left of a truncated scene file either loads or is an InputError.
TEST(Scene, EveryTruncationLoadsOrThrowsInputError) {
  const std::string text = relocatableGoodScene();
  const fs::path tmp = test::tempDir("scene_truncate");
  const fs::path file = tmp / "scene.yaml";
  int loaded = 0;
  for (std::size_t n = 0; n <= text.size(); n += 5) {
    writeText(file, text.substr(0, n));
    try {
      loadScene(file);
      ++loaded;
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "truncation at " << n << " threw a non-InputError: " << e.what();
    }
  }
  // Cutting inside the trailing x-comment or the params still leaves a valid scene.
  EXPECT_GT(loaded, 0);
  fs::remove_all(tmp);
}

TEST(Scene, RandomByteEditsLoadOrThrowInputError) {
  const unsigned seed = 20240611;
  std::mt19937 rng(seed);
  const std::string text = relocatableGoodScene();
  const std::string alphabet = "[]{}:,-#'\"0123456789.ex \n\t&*!|>?";
  std::uniform_int_distribution<std::size_t> pos(0, text.size() - 1);
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  const fs::path tmp = test::tempDir("scene_mutate");
  const fs::path file = tmp / "scene.yaml";
  for (int trial = 0; trial < 200; ++trial) {
    std::string edited = text;
    const int edits = 1 + trial % 3;
    for (int k = 0; k < edits; ++k) edited[pos(rng)] = alphabet[pick(rng)];
    writeText(file, edited);
    try {
      loadScene(file);
    } catch (const InputError&) {
    } catch (const std::exception& e) {
      ADD_FAILURE() << "seed " << seed << ", trial " << trial << ": non-InputError: " << e.what()
                    << "\n--- scene ---\n"
                    << edited;
    }
  }
  fs::remove_all(tmp);
}

// --- the Panda scene: joint_values, srdf, gripper_state, allowed_contacts ----------

fs::path pandaDescription() { return test::scenesDir() / "common" / "panda_description"; }

// A Panda scene whose robot section ends with `robot_extra` (lines from 6 on)
// and whose top level ends with `top_extra`.
std::string pandaScene(const std::string& robot_extra, const std::string& top_extra = "") {
  const std::string good = fs::weakly_canonical(goodDir()).string();
  return "name: panda_test\n"
         "robot:\n"
         "  urdf: " +
         (pandaDescription() / "urdf/panda.urdf").string() +
         "\n"
         "  start: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]\n"
         "  end_effector: panda_hand\n" +
         robot_extra +
         "static:\n"
         "  - {name: table, mesh: " +
         good +
         "/meshes/table.obj, pose: {xyz: [0.5, 0, 0.4]}}\n"
         "movable:\n"
         "  - name: block\n"
         "    mesh: " +
         good +
         "/meshes/block.obj\n"
         "    pose: {xyz: [0.5, 0.1, 0.45]}\n"
         "    grasps: [{xyz: [0.1, 0.05, 0.35]}]\n"
         "goal: {object: block, pose: {xyz: [0.6, 0.2, 0.45]}}\n" +
         top_extra;
}

class PandaScene : public ::testing::Test {
 protected:
  void SetUp() override { tmp_ = test::tempDir("panda_scene"); }
  void TearDown() override { fs::remove_all(tmp_); }
  fs::path write(const std::string& text, const std::string& name = "scene.yaml") {
    writeText(tmp_ / name, text);
    return tmp_ / name;
  }
  Scene load(const std::string& robot_extra, const std::string& top_extra = "") {
    return loadScene(write(pandaScene(robot_extra, top_extra)));
  }
  void expectError(const std::string& robot_extra, const std::string& top_extra,
                   const std::string& prefix, const std::string& reason) {
    const fs::path file = write(pandaScene(robot_extra, top_extra));
    EXPECT_THROW_MSG(loadScene(file), InputError, "scene.yaml:" + prefix);
    EXPECT_THROW_MSG(loadScene(file), InputError, reason);
  }
  fs::path tmp_;
};

TEST_F(PandaScene, JointValuesOpenTheGripper) {
  const Scene closed = load("");
  const Scene open = load("  joint_values: {panda_finger_joint1: 0.04}\n");
  EXPECT_TRUE(closed.robot.joint_values.empty());
  EXPECT_EQ(open.robot.joint_values,
            (std::map<std::string, double>{{"panda_finger_joint1", 0.04}}));
  const RobotModel& a = closed.robot_model;
  const RobotModel& b = open.robot_model;
  ASSERT_EQ(b.dof(), 7);
  const Eigen::VectorXd q = open.robot.start;
  std::vector<Pose> X_closed, X_open;
  a.forwardKinematics(q, X_closed);
  b.forwardKinematics(q, X_open);
  const int hand = b.linkIndex("panda_hand");
  const Eigen::Vector3d y_W = X_open[hand].linear().col(1);
  const int left = b.linkIndex("panda_leftfinger"), right = b.linkIndex("panda_rightfinger");
  EXPECT_TRUE(
      (X_open[left].translation() - X_closed[left].translation()).isApprox(0.04 * y_W, 1e-12));
  // panda_finger_joint2 mimics joint1 (axis -y).
  EXPECT_TRUE(
      (X_open[right].translation() - X_closed[right].translation()).isApprox(-0.04 * y_W, 1e-12));
  EXPECT_TRUE(b.linkPose(q, left).isApprox(X_open[left], 1e-12));
  EXPECT_DOUBLE_EQ(b.fixedJointValue(b.jointIndex("panda_finger_joint2")), 0.04);
  // The base and what is welded to it never move; the arm and fingers do.
  EXPECT_FALSE(b.movedByPlanning(b.linkIndex("panda_link0")));
  EXPECT_TRUE(b.movedByPlanning(b.linkIndex("panda_link1")));
  EXPECT_TRUE(b.movedByPlanning(left));
}

TEST_F(PandaScene, JointValuesErrors) {
  expectError("  joint_values: {panda_finger_joint9: 0.04}\n", "",
              "6: robot.joint_values.panda_finger_joint9: ",
              "no joint named 'panda_finger_joint9' in the URDF");
  expectError("  joint_values: {panda_finger_joint9: 0.04}\n", "",
              "6: robot.joint_values.panda_finger_joint9: ",
              "(joints off the planning chain: panda_finger_joint1)");
  expectError("  joint_values: {panda_joint2: 0.1}\n", "",
              "6: robot.joint_values.panda_joint2: ", "joint 'panda_joint2' is a planning joint");
  // A mimic value must agree with its master (here at its default, 0).
  expectError("  joint_values: {panda_finger_joint2: 0.01}\n", "",
              "6: robot.joint_values.panda_finger_joint2: ",
              "joint 'panda_finger_joint2' value 0.01 disagrees with 'panda_finger_joint1' = 0: "
              "'panda_finger_joint2' mimics it as 1 * 'panda_finger_joint1' + 0 = 0");
  expectError("  joint_values:\n    panda_finger_joint1: 0.05\n", "",
              "7: robot.joint_values.panda_finger_joint1: ",
              "joint 'panda_finger_joint1' value 0.05 is outside its limits [0, 0.04]");
  expectError("  joint_values: {panda_finger_joint1: wide}\n", "",
              "6: robot.joint_values.panda_finger_joint1: ", "expected a number, got 'wide'");
  expectError("  joint_values: [0.04]\n", "",
              "6: robot.joint_values: ", "expected a map of joint name: value, got a sequence");
  expectError("  joint_values: {panda_finger_joint1: 0.01, panda_finger_joint1: 0.02}\n", "",
              "6: robot.joint_values.panda_finger_joint1: ", "duplicate key");
}

TEST_F(PandaScene, ConsistentMimicValuesAreAcceptedAsRosListsThem) {
  // A joint_states message lists the mimic joint too, with its master's value.
  const Scene both =
      load("  joint_values: {panda_finger_joint1: 0.04, panda_finger_joint2: 0.04}\n");
  const Scene master = load("  joint_values: {panda_finger_joint1: 0.04}\n");
  const RobotModel& m = both.robot_model;
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("panda_finger_joint2")), 0.04);
  EXPECT_EQ(both.robot.joint_values, master.robot.joint_values);
  // The mimic may come first in the map.
  EXPECT_NO_THROW(load("  joint_values: {panda_finger_joint2: 0.02, panda_finger_joint1: 0.02}\n"));
  // Inconsistent: both joints, both values and the mimic rule are named.
  expectError("  joint_values: {panda_finger_joint1: 0.04, panda_finger_joint2: 0.03}\n", "",
              "6: robot.joint_values.panda_finger_joint2: ",
              "joint 'panda_finger_joint2' value 0.03 disagrees with 'panda_finger_joint1' = 0.04: "
              "'panda_finger_joint2' mimics it as 1 * 'panda_finger_joint1' + 0 = 0.04");
}

TEST_F(PandaScene, SrdfPairsMergedAndFileTracked) {
  // A package:// URI, resolved like the URDF's meshes.
  const Scene s = load(
      "  srdf: package://moveit_resources_panda_description/config/panda.srdf\n"
      "  disable_collisions: [[panda_link1, panda_link0], [panda_link0, panda_link5]]\n");
  EXPECT_EQ(fs::weakly_canonical(s.robot.srdf),
            fs::weakly_canonical(pandaDescription() / "config/panda.srdf"));
  // The scene's two pairs first; the SRDF's 33 after, link0-link1 only once.
  ASSERT_EQ(s.robot.disable_collisions.size(), 34u);
  EXPECT_EQ(s.robot.disable_collisions[1],
            std::make_pair(std::string("panda_link0"), std::string("panda_link5")));
  const auto files = s.inputFiles();
  EXPECT_NE(std::find(files.begin(), files.end(),
                      fs::weakly_canonical(pandaDescription() / "config/panda.srdf")),
            files.end());
  EXPECT_TRUE(s.robot.joint_values.empty());  // no gripper_state: the SRDF sets no values

  // A path relative to the scene directory.
  fs::create_directories(tmp_ / "config");
  fs::copy_file(pandaDescription() / "config/panda.srdf", tmp_ / "config/my.srdf");
  const Scene r = load("  srdf: config/my.srdf\n");
  EXPECT_EQ(r.robot.srdf, (tmp_ / "config/my.srdf").lexically_normal());
  EXPECT_EQ(r.robot.disable_collisions.size(), 33u);
}

TEST_F(PandaScene, GripperStateFillsJointValues) {
  const std::string srdf = "  srdf: " + (pandaDescription() / "config/panda.srdf").string() + "\n";
  const Scene open = load(srdf + "  gripper_state: open\n");
  EXPECT_EQ(open.robot.gripper_state, "open");
  // panda_finger_joint2 (a mimic) is skipped: it follows joint1.
  EXPECT_EQ(open.robot.joint_values,
            (std::map<std::string, double>{{"panda_finger_joint1", 0.035}}));
  const RobotModel& m = open.robot_model;
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("panda_finger_joint1")), 0.035);
  EXPECT_DOUBLE_EQ(m.fixedJointValue(m.jointIndex("panda_finger_joint2")), 0.035);
  const int hand = m.linkIndex("panda_hand"), left = m.linkIndex("panda_leftfinger");
  const Pose X_HL =
      m.linkPose(open.robot.start, hand).inverse() * m.linkPose(open.robot.start, left);
  EXPECT_TRUE(X_HL.translation().isApprox(Eigen::Vector3d(0, 0.035, 0.0584), 1e-12));

  // Explicit joint_values win over the state.
  const Scene over =
      load(srdf + "  gripper_state: open\n  joint_values: {panda_finger_joint1: 0.01}\n");
  EXPECT_EQ(over.robot.joint_values.at("panda_finger_joint1"), 0.01);
  EXPECT_DOUBLE_EQ(over.robot_model.fixedJointValue(m.jointIndex("panda_finger_joint2")), 0.01);
  // An arm state: every joint is a planning joint (robot.start sets them), so nothing is filled.
  const Scene ready = load(srdf + "  gripper_state: ready\n");
  EXPECT_TRUE(ready.robot.joint_values.empty());
  EXPECT_DOUBLE_EQ(ready.robot_model.fixedJointValue(m.jointIndex("panda_finger_joint1")), 0.0);
}

TEST_F(PandaScene, SrdfAndGripperStateErrors) {
  const std::string srdf_path = (pandaDescription() / "config/panda.srdf").string();
  const std::string srdf = "  srdf: " + srdf_path + "\n";
  expectError(srdf + "  gripper_state: half_open\n", "", "7: robot.gripper_state: ",
              "no group_state 'half_open' in the SRDF " + srdf_path +
                  " (group states: ready, open, close)");
  expectError("  gripper_state: open\n", "", "6: robot.gripper_state: ",
              "needs robot.srdf, the SRDF that defines group_state 'open'");
  expectError("  srdf: config/none.srdf\n", "",
              "6: robot.srdf: ", "SRDF file 'config/none.srdf' does not exist");
  expectError(
      "  srdf: package://moveit_resources_panda_description/config/none.srdf\n", "",
      "6: robot.srdf: ",
      "SRDF file 'package://moveit_resources_panda_description/config/none.srdf' does not exist");
  expectError("  srdf: package://rsc_no_such_package/panda.srdf\n", "",
              "6: robot.srdf: ", "package 'rsc_no_such_package' not found");
  writeText(tmp_ / "broken.srdf", "<robot name=\"panda\">\n  <group name=\"hand\">\n</robot>\n");
  expectError("  srdf: broken.srdf\n", "",
              "6: robot.srdf: cannot load SRDF: ", "broken.srdf:2: malformed XML");
  writeText(tmp_ / "alien.srdf",
            "<robot name=\"panda\">\n"
            "  <disable_collisions link1=\"panda_link0\" link2=\"panda_link9\" reason=\"Never\"/>\n"
            "</robot>\n");
  expectError("  srdf: alien.srdf\n", "", "6: robot.srdf: cannot load SRDF: ",
              "alien.srdf:2: disable_collisions: link 'panda_link9' is not in the URDF");
  // A group_state value outside the joint's limits names the state and the SRDF.
  writeText(
      tmp_ / "wide.srdf",
      "<robot name=\"panda\">\n  <group name=\"hand\"><link name=\"panda_hand\"/></group>\n"
      "  <group_state name=\"wide\" group=\"hand\">\n"
      "    <joint name=\"panda_finger_joint1\" value=\"0.08\"/>\n  </group_state>\n</robot>\n");
  expectError("  srdf: wide.srdf\n  gripper_state: wide\n", "", "7: robot.gripper_state: ",
              "group_state 'wide' of the SRDF " + (tmp_ / "wide.srdf").string() +
                  " (line 3): joint 'panda_finger_joint1' value 0.08 is outside its limits");
}

TEST_F(PandaScene, AllowedContacts) {
  const Scene s = load("",
                       "allowed_contacts: [[panda_link0, table], [panda_link1, table], "
                       "[panda_link0, table]]\n");
  const int link0 = s.robot_model.linkIndex("panda_link0");
  const int link1 = s.robot_model.linkIndex("panda_link1");
  EXPECT_EQ(s.allowed_contacts, (std::vector<std::pair<int, int>>{{link0, 0}, {link1, 0}}));
  EXPECT_EQ(s.allowed_contact_names, (std::vector<std::pair<std::string, std::string>>{
                                         {"panda_link0", "table"}, {"panda_link1", "table"}}));
  EXPECT_TRUE(load("").allowed_contacts.empty());

  // Top-level key on line 14 (the scene text has 13 lines before it).
  expectError("", "allowed_contacts: [[panda_link9, table]]\n",
              "14: allowed_contacts[0][0]: ", "link 'panda_link9' is not in the URDF");
  expectError("", "allowed_contacts: [[panda_link0, bench]]\n", "14: allowed_contacts[0][1]: ",
              "unknown static object 'bench' (static objects: table)");
  expectError(
      "", "allowed_contacts: [[panda_link0, block]]\n", "14: allowed_contacts[0][1]: ",
      "'block' is a movable object; allowed_contacts pairs a robot link with a static object");
  expectError("", "allowed_contacts:\n  - [panda_link0]\n",
              "15: allowed_contacts[0]: ", "expected a pair [link, static object], got a sequence");
  expectError("", "allowed_contacts: {panda_link0: table}\n", "14: allowed_contacts: ",
              "expected a sequence of [link, static object] pairs, got a map");
}

}  // namespace
}  // namespace rsc
