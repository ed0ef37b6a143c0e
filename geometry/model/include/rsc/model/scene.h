#pragma once
// The scene: scene.yaml (DESIGN.md "Scene directory") with its meshes and
// robot loaded and validated. Immutable once loaded.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/robot.h"
#include "rsc/model/self_collision.h"

namespace rsc {

// Motion constraint of an articulated object (a door about its hinge, a
// drawer along its rail): the object frame moves only along the free
// coordinates (x y z roll pitch yaw) of `frame`, within [lower, upper].
struct MotionConstraint {
  Pose X_OF = Pose::Identity();  // constraint frame in the object frame
  std::array<bool, 6> free{};
  Eigen::Matrix<double, 6, 1> lower = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> upper = Eigen::Matrix<double, 6, 1>::Zero();
};

// Coordinates (x y z roll pitch yaw) of a pose of a constrained object: the
// motion of its constraint frame F from the initial pose, in F (URDF's
// fixed-axis rpy).
struct MovableObject;
Eigen::Matrix<double, 6, 1> constraintCoordinates(const MovableObject& obj, const Pose& X_WO);
// The object's pose at coordinates v (inverse of constraintCoordinates).
Pose constrainedPose(const MovableObject& obj, const Eigen::Matrix<double, 6, 1>& v);
// v with every fixed coordinate zeroed and every free one clamped to its
// limits: the nearest admissible coordinates, coordinate by coordinate.
Eigen::Matrix<double, 6, 1> clampToConstraint(const MotionConstraint& c,
                                              Eigen::Matrix<double, 6, 1> v);

struct StaticObject {
  std::string name;
  std::filesystem::path mesh_path;  // absolute
  Pose X_WO = Pose::Identity();
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  // `scale`, already applied to mesh
  TriangleMesh mesh;                                     // object frame, cleaned
};

struct MovableObject {
  std::string name;
  std::filesystem::path mesh_path;                   // absolute
  Pose X_WO = Pose::Identity();                      // initial pose
  Eigen::Vector3d p_OCog = Eigen::Vector3d::Zero();  // object frame
  bool cog_given = false;                            // false: volume centroid of the mesh
  std::vector<Pose> grasps;                          // X_OG: end-effector frame in the object frame
  std::optional<MotionConstraint> motion;
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  // `scale`, already applied to mesh
  TriangleMesh mesh;                                     // object frame, cleaned
};

// Name of the link added for RobotSpec::tool_frame.
inline constexpr const char* kToolFrameLink = "rsc_tool_frame";

struct RobotSpec {
  std::filesystem::path urdf;    // absolute
  Pose X_WB = Pose::Identity();  // base_pose
  Eigen::VectorXd start;         // one value per planning joint
  std::string end_effector;
  // Optional `tool_frame` (extension): the frame grasps and the approach are
  // given in, as a pose in the end_effector link (a tool centre point). When
  // present, the robot model gets a geometry-free link kToolFrameLink there
  // and that link is the model's end effector, so a scene's grasps can stay
  // the same when the arm is swapped.
  std::optional<Pose> tool_frame;
  std::vector<std::string> gripper_links;
  // The scene's own pairs, then the SRDF's <disable_collisions> (each
  // unordered pair once).
  std::vector<std::pair<std::string, std::string>> disable_collisions;
  // How many of disable_collisions (the first ones) are the scene's own.
  int scene_disable_collisions = 0;
  // Optional `srdf`: absolute path of the MoveIt SRDF (empty when none); a
  // relative path is taken from the scene directory, package:// and file://
  // URIs are resolved like the URDF's meshes.
  std::filesystem::path srdf;
  // Optional `gripper_state`: an SRDF group_state whose joints off the
  // planning chain fill joint_values (its planning and mimic joints are
  // skipped: robot.start sets the former, the latter follow their master).
  std::string gripper_state;
  // Values of joints off the planning chain, as set on robot_model
  // (RobotModel::setJointValue): gripper_state's, overridden by the scene's
  // own `joint_values` map. Joints not named stay at 0 clamped into limits.
  std::map<std::string, double> joint_values;
  // Optional `group`: SRDF planning groups (one name or a list, united) whose
  // joints are the planning joints (robot.start gives one value per planning
  // joint, in chain order); every other joint is held (joint_values,
  // hold_states, else 0 clamped into its limits). Empty: the whole chain
  // root -> end_effector plans.
  std::vector<std::string> group;
  // Optional `hold_states`: SRDF group_states applied in order (before
  // gripper_state and joint_values) to the joints that do not plan.
  std::vector<std::string> hold_states;
  // The mobile base, when planned: an SRDF planar virtual joint (joints
  // NAME/x, NAME/y, NAME/theta added below the URDF root) or the URDF's own
  // joints named by `base_joint` (x, y[, theta]); their limits are
  // `base_bounds` {x: [lo, hi], y: [lo, hi], theta: [lo, hi]} (theta
  // defaults to [-pi, pi]). Empty when the base does not move.
  std::vector<std::string> base_joints;
  // Optional `base_weight` (with a mobile base): the base joints' factor in
  // the planner's path metric (RRT distances, extension range, shortcut
  // lengths, the IK step), on top of the lever-arm weights that make a joint
  // unit cost the displacement it causes (1 m per metre of base travel, the
  // farthest point's radius per radian of base turn). Above 1 the planner
  // prefers moving the arm to driving the base; the default 3 makes a metre
  // driven cost what three metres of arm motion do (the PR2 in
  // scenes/pr2_kitchen drives a quarter less than with 1, in the same time).
  // The spacing of collision checks never depends on it.
  double base_weight = kDefaultBaseWeight;
  static constexpr double kDefaultBaseWeight = 3.0;
  // Grasp approach (extension): the end effector moves along +approach_axis
  // (end-effector frame) over approach_length to reach a grasp; the gripper's
  // cross-section across that axis is approach_width x approach_height.
  Eigen::Vector3d approach_axis = Eigen::Vector3d::UnitZ();
  double approach_length = 0.08;
  double approach_width = 0.04;
  double approach_height = 0.02;
};

struct GoalSpec {
  std::string object;
  int object_index = -1;  // into Scene::movables
  Pose X_WO = Pose::Identity();
};

struct Scene {
  std::string name;
  std::filesystem::path dir;   // absolute scene directory
  std::filesystem::path file;  // absolute path of scene.yaml
  RobotSpec robot;
  RobotModel robot_model;  // loaded from robot.urdf, base pose and end effector set
  std::vector<StaticObject> statics;
  std::vector<MovableObject> movables;
  // What must end where: `goal:` (one) or `goals:` (a list) of scene.yaml,
  // at least one, each object once, in file order. The scene's default
  // planning request (rsc::PlanRequest); preprocessing never reads it.
  std::vector<GoalSpec> goals;
  // The index into `goals` of movable `object`, -1 when it has no goal.
  int goalOf(int object) const;
  // Optional top-level `allowed_contacts: [[link, static], ...]`: robot links
  // and static objects that may touch (a robot base mounted on its table), as
  // (link index in robot_model, index into statics), each pair once, in file
  // order; allowed_contact_names holds the same pairs by name.
  std::vector<std::pair<int, int>> allowed_contacts;
  std::vector<std::pair<std::string, std::string>> allowed_contact_names;
  // The offline self-collision matrix (computeSelfCollisionMatrix), empty
  // after loadScene: rsc-preprocess computes it, the cache stores it and
  // useCachedSelfCollision puts it here, where every CollisionWorld built
  // on the scene afterwards finds it (SelfCollisionUse says which pairs it skips).
  SelfCollisionMatrix self_collision;
  // Numeric settings from the optional `preprocess:` and `planner:` maps,
  // flattened with dots: {preprocess: {support: {tol: 0.1}}} gives
  // params["preprocess.support.tol"] = 0.1 (booleans are 0/1). The scene
  // loader does not interpret them; each stage reads its own prefix.
  std::map<std::string, double> params;
  // params[key], or `fallback` when the scene does not set it.
  double param(const std::string& key, double fallback) const;

  int movableIndex(const std::string& name) const;  // -1 when absent
  int staticIndex(const std::string& name) const;   // -1 when absent
  // Every file the scene depends on (scene.yaml, meshes, URDF, URDF meshes, SRDF),
  // absolute, sorted, unique: what the cache fingerprint hashes (computeFingerprint).
  std::vector<std::filesystem::path> inputFiles() const;
};

struct SceneLoadOptions {
  // urdf.mesh_source serves the statics' and movables' meshes too.
  UrdfLoadOptions urdf;
};

// `path` is a scene directory (containing scene.yaml) or a YAML file. Throws
// InputError naming the file, the line and the key for every problem:
// malformed YAML, a missing key, a wrong type, duplicate names, a movable
// object without grasps, an unknown goal object, a start configuration outside
// the joint limits or of the wrong size, a mesh path that does not exist, a
// joint_values entry for an unknown, planning or mimic joint or outside its
// limits, an SRDF that cannot be read or names links the URDF lacks, an
// unknown gripper_state, an allowed_contacts pair naming an unknown link or
// static object.
// Unknown keys are errors (a typo must not be silently ignored), except keys
// starting with "x-", which are reserved for user extensions and skipped.
Scene loadScene(const std::filesystem::path& path, const SceneLoadOptions& options = {});

// The scene file `file` as a stage that ignores some of its top-level keys
// sees it: the YAML document re-emitted by yaml-cpp without the top-level keys
// in `drop` (the cache fingerprint leaves out `goal`, `goals` and `planner`,
// which preprocessing never reads). Comments, blank lines and indentation do
// not survive the re-emission; keys, values and their order do. Throws
// InputError naming the file when it cannot be read or is malformed YAML.
std::string sceneTextWithout(const std::filesystem::path& file,
                             const std::vector<std::string>& drop);

// The scene file `file` with the height (the third `xyz` value of `pose`) of
// some movables replaced: (index into `movable:`, new z) pairs. A textual
// edit of those numbers only, so comments, layout and every other byte stay
// as they were (rsc-preprocess --settle). Throws InputError naming the file
// and the key when the file cannot be read, is malformed, or a height is not
// a plain number in the text (an alias, say).
std::string sceneTextWithHeights(const std::filesystem::path& file,
                                 const std::vector<std::pair<int, double>>& heights);

}  // namespace rsc
