#pragma once
// MoveIt problem files as MotionBenchMaker writes them (and VAMP ships them,
// resources/panda/problems.tar.bz2): a PlanningScene YAML (the world's
// collision objects made of box, cylinder and sphere primitives; the
// allowed-collision matrix of the robot's links) and a MotionPlanRequest YAML
// (start state, one goal of joint constraints). Read into rsc's own types: a
// Scene whose statics are the primitives, for rsc's collision world and
// planner, and the primitives themselves, exact, for a checker of its own.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/model/scene.h"

namespace rsc {

// One primitive of a collision object, in the world frame (MoveIt's
// shape_msgs/SolidPrimitive: a box's dimensions are its full extents, a
// cylinder's [height, radius] about its z axis, a sphere's [radius]).
struct WorldPrimitive {
  enum class Kind { Box, Cylinder, Sphere };
  // The collision object's id; "#k" is appended for its k-th primitive (k
  // from 1) when it has several.
  std::string name;
  Kind kind = Kind::Box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double length = 0.0;  // cylinder height
  Pose X_WP = Pose::Identity();
};

struct PlanningSceneFile {
  std::filesystem::path file;
  std::vector<WorldPrimitive> primitives;  // in file order
  // Link pairs the allowed-collision matrix allows (true entries), each
  // unordered pair once, in matrix order.
  std::vector<std::pair<std::string, std::string>> allowed_pairs;
};

struct MotionPlanRequestFile {
  std::filesystem::path file;
  std::string group;  // group_name ("" when absent)
  // start_state.joint_state, by joint name.
  std::map<std::string, double> start;
  // goal_constraints[0].joint_constraints, by joint name.
  std::map<std::string, double> goal;
};

// Throw InputError naming the file, the line and the key for malformed YAML,
// a missing or mistyped key, an unknown primitive type, wrong dimensions (not
// positive, or the wrong count), a quaternion of zero length, a collision
// object with meshes or planes (not supported), a matrix that is not square
// or names a link twice; for a request, a start state whose names and
// positions differ in count, not exactly one goal constraint, or a goal
// without joint constraints.
PlanningSceneFile readPlanningScene(const std::filesystem::path& file);
MotionPlanRequestFile readMotionPlanRequest(const std::filesystem::path& file);

// A joint-space planning problem on a scene of primitives.
struct MotionProblem {
  std::string name;                        // e.g. "box/0001"
  Scene scene;                             // statics from the primitives, no movables, no goals
  std::vector<WorldPrimitive> primitives;  // the statics' exact shapes, same order
  Eigen::VectorXd start, goal;             // planning joints, in chain order
  // What was adapted, for a person to read (a joint value clamped into its
  // limits, say); empty when nothing.
  std::vector<std::string> notes;
};

// Segments of the prism that stands for a cylinder in the scene's meshes.
inline constexpr int kCylinderSegments = 32;

// The problem of `scene` and `request` for `robot` (loaded from robot_urdf,
// its end effector chosen; copied into the scene): statics named after the
// primitives, as meshes that contain each primitive (a box exactly, a
// cylinder as the kCylinderSegments-gon prism circumscribed about it, a
// sphere as a geodesic polyhedron scaled to circumscribe it); the robot at
// the identity base pose; disable_collisions from the matrix's allowed pairs
// of links the robot has; start and goal from the request, in the order of
// the planning joints. Joints off the planning chain take the request's start
// values; a value beyond the joint's limits widens them (MotionBenchMaker's
// fingers at 0.065, beyond the URDF's 0.04; a note says so). Throws InputError
// (naming the request) when a planning joint has no start or goal value, or a
// start or goal lies outside the joint limits.
MotionProblem makeMotionProblem(const PlanningSceneFile& scene,
                                const MotionPlanRequestFile& request, const RobotModel& robot,
                                const std::filesystem::path& robot_urdf,
                                const std::string& name = {});

}  // namespace rsc
