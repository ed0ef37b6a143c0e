#include "rsc/model/moveit_scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/mesh/mesh.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

int lineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return -1;
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? -1 : mark.line + 1;
}

// Reads one file's nodes; every failure names the file, the line and the key path.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& why) const {
    throw InputError(file_, why, lineOf(node), path);
  }

  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& path) const {
    if (!map.IsMap()) fail(map, path, "expected a map");
    const YAML::Node n = map[key];
    if (!n.IsDefined()) fail(map, path, "missing key '" + key + "'");
    return n;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, path, "expected a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(n, path, "expected a number, got '" + n.Scalar() + "'");
    }
  }

  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a string");
    return n.Scalar();
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) fail(n, path, "expected a sequence of numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n.size(); ++i)
      out.push_back(number(n[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& path,
                              std::size_t count) const {
    std::vector<double> v = numbers(n, path);
    if (v.size() != count)
      fail(n, path,
           "expected " + std::to_string(count) + " numbers, got " + std::to_string(v.size()));
    return v;
  }

  std::vector<std::string> texts(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) fail(n, path, "expected a sequence of names");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.size(); ++i)
      out.push_back(text(n[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }

  // geometry_msgs/Pose: position [x y z], orientation [x y z w] (normalised).
  Pose pose(const YAML::Node& n, const std::string& path) const {
    const std::vector<double> p = numbers(require(n, "position", path), path + ".position", 3);
    const YAML::Node qn = require(n, "orientation", path);
    const std::vector<double> q = numbers(qn, path + ".orientation", 4);
    Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    if (!(quat.norm() > 1e-9)) fail(qn, path + ".orientation", "quaternion of zero length");
    quat.normalize();
    return poseFromXyzQuat(Eigen::Vector3d(p[0], p[1], p[2]), quat);
  }

  // A joint_state: names and positions of equal count.
  std::map<std::string, double> jointState(const YAML::Node& n, const std::string& path) const {
    const YAML::Node names_node = require(n, "name", path);
    const std::vector<std::string> names = texts(names_node, path + ".name");
    const YAML::Node pos_node = require(n, "position", path);
    const std::vector<double> pos = numbers(pos_node, path + ".position");
    if (pos.size() != names.size())
      fail(
          pos_node, path + ".position",
          std::to_string(pos.size()) + " positions for " + std::to_string(names.size()) + " names");
    std::map<std::string, double> out;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (!out.emplace(names[i], pos[i]).second)
        fail(names_node, path + ".name", "joint '" + names[i] + "' twice");
    return out;
  }

 private:
  std::string file_;
};

YAML::Node loadYaml(const fs::path& file, const std::string& what) {
  const std::string text = readInputFile(file, what);
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), "malformed YAML: " + e.msg,
                     e.mark.is_null() ? -1 : e.mark.line + 1);
  }
}

WorldPrimitive readPrimitive(const Reader& r, const YAML::Node& n, const std::string& path) {
  WorldPrimitive p;
  const YAML::Node type_node = r.require(n, "type", path);
  const std::string type = r.text(type_node, path + ".type");
  const YAML::Node dims_node = r.require(n, "dimensions", path);
  const std::string dpath = path + ".dimensions";
  std::vector<double> d;
  if (type == "box") {
    p.kind = WorldPrimitive::Kind::Box;
    d = r.numbers(dims_node, dpath, 3);
    p.box_size = Eigen::Vector3d(d[0], d[1], d[2]);
  } else if (type == "cylinder") {
    p.kind = WorldPrimitive::Kind::Cylinder;
    d = r.numbers(dims_node, dpath, 2);
    p.length = d[0];
    p.radius = d[1];
  } else if (type == "sphere") {
    p.kind = WorldPrimitive::Kind::Sphere;
    d = r.numbers(dims_node, dpath, 1);
    p.radius = d[0];
  } else {
    r.fail(type_node, path + ".type",
           "unsupported primitive type '" + type + "' (box, cylinder, sphere)");
  }
  for (double v : d)
    if (!(v > 0.0)) r.fail(dims_node, dpath, "dimensions must be positive");
  return p;
}

}  // namespace

PlanningSceneFile readPlanningScene(const fs::path& file) {
  PlanningSceneFile out;
  out.file = file;
  const Reader r(file.string());
  try {
    const YAML::Node root = loadYaml(file, "planning scene");
    if (!root.IsMap()) r.fail(root, "", "expected a MoveIt PlanningScene (a map)");
    const YAML::Node world = r.require(root, "world", "");
    const YAML::Node objects = world["collision_objects"];
    if (objects.IsDefined() && !objects.IsNull()) {
      if (!objects.IsSequence()) r.fail(objects, "world.collision_objects", "expected a sequence");
      for (std::size_t i = 0; i < objects.size(); ++i) {
        const YAML::Node obj = objects[i];
        const std::string path = "world.collision_objects[" + std::to_string(i) + "]";
        const std::string id = r.text(r.require(obj, "id", path), path + ".id");
        for (const char* unsupported : {"meshes", "planes"}) {
          const YAML::Node u = obj[unsupported];
          if (u.IsDefined() && u.IsSequence() && u.size() > 0)
            r.fail(u, path + "." + unsupported,
                   std::string("object '") + id + "': " + unsupported +
                       " are not supported (primitives only)");
        }
        // The object's own pose, when given, carries its primitives' poses.
        Pose X_WO = Pose::Identity();
        if (obj["pose"].IsDefined()) X_WO = r.pose(obj["pose"], path + ".pose");
        const YAML::Node prims = obj["primitives"];
        const YAML::Node poses = obj["primitive_poses"];
        const std::size_t n = prims.IsDefined() && prims.IsSequence() ? prims.size() : 0;
        if (prims.IsDefined() && !prims.IsSequence())
          r.fail(prims, path + ".primitives", "expected a sequence");
        if (n > 0 && (!poses.IsDefined() || !poses.IsSequence() || poses.size() != n))
          r.fail(obj, path + ".primitive_poses",
                 "expected one pose per primitive (" + std::to_string(n) + ")");
        for (std::size_t k = 0; k < n; ++k) {
          const std::string kp = "[" + std::to_string(k) + "]";
          WorldPrimitive p = readPrimitive(r, prims[k], path + ".primitives" + kp);
          p.name = n > 1 ? id + "#" + std::to_string(k + 1) : id;
          p.X_WP = X_WO * r.pose(poses[k], path + ".primitive_poses" + kp);
          out.primitives.push_back(std::move(p));
        }
      }
    }
    const YAML::Node acm = root["allowed_collision_matrix"];
    if (acm.IsDefined() && !acm.IsNull()) {
      const std::vector<std::string> names =
          r.texts(r.require(acm, "entry_names", "allowed_collision_matrix"),
                  "allowed_collision_matrix.entry_names");
      std::set<std::string> seen;
      for (const auto& nm : names)
        if (!seen.insert(nm).second)
          r.fail(acm, "allowed_collision_matrix.entry_names", "'" + nm + "' twice");
      const YAML::Node values = r.require(acm, "entry_values", "allowed_collision_matrix");
      if (!values.IsSequence() || values.size() != names.size())
        r.fail(values, "allowed_collision_matrix.entry_values",
               "expected " + std::to_string(names.size()) + " rows (one per entry name)");
      for (std::size_t a = 0; a < names.size(); ++a) {
        const YAML::Node row = values[a];
        const std::string rp = "allowed_collision_matrix.entry_values[" + std::to_string(a) + "]";
        if (!row.IsSequence() || row.size() != names.size())
          r.fail(row, rp, "expected a row of " + std::to_string(names.size()) + " booleans");
        for (std::size_t b = 0; b < names.size(); ++b) {
          bool v = false;
          try {
            v = row[b].as<bool>();
          } catch (const YAML::Exception&) {
            r.fail(row[b], rp + "[" + std::to_string(b) + "]", "expected true or false");
          }
          if (v && a < b) out.allowed_pairs.emplace_back(names[a], names[b]);
        }
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), e.msg, e.mark.is_null() ? -1 : e.mark.line + 1);
  }
  return out;
}

MotionPlanRequestFile readMotionPlanRequest(const fs::path& file) {
  MotionPlanRequestFile out;
  out.file = file;
  const Reader r(file.string());
  try {
    const YAML::Node root = loadYaml(file, "motion plan request");
    if (!root.IsMap()) r.fail(root, "", "expected a MoveIt MotionPlanRequest (a map)");
    if (root["group_name"].IsDefined()) out.group = r.text(root["group_name"], "group_name");
    const YAML::Node start = r.require(root, "start_state", "");
    out.start =
        r.jointState(r.require(start, "joint_state", "start_state"), "start_state.joint_state");
    const YAML::Node goals = r.require(root, "goal_constraints", "");
    if (!goals.IsSequence() || goals.size() != 1)
      r.fail(goals, "goal_constraints", "expected exactly one goal constraint");
    const YAML::Node joints = goals[0]["joint_constraints"];
    if (!joints.IsDefined() || !joints.IsSequence() || joints.size() == 0)
      r.fail(goals[0], "goal_constraints[0].joint_constraints",
             "expected a joint goal (joint_constraints)");
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const std::string path = "goal_constraints[0].joint_constraints[" + std::to_string(i) + "]";
      const std::string name =
          r.text(r.require(joints[i], "joint_name", path), path + ".joint_name");
      const double v = r.number(r.require(joints[i], "position", path), path + ".position");
      if (!out.goal.emplace(name, v).second) r.fail(joints[i], path, "joint '" + name + "' twice");
    }
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(), e.msg, e.mark.is_null() ? -1 : e.mark.line + 1);
  }
  return out;
}

namespace {

// A closed mesh containing the primitive (primitive frame).
TriangleMesh primitiveMesh(const WorldPrimitive& p) {
  switch (p.kind) {
    case WorldPrimitive::Kind::Box:
      return makeBox(p.box_size);
    case WorldPrimitive::Kind::Cylinder:
      // The n-gon circumscribed about the circle: its apothem is the radius.
      return makeCylinder(p.radius / std::cos(M_PI / kCylinderSegments), p.length,
                          kCylinderSegments);
    case WorldPrimitive::Kind::Sphere:
      break;
  }
  // A geodesic polyhedron whose every face plane is at least `radius` out.
  TriangleMesh m = makeSphere(1.0, 2);
  double inradius = 1.0;
  for (int f = 0; f < static_cast<int>(m.triangles.size()); ++f)
    inradius = std::min(inradius, std::abs(m.faceNormal(f).dot(m.vertices[m.triangles[f][0]])));
  for (auto& v : m.vertices) v *= p.radius / inradius;
  return m;
}

}  // namespace

MotionProblem makeMotionProblem(const PlanningSceneFile& ps, const MotionPlanRequestFile& req,
                                const RobotModel& robot, const fs::path& robot_urdf,
                                const std::string& name) {
  MotionProblem out;
  out.name = name;
  out.primitives = ps.primitives;
  Scene& s = out.scene;
  s.name = name.empty() ? ps.file.stem().string() : name;
  s.file = ps.file;
  s.dir = ps.file.parent_path();
  s.robot_model = robot;
  s.robot_model.setBasePose(Pose::Identity());
  s.robot.urdf = robot_urdf;
  s.robot.end_effector = robot.link(robot.endEffector()).name;
  for (const auto& [a, b] : ps.allowed_pairs)
    if (robot.linkIndex(a) >= 0 && robot.linkIndex(b) >= 0)
      s.robot.disable_collisions.emplace_back(a, b);
  for (const WorldPrimitive& p : ps.primitives) {
    StaticObject st;
    st.name = p.name;
    st.X_WO = p.X_WP;
    st.mesh = primitiveMesh(p);
    s.statics.push_back(std::move(st));
  }

  const std::string file = req.file.string();
  // Joints off the chain (the fingers): the request's start values, clamped.
  const std::vector<int>& chain = robot.planningJoints();
  for (int j = 0; j < robot.numJoints(); ++j) {
    const Joint& joint = robot.joint(j);
    if (joint.type == JointType::Fixed || joint.mimic_joint >= 0) continue;
    if (std::find(chain.begin(), chain.end(), j) != chain.end()) continue;
    const auto it = req.start.find(joint.name);
    if (it == req.start.end()) continue;
    const double v = it->second;
    if (!std::isfinite(v))
      throw InputError(file, "joint '" + joint.name + "': not a finite value", -1, "start_state");
    if (v < joint.lower || v > joint.upper) {
      // The problem's own hand state (MotionBenchMaker opens the Panda's
      // fingers to 0.065, the URDF says 0.04): the joint's range widened.
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "joint '%s' at %g, the request's start state, beyond its URDF limits [%g, %g] "
                    "(limits widened)",
                    joint.name.c_str(), v, joint.lower, joint.upper);
      out.notes.emplace_back(buf);
      s.robot_model.setJointLimits(j, std::min(v, joint.lower), std::max(v, joint.upper));
    }
    s.robot_model.setJointValue(j, v);
    s.robot.joint_values[joint.name] = v;
  }

  const int n = robot.dof();
  out.start.resize(n);
  out.goal.resize(n);
  for (int i = 0; i < n; ++i) {
    const Joint& joint = robot.joint(chain[i]);
    const auto st = req.start.find(joint.name);
    if (st == req.start.end())
      throw InputError(file, "no start value for planning joint '" + joint.name + "'", -1,
                       "start_state");
    const auto gl = req.goal.find(joint.name);
    if (gl == req.goal.end())
      throw InputError(file, "no goal value for planning joint '" + joint.name + "'", -1,
                       "goal_constraints");
    out.start[i] = st->second;
    out.goal[i] = gl->second;
  }
  if (!robot.withinLimits(out.start, 1e-9))
    throw InputError(file, "the start state lies outside the joint limits", -1, "start_state");
  if (!robot.withinLimits(out.goal, 1e-9))
    throw InputError(file, "the goal lies outside the joint limits", -1, "goal_constraints");
  s.robot.start = out.start;
  return out;
}

}  // namespace rsc
