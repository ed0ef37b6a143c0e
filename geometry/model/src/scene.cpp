// scene.yaml reader (DESIGN.md "Scene directory"). yaml-cpp stays in this file.
//
// Every problem becomes an InputError carrying the scene file, the 1-based line
// of the offending node and its key path ("movable[2].grasps[0].xyz"). Values
// are decoded with YAML::convert<>::decode, which reports failure instead of
// throwing BadConversion, so no yaml-cpp exception leaves this file.
#include "rsc/model/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/common/numeric_policy.h"
#include "rsc/model/srdf.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using Vector6d = Eigen::Matrix<double, 6, 1>;

constexpr const char* kCoordinateNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

int lineOf(const YAML::Node& node) {
  // A zombie node (a lookup of an absent key) throws from Mark().
  if (!node.IsDefined()) return -1;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? -1 : mark.line + 1;
}

std::string describeKind(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar: {
      // Keep messages readable when the value is a whole pasted file.
      const std::string& text = node.Scalar();
      return "'" + (text.size() > 60 ? text.substr(0, 57) + "..." : text) + "'";
    }
    case YAML::NodeType::Sequence:
      return "a sequence";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::string indexPath(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Absolute, normalized; what messages and inputFiles() report.
fs::path absoluteNormal(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  return abs.lexically_normal();
}

class Reader {
 public:
  explicit Reader(std::string file, const MeshSource* meshes = nullptr)
      : file_(std::move(file)), mesh_source_(meshes) {}
  const std::string& file() const { return file_; }
  // Asked before a mesh file is parsed (UrdfLoadOptions::mesh_source); may be null.
  const MeshSource* meshSource() const { return mesh_source_; }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& reason) const {
    throw InputError(file_, reason, lineOf(node), path);
  }

  // Meshes loaded so far, by file and scale: a scene that uses one mesh for
  // many objects reads (and cleans) it once.
  std::map<std::pair<std::string, std::array<double, 3>>, TriangleMesh>& meshMemo() const {
    return mesh_memo_;
  }

 private:
  std::string file_;
  const MeshSource* mesh_source_ = nullptr;
  mutable std::map<std::pair<std::string, std::array<double, 3>>, TriangleMesh> mesh_memo_;
};

// A YAML map whose keys have been checked: all strings, no duplicates, none
// outside `allowed` (except the "x-" extension prefix).
class MapView {
 public:
  MapView(const Reader& reader, const YAML::Node& node, std::string path,
          std::initializer_list<const char*> allowed)
      : reader_(reader), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) reader.fail(node, path_, "expected a map, got " + describeKind(node));
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) reader.fail(key, path_, "map keys must be strings");
      const std::string name = key.Scalar();
      if (find(name)) reader.fail(key, child(name), "duplicate key '" + name + "'");
      const bool known =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; });
      if (!known && name.rfind("x-", 0) != 0) {
        std::string expected;
        for (const char* a : allowed) expected += (expected.empty() ? "" : ", ") + std::string(a);
        reader.fail(key, path_, "unknown key '" + name + "' (expected one of: " + expected + ")");
      }
      entries_.emplace_back(name, it->second);
    }
  }

  std::optional<YAML::Node> find(const std::string& key) const {
    for (const auto& [name, value] : entries_) {
      if (name == key) return value;
    }
    return std::nullopt;
  }

  YAML::Node require(const std::string& key) const {
    if (auto value = find(key)) return *value;
    reader_.fail(node_, child(key), "required key '" + key + "' is missing");
  }

  std::string child(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  const std::vector<std::pair<std::string, YAML::Node>>& entries() const { return entries_; }

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

// ---- scalars and vectors ----------------------------------------------------

std::string parseString(const Reader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) r.fail(node, path, "expected a string, got " + describeKind(node));
  return node.Scalar();
}

std::string parseName(const Reader& r, const YAML::Node& node, const std::string& path) {
  std::string s = parseString(r, node, path);
  if (s.empty()) r.fail(node, path, "expected a non-empty name");
  return s;
}

// A finite number, within `range` when one is given (numeric_policy.h).
double parseNumber(const Reader& r, const YAML::Node& node, const std::string& path,
                   const NumericRange* range = nullptr) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v)) {
    r.fail(node, path, "expected a number, got " + describeKind(node));
  }
  if (!std::isfinite(v)) r.fail(node, path, "expected a finite number, got " + describeKind(node));
  if (range) checkRange(v, *range, {r.file(), path, lineOf(node)});
  return v;
}

double parsePositive(const Reader& r, const YAML::Node& node, const std::string& path,
                     const NumericRange& range) {
  const double v = parseNumber(r, node, path, &range);
  if (!(v > 0.0)) r.fail(node, path, "expected a positive number, got " + formatNumber(v));
  return v;
}

// true/false or 1/0.
bool parseFlag(const Reader& r, const YAML::Node& node, const std::string& path) {
  bool b = false;
  if (node.IsScalar() && YAML::convert<bool>::decode(node, b)) return b;
  if (node.IsScalar()) {
    if (node.Scalar() == "1") return true;
    if (node.Scalar() == "0") return false;
  }
  r.fail(node, path, "expected 0, 1, true or false, got " + describeKind(node));
}

// `ranges`: none, one for every element, or one per element.
Eigen::VectorXd parseVector(const Reader& r, const YAML::Node& node, const std::string& path,
                            int expected_size, const std::vector<NumericRange>& ranges) {
  const std::string what = expected_size >= 0
                               ? "a sequence of " + std::to_string(expected_size) + " numbers"
                               : std::string("a sequence of numbers");
  if (!node.IsSequence()) r.fail(node, path, "expected " + what + ", got " + describeKind(node));
  if (expected_size >= 0 && static_cast<int>(node.size()) != expected_size) {
    r.fail(node, path,
           "expected " + std::to_string(expected_size) + " numbers, got " +
               std::to_string(node.size()));
  }
  Eigen::VectorXd v(static_cast<Eigen::Index>(node.size()));
  std::size_t i = 0;
  for (const auto& element : node) {
    const NumericRange* range = ranges.empty()       ? nullptr
                                : ranges.size() == 1 ? &ranges[0]
                                                     : &ranges.at(i);
    v[static_cast<Eigen::Index>(i)] = parseNumber(r, element, indexPath(path, i), range);
    ++i;
  }
  return v;
}

Eigen::Vector3d parseVector3(const Reader& r, const YAML::Node& node, const std::string& path,
                             const NumericRange& range) {
  return parseVector(r, node, path, 3, {range});
}

// x y z (metres) then roll pitch yaw (radians).
Vector6d parseVector6(const Reader& r, const YAML::Node& node, const std::string& path) {
  return parseVector(r, node, path, 6,
                     {kCoordinateRange, kCoordinateRange, kCoordinateRange, kAngleRange,
                      kAngleRange, kAngleRange});
}

// {xyz: [..], rpy: [..]} or {xyz: [..], quat: [x, y, z, w]}; no rotation = identity.
Pose parsePose(const Reader& r, const YAML::Node& node, const std::string& path) {
  const MapView map(r, node, path, {"xyz", "rpy", "quat"});
  const Eigen::Vector3d xyz =
      parseVector3(r, map.require("xyz"), map.child("xyz"), kCoordinateRange);
  const auto rpy = map.find("rpy");
  const auto quat = map.find("quat");
  if (rpy && quat) r.fail(*quat, path, "give either rpy or quat, not both");
  if (quat) {
    const Eigen::Vector4d q = parseVector(r, *quat, map.child("quat"), 4, {kQuaternionRange});
    if (q.norm() < 1e-12) r.fail(*quat, map.child("quat"), "quaternion [x, y, z, w] is zero");
    return poseFromXyzQuat(xyz, Eigen::Quaterniond(q[3], q[0], q[1], q[2]));
  }
  const Eigen::Vector3d angles =
      rpy ? parseVector3(r, *rpy, map.child("rpy"), kAngleRange) : Eigen::Vector3d::Zero();
  return poseFromXyzRpy(xyz, angles);
}

// A positive number (uniform) or [sx, sy, sz].
Eigen::Vector3d parseScale(const Reader& r, const YAML::Node& node, const std::string& path) {
  if (node.IsScalar()) return Eigen::Vector3d::Constant(parsePositive(r, node, path, kScaleRange));
  if (!node.IsSequence()) {
    r.fail(node, path,
           "expected a positive number or a sequence of 3 positive numbers, got " +
               describeKind(node));
  }
  const Eigen::Vector3d s = parseVector3(r, node, path, kScaleRange);
  for (int i = 0; i < 3; ++i) {
    if (!(s[i] > 0.0)) {
      r.fail(node, indexPath(path, i), "expected a positive number, got " + formatNumber(s[i]));
    }
  }
  return s;
}

// ---- files --------------------------------------------------------------------

fs::path resolveFile(const Reader& r, const fs::path& dir, const YAML::Node& node,
                     const std::string& path, const char* what) {
  const std::string text = parseName(r, node, path);
  const fs::path resolved =
      absoluteNormal(fs::path(text).is_absolute() ? fs::path(text) : dir / text);
  const std::string problem = regularFileProblem(resolved);
  if (!problem.empty()) {
    r.fail(node, path,
           std::string(what) + " '" + text + "' " + problem + " (resolved to " + resolved.string() +
               ")");
  }
  return resolved;
}

TriangleMesh loadObjectMesh(const Reader& r, const YAML::Node& node, const std::string& path,
                            const fs::path& mesh_path, const Eigen::Vector3d& scale) {
  MeshLoadOptions options;
  options.scale = scale;
  auto& memo = r.meshMemo();
  const auto key = std::make_pair(mesh_path.lexically_normal().string(),
                                  std::array<double, 3>{scale.x(), scale.y(), scale.z()});
  if (const auto it = memo.find(key); it != memo.end()) return it->second;
  try {
    if (r.meshSource())
      if (const auto cached = r.meshSource()->find(mesh_path, options))
        return memo.emplace(key, *cached).first->second;
    return memo.emplace(key, loadMesh(mesh_path, options)).first->second;
  } catch (const InputError& e) {
    // loadMesh names the mesh file; add where the scene asked for it.
    r.fail(node, path, std::string("cannot load mesh: ") + e.what());
  }
}

// ---- sections -----------------------------------------------------------------

bool sameUnorderedPair(const std::pair<std::string, std::string>& a,
                       const std::pair<std::string, std::string>& b) {
  return (a.first == b.first && a.second == b.second) ||
         (a.first == b.second && a.second == b.first);
}

// robot.srdf: read it and check its names against the URDF.
// The model is for parseJointValues (robot.gripper_state).
SrdfModel parseSrdf(const Reader& r, const fs::path& dir, const YAML::Node& node,
                    const std::string& path, const SceneLoadOptions& options, Scene& scene) {
  RobotSpec& spec = scene.robot;
  const std::string text = parseName(r, node, path);
  if (text.find("://") != std::string::npos) {
    try {
      spec.srdf = absoluteNormal(resolveResourceUri(text, spec.urdf.parent_path(), options.urdf));
    } catch (const std::invalid_argument& e) {
      r.fail(node, path, "SRDF '" + text + "': " + e.what());
    }
    const std::string problem = regularFileProblem(spec.srdf);
    if (!problem.empty()) {
      r.fail(node, path,
             "SRDF file '" + text + "' " + problem + " (resolved to " + spec.srdf.string() + ")");
    }
  } else {
    spec.srdf = resolveFile(r, dir, node, path, "SRDF file");
  }
  SrdfModel srdf;
  try {
    srdf = readSrdf(spec.srdf);
    checkSrdfAgainstRobot(srdf, scene.robot_model);
  } catch (const InputError& e) {
    r.fail(node, path, std::string("cannot load SRDF: ") + e.what());
  }
  return srdf;
}

// The SRDF's <disable_collisions> after the scene's own pairs.
void mergeSrdfPairs(const SrdfModel& srdf, RobotSpec& spec) {
  for (const SrdfDisabledPair& p : srdf.disable_collisions) {
    const std::pair<std::string, std::string> pair(p.link1, p.link2);
    const bool known = std::any_of(spec.disable_collisions.begin(), spec.disable_collisions.end(),
                                   [&](const auto& q) { return sameUnorderedPair(pair, q); });
    if (!known) spec.disable_collisions.push_back(pair);
  }
}

// One name or a non-empty sequence of names (robot.group, robot.hold_states).
std::vector<std::pair<std::string, YAML::Node>> parseNameList(const Reader& r,
                                                              const YAML::Node& node,
                                                              const std::string& path) {
  std::vector<std::pair<std::string, YAML::Node>> names;
  if (node.IsSequence()) {
    if (node.size() == 0) r.fail(node, path, "expected a name or a non-empty sequence of names");
    std::size_t i = 0;
    for (const auto& element : node) {
      const std::string name = parseName(r, element, indexPath(path, i++));
      for (const auto& [n, unused] : names) {
        if (n == name) r.fail(element, path, "'" + name + "' is given twice");
      }
      names.emplace_back(name, element);
    }
  } else {
    names.emplace_back(parseName(r, node, path), node);
  }
  return names;
}

// robot.base_bounds with robot.base_joint or the SRDF's planar virtual joint:
// the mobile base's joints get the bounds as limits (the virtual joint's are
// added to the model first). Returns their indices, empty without bounds.
std::vector<int> parseBase(const Reader& r, const MapView& map, const SrdfModel* srdf,
                           Scene& scene) {
  RobotSpec& spec = scene.robot;
  RobotModel& model = scene.robot_model;
  const std::optional<YAML::Node> bounds_node = map.find("base_bounds");
  const std::optional<YAML::Node> joint_node = map.find("base_joint");
  const std::optional<YAML::Node> weight_node = map.find("base_weight");
  if (!bounds_node) {
    for (const auto& [node, key] :
         {std::make_pair(joint_node, "base_joint"), std::make_pair(weight_node, "base_weight")}) {
      if (node) {
        r.fail(*node, map.child(key),
               "needs robot.base_bounds ({x: [lo, hi], y: [lo, hi], theta: [lo, hi]}): the base "
               "moves within them");
      }
    }
    return {};
  }
  if (weight_node) {
    static constexpr NumericRange kBaseWeightRange{
        1e-3, 1e3, "the base weight is a factor in [0.001, 1000] on the base joints' metric"};
    spec.base_weight = parsePositive(r, *weight_node, map.child("base_weight"), kBaseWeightRange);
  }
  const std::string bounds_path = map.child("base_bounds");
  const MapView bounds(r, *bounds_node, bounds_path, {"x", "y", "theta"});
  constexpr double kPi = 3.14159265358979323846;
  Eigen::Vector3d lower(0, 0, -kPi), upper(0, 0, kPi);
  const char* axes[3] = {"x", "y", "theta"};
  for (int k = 0; k < 3; ++k) {
    const std::optional<YAML::Node> n =
        k < 2 ? std::optional<YAML::Node>(bounds.require(axes[k])) : bounds.find(axes[k]);
    if (!n) continue;
    const std::string path = bounds.child(axes[k]);
    if (!n->IsSequence() || n->size() != 2) {
      r.fail(*n, path, "expected [lower, upper], got " + describeKind(*n));
    }
    const Eigen::VectorXd v = parseVector(r, *n, path, 2, {k < 2 ? kCoordinateRange : kAngleRange});
    if (!(v[0] <= v[1])) {
      r.fail(*n, path, "lower " + formatNumber(v[0]) + " > upper " + formatNumber(v[1]));
    }
    lower[k] = v[0];
    upper[k] = v[1];
  }
  std::vector<int> joints;
  if (joint_node) {
    const std::string path = map.child("base_joint");
    if (!joint_node->IsSequence() || joint_node->size() < 2 || joint_node->size() > 3) {
      r.fail(*joint_node, path,
             "expected the URDF's base joints [x, y] or [x, y, theta], got " +
                 describeKind(*joint_node));
    }
    for (std::size_t k = 0; k < joint_node->size(); ++k) {
      const YAML::Node element = (*joint_node)[k];
      const std::string element_path = indexPath(path, k);
      const std::string name = parseName(r, element, element_path);
      const int j = model.jointIndex(name);
      if (j < 0)
        r.fail(element, element_path,
               "no joint named '" + name + "' in the URDF " + spec.urdf.string());
      const JointType type = model.joint(j).type;
      const bool ok = k < 2 ? type == JointType::Prismatic
                            : type == JointType::Revolute || type == JointType::Continuous;
      if (!ok || model.joint(j).mimic_joint >= 0) {
        r.fail(element, element_path,
               "joint '" + name + "' must be " +
                   (k < 2 ? "a prismatic joint (the base's " + std::string(axes[k]) + ")"
                          : std::string("a revolute or continuous joint (the base's theta)")) +
                   " that mimics no other");
      }
      if (std::find(joints.begin(), joints.end(), j) != joints.end()) {
        r.fail(element, element_path, "joint '" + name + "' is given twice");
      }
      model.setJointLimits(j, lower[static_cast<int>(k)], upper[static_cast<int>(k)]);
      joints.push_back(j);
      spec.base_joints.push_back(name);
    }
    if (map.find("base_bounds") && joint_node->size() == 2 && bounds.find("theta")) {
      r.fail(*bounds.find("theta"), bounds.child("theta"),
             "robot.base_joint names no theta joint (x and y only)");
    }
    return joints;
  }
  const SrdfVirtualJoint* planar = nullptr;
  if (srdf) {
    for (const SrdfVirtualJoint& v : srdf->virtual_joints) {
      if (v.type == "planar") {
        planar = &v;
        break;
      }
    }
  }
  if (!planar) {
    r.fail(*bounds_node, bounds_path,
           srdf ? "the SRDF " + spec.srdf.string() +
                      " has no planar virtual_joint and robot.base_joint is not given: nothing "
                      "to move the base"
                : std::string("needs a mobile base: robot.srdf with a planar virtual_joint, or "
                              "robot.base_joint naming the URDF's x, y, theta joints"));
  }
  const std::string root = model.link(model.rootLink()).name;
  if (planar->child_link != root) {
    r.fail(*bounds_node, bounds_path,
           "the planar virtual_joint '" + planar->name + "' of the SRDF " + spec.srdf.string() +
               " (line " + std::to_string(planar->line) + ") moves link '" + planar->child_link +
               "', not the URDF's root link '" + root + "'");
  }
  try {
    model.addPlanarBase(planar->name, planar->parent_frame, lower, upper);
  } catch (const InputError& e) {
    r.fail(*bounds_node, bounds_path, e.reason());
  }
  for (const char* axis : {"/x", "/y", "/theta"}) {
    spec.base_joints.push_back(planar->name + axis);
    joints.push_back(model.jointIndex(planar->name + axis));
  }
  return joints;
}

// robot.gripper_state, then robot.joint_values over it: each value set on the
// model, which checks it (RobotModel::setJointValue).
void parseJointValues(const Reader& r, const MapView& robot_map, const SrdfModel* srdf,
                      Scene& scene) {
  RobotSpec& spec = scene.robot;
  RobotModel& model = scene.robot_model;
  // The joints a value may be given for, for messages.
  std::vector<std::string> settable;
  for (int j = 0; j < model.numJoints(); ++j) {
    const Joint& joint = model.joint(j);
    const bool planning = std::find(model.planningJoints().begin(), model.planningJoints().end(),
                                    j) != model.planningJoints().end();
    if (joint.type != JointType::Fixed && joint.mimic_joint < 0 && !planning) {
      settable.push_back(joint.name);
    }
  }
  const std::string settable_text = settable.empty() ? "none" : joinNames(settable);

  struct Entry {
    std::string joint;
    double value;
    YAML::Node node;
    std::string path;
  };
  std::vector<Entry> explicit_values;
  if (auto n = robot_map.find("joint_values")) {
    const std::string path = robot_map.child("joint_values");
    if (!n->IsMap()) {
      r.fail(*n, path, "expected a map of joint name: value, got " + describeKind(*n));
    }
    for (auto it = n->begin(); it != n->end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) r.fail(key, path, "map keys must be joint names");
      const std::string name = key.Scalar();
      const std::string entry_path = path + "." + name;
      for (const Entry& e : explicit_values) {
        if (e.joint == name) r.fail(key, entry_path, "duplicate key '" + name + "'");
      }
      if (model.jointIndex(name) < 0) {
        r.fail(key, entry_path,
               "no joint named '" + name + "' in the URDF " + spec.urdf.string() +
                   " (joints off the planning chain: " + settable_text + ")");
      }
      explicit_values.push_back({name, parseNumber(r, it->second, entry_path, &kJointValueRange),
                                 it->second, entry_path});
    }
  }

  if (auto n = robot_map.find("hold_states")) {
    const std::string path = robot_map.child("hold_states");
    const auto names = parseNameList(r, *n, path);
    if (!srdf) {
      r.fail(*n, path,
             "needs robot.srdf, the SRDF that defines group_state '" + names.front().first + "'");
    }
    for (const auto& [name, node] : names) {
      const SrdfGroupState* state = srdf->groupState(name);
      if (!state) {
        r.fail(node, path,
               "no group_state '" + name + "' in the SRDF " + spec.srdf.string() +
                   " (group states: " + srdf->groupStateNames() + ")");
      }
      spec.hold_states.push_back(name);
      for (const auto& [joint_name, value] : state->joint_values) {
        const int j = model.jointIndex(joint_name);  // checked by checkSrdfAgainstRobot
        const Joint& joint = model.joint(j);
        const bool planning =
            std::find(model.planningJoints().begin(), model.planningJoints().end(), j) !=
            model.planningJoints().end();
        // Planning joints take robot.start, mimics follow their master, fixed
        // joints cannot move.
        if (planning || joint.mimic_joint >= 0 || joint.type == JointType::Fixed) continue;
        const std::string& held = joint_name;
        if (std::any_of(explicit_values.begin(), explicit_values.end(),
                        [&](const Entry& e) { return e.joint == held; })) {
          continue;
        }
        try {
          model.setJointValue(j, value);
        } catch (const InputError& e) {
          r.fail(node, path,
                 "group_state '" + state->name + "' of the SRDF " + spec.srdf.string() + " (line " +
                     std::to_string(state->line) + "): " + e.reason());
        }
        spec.joint_values[joint_name] = value;
      }
    }
  }

  if (auto n = robot_map.find("gripper_state")) {
    const std::string path = robot_map.child("gripper_state");
    spec.gripper_state = parseName(r, *n, path);
    if (!srdf) {
      r.fail(*n, path,
             "needs robot.srdf, the SRDF that defines group_state '" + spec.gripper_state + "'");
    }
    const SrdfGroupState* state = srdf->groupState(spec.gripper_state);
    if (!state) {
      r.fail(*n, path,
             "no group_state '" + spec.gripper_state + "' in the SRDF " + spec.srdf.string() +
                 " (group states: " + srdf->groupStateNames() + ")");
    }
    for (const auto& [name, value] : state->joint_values) {
      const int j = model.jointIndex(name);  // checked by checkSrdfAgainstRobot
      const bool planning = std::find(model.planningJoints().begin(), model.planningJoints().end(),
                                      j) != model.planningJoints().end();
      if (planning || model.joint(j).mimic_joint >= 0) continue;
      const std::string& joint_name = name;
      if (std::any_of(explicit_values.begin(), explicit_values.end(),
                      [&](const Entry& e) { return e.joint == joint_name; })) {
        continue;
      }
      try {
        model.setJointValue(j, value);
      } catch (const InputError& e) {
        r.fail(*n, path,
               "group_state '" + state->name + "' of the SRDF " + spec.srdf.string() + " (line " +
                   std::to_string(state->line) + "): " + e.reason());
      }
      spec.joint_values[name] = value;
    }
  }

  // A mimic joint's value is its master's mapped (ROS lists both in a
  // joint_states message): accepted when it agrees, once the masters are set.
  for (const Entry& e : explicit_values) {
    if (model.joint(model.jointIndex(e.joint)).mimic_joint >= 0) continue;
    try {
      model.setJointValue(model.jointIndex(e.joint), e.value);
    } catch (const InputError& err) {
      r.fail(e.node, e.path, err.reason());
    }
    spec.joint_values[e.joint] = e.value;
  }
  constexpr double kMimicTolerance = 1e-6;  // radians or metres
  for (const Entry& e : explicit_values) {
    const int j = model.jointIndex(e.joint);
    const Joint& joint = model.joint(j);
    if (joint.mimic_joint < 0) continue;
    const Joint& master = model.joint(joint.mimic_joint);
    const double master_value = model.jointValueAt(joint.mimic_joint, spec.start);
    const double expected = model.jointValueAt(j, spec.start);
    if (std::abs(e.value - expected) <= kMimicTolerance) continue;
    const bool planned = std::find(model.planningJoints().begin(), model.planningJoints().end(),
                                   joint.mimic_joint) != model.planningJoints().end();
    r.fail(e.node, e.path,
           "joint '" + e.joint + "' value " + formatNumber(e.value) + " disagrees with '" +
               master.name + "' = " + formatNumber(master_value) +
               (planned ? " (robot.start)" : "") + ": '" + e.joint + "' mimics it as " +
               formatNumber(joint.mimic_multiplier) + " * '" + master.name + "' + " +
               formatNumber(joint.mimic_offset) + " = " + formatNumber(expected) +
               " (give a consistent value, or only '" + master.name + "')");
  }
}

// allowed_contacts: [[link, static], ...].
void parseAllowedContacts(const Reader& r, const YAML::Node& node, Scene& scene) {
  const std::string path = "allowed_contacts";
  if (!node.IsSequence()) {
    r.fail(node, path,
           "expected a sequence of [link, static object] pairs, got " + describeKind(node));
  }
  std::size_t i = 0;
  for (const auto& pair : node) {
    const std::string pair_path = indexPath(path, i++);
    if (!pair.IsSequence() || pair.size() != 2) {
      r.fail(pair, pair_path, "expected a pair [link, static object], got " + describeKind(pair));
    }
    const std::string link = parseName(r, pair[0], indexPath(pair_path, 0));
    const int link_index = scene.robot_model.linkIndex(link);
    if (link_index < 0) {
      r.fail(pair[0], indexPath(pair_path, 0),
             "link '" + link + "' is not in the URDF " + scene.robot.urdf.string());
    }
    const std::string object = parseName(r, pair[1], indexPath(pair_path, 1));
    const int static_index = scene.staticIndex(object);
    if (static_index < 0) {
      if (scene.movableIndex(object) >= 0) {
        r.fail(pair[1], indexPath(pair_path, 1),
               "'" + object +
                   "' is a movable object; allowed_contacts pairs a robot link with a "
                   "static object");
      }
      std::vector<std::string> names;
      for (const auto& s : scene.statics) names.push_back(s.name);
      r.fail(pair[1], indexPath(pair_path, 1),
             "unknown static object '" + object + "' (static objects: " +
                 (names.empty() ? std::string("none") : joinNames(names)) + ")");
    }
    const std::pair<int, int> contact(link_index, static_index);
    if (std::find(scene.allowed_contacts.begin(), scene.allowed_contacts.end(), contact) ==
        scene.allowed_contacts.end()) {
      scene.allowed_contacts.push_back(contact);
      scene.allowed_contact_names.emplace_back(link, object);
    }
  }
}

void parseRobot(const Reader& r, const fs::path& dir, const YAML::Node& node,
                const SceneLoadOptions& options, Scene& scene) {
  const MapView map(r, node, "robot",
                    {"urdf", "base_pose", "start", "end_effector", "tool_frame", "gripper_links",
                     "disable_collisions", "approach", "srdf", "gripper_state", "joint_values",
                     "group", "hold_states", "base_bounds", "base_joint", "base_weight"});
  RobotSpec& spec = scene.robot;

  const YAML::Node urdf_node = map.require("urdf");
  spec.urdf = resolveFile(r, dir, urdf_node, map.child("urdf"), "URDF file");
  try {
    scene.robot_model = RobotModel::loadUrdf(spec.urdf, options.urdf);
  } catch (const InputError& e) {
    r.fail(urdf_node, map.child("urdf"), std::string("cannot load robot: ") + e.what());
  }
  RobotModel& model = scene.robot_model;
  const auto requireLink = [&](const YAML::Node& n, const std::string& path) {
    std::string link = parseName(r, n, path);
    if (model.linkIndex(link) < 0) {
      r.fail(n, path, "link '" + link + "' is not in the URDF " + spec.urdf.string());
    }
    return link;
  };

  // The SRDF first: groups, the virtual joint and end effectors shape the model.
  std::optional<SrdfModel> srdf;
  if (auto n = map.find("srdf")) srdf = parseSrdf(r, dir, *n, map.child("srdf"), options, scene);
  const std::vector<int> base_joints = parseBase(r, map, srdf ? &*srdf : nullptr, scene);

  // robot.group: the planned joints (and, unless given, the end effector).
  const std::optional<YAML::Node> group_node = map.find("group");
  const std::string group_path = map.child("group");
  SrdfGroupContents group;
  std::string group_text;  // "'a', 'b'" for messages
  std::vector<std::string> group_names;
  if (group_node) {
    const auto names = parseNameList(r, *group_node, group_path);
    if (!srdf) {
      r.fail(*group_node, group_path,
             "needs robot.srdf, the SRDF that defines group '" + names.front().first + "'");
    }
    std::set<int> joints, links;
    std::set<std::string> virtual_joints;
    for (const auto& [name, node] : names) {
      SrdfGroupContents c;
      try {
        c = expandSrdfGroup(*srdf, model, name);
      } catch (const InputError& e) {
        r.fail(node, group_path, "group '" + name + "': " + e.what());
      }
      joints.insert(c.joints.begin(), c.joints.end());
      links.insert(c.links.begin(), c.links.end());
      virtual_joints.insert(c.virtual_joints.begin(), c.virtual_joints.end());
      group_names.push_back(name);
      group_text += (group_text.empty() ? "'" : ", '") + name + "'";
    }
    for (const std::string& v : virtual_joints) {
      const auto vj = std::find_if(srdf->virtual_joints.begin(), srdf->virtual_joints.end(),
                                   [&](const SrdfVirtualJoint& x) { return x.name == v; });
      if (vj->type == "fixed") continue;
      if (vj->type == "planar" && !base_joints.empty()) continue;
      r.fail(*group_node, group_path,
             "group " + group_text + " of the SRDF " + spec.srdf.string() + " includes the " +
                 vj->type + " virtual joint '" + v + "'" +
                 (vj->type == "planar" ? ": give robot.base_bounds ({x: [lo, hi], y: [lo, hi], "
                                         "theta: [lo, hi]}) to plan the base"
                                       : ": only planar virtual joints can be planned"));
    }
    group.joints.assign(joints.begin(), joints.end());
    group.links.assign(links.begin(), links.end());
    spec.group = group_names;
  }

  // The end effector: robot.end_effector, else the SRDF end_effector of the group.
  const SrdfEndEffector* srdf_ee = nullptr;
  std::optional<YAML::Node> ee_node = map.find("end_effector");
  if (ee_node) {
    spec.end_effector = requireLink(*ee_node, map.child("end_effector"));
  } else if (group_node) {
    std::vector<const SrdfEndEffector*> candidates;
    for (const SrdfEndEffector& e : srdf->end_effectors) {
      const bool by_group =
          std::find(group_names.begin(), group_names.end(), e.parent_group) != group_names.end();
      const bool by_link =
          e.parent_group.empty() && std::binary_search(group.links.begin(), group.links.end(),
                                                       model.linkIndex(e.parent_link));
      if (by_group || by_link) candidates.push_back(&e);
    }
    if (candidates.size() != 1) {
      std::string listed;
      for (const SrdfEndEffector* e : candidates) listed += (listed.empty() ? "" : ", ") + e->name;
      r.fail(*group_node, group_path,
             "group " + group_text + " of the SRDF " + spec.srdf.string() +
                 (candidates.empty()
                      ? std::string(" has no end_effector (none names it as parent_group "
                                    "or has its parent_link in it)")
                      : " has " + std::to_string(candidates.size()) + " end effectors (" + listed +
                            ")") +
                 ": give robot.end_effector");
    }
    srdf_ee = candidates.front();
    spec.end_effector = srdf_ee->parent_link;
  } else {
    ee_node = map.require("end_effector");
  }
  const YAML::Node ee_error_node = ee_node ? *ee_node : *group_node;
  const std::string ee_error_path = ee_node ? map.child("end_effector") : group_path;
  try {
    model.setEndEffector(spec.end_effector);
  } catch (const InputError& e) {
    r.fail(ee_error_node, ee_error_path, e.what());
  }
  if (auto n = map.find("tool_frame")) {
    spec.tool_frame = parsePose(r, *n, map.child("tool_frame"));
    try {
      model.addFixedFrame(kToolFrameLink, spec.end_effector, *spec.tool_frame);
      model.setEndEffector(kToolFrameLink);
    } catch (const InputError& e) {
      r.fail(*n, map.child("tool_frame"), e.what());
    }
  }
  if (group_node) {
    std::vector<int> planned = group.joints;
    planned.insert(planned.end(), base_joints.begin(), base_joints.end());
    try {
      model.setPlannedJoints(planned);
    } catch (const InputError& e) {
      r.fail(*group_node, group_path,
             "group " + group_text + " of the SRDF " + spec.srdf.string() + ": " + e.reason());
    }
    if (model.dof() == 0) {
      r.fail(*group_node, group_path,
             "group " + group_text + " of the SRDF " + spec.srdf.string() + " plans no joint");
    }
  } else {
    for (int j : base_joints) {
      const auto& pj = model.planningJoints();
      if (std::find(pj.begin(), pj.end(), j) == pj.end()) {
        r.fail(*map.find("base_joint"), map.child("base_joint"),
               "joint '" + model.joint(j).name +
                   "' is not between the root link and the end effector '" + spec.end_effector +
                   "'");
      }
    }
  }

  if (auto n = map.find("base_pose")) spec.X_WB = parsePose(r, *n, map.child("base_pose"));
  model.setBasePose(spec.X_WB);

  const YAML::Node start_node = map.require("start");
  const std::string start_path = map.child("start");
  const std::vector<std::string> joint_names = model.planningJointNames();
  if (!start_node.IsSequence()) {
    r.fail(start_node, start_path,
           "expected a sequence of " + std::to_string(model.dof()) +
               " numbers (one per planning joint), got " + describeKind(start_node));
  }
  if (static_cast<int>(start_node.size()) != model.dof()) {
    r.fail(start_node, start_path,
           "expected " + std::to_string(model.dof()) + " values, one per planning joint (" +
               joinNames(joint_names) + "), got " + std::to_string(start_node.size()));
  }
  spec.start = parseVector(r, start_node, start_path, model.dof(), {kJointValueRange});
  const Eigen::VectorXd lower = model.lowerLimits();
  const Eigen::VectorXd upper = model.upperLimits();
  constexpr double kLimitTolerance = 1e-9;  // same as RobotModel::withinLimits
  for (int i = 0; i < model.dof(); ++i) {
    if (spec.start[i] < lower[i] - kLimitTolerance || spec.start[i] > upper[i] + kLimitTolerance) {
      r.fail(start_node[static_cast<std::size_t>(i)], indexPath(start_path, i),
             "joint '" + joint_names[i] + "' value " + formatNumber(spec.start[i]) +
                 " is outside its limits [" + formatNumber(lower[i]) + ", " +
                 formatNumber(upper[i]) + "]");
    }
  }

  if (auto n = map.find("gripper_links")) {
    const std::string path = map.child("gripper_links");
    if (!n->IsSequence()) {
      r.fail(*n, path, "expected a sequence of link names, got " + describeKind(*n));
    }
    std::size_t i = 0;
    for (const auto& element : *n) {
      spec.gripper_links.push_back(requireLink(element, indexPath(path, i++)));
    }
  } else if (srdf_ee) {
    // The end effector's own link and the links of its SRDF group.
    spec.gripper_links = {spec.end_effector};
    SrdfGroupContents eef;
    try {
      eef = expandSrdfGroup(*srdf, model, srdf_ee->group);
    } catch (const InputError& e) {
      r.fail(*group_node, group_path, "end_effector '" + srdf_ee->name + "': " + e.what());
    }
    for (int l : eef.links) {
      const std::string& name = model.link(l).name;
      if (name != spec.end_effector) spec.gripper_links.push_back(name);
    }
  } else {
    spec.gripper_links = {spec.end_effector};
  }

  if (auto n = map.find("disable_collisions")) {
    const std::string path = map.child("disable_collisions");
    if (!n->IsSequence()) {
      r.fail(*n, path, "expected a sequence of [link, link] pairs, got " + describeKind(*n));
    }
    std::size_t i = 0;
    for (const auto& pair : *n) {
      const std::string pair_path = indexPath(path, i++);
      if (!pair.IsSequence() || pair.size() != 2) {
        r.fail(pair, pair_path, "expected a pair [link, link], got " + describeKind(pair));
      }
      std::string a = requireLink(pair[0], indexPath(pair_path, 0));
      std::string b = requireLink(pair[1], indexPath(pair_path, 1));
      spec.disable_collisions.emplace_back(std::move(a), std::move(b));
    }
  }

  spec.scene_disable_collisions = static_cast<int>(spec.disable_collisions.size());
  if (srdf) mergeSrdfPairs(*srdf, spec);
  parseJointValues(r, map, srdf ? &*srdf : nullptr, scene);

  if (auto n = map.find("approach")) {
    const MapView approach(r, *n, map.child("approach"), {"axis", "length", "width", "height"});
    if (auto axis = approach.find("axis")) {
      const Eigen::Vector3d a = parseVector3(r, *axis, approach.child("axis"), kCoordinateRange);
      if (a.norm() < 1e-12) r.fail(*axis, approach.child("axis"), "approach axis is zero");
      spec.approach_axis = a.normalized();
    }
    if (auto v = approach.find("length")) {
      spec.approach_length = parsePositive(r, *v, approach.child("length"), kLengthRange);
    }
    if (auto v = approach.find("width")) {
      spec.approach_width = parsePositive(r, *v, approach.child("width"), kLengthRange);
    }
    if (auto v = approach.find("height")) {
      spec.approach_height = parsePositive(r, *v, approach.child("height"), kLengthRange);
    }
  }
}

MotionConstraint parseMotion(const Reader& r, const YAML::Node& node, const std::string& path) {
  const MapView map(r, node, path, {"frame", "free", "lower", "upper"});
  MotionConstraint motion;
  if (auto n = map.find("frame")) motion.X_OF = parsePose(r, *n, map.child("frame"));

  const YAML::Node free_node = map.require("free");
  const std::string free_path = map.child("free");
  if (!free_node.IsSequence() || free_node.size() != 6) {
    r.fail(free_node, free_path,
           "expected a sequence of 6 flags (x y z roll pitch yaw), got " +
               (free_node.IsSequence() ? std::to_string(free_node.size()) + " values"
                                       : describeKind(free_node)));
  }
  for (std::size_t i = 0; i < 6; ++i) {
    motion.free[i] = parseFlag(r, free_node[i], indexPath(free_path, i));
  }
  if (std::none_of(motion.free.begin(), motion.free.end(), [](bool b) { return b; })) {
    r.fail(free_node, free_path,
           "no free coordinate; an object that cannot move belongs in 'static'");
  }

  const YAML::Node lower_node = map.require("lower");
  const YAML::Node upper_node = map.require("upper");
  motion.lower = parseVector6(r, lower_node, map.child("lower"));
  motion.upper = parseVector6(r, upper_node, map.child("upper"));
  for (int i = 0; i < 6; ++i) {
    const std::string coord = kCoordinateNames[i];
    const double lo = motion.lower[i], hi = motion.upper[i];
    if (!motion.free[i]) {
      if (lo != 0.0 || hi != 0.0) {
        r.fail(lower_node, path,
               "coordinate '" + coord + "' is not free, so its limits must be 0, got [" +
                   formatNumber(lo) + ", " + formatNumber(hi) + "]");
      }
      continue;
    }
    if (lo > hi) {
      r.fail(
          lower_node, path,
          "coordinate '" + coord + "': lower " + formatNumber(lo) + " > upper " + formatNumber(hi));
    }
    // The initial pose is coordinate 0 of the constraint frame; it must be allowed.
    if (lo > 0.0 || hi < 0.0) {
      r.fail(lower_node, path,
             "coordinate '" + coord + "': limits [" + formatNumber(lo) + ", " + formatNumber(hi) +
                 "] exclude the initial pose (0)");
    }
  }
  return motion;
}

StaticObject parseStatic(const Reader& r, const fs::path& dir, const YAML::Node& node,
                         const std::string& path) {
  const MapView map(r, node, path, {"name", "mesh", "pose", "scale"});
  StaticObject obj;
  obj.name = parseName(r, map.require("name"), map.child("name"));
  const YAML::Node mesh_node = map.require("mesh");
  obj.mesh_path = resolveFile(r, dir, mesh_node, map.child("mesh"), "mesh file");
  obj.X_WO = parsePose(r, map.require("pose"), map.child("pose"));
  if (auto n = map.find("scale")) obj.mesh_scale = parseScale(r, *n, map.child("scale"));
  obj.mesh = loadObjectMesh(r, mesh_node, map.child("mesh"), obj.mesh_path, obj.mesh_scale);
  return obj;
}

MovableObject parseMovable(const Reader& r, const fs::path& dir, const YAML::Node& node,
                           const std::string& path) {
  const MapView map(r, node, path, {"name", "mesh", "pose", "cog", "grasps", "motion", "scale"});
  MovableObject obj;
  obj.name = parseName(r, map.require("name"), map.child("name"));
  const YAML::Node mesh_node = map.require("mesh");
  obj.mesh_path = resolveFile(r, dir, mesh_node, map.child("mesh"), "mesh file");
  obj.X_WO = parsePose(r, map.require("pose"), map.child("pose"));
  if (auto n = map.find("scale")) obj.mesh_scale = parseScale(r, *n, map.child("scale"));

  const YAML::Node grasps = map.require("grasps");
  const std::string grasps_path = map.child("grasps");
  if (!grasps.IsSequence()) {
    r.fail(grasps, grasps_path, "expected a sequence of poses, got " + describeKind(grasps));
  }
  if (grasps.size() == 0) {
    r.fail(grasps, grasps_path, "movable object '" + obj.name + "' has no grasps");
  }
  std::size_t i = 0;
  for (const auto& g : grasps) obj.grasps.push_back(parsePose(r, g, indexPath(grasps_path, i++)));

  if (auto n = map.find("motion")) obj.motion = parseMotion(r, *n, map.child("motion"));

  obj.mesh = loadObjectMesh(r, mesh_node, map.child("mesh"), obj.mesh_path, obj.mesh_scale);
  if (auto n = map.find("cog")) {
    obj.p_OCog = parseVector3(r, *n, map.child("cog"), kCoordinateRange);
    obj.cog_given = true;
  } else {
    obj.p_OCog = obj.mesh.centroid();
  }
  return obj;
}

// Numbers and booleans, nested maps flattened with dots. `ancestors` guards
// against an alias to an enclosing map (`p: &a {q: *a}`), which would recurse forever.
void parseParams(const Reader& r, const YAML::Node& node, const std::string& path,
                 std::map<std::string, double>& params, std::vector<YAML::Node>& ancestors) {
  if (!node.IsMap()) r.fail(node, path, "expected a map, got " + describeKind(node));
  for (const auto& a : ancestors) {
    if (a.is(node)) r.fail(node, path, "a map that contains itself (recursive alias)");
  }
  ancestors.push_back(node);
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) r.fail(key, path, "map keys must be strings");
    if (key.Scalar().rfind("x-", 0) == 0) continue;
    const std::string child = path + "." + key.Scalar();
    const YAML::Node value = it->second;
    if (value.IsMap()) {
      parseParams(r, value, child, params, ancestors);
      continue;
    }
    if (params.count(child)) r.fail(key, child, "duplicate key '" + key.Scalar() + "'");
    double v = 0.0;
    bool b = false;
    if (value.IsScalar() && YAML::convert<double>::decode(value, v) && std::isfinite(v)) {
      params[child] = v;
    } else if (value.IsScalar() && YAML::convert<bool>::decode(value, b)) {
      params[child] = b ? 1.0 : 0.0;
    } else {
      r.fail(value, child, "expected a finite number or a boolean, got " + describeKind(value));
    }
  }
  ancestors.pop_back();
}

Scene parseScene(const Reader& r, const YAML::Node& root, const SceneLoadOptions& options,
                 Scene scene) {
  if (root.IsNull() || !root.IsDefined()) {
    throw InputError(r.file(), "the scene file is empty", -1);
  }
  const MapView top(r, root, "",
                    {"name", "robot", "static", "movable", "goal", "goals", "allowed_contacts",
                     "preprocess", "planner"});

  if (auto n = top.find("name")) scene.name = parseName(r, *n, "name");

  parseRobot(r, scene.dir, top.require("robot"), options, scene);

  // Where each name was declared, for the duplicate message.
  std::map<std::string, std::pair<std::string, int>> declared;
  const auto declare = [&](const std::string& name, const YAML::Node& node,
                           const std::string& path) {
    auto [it, inserted] = declared.emplace(name, std::make_pair(path, lineOf(node)));
    if (!inserted) {
      r.fail(node, path + ".name",
             "duplicate object name '" + name + "' (first used by " + it->second.first + ", line " +
                 std::to_string(it->second.second) + ")");
    }
  };

  if (auto n = top.find("static")) {
    if (!n->IsSequence()) {
      r.fail(*n, "static", "expected a sequence of objects, got " + describeKind(*n));
    }
    std::size_t i = 0;
    for (const auto& element : *n) {
      const std::string path = indexPath("static", i++);
      scene.statics.push_back(parseStatic(r, scene.dir, element, path));
      declare(scene.statics.back().name, element, path);
    }
  }

  const YAML::Node movable = top.require("movable");
  if (!movable.IsSequence()) {
    r.fail(movable, "movable", "expected a sequence of objects, got " + describeKind(movable));
  }
  std::size_t i = 0;
  for (const auto& element : movable) {
    const std::string path = indexPath("movable", i++);
    scene.movables.push_back(parseMovable(r, scene.dir, element, path));
    declare(scene.movables.back().name, element, path);
  }

  // `goal: {object, pose}` (one) or `goals: [{object, pose}, ...]` (several).
  const auto parseGoal = [&](const YAML::Node& node, const std::string& path) {
    const MapView goal(r, node, path, {"object", "pose"});
    const YAML::Node object_node = goal.require("object");
    GoalSpec g;
    g.object = parseName(r, object_node, goal.child("object"));
    g.object_index = scene.movableIndex(g.object);
    if (g.object_index < 0) {
      if (scene.staticIndex(g.object) >= 0) {
        r.fail(object_node, goal.child("object"),
               "'" + g.object + "' is a static obstacle; a goal must be a movable object");
      }
      std::vector<std::string> names;
      for (const auto& m : scene.movables) names.push_back(m.name);
      r.fail(object_node, goal.child("object"),
             "unknown object '" + g.object + "' (movable objects: " + joinNames(names) + ")");
    }
    for (const GoalSpec& other : scene.goals)
      if (other.object_index == g.object_index)
        r.fail(object_node, goal.child("object"),
               "'" + g.object + "' has two goals (an object ends at one pose)");
    g.X_WO = parsePose(r, goal.require("pose"), goal.child("pose"));
    scene.goals.push_back(std::move(g));
  };
  const auto one = top.find("goal");
  const auto several = top.find("goals");
  if (one && several) {
    r.fail(*several, "goals", "give either 'goal' (one) or 'goals' (a list), not both");
  } else if (one) {
    parseGoal(*one, "goal");
  } else if (several) {
    if (!several->IsSequence() || several->size() == 0)
      r.fail(*several, "goals",
             "expected a non-empty sequence of {object, pose}, got " +
                 (several->IsSequence() ? std::string("an empty one") : describeKind(*several)));
    std::size_t k = 0;
    for (const auto& element : *several) {
      parseGoal(element, indexPath("goals", k));
      ++k;
    }
  } else {
    r.fail(root, "goal", "required key 'goal' (or 'goals', a list) is missing");
  }

  if (auto n = top.find("allowed_contacts")) parseAllowedContacts(r, *n, scene);

  for (const char* section : {"preprocess", "planner"}) {
    std::vector<YAML::Node> ancestors;
    if (auto n = top.find(section)) parseParams(r, *n, section, scene.params, ancestors);
  }
  return scene;
}

}  // namespace

int Scene::goalOf(int object) const {
  for (std::size_t k = 0; k < goals.size(); ++k)
    if (goals[k].object_index == object) return static_cast<int>(k);
  return -1;
}

double Scene::param(const std::string& key, double fallback) const {
  const auto it = params.find(key);
  return it == params.end() ? fallback : it->second;
}

int Scene::movableIndex(const std::string& object_name) const {
  for (std::size_t i = 0; i < movables.size(); ++i) {
    if (movables[i].name == object_name) return static_cast<int>(i);
  }
  return -1;
}

int Scene::staticIndex(const std::string& object_name) const {
  for (std::size_t i = 0; i < statics.size(); ++i) {
    if (statics[i].name == object_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<fs::path> Scene::inputFiles() const {
  std::vector<fs::path> files;
  const auto add = [&](const fs::path& p) {
    if (p.empty()) return;
    // Canonical so that two spellings of one file (../x, symlinks) count once.
    std::error_code ec;
    fs::path c = fs::weakly_canonical(p, ec);
    files.push_back(ec ? absoluteNormal(p) : c);
  };
  add(file);
  add(robot.urdf);
  add(robot.srdf);
  for (const auto& s : statics) add(s.mesh_path);
  for (const auto& m : movables) add(m.mesh_path);
  for (int i = 0; i < robot_model.numLinks(); ++i) {
    for (const auto& shape : robot_model.link(i).collision) {
      if (shape.kind == Shape::Kind::Mesh) add(shape.mesh_file);
    }
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  return files;
}

Scene loadScene(const fs::path& path, const SceneLoadOptions& options) {
  Scene scene;
  std::error_code ec;
  fs::path file = absoluteNormal(path);
  if (fs::is_directory(file, ec)) file = (file / "scene.yaml").lexically_normal();
  scene.file = file;
  scene.dir = file.parent_path();
  // A directory's scene.yaml is named after the directory; any other YAML file after itself.
  scene.name =
      file.filename() == "scene.yaml" ? scene.dir.filename().string() : file.stem().string();

  const Reader reader(file.string(), options.urdf.mesh_source);
  const std::string text = readInputFile(file, "scene file");

  try {
    const YAML::Node root = YAML::Load(text);
    return parseScene(reader, root, options, std::move(scene));
  } catch (const YAML::Exception& e) {
    // Malformed YAML (ParserException) or anything else yaml-cpp rejects.
    throw InputError(file.string(), "malformed YAML: " + e.msg,
                     e.mark.is_null() ? -1 : e.mark.line + 1);
  }
}

std::string sceneTextWithout(const fs::path& file, const std::vector<std::string>& drop) {
  const std::string text = readInputFile(file, "scene file");
  try {
    YAML::Node root = YAML::Load(text);
    if (root.IsMap())
      for (const std::string& key : drop) root.remove(key);
    YAML::Emitter out;
    out << root;
    // The emitter refuses what it cannot write back (it sets an error rather
    // than throwing); hashing the whole file then is the safe side: an edit of
    // a dropped key rebuilds the cache, nothing else is missed.
    if (!out.good()) return text;
    return std::string(out.c_str(), out.size());
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), "malformed YAML: " + e.msg,
                     e.mark.is_null() ? -1 : e.mark.line + 1);
  }
}

std::string sceneTextWithHeights(const fs::path& file,
                                 const std::vector<std::pair<int, double>>& heights) {
  std::string text = readInputFile(file, "scene file");
  const Reader r(file.string());
  struct Edit {
    std::size_t pos, size;
    std::string value;
  };
  std::vector<Edit> edits;
  try {
    const YAML::Node root = YAML::Load(text);
    const YAML::Node movable = root.IsMap() ? root["movable"] : YAML::Node();
    for (const auto& [index, z] : heights) {
      const std::string path =
          indexPath("movable", static_cast<std::size_t>(index)) + ".pose.xyz[2]";
      if (!movable.IsSequence() || index < 0 || static_cast<std::size_t>(index) >= movable.size())
        r.fail(movable, path, "no such movable object");
      const YAML::Node obj = movable[static_cast<std::size_t>(index)];
      const YAML::Node xyz = obj.IsMap() && obj["pose"].IsMap() ? obj["pose"]["xyz"] : YAML::Node();
      if (!xyz.IsSequence() || xyz.size() != 3 || !xyz[2].IsScalar())
        r.fail(obj, path, "expected a pose with xyz: [x, y, z]");
      const YAML::Node node = xyz[2];
      const YAML::Mark mark = node.Mark();
      const std::string& scalar = node.Scalar();
      if (mark.is_null() || mark.pos < 0 ||
          text.compare(static_cast<std::size_t>(mark.pos), scalar.size(), scalar) != 0)
        r.fail(node, path, "the height is not written as a plain number here; edit it by hand");
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6f", z);
      std::string value = buf;
      while (value.size() > 1 && value.back() == '0' && value[value.size() - 2] != '.')
        value.pop_back();
      edits.push_back({static_cast<std::size_t>(mark.pos), scalar.size(), value});
    }
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), "malformed YAML: " + e.msg,
                     e.mark.is_null() ? -1 : e.mark.line + 1);
  }
  // From the end, so that earlier offsets stay valid.
  std::sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.pos > b.pos; });
  for (const Edit& e : edits) text.replace(e.pos, e.size, e.value);
  return text;
}

Eigen::Matrix<double, 6, 1> constraintCoordinates(const MovableObject& obj, const Pose& X_WO) {
  const Pose X_OF = obj.motion ? obj.motion->X_OF : Pose::Identity();
  const Pose delta = X_OF.inverse() * obj.X_WO.inverse() * X_WO * X_OF;
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = delta.translation();
  v.tail<3>() = rpyFromRotation(delta.linear());
  return v;
}

Pose constrainedPose(const MovableObject& obj, const Eigen::Matrix<double, 6, 1>& v) {
  const Pose X_OF = obj.motion ? obj.motion->X_OF : Pose::Identity();
  return obj.X_WO * X_OF * poseFromXyzRpy(v.head<3>(), v.tail<3>()) * X_OF.inverse();
}

Eigen::Matrix<double, 6, 1> clampToConstraint(const MotionConstraint& c,
                                              Eigen::Matrix<double, 6, 1> v) {
  for (int i = 0; i < 6; ++i) v[i] = c.free[i] ? std::clamp(v[i], c.lower[i], c.upper[i]) : 0.0;
  return v;
}

}  // namespace rsc
