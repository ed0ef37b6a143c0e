#pragma once
// Robot model from URDF (urdfdom): links with collision geometry, joints,
// the planning chain from the root to the end effector, forward kinematics
// of every link and the end effector's geometric Jacobian.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc {

enum class JointType { Revolute, Continuous, Prismatic, Fixed };

// One collision element of a link.
struct Shape {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // Box: full extents
  double radius = 0.0;                                 // Cylinder, Sphere
  double length = 0.0;                                 // Cylinder (along z)
  std::shared_ptr<const TriangleMesh> mesh;            // Mesh: scale already applied
  std::string mesh_file;                               // Mesh: resolved path (for messages)
  Pose X_LS = Pose::Identity();                        // shape frame in link frame
  // Mesh: the URDF's scale (already applied to `mesh`).
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();

  // Triangle mesh of the shape in the link frame (primitives tessellated).
  TriangleMesh toMesh() const;
};

struct Link {
  std::string name;
  std::vector<Shape> collision;
  int parent_joint = -1;          // -1 for the root
  std::vector<int> child_joints;  // in URDF document order
};

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  Pose X_PJ = Pose::Identity();  // joint frame in parent link frame (URDF <origin>)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in joint frame
  // Continuous joints have lower = -inf, upper = +inf: samplers and planners
  // must clamp them to a finite range (or wrap the angle) themselves.
  double lower = 0.0, upper = 0.0;  // continuous: -inf, +inf
  double max_velocity = 0.0;        // 0 when the URDF gives none
  // URDF <mimic>: value = mimic_multiplier * value(mimic_joint) + mimic_offset.
  // -1 when the joint is independent. A mimic joint is never a planning joint.
  int mimic_joint = -1;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

struct UrdfLoadOptions {
  // Extra package roots, searched recursively (in addition to RSC_PACKAGE_PATH,
  // a ':'-separated list from the environment, and the URDF's ancestors).
  //
  // package://NAME/REST resolves to PKG/REST where PKG is a package folder
  // called NAME. A folder is package NAME when its package.xml has
  // <name>NAME</name>; only when no such folder exists anywhere is a folder
  // whose own name is NAME accepted instead. Search roots, in this order:
  //   1. each folder of package_path below (itself and sub-folders, 8 deep),
  //   2. each folder of $RSC_PACKAGE_PATH (same),
  //   3. the URDF's folder and up to 3 of its ancestors (each itself and its
  //      sub-folders 2 deep; the filesystem root is never crawled).
  // Hidden folders are skipped; the first match in sorted breadth-first order
  // wins; results are cached for the duration of one loadUrdf call.
  std::vector<std::filesystem::path> package_path;
  // Asked for every collision mesh before it is parsed (a cache of meshes);
  // null: every mesh file is parsed. Not owned; must outlive the call.
  const MeshSource* mesh_source = nullptr;
};

// Resolves a resource URI the way loadUrdf resolves collision mesh names:
// package://NAME/REST (packages found as UrdfLoadOptions describes, base_dir
// standing in for the URDF's folder), file:// (percent-decoded), or a plain
// path, a relative one against base_dir. The file need not exist. Throws
// std::invalid_argument with the reason (malformed package URI, unsupported
// scheme, package not found).
std::filesystem::path resolveResourceUri(const std::string& uri,
                                         const std::filesystem::path& base_dir,
                                         const UrdfLoadOptions& options = {});

// Links are numbered depth-first from the root (link 0), children in URDF
// document order; joint i is the parent joint of link i + 1, so iterating
// joints in index order visits every parent before its child.
class RobotModel {
 public:
  // Throws InputError naming the URDF (and the link/joint) on any problem:
  // unparsable XML, unknown joint type, a mesh that cannot be found or loaded,
  // a <mimic> naming a missing joint (or mimics in a cycle), a link with two
  // parent joints, a joint cycle. Only <collision> geometry is read: <visual>
  // meshes are never resolved, so they may be absent.
  static RobotModel loadUrdf(const std::filesystem::path& urdf_path,
                             const UrdfLoadOptions& options = {});

  const std::string& name() const { return name_; }
  const std::filesystem::path& sourceFile() const { return source_; }

  int numLinks() const { return static_cast<int>(links_.size()); }
  int numJoints() const { return static_cast<int>(joints_.size()); }
  const Link& link(int i) const { return links_[i]; }
  const Joint& joint(int i) const { return joints_[i]; }
  int rootLink() const { return root_; }
  // Links that have <visual> geometry but no <collision>: they get no shapes
  // and so never collide (a scene may want to warn about them).
  const std::vector<int>& visualOnlyLinks() const { return visual_only_links_; }
  // -1 when absent.
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;

  // Chooses the end effector; the planning joints become the non-fixed,
  // non-mimic joints on the chain root -> end effector, in chain order. Throws
  // InputError for an unknown link. loadUrdf picks the deepest leaf of the first
  // branch until set. Values set by setJointValue are kept (a joint that has
  // become a planning joint takes its value from q instead).
  void setEndEffector(const std::string& link_name);
  // Adds a link without geometry, rigidly attached to `parent_link` at X_PC
  // (a tool centre point, say), and returns its index. The end effector is
  // kept. Throws InputError for an unknown parent or a name in use.
  int addFixedFrame(const std::string& name, const std::string& parent_link, const Pose& X_PC);
  int endEffector() const { return end_effector_; }
  // Restricts the planning joints to `joints` (a planning group): the
  // non-fixed, non-mimic joints among them, in chain order; every other joint
  // on the chain is held at its fixed value (setJointValue) like a joint off
  // it. Empty: every chain joint plans again. Kept by later setEndEffector and
  // addFixedFrame calls (a joint no longer on the new chain drops out). Throws
  // InputError naming the joint when one is not between the root and the end
  // effector (the group is not a serial chain to it), fixed or a mimic joint.
  void setPlannedJoints(const std::vector<int>& joints);
  // A planar base below the root (an SRDF planar virtual joint): a new root
  // link `parent_frame` and joints NAME/x, NAME/y (prismatic along the new
  // root's x and y) and NAME/theta (revolute about its z) down to the old
  // root, limits from the bounds (theta within [-pi, pi] ideally, as any
  // revolute joint). Every link and joint index shifts by 3 (links by 3 as
  // well: the new root and two massless links between the base joints); the
  // end effector is kept and the three joints are planned (if
  // setPlannedJoints restricted the set they are added to it). Throws
  // InputError for a name in use or bounds with lower > upper.
  void addPlanarBase(const std::string& name, const std::string& parent_frame,
                     const Eigen::Vector3d& lower, const Eigen::Vector3d& upper);

  int dof() const { return static_cast<int>(planning_joints_.size()); }
  const std::vector<int>& planningJoints() const { return planning_joints_; }
  std::vector<std::string> planningJointNames() const;
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
  bool withinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  // Pose of the root link in the world.
  void setBasePose(const Pose& X_WB) { X_WB_ = X_WB; }
  const Pose& basePose() const { return X_WB_; }

  // The fixed value of joint `j` off the planning chain (an open gripper).
  // Until set, such a joint sits at 0 clamped into its limits. Mimic joints of
  // j follow it. Throws InputError (the URDF as file, "joint 'NAME'" as
  // element) when j is a planning joint, a mimic joint, a fixed joint, or the
  // value is outside its limits (1e-9 tolerance) or not finite; the reason
  // reads well on its own (e.reason()).
  void setJointValue(int j, double value);
  // Widens or narrows joint j's limits (a gripper opened beyond its URDF
  // limit, as a problem set states it). Throws std::invalid_argument for a
  // fixed joint, NaN or lower > upper; std::out_of_range for a bad index.
  void setJointLimits(int j, double lower, double upper);
  // The value joint j takes off the planning chain (setJointValue's, or the
  // default; a mimic joint's follows its master's). Meaningless for planning
  // joints and mimics of them, which move with q.
  double fixedJointValue(int j) const { return joint_source_[j].value; }
  // The value joint j takes at planning-joint values q (any joint: a planning
  // joint's from q, a mimic's from its master, the others their fixed value).
  double jointValueAt(int j, const Eigen::VectorXd& q) const {
    checkConfiguration(q, "jointValueAt");
    return jointValue(j, q);
  }
  // Smallest interval holding every value joint j takes over all q within the
  // limits: the limits for a planning joint (continuous: +-inf), the mapped
  // master range for a mimic of one, a single value off the chain (0 for a
  // fixed joint).
  std::pair<double, double> jointValueRange(int j) const;
  // True when some planning joint, or a mimic of one, lies between the root
  // and `link`: the link can move relative to the world. False for the root,
  // a fixed base and everything welded to it or attached through joints off
  // the planning chain (those hold their fixed values). Such links never move,
  // so the collision world need not test them against the static obstacles.
  bool movedByPlanning(int link) const { return moved_by_planning_[link] != 0; }

  // World pose of every link for planning-joint values q (size dof()). Joints
  // off the planning chain hold their fixed values (setJointValue); mimic
  // joints follow their master.
  void forwardKinematics(const Eigen::VectorXd& q, std::vector<Pose>& X_WL) const;
  Pose linkPose(const Eigen::VectorXd& q, int link) const;
  Pose endEffectorPose(const Eigen::VectorXd& q) const { return linkPose(q, end_effector_); }

  // Geometric Jacobian (6 x dof) of the end effector origin in world
  // coordinates: rows 0-2 linear velocity, rows 3-5 angular velocity. A mimic
  // joint on the chain adds multiplier times its own column to its master's.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) const;

  // Links rigidly attached (a chain of fixed joints) or joined by one joint:
  // their collisions are never checked. Precisely: same fixed-joint group, or
  // the two groups are joined directly by one non-fixed joint.
  bool adjacent(int link_a, int link_b) const;
  // No joint whose value changes with q lies on the tree path between the
  // two links: they are welded by fixed joints or joined through joints held
  // at constant values (off the planning chain, or a mimic with multiplier
  // 0), so their relative pose never changes and their collision answer never
  // does either (a self-collision matrix's "never moving" pairs).
  bool relativelyFixed(int link_a, int link_b) const;

 private:
  std::string name_;
  std::filesystem::path source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  int root_ = 0;
  int end_effector_ = 0;
  std::vector<int> planning_joints_;
  std::vector<char> planned_subset_;  // per joint, empty when every chain joint plans
  std::vector<int> joint_to_q_;       // joint index -> index in q (planning joints only), or -1
  // Per joint, where forwardKinematics takes its value from: multiplier *
  // q[q] + offset when q >= 0 (a planning joint: 1, 0; a mimic of one), else
  // `value`. Recomputed by updateJointSources, never per call.
  struct JointSource {
    int q = -1;
    double multiplier = 1.0;
    double offset = 0.0;
    double value = 0.0;
  };
  std::vector<JointSource> joint_source_;
  std::vector<double> off_chain_value_;  // per joint: setJointValue's value or the default
  std::vector<char> moved_by_planning_;  // per link
  std::vector<int> motion_group_;        // link -> id of its group over constant-valued joints
  std::vector<int> rigid_group_;         // link -> id of its fixed-joint group
  Pose X_WB_ = Pose::Identity();
  std::vector<int> chain_joints_;  // joints root -> end effector, in order
  std::vector<int> visual_only_links_;
  int num_groups_ = 0;
  std::vector<char> group_adjacent_;  // num_groups_^2, symmetric
  // Per joint, for forwardKinematics' special cases: the axis when it is +x,
  // +y or +z exactly (0, 1, 2; else -1), and whether X_PJ has no rotation.
  struct FkHint {
    signed char unit_axis = -1;
    bool no_rotation = false;
  };
  std::vector<FkHint> fk_hints_;

  // After links_/joints_ are filled: rigid groups, adjacency, default end effector.
  void finalizeTopology();
  // joint_source_ and moved_by_planning_ from the chain, mimics and values.
  void updateJointSources();
  // Value of joint j for planning values q (its fixed value when off the chain).
  double jointValue(int j, const Eigen::VectorXd& q) const {
    const JointSource& s = joint_source_[j];
    return s.q >= 0 ? s.multiplier * q[s.q] + s.offset : s.value;
  }
  void checkConfiguration(const Eigen::VectorXd& q, const char* caller) const;
};

// A conservative world-frame box around every point of each link (points_L[l]:
// points of link l in its frame, e.g. its collision mesh vertices) over all
// configurations within the joint limits (continuous joints: any angle; joints
// off the planning chain at their fixed values, mimics following them), by
// interval forward kinematics at the robot's base pose. Null (empty) boxes for
// links without points; unbounded where a prismatic joint is. Loose in general,
// exact in what the chain never changes (a planar arm's heights).
std::vector<Eigen::AlignedBox3d> reachableBoxes(
    const RobotModel& robot, const std::vector<std::vector<Eigen::Vector3d>>& points_L);

}  // namespace rsc
