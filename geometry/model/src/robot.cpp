// RobotModel kinematics and topology: chain selection, forward kinematics,
// geometric Jacobian, adjacency. URDF loading lives in robot_urdf.cpp.
#include "rsc/model/robot.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rsc/common/error.h"
#include "rsc/common/kernels.h"

namespace rsc {
namespace {

// Transform of a joint's child link in its parent link for joint value v.
Pose jointMotion(const Joint& joint, double v) {
  Pose X_PC = joint.X_PJ;
  switch (joint.type) {
    case JointType::Revolute:
    case JointType::Continuous:
      X_PC.linear() = joint.X_PJ.linear() * Eigen::AngleAxisd(v, joint.axis).toRotationMatrix();
      break;
    case JointType::Prismatic:
      X_PC.translation() += joint.X_PJ.linear() * (v * joint.axis);
      break;
    case JointType::Fixed:
      break;
  }
  return X_PC;
}

// Joint j of `joints` for a caller that sets it or plans it on its own
// (`caller` names it in the range error): neither fixed nor a mimic, else an
// InputError on `source` naming the joint. For a mimic the message suggests
// its leader when `suggest_leader`.
const Joint& independentJoint(const std::vector<Joint>& joints, const std::filesystem::path& source,
                              int j, const char* caller, bool suggest_leader) {
  if (j < 0 || j >= static_cast<int>(joints.size())) {
    throw std::out_of_range(std::string(caller) + ": joint index " + std::to_string(j) +
                            " out of range");
  }
  const Joint& joint = joints[static_cast<std::size_t>(j)];
  const auto fail = [&](const std::string& reason) {
    throw InputError(source.string(), reason, -1, "joint '" + joint.name + "'");
  };
  if (joint.type == JointType::Fixed) fail("joint '" + joint.name + "' is a fixed joint");
  if (joint.mimic_joint >= 0) {
    const std::string& leader = joints[static_cast<std::size_t>(joint.mimic_joint)].name;
    fail("joint '" + joint.name + "' mimics '" + leader + "' " +
         (suggest_leader ? "and follows it; set '" + leader + "' instead"
                         : std::string("and cannot be planned on its own")));
  }
  return joint;
}

}  // namespace

TriangleMesh Shape::toMesh() const {
  switch (kind) {
    case Kind::Box:
      return makeBox(box_size).transformed(X_LS);
    case Kind::Cylinder:
      return makeCylinder(radius, length).transformed(X_LS);
    case Kind::Sphere:
      return makeSphere(radius).transformed(X_LS);
    case Kind::Mesh:
      return mesh ? mesh->transformed(X_LS) : TriangleMesh{};
  }
  return {};
}

int RobotModel::linkIndex(const std::string& name) const {
  for (int i = 0; i < numLinks(); ++i) {
    if (links_[i].name == name) return i;
  }
  return -1;
}

int RobotModel::jointIndex(const std::string& name) const {
  for (int i = 0; i < numJoints(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return -1;
}

void RobotModel::finalizeTopology() {
  const int n = numLinks();
  fk_hints_.assign(joints_.size(), FkHint{});
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    for (int a = 0; a < 3; ++a)
      if (joint.axis == Eigen::Vector3d::Unit(a))
        fk_hints_[j].unit_axis = static_cast<signed char>(a);
    fk_hints_[j].no_rotation = joint.X_PJ.linear() == Eigen::Matrix3d::Identity();
  }
  // Union links over fixed joints; group ids are numbered in link order.
  rigid_group_.assign(n, -1);
  num_groups_ = 0;
  for (int l = 0; l < n; ++l) {
    const int pj = links_[l].parent_joint;
    if (pj >= 0 && joints_[pj].type == JointType::Fixed) {
      // Depth-first numbering puts the parent before the child.
      rigid_group_[l] = rigid_group_[joints_[pj].parent_link];
    } else {
      rigid_group_[l] = num_groups_++;
    }
  }
  group_adjacent_.assign(static_cast<size_t>(num_groups_) * num_groups_, 0);
  for (int g = 0; g < num_groups_; ++g) group_adjacent_[g * num_groups_ + g] = 1;
  for (const Joint& j : joints_) {
    if (j.type == JointType::Fixed) continue;
    const int a = rigid_group_[j.parent_link];
    const int b = rigid_group_[j.child_link];
    group_adjacent_[a * num_groups_ + b] = 1;
    group_adjacent_[b * num_groups_ + a] = 1;
  }

  // Values already set survive addFixedFrame, which only appends joints.
  for (size_t j = off_chain_value_.size(); j < joints_.size(); ++j) {
    off_chain_value_.push_back(std::clamp(0.0, joints_[j].lower, joints_[j].upper));
  }

  // Default end effector: follow the first child joint down to a leaf.
  int link = root_;
  while (!links_[link].child_joints.empty()) {
    link = joints_[links_[link].child_joints.front()].child_link;
  }
  setEndEffector(links_[link].name);
}

void RobotModel::setEndEffector(const std::string& link_name) {
  const int ee = linkIndex(link_name);
  if (ee < 0) {
    throw InputError(source_.string(), "no link named '" + link_name + "' in robot '" + name_ + "'",
                     -1, "end effector");
  }
  end_effector_ = ee;
  chain_joints_.clear();
  for (int l = ee; links_[l].parent_joint >= 0; l = joints_[links_[l].parent_joint].parent_link) {
    chain_joints_.push_back(links_[l].parent_joint);
  }
  std::reverse(chain_joints_.begin(), chain_joints_.end());
  planning_joints_.clear();
  joint_to_q_.assign(joints_.size(), -1);
  for (int j : chain_joints_) {
    if (joints_[j].type == JointType::Fixed || joints_[j].mimic_joint >= 0) continue;
    if (!planned_subset_.empty() && !planned_subset_[j]) continue;
    joint_to_q_[j] = static_cast<int>(planning_joints_.size());
    planning_joints_.push_back(j);
  }
  updateJointSources();
}

void RobotModel::updateJointSources() {
  joint_source_.assign(joints_.size(), JointSource{});
  for (size_t j = 0; j < joints_.size(); ++j) {
    JointSource& src = joint_source_[j];
    // Follow the mimic chain to an independent joint (loadUrdf rejects cycles).
    int master = static_cast<int>(j);
    while (joints_[master].mimic_joint >= 0) {
      const Joint& m = joints_[master];
      src.offset = m.mimic_multiplier * src.offset + m.mimic_offset;
      src.multiplier *= m.mimic_multiplier;
      master = m.mimic_joint;
    }
    if (joints_[j].type == JointType::Fixed) {
      src = JointSource{};
    } else if (joint_to_q_[master] >= 0) {
      src.q = joint_to_q_[master];
    } else {
      src.value = src.multiplier * off_chain_value_[master] + src.offset;
    }
  }
  moved_by_planning_.assign(links_.size(), 0);
  // Joint order is topological: the parent link is decided first.
  for (size_t j = 0; j < joints_.size(); ++j) {
    const JointSource& src = joint_source_[j];
    const bool moves = src.q >= 0 && src.multiplier != 0.0;
    moved_by_planning_[joints_[j].child_link] =
        moved_by_planning_[joints_[j].parent_link] || moves ? 1 : 0;
  }
  // Links joined through joints whose value never changes share a group
  // (joint order is topological, so the parent's group is known first).
  motion_group_.assign(links_.size(), -1);
  motion_group_[root_] = 0;
  int groups = 1;
  for (size_t j = 0; j < joints_.size(); ++j) {
    const JointSource& src = joint_source_[j];
    const bool varies = src.q >= 0 && src.multiplier != 0.0;
    motion_group_[joints_[j].child_link] =
        varies ? groups++ : motion_group_[joints_[j].parent_link];
  }
}

void RobotModel::setJointValue(int j, double value) {
  const Joint& joint = independentJoint(joints_, source_, j, "RobotModel::setJointValue", true);
  const auto fail = [&](const std::string& reason) {
    throw InputError(source_.string(), reason, -1, "joint '" + joint.name + "'");
  };
  if (joint_to_q_[j] >= 0) {
    fail("joint '" + joint.name +
         "' is a planning joint (its value comes from the configuration, robot.start)");
  }
  constexpr double kLimitTolerance = 1e-9;  // as withinLimits
  if (!std::isfinite(value) || !(value >= joint.lower - kLimitTolerance) ||
      !(value <= joint.upper + kLimitTolerance)) {
    std::ostringstream msg;
    msg << "joint '" << joint.name << "' value " << value << " is outside its limits ["
        << joint.lower << ", " << joint.upper << "]";
    fail(msg.str());
  }
  off_chain_value_[j] = std::clamp(value, joint.lower, joint.upper);
  updateJointSources();
}

void RobotModel::setJointLimits(int j, double lower, double upper) {
  if (j < 0 || j >= numJoints())
    throw std::out_of_range("RobotModel::setJointLimits: joint index " + std::to_string(j) +
                            " out of range");
  if (joints_[j].type == JointType::Fixed)
    throw std::invalid_argument("RobotModel::setJointLimits: joint '" + joints_[j].name +
                                "' is fixed");
  if (!(lower <= upper))
    throw std::invalid_argument("RobotModel::setJointLimits: joint '" + joints_[j].name +
                                "': lower " + std::to_string(lower) + " > upper " +
                                std::to_string(upper));
  joints_[j].lower = lower;
  joints_[j].upper = upper;
  off_chain_value_[j] = std::clamp(off_chain_value_[j], lower, upper);
  updateJointSources();
}

std::pair<double, double> RobotModel::jointValueRange(int j) const {
  const JointSource& src = joint_source_[j];
  if (src.q < 0) return {src.value, src.value};
  if (src.multiplier == 0.0) return {src.offset, src.offset};
  const Joint& master = joints_[planning_joints_[src.q]];
  double lo = src.multiplier * master.lower + src.offset;
  double hi = src.multiplier * master.upper + src.offset;
  if (lo > hi) std::swap(lo, hi);
  return {lo, hi};
}

int RobotModel::addFixedFrame(const std::string& name, const std::string& parent_link,
                              const Pose& X_PC) {
  const int parent = linkIndex(parent_link);
  if (parent < 0)
    throw InputError(source_.string(),
                     "no link named '" + parent_link + "' in robot '" + name_ + "'", -1,
                     "tool frame parent");
  if (linkIndex(name) >= 0)
    throw InputError(source_.string(),
                     "robot '" + name_ + "' already has a link named '" + name + "'", -1,
                     "tool frame");
  Joint joint;
  joint.name = name + "_joint";
  joint.type = JointType::Fixed;
  joint.parent_link = parent;
  joint.child_link = numLinks();
  joint.X_PJ = X_PC;
  Link link;
  link.name = name;
  link.parent_joint = numJoints();
  links_[parent].child_joints.push_back(numJoints());
  if (!planned_subset_.empty()) planned_subset_.push_back(0);
  // Appended after its parent: joint order stays topological.
  joints_.push_back(joint);
  links_.push_back(link);
  const std::string ee = links_[end_effector_].name;
  finalizeTopology();
  setEndEffector(ee);
  return numLinks() - 1;
}

void RobotModel::setPlannedJoints(const std::vector<int>& joints) {
  if (joints.empty()) {
    planned_subset_.clear();
    setEndEffector(links_[end_effector_].name);
    return;
  }
  std::vector<char> on_chain(joints_.size(), 0);
  for (int l = end_effector_; links_[l].parent_joint >= 0;
       l = joints_[links_[l].parent_joint].parent_link) {
    on_chain[links_[l].parent_joint] = 1;
  }
  std::vector<char> subset(joints_.size(), 0);
  for (int j : joints) {
    const Joint& joint =
        independentJoint(joints_, source_, j, "RobotModel::setPlannedJoints", false);
    if (!on_chain[j]) {
      throw InputError(source_.string(),
                       "joint '" + joint.name + "' is not between the root link '" +
                           links_[root_].name + "' and the end effector '" +
                           links_[end_effector_].name +
                           "' (the planner needs a serial chain to the end effector)",
                       -1, "joint '" + joint.name + "'");
    }
    subset[j] = 1;
  }
  planned_subset_ = std::move(subset);
  setEndEffector(links_[end_effector_].name);
}

void RobotModel::addPlanarBase(const std::string& name, const std::string& parent_frame,
                               const Eigen::Vector3d& lower, const Eigen::Vector3d& upper) {
  const std::string names[3] = {name + "/x", name + "/y", name + "/theta"};
  const std::string link_names[3] = {parent_frame, name + "/x_link", name + "/y_link"};
  for (const std::string& n : names) {
    if (jointIndex(n) >= 0) {
      throw InputError(source_.string(),
                       "robot '" + name_ + "' already has a joint named '" + n + "'", -1,
                       "planar base");
    }
  }
  for (const std::string& n : link_names) {
    if (linkIndex(n) >= 0) {
      throw InputError(source_.string(),
                       "robot '" + name_ + "' already has a link named '" + n + "'", -1,
                       "planar base");
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!(lower[k] <= upper[k]) || !std::isfinite(lower[k]) || !std::isfinite(upper[k])) {
      throw InputError(source_.string(),
                       "planar base '" + name + "': bounds of '" + names[k] +
                           "' must be finite with lower <= upper",
                       -1, "planar base");
    }
  }
  const std::string ee = links_[end_effector_].name;
  constexpr int kShift = 3;
  for (Link& l : links_) {
    if (l.parent_joint >= 0) l.parent_joint += kShift;
    for (int& c : l.child_joints) c += kShift;
  }
  for (Joint& j : joints_) {
    j.parent_link += kShift;
    j.child_link += kShift;
    if (j.mimic_joint >= 0) j.mimic_joint += kShift;
  }
  for (int& l : visual_only_links_) l += kShift;
  std::vector<Link> new_links(kShift);
  std::vector<Joint> new_joints(kShift);
  for (int k = 0; k < kShift; ++k) {
    new_links[k].name = link_names[k];
    new_links[k].parent_joint = k == 0 ? -1 : k - 1;
    new_links[k].child_joints = {k};
    Joint& j = new_joints[k];
    j.name = names[k];
    j.type = k == 2 ? JointType::Revolute : JointType::Prismatic;
    j.parent_link = k;
    j.child_link = k + 1;
    j.axis = Eigen::Vector3d::Unit(k);
    j.lower = lower[k];
    j.upper = upper[k];
  }
  links_[root_].parent_joint = kShift - 1;
  links_.insert(links_.begin(), new_links.begin(), new_links.end());
  joints_.insert(joints_.begin(), new_joints.begin(), new_joints.end());
  std::vector<double> values(kShift);
  for (int k = 0; k < kShift; ++k) values[k] = std::clamp(0.0, lower[k], upper[k]);
  off_chain_value_.insert(off_chain_value_.begin(), values.begin(), values.end());
  if (!planned_subset_.empty()) planned_subset_.insert(planned_subset_.begin(), kShift, 1);
  root_ = 0;
  finalizeTopology();
  setEndEffector(ee);
}

std::vector<std::string> RobotModel::planningJointNames() const {
  std::vector<std::string> names;
  names.reserve(planning_joints_.size());
  for (int j : planning_joints_) names.push_back(joints_[j].name);
  return names;
}

Eigen::VectorXd RobotModel::lowerLimits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[planning_joints_[i]].lower;
  return v;
}

Eigen::VectorXd RobotModel::upperLimits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[planning_joints_[i]].upper;
  return v;
}

bool RobotModel::withinLimits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i) {
    const Joint& j = joints_[planning_joints_[i]];
    // Written so that NaN fails.
    if (!std::isfinite(q[i]) || !(q[i] >= j.lower - tolerance && q[i] <= j.upper + tolerance)) {
      return false;
    }
  }
  return true;
}

void RobotModel::checkConfiguration(const Eigen::VectorXd& q, const char* caller) const {
  if (q.size() != dof()) {
    throw std::invalid_argument(std::string("RobotModel::") + caller + ": configuration has " +
                                std::to_string(q.size()) + " values, robot '" + name_ + "' has " +
                                std::to_string(dof()) + " planning joints");
  }
}

void RobotModel::forwardKinematics(const Eigen::VectorXd& q, std::vector<Pose>& X_WL) const {
  checkConfiguration(q, "forwardKinematics");
  X_WL.resize(links_.size());
  X_WL[root_] = X_WB_;
  // Joint order is topological (see the class comment). Written on the raw
  // 4x4 storage (the hot path of every collision check; see kernels.h):
  // X_WC = X_WP * X_PJ * M(v).
  for (size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    const FkHint hint = fk_hints_[j];
    Pose& C = X_WL[joint.child_link];
    const Pose& P = X_WL[joint.parent_link];
    if (hint.no_rotation) {
      C.matrix() = P.matrix();
      C.translation() = kernels::apply(P, joint.X_PJ.translation());
    } else {
      kernels::compose(P, joint.X_PJ, C);
    }
    switch (joint.type) {
      case JointType::Revolute:
      case JointType::Continuous: {
        const double v = jointValue(static_cast<int>(j), q);
        const double s = std::sin(v), c = std::cos(v);
        if (hint.unit_axis >= 0) {
          kernels::rotateAboutUnitAxis(C, hint.unit_axis, c, s);
          break;
        }
        // Rodrigues: M = I + sin(v) K + (1 - cos(v)) K^2 for the unit axis.
        const double k = 1.0 - c;
        const Eigen::Vector3d& a = joint.axis;
        const double M[9] = {c + k * a.x() * a.x(),         k * a.x() * a.y() - s * a.z(),
                             k * a.x() * a.z() + s * a.y(), k * a.y() * a.x() + s * a.z(),
                             c + k * a.y() * a.y(),         k * a.y() * a.z() - s * a.x(),
                             k * a.z() * a.x() - s * a.y(), k * a.z() * a.y() + s * a.x(),
                             c + k * a.z() * a.z()};
        kernels::rotateRight(C, M);
        break;
      }
      case JointType::Prismatic: {
        const double v = jointValue(static_cast<int>(j), q);
        C.translation() += kernels::rotate(C, v * joint.axis);
        break;
      }
      case JointType::Fixed:
        break;
    }
  }
}

Pose RobotModel::linkPose(const Eigen::VectorXd& q, int link) const {
  checkConfiguration(q, "linkPose");
  if (link < 0 || link >= numLinks()) {
    throw std::out_of_range("RobotModel::linkPose: link index " + std::to_string(link) +
                            " out of range");
  }
  // Compose from the link up to the root: X_WL = X_WB * X_1 * ... * X_k.
  Pose X = Pose::Identity();
  for (int l = link; links_[l].parent_joint >= 0;) {
    const int j = links_[l].parent_joint;
    X = jointMotion(joints_[j], jointValue(j, q)) * X;
    l = joints_[j].parent_link;
  }
  return X_WB_ * X;
}

Eigen::MatrixXd RobotModel::jacobian(const Eigen::VectorXd& q) const {
  checkConfiguration(q, "jacobian");
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, dof());
  // First pass: walk the chain, leaving each planning joint's world axis in
  // rows 3-5 and its world origin in rows 0-2; the EE origin is known after.
  // First pass: walk the chain, noting each moving joint's world axis and
  // origin; the EE origin is known after. A mimic joint on the chain (value
  // m * q_i + c) adds m times its own column to column i.
  struct Moving {
    int joint;
    Eigen::Vector3d p_WJ, axis_W;
  };
  std::vector<Moving> moving;
  moving.reserve(chain_joints_.size());
  Pose X = X_WB_;
  for (int j : chain_joints_) {
    const Joint& joint = joints_[j];
    if (joint_source_[j].q >= 0) {
      const Pose X_WJ = X * joint.X_PJ;
      moving.push_back({j, X_WJ.translation(), X_WJ.linear() * joint.axis});
    }
    X = X * jointMotion(joint, jointValue(j, q));
  }
  const Eigen::Vector3d p_WE = X.translation();
  for (const Moving& m : moving) {
    const JointSource& src = joint_source_[m.joint];
    if (joints_[m.joint].type == JointType::Prismatic) {
      J.block<3, 1>(0, src.q) += src.multiplier * m.axis_W;
    } else {
      J.block<3, 1>(0, src.q) += src.multiplier * m.axis_W.cross(p_WE - m.p_WJ);
      J.block<3, 1>(3, src.q) += src.multiplier * m.axis_W;
    }
  }
  return J;
}

bool RobotModel::adjacent(int link_a, int link_b) const {
  if (link_a < 0 || link_a >= numLinks() || link_b < 0 || link_b >= numLinks()) {
    throw std::out_of_range("RobotModel::adjacent: link index out of range");
  }
  const int a = rigid_group_[link_a];
  const int b = rigid_group_[link_b];
  return group_adjacent_[static_cast<size_t>(a) * num_groups_ + b] != 0;
}

bool RobotModel::relativelyFixed(int link_a, int link_b) const {
  if (link_a < 0 || link_a >= numLinks() || link_b < 0 || link_b >= numLinks()) {
    throw std::out_of_range("RobotModel::relativelyFixed: link index out of range");
  }
  return motion_group_[link_a] == motion_group_[link_b];
}

}  // namespace rsc
