#include "rsc/view/view.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/model/scene.h"
#include "rsc/plan/plan.h"
#include "rsc/proximity/collision.h"
#include "rsc/render/render.h"
#include "rsc/surfaces/hull.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string base64(const void* data, std::size_t n) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < n) {
    const unsigned v = (p[i] << 16) | (i + 1 < n ? p[i + 1] << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

template <typename T>
std::string base64(const std::vector<T>& v) {
  return base64(v.data(), v.size() * sizeof(T));
}

Json poseJson(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return Json::array({p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()});
}

// FNV-1a over the mesh's bytes: the key that de-duplicates identical meshes
// (six boxes from one file are embedded once).
std::uint64_t meshHash(const TriangleMesh& m) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* d, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(d);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(m.vertices.data(), m.vertices.size() * sizeof(Eigen::Vector3d));
  mix(m.triangles.data(), m.triangles.size() * sizeof(std::array<int, 3>));
  return h;
}

bool sameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::equal(a.vertices.begin(), a.vertices.end(), b.vertices.begin()) &&
         std::equal(a.triangles.begin(), a.triangles.end(), b.triangles.begin());
}

// Meshes embedded once each: positions quantised to uint16 over the mesh's
// bounding box (1/65535 of its size: 15 um on a metre), indices as uint16 when
// they fit.
class MeshTable {
 public:
  int add(const TriangleMesh& m) {
    const std::uint64_t h = meshHash(m);
    auto range = index_.equal_range(h);
    for (auto it = range.first; it != range.second; ++it) {
      if (sameMesh(*meshes_[it->second], m)) return it->second;
    }
    const int id = static_cast<int>(meshes_.size());
    meshes_.push_back(&m);
    index_.emplace(h, id);
    return id;
  }
  int size() const { return static_cast<int>(meshes_.size()); }

  Json toJson() const {
    Json out = Json::array();
    for (const TriangleMesh* m : meshes_) {
      const Eigen::AlignedBox3d b = m->bounds();
      const Eigen::Vector3d lo = b.min(), span = b.max() - b.min();
      std::vector<std::uint16_t> q;
      q.reserve(m->vertices.size() * 3);
      for (const auto& v : m->vertices) {
        for (int k = 0; k < 3; ++k) {
          const double t = span[k] > 0 ? (v[k] - lo[k]) / span[k] : 0.0;
          q.push_back(static_cast<std::uint16_t>(std::lround(std::clamp(t, 0.0, 1.0) * 65535.0)));
        }
      }
      Json j;
      j["min"] = {lo.x(), lo.y(), lo.z()};
      j["max"] = {b.max().x(), b.max().y(), b.max().z()};
      j["q"] = base64(q);
      const bool wide = m->vertices.size() > 65535;
      j["i32"] = wide;
      if (wide) {
        std::vector<std::uint32_t> idx;
        for (const auto& t : m->triangles)
          for (int v : t) idx.push_back(static_cast<std::uint32_t>(v));
        j["i"] = base64(idx);
      } else {
        std::vector<std::uint16_t> idx;
        for (const auto& t : m->triangles)
          for (int v : t) idx.push_back(static_cast<std::uint16_t>(v));
        j["i"] = base64(idx);
      }
      out.push_back(std::move(j));
    }
    return out;
  }

 private:
  std::vector<const TriangleMesh*> meshes_;
  std::multimap<std::uint64_t, int> index_;
};

std::string hullPointsBase64(const TriangleMesh& mesh) {
  const TriangleMesh hull = convexHull(mesh);
  std::vector<float> f;
  for (const auto& v : hull.vertices)
    for (int k = 0; k < 3; ++k) f.push_back(static_cast<float>(v[k]));
  return base64(f);
}

// Empty when `p` is not a readable regular file (never blocks on a FIFO).
std::string readText(const fs::path& p) {
  try {
    return readInputFile(p, "viewer script");
  } catch (const InputError&) {
    return {};
  }
}

// Text inside <script> must not close the element early: "</script" (any
// case) becomes "<\/script", which means the same in JSON strings and in
// JavaScript strings, templates and regular expressions.
std::string escapeForScript(const std::string& s) {
  static const std::string kTag = "script";
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    out += s[i];
    if (s[i] != '<' || i + 1 + kTag.size() >= s.size() || s[i + 1] != '/') continue;
    bool tag = true;
    for (std::size_t k = 0; k < kTag.size() && tag; ++k) {
      tag = std::tolower(static_cast<unsigned char>(s[i + 2 + k])) == kTag[k];
    }
    if (tag) out += '\\';
  }
  return out;
}

std::string htmlEscape(const std::string& s) { return markupEscape(s); }

std::vector<int> trackedLinks(const RobotModel& robot, const std::vector<TriangleMesh>& meshes) {
  std::vector<int> out;
  for (int l = 0; l < robot.numLinks(); ++l) {
    if (!meshes[l].empty() || l == robot.endEffector()) out.push_back(l);
  }
  return out;
}

const char* kPageHead = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="rsc-view">
)HTML";

const char* kPageStyle = R"HTML(<style>
html, body { margin: 0; height: 100%; font: 14px/1.35 system-ui, sans-serif; color: #1d2330; background: #eef0f4; }
body { display: flex; flex-direction: column; }
header { display: flex; flex-wrap: wrap; gap: 10px; align-items: center; padding: 6px 10px; background: #fff; border-bottom: 1px solid #d5d9e0; }
header h1 { font-size: 15px; margin: 0 8px 0 0; }
#time { flex: 1 1 260px; }
#clock { font-variant-numeric: tabular-nums; min-width: 9em; }
main { flex: 1; display: flex; min-height: 0; }
#view { flex: 1; position: relative; min-width: 0; }
#view canvas { display: block; }
#step-label { position: absolute; left: 10px; top: 8px; padding: 4px 8px; background: rgba(255,255,255,.85); border-radius: 4px; font-weight: 600; pointer-events: none; }
aside { width: 290px; overflow: auto; background: #fff; border-left: 1px solid #d5d9e0; }
aside h2 { font-size: 13px; margin: 8px 10px 4px; color: #56677d; }
ol { margin: 0; padding: 0 6px 8px 30px; }
li { padding: 2px 4px; cursor: pointer; border-radius: 3px; }
li.current { background: #dce8f7; font-weight: 600; }
.swatch { display: inline-block; width: 10px; height: 10px; margin-right: 6px; border: 1px solid #0003; vertical-align: -1px; }
#legend div { padding: 1px 10px; }
#rsc-errors { display: none; margin: 0; padding: 6px 10px; background: #fde2e2; color: #8a1010; white-space: pre-wrap; }
</style>
)HTML";

// Installed before anything else runs: collects errors into the DOM
// (data-rsc-errors on <html>, and a visible box) so that a headless test
// and a person both see them.
const char* kErrorHook = R"JS(
(function () {
  var root = document.documentElement, errors = [];
  root.setAttribute('data-rsc-errors', '0');
  function report(msg) {
    errors.push(String(msg));
    root.setAttribute('data-rsc-errors', String(errors.length));
    var box = document.getElementById('rsc-errors');
    if (box) { box.textContent = errors.join('\n'); box.style.display = 'block'; }
  }
  window.rscReportError = report;
  window.addEventListener('error', function (e) {
    report('error: ' + (e.message || e) + (e.filename ? ' (' + e.filename + ':' + e.lineno + ')' : ''));
  });
  window.addEventListener('unhandledrejection', function (e) {
    report('unhandled rejection: ' + ((e.reason && e.reason.stack) || e.reason));
  });
  var consoleError = console.error;
  console.error = function () {
    report('console.error: ' + Array.prototype.join.call(arguments, ' '));
    return consoleError.apply(console, arguments);
  };
})();
)JS";

// Edges between faces that meet at an angle (and boundary edges): the outline
// of a body without its triangulation's diagonals.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> featureEdges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, std::vector<int>> faces_of_edge;
  for (std::size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
    }
  }
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  for (const auto& [edge, faces] : faces_of_edge) {
    bool sharp = faces.size() != 2;
    if (!sharp)
      sharp = m.faceNormal(faces[0]).dot(m.faceNormal(faces[1])) < std::cos(20 * M_PI / 180);
    if (sharp) out.emplace_back(m.vertices[edge.first], m.vertices[edge.second]);
  }
  return out;
}

}  // namespace

fs::path defaultViewerScript() {
  if (const char* env = std::getenv("RSC_VIEWER_JS")) {
    if (*env) return fs::path(env);
  }
#ifdef RSC_VIEWER_JS_DEFAULT
  return fs::path(RSC_VIEWER_JS_DEFAULT);
#else
  return fs::path("rsc-viewer.js");
#endif
}

void checkPlanFitsScene(const Scene& scene, const Plan& plan, const std::string& plan_file) {
  const RobotModel& robot = scene.robot_model;
  const std::vector<std::string> names = robot.planningJointNames();
  if (!plan.joints.empty() && plan.joints != names) {
    std::string want;
    for (const auto& n : names) want += (want.empty() ? "" : ", ") + n;
    throw InputError(plan_file,
                     "joint names do not match the robot's planning joints (" + want + ")", -1,
                     "joints");
  }
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const PlanStep& s = plan.steps[k];
    const std::string el = "steps[" + std::to_string(k) + "]";
    if (s.path.empty()) throw InputError(plan_file, "empty path", -1, el + ".path");
    for (std::size_t w = 0; w < s.path.size(); ++w) {
      if (s.path[w].size() != robot.dof()) {
        throw InputError(plan_file,
                         "waypoint has " + std::to_string(s.path[w].size()) +
                             " values, the robot has " + std::to_string(robot.dof()) +
                             " planning joints",
                         -1, el + ".path[" + std::to_string(w) + "]");
      }
      if (!s.path[w].allFinite()) {
        throw InputError(plan_file, "non-finite joint value", -1,
                         el + ".path[" + std::to_string(w) + "]");
      }
    }
    if (s.op == PlanStep::Op::Manipulate) {
      const int m = scene.movableIndex(s.object);
      if (m < 0)
        throw InputError(plan_file, "unknown object '" + s.object + "'", -1, el + ".object");
      if (s.grasp < 0 || s.grasp >= static_cast<int>(scene.movables[m].grasps.size())) {
        throw InputError(plan_file,
                         "grasp " + std::to_string(s.grasp) + " out of range (object '" + s.object +
                             "' has " + std::to_string(scene.movables[m].grasps.size()) + ")",
                         -1, el + ".grasp");
      }
      if (!s.final_pose.matrix().allFinite()) {
        throw InputError(plan_file, "non-finite final_pose", -1, el + ".final_pose");
      }
    }
  }
}

PlanState planStateAt(const Scene& scene, const Plan& plan, int step, bool at_end) {
  PlanState st;
  for (const auto& m : scene.movables) st.X_WO.push_back(m.X_WO);
  if (plan.steps.empty()) {
    st.q = scene.robot.start;
    return st;
  }
  step = std::clamp(step, 0, static_cast<int>(plan.steps.size()) - 1);
  const int done = at_end ? step + 1 : step;
  for (int k = 0; k < done; ++k) {
    const PlanStep& s = plan.steps[k];
    if (s.op == PlanStep::Op::Manipulate) {
      const int m = scene.movableIndex(s.object);
      if (m >= 0) st.X_WO[m] = s.final_pose;
    }
  }
  const PlanStep& s = plan.steps[step];
  st.q = at_end ? s.path.back() : s.path.front();
  return st;
}

std::string stepLabel(const Scene& scene, const Plan& plan, int step) {
  const PlanStep& s = plan.steps.at(step);
  char buf[256];
  if (s.op == PlanStep::Op::Manipulate) {
    const Eigen::Vector3d p = s.final_pose.translation();
    std::snprintf(buf, sizeof buf, "manipulate %s (grasp %d) to (%.2f, %.2f)", s.object.c_str(),
                  s.grasp, p.x(), p.y());
    return buf;
  }
  // A Navigate step leads to the next Manipulate step's object, if any.
  if (step + 1 < static_cast<int>(plan.steps.size()) &&
      plan.steps[step + 1].op == PlanStep::Op::Manipulate) {
    return "navigate to " + plan.steps[step + 1].object;
  }
  return "navigate";
}

std::string replayHtml(const Scene& scene, const Plan& plan, const std::string& plan_file,
                       const ReplayOptions& opt, ReplayStats* stats) {
  if (!(opt.linear_speed > 0) || !(opt.angular_speed > 0)) {
    throw std::invalid_argument("replayHtml: speeds must be > 0");
  }
  checkPlanFitsScene(scene, plan, plan_file);
  fs::path script_path = opt.viewer_script;
  std::string script;
  if (!script_path.empty()) {
    script = readText(script_path);
    if (script.empty()) throw InputError(script_path.string(), "cannot read the viewer script");
  } else {
    script_path = defaultViewerScript();
    script = readText(script_path);
    if (script.empty()) {
      throw std::runtime_error(
          "viewer script " + script_path.string() +
          " is missing: run tools/scripts/install-deps.sh (installs three.js) and "
          "rebuild, or set RSC_VIEWER_JS");
    }
  }

  const RobotModel& robot = scene.robot_model;
  const ScenePalette pal = scenePalette(scene);
  const std::vector<TriangleMesh> link_meshes = robotLinkMeshes(robot);
  // Links whose motion sets the pace: those with geometry, and the end
  // effector (the held object follows it).
  const std::vector<int> tracked = trackedLinks(robot, link_meshes);
  MeshTable meshes;
  Json data;
  data["format"] = "rsc-replay";
  data["version"] = 1;
  data["scene"] = scene.name;
  data["status"] = plan.status;
  int bodies = 0;

  Json statics = Json::array();
  for (std::size_t i = 0; i < scene.statics.size(); ++i) {
    const auto& s = scene.statics[i];
    statics.push_back({{"name", s.name},
                       {"mesh", meshes.add(s.mesh)},
                       {"colour", colourToHex(pal.statics[i])},
                       {"pose", poseJson(s.X_WO)}});
    ++bodies;
  }
  data["statics"] = std::move(statics);
  Json movables = Json::array();
  std::map<int, std::string> hull_of_mesh;  // one hull per distinct mesh
  for (std::size_t i = 0; i < scene.movables.size(); ++i) {
    const auto& m = scene.movables[i];
    const int id = meshes.add(m.mesh);
    if (!hull_of_mesh.count(id)) hull_of_mesh[id] = hullPointsBase64(m.mesh);
    movables.push_back({{"name", m.name},
                        {"mesh", id},
                        {"colour", colourToHex(pal.movables[i])},
                        {"pose", poseJson(m.X_WO)},
                        {"hull", hull_of_mesh[id]}});
    ++bodies;
  }
  data["movables"] = std::move(movables);

  // The robot as a kinematic tree: the page computes forward kinematics from
  // the joint values (the same recursion as RobotModel::forwardKinematics),
  // so the file holds one short vector per waypoint instead of link poses.
  Json links = Json::array();
  for (int l = 0; l < robot.numLinks(); ++l) {
    Json j{{"name", robot.link(l).name}, {"colour", colourToHex(pal.links[l])}};
    if (link_meshes[l].empty()) {
      j["mesh"] = -1;
    } else {
      j["mesh"] = meshes.add(link_meshes[l]);
      j["hull"] = hullPointsBase64(link_meshes[l]);
      ++bodies;
    }
    links.push_back(std::move(j));
  }
  std::vector<int> q_index(robot.numJoints(), -1);
  for (int i = 0; i < robot.dof(); ++i) q_index[robot.planningJoints()[i]] = i;
  Json joints = Json::array();
  for (int jn = 0; jn < robot.numJoints(); ++jn) {
    const Joint& jt = robot.joint(jn);
    const char* type = jt.type == JointType::Prismatic ? "prismatic"
                       : jt.type == JointType::Fixed   ? "fixed"
                                                       : "revolute";
    // Off the planning chain a joint holds the model's value (robot.joint_values,
    // an SRDF group_state: an open gripper; mimic joints follow their master);
    // a mimic of a planning joint moves with it: value = mult * q + offset.
    int q = q_index[jn];
    double mult = 1.0, offset = 0.0;
    if (q < 0 && jt.mimic_joint >= 0 && q_index[jt.mimic_joint] >= 0) {
      q = q_index[jt.mimic_joint];
      mult = jt.mimic_multiplier;
      offset = jt.mimic_offset;
    }
    const double value = q < 0 && jt.type != JointType::Fixed ? robot.fixedJointValue(jn) : 0.0;
    Json j{{"name", jt.name},
           {"type", type},
           {"parent", jt.parent_link},
           {"child", jt.child_link},
           {"origin", poseJson(jt.X_PJ)},
           {"axis", {jt.axis.x(), jt.axis.y(), jt.axis.z()}},
           {"q", q},
           {"value", value}};
    if (mult != 1.0 || offset != 0.0) {
      j["mult"] = mult;
      j["offset"] = offset;
    }
    joints.push_back(std::move(j));
  }
  data["robot"] = {{"links", std::move(links)},          {"joints", std::move(joints)},
                   {"root", robot.rootLink()},           {"ee", robot.endEffector()},
                   {"base", poseJson(robot.basePose())}, {"dof", robot.dof()}};

  // The time line: one time per waypoint; a segment lasts as long as its
  // fastest link takes (see ReplayOptions).
  std::vector<float> times, qs;
  std::vector<Pose> X_a, X_b;
  double t = 0;
  auto addWaypoint = [&](const Eigen::VectorXd& q) {
    times.push_back(static_cast<float>(t));
    for (int i = 0; i < q.size(); ++i) qs.push_back(static_cast<float>(q[i]));
  };
  Json steps = Json::array();
  if (plan.steps.empty()) addWaypoint(scene.robot.start);
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const PlanStep& s = plan.steps[k];
    Json j;
    j["op"] = s.op == PlanStep::Op::Manipulate ? "manipulate" : "navigate";
    j["label"] = stepLabel(scene, plan, static_cast<int>(k));
    j["t0"] = t;
    j["w0"] = times.size();
    robot.forwardKinematics(s.path.front(), X_a);
    addWaypoint(s.path.front());
    for (std::size_t w = 0; w + 1 < s.path.size(); ++w) {
      robot.forwardKinematics(s.path[w + 1], X_b);
      double dp = 0, da = 0;
      for (int l : tracked) {
        dp = std::max(dp, (X_b[l].translation() - X_a[l].translation()).norm());
        da = std::max(da, rotationDistance(X_a[l].linear(), X_b[l].linear()));
      }
      t += std::max({dp / opt.linear_speed, da / opt.angular_speed, 0.02});
      addWaypoint(s.path[w + 1]);
      std::swap(X_a, X_b);
    }
    j["w1"] = times.size() - 1;
    j["t1"] = t;
    if (s.op == PlanStep::Op::Manipulate) {
      const int m = scene.movableIndex(s.object);
      j["object"] = m;
      j["grasp"] = s.grasp;
      j["X_EO"] = poseJson(scene.movables[m].grasps[s.grasp].inverse());
      j["final"] = poseJson(s.final_pose);
    }
    steps.push_back(std::move(j));
  }
  data["steps"] = std::move(steps);
  data["duration"] = t;
  data["timeline"] = {{"count", times.size()}, {"t", base64(times)}, {"q", base64(qs)}};
  Json goals = Json::array();
  for (const GoalSpec& g : scene.goals)
    if (g.object_index >= 0)
      goals.push_back({{"object", g.object_index}, {"pose", poseJson(g.X_WO)}});
  data["goals"] = std::move(goals);
  data["meshes"] = meshes.toJson();

  std::string html = kPageHead;
  html += "<title>" + htmlEscape(scene.name) + " — rsc plan replay</title>\n";
  html += kPageStyle;
  html += "</head>\n<body>\n<pre id=\"rsc-errors\"></pre>\n<header>\n<h1 id=\"title\"></h1>\n";
  html +=
      "<button id=\"play\">Pause</button>\n<input id=\"time\" type=\"range\" min=\"0\" "
      "value=\"0\">\n";
  html +=
      "<span id=\"clock\"></span>\n<label>speed <select id=\"speed\"><option>0.25</option>"
      "<option>0.5</option><option selected>1</option><option>2</option><option>4</option>"
      "</select></label>\n";
  html += "<label><input id=\"sweep\" type=\"checkbox\"> swept volume</label>\n";
  html += "<label><input id=\"placements\" type=\"checkbox\" checked> placements</label>\n";
  html += "</header>\n<main>\n<div id=\"view\"><div id=\"step-label\"></div></div>\n<aside>\n";
  html += "<h2>Steps</h2>\n<ol id=\"steps\"></ol>\n<h2>Objects</h2>\n<div id=\"legend\">\n";
  for (std::size_t i = 0; i < scene.movables.size(); ++i) {
    html += "<div><span class=\"swatch\" style=\"background:" + colourToHex(pal.movables[i]) +
            "\"></span>" + htmlEscape(scene.movables[i].name) +
            (scene.goalOf(static_cast<int>(i)) >= 0 ? " (goal)" : "") + "</div>\n";
  }
  html +=
      "</div>\n<h2>Keys</h2>\n<div id=\"legend-keys\" style=\"padding:0 10px 10px\">space: "
      "play/pause; arrows: previous/next step; drag: orbit; wheel: zoom. Ghosts: placements "
      "(gold: goal poses).</div>\n";
  html += "</aside>\n</main>\n";
  html += std::string("<script>") + kErrorHook + "</script>\n";
  html += "<script type=\"application/json\" id=\"rsc-data\">" + escapeForScript(data.dump()) +
          "</script>\n";
  html += "<script>\n" + escapeForScript(script) + "\n</script>\n</body>\n</html>\n";

  if (stats) {
    stats->html_bytes = html.size();
    stats->meshes = meshes.size();
    stats->bodies = bodies;
    stats->waypoints = static_cast<int>(times.size());
    stats->duration = t;
  }
  return html;
}

namespace {

// Configurations along a path, segments subdivided so that no planning joint
// moves more than 0.05 rad (revolute) or 5 mm (prismatic) between two.
std::vector<Eigen::VectorXd> densePath(const RobotModel& robot,
                                       const std::vector<Eigen::VectorXd>& path) {
  std::vector<Eigen::VectorXd> out;
  if (path.empty()) return out;
  Eigen::VectorXd step(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    step[i] = robot.joint(robot.planningJoints()[i]).type == JointType::Prismatic ? 0.005 : 0.05;
  }
  out.push_back(path.front());
  for (std::size_t w = 0; w + 1 < path.size(); ++w) {
    const Eigen::VectorXd d = path[w + 1] - path[w];
    // In double first: a huge (finite) jump must not overflow the int.
    const double pieces = std::ceil((d.cwiseAbs().array() / step.array()).maxCoeff());
    const int n = pieces >= 1 ? static_cast<int>(std::min(pieces, 2000.0)) : 1;
    for (int k = 1; k <= n; ++k) out.push_back(path[w] + d * (static_cast<double>(k) / n));
  }
  return out;
}

// Blockers: how close (metres) an earlier object's pose must come to the
// robot or the carried object to count as in the way.
constexpr double kBlockerPadding = 0.01;

void extendBox(Eigen::AlignedBox3d& box, const TriangleMesh& m, const Pose& X) {
  for (const auto& v : m.vertices) box.extend(X * v);
}

// The step whose Manipulate the focus of `step` is (itself, or the next one
// after a Navigate), -1 when there is none.
int manipulateStepOf(const Plan& plan, int step) {
  const int n = static_cast<int>(plan.steps.size());
  if (step < 0 || step >= n) return -1;
  if (plan.steps[step].op == PlanStep::Op::Manipulate) return step;
  if (step + 1 < n && plan.steps[step + 1].op == PlanStep::Op::Manipulate) return step + 1;
  return -1;
}

// A colour pushed towards a light grey: objects a frame is not about.
Colour muted(const Colour& c, float keep) {
  return c * keep + Colour(0.80f, 0.81f, 0.83f) * (1.0f - keep);
}

// The focus object's colour at full strength: saturation raised to at least
// 0.75 (HSV), or a vivid violet for a grey one.
Colour vivid(const Colour& c) {
  const float mx = c.maxCoeff(), mn = c.minCoeff();
  if (mx <= 0 || (mx - mn) / mx < 0.2f) return Colour(0.58f, 0.40f, 0.74f);
  const float s = (mx - mn) / mx;
  if (s >= 0.75f) return c;
  // Keep hue and value: scale the distance from the maximum.
  const float f = 0.75f / s;
  return (Colour::Constant(mx) - (Colour::Constant(mx) - c) * f).cwiseMax(0.0f);
}

void addOutline(RenderScene& rs, const TriangleMesh& mesh, const Pose& X, const Colour& c,
                float width) {
  for (const auto& [a, b] : featureEdges(mesh)) {
    OverlayLine line;
    line.a = X * a;
    line.b = X * b;
    line.colour = c;
    line.width_px = width;
    line.depth_test = true;
    rs.lines.push_back(line);
  }
}

Eigen::AlignedBox3d overviewBox(const Scene& scene, const Plan& plan,
                                const std::vector<TriangleMesh>& link_meshes) {
  // The statics, every object pose of the plan and the robot at every waypoint.
  Eigen::AlignedBox3d box;
  for (const auto& s : scene.statics) extendBox(box, s.mesh, s.X_WO);
  for (const auto& m : scene.movables) extendBox(box, m.mesh, m.X_WO);
  std::vector<Pose> X_WL;
  std::vector<Eigen::VectorXd> configs{scene.robot.start};
  for (const auto& s : plan.steps) {
    configs.insert(configs.end(), s.path.begin(), s.path.end());
    if (s.op == PlanStep::Op::Manipulate) {
      const int m = scene.movableIndex(s.object);
      extendBox(box, scene.movables[m].mesh, s.final_pose);
    }
  }
  for (const auto& q : configs) {
    scene.robot_model.forwardKinematics(q, X_WL);
    for (int l = 0; l < scene.robot_model.numLinks(); ++l) extendBox(box, link_meshes[l], X_WL[l]);
  }
  return box;
}

// Draws `tile` into `sheet` with its top-left corner at (x, y).
void paste(Image& sheet, const Image& tile, int x, int y) {
  for (int ty = 0; ty < tile.height; ++ty)
    for (int tx = 0; tx < tile.width; ++tx) sheet.set(x + tx, y + ty, tile.at(tx, ty));
}

// `text` cut to at most `max_px` pixels of the font at `scale` ("..." marks a cut).
std::string fitText(const std::string& text, int max_px, int scale) {
  if (textWidth(text, scale) <= max_px) return text;
  std::string t = text;
  while (!t.empty() && textWidth(t + "...", scale) > max_px) t.pop_back();
  return t + "...";
}

}  // namespace

std::vector<StepFocus> stepFoci(const Scene& scene, const Plan& plan,
                                const std::string& plan_file) {
  checkPlanFitsScene(scene, plan, plan_file);
  const RobotModel& robot = scene.robot_model;
  const std::vector<TriangleMesh> link_meshes = robotLinkMeshes(robot);
  const int n = static_cast<int>(plan.steps.size());
  std::vector<int> goals;
  for (const GoalSpec& g : scene.goals)
    if (g.object_index >= 0) goals.push_back(g.object_index);

  // Pose of every movable at the start of every step (and after the last).
  std::vector<std::vector<Pose>> X_at(n + 1);
  X_at[0].clear();
  for (const auto& m : scene.movables) X_at[0].push_back(m.X_WO);
  for (int k = 0; k < n; ++k) {
    X_at[k + 1] = X_at[k];
    const PlanStep& s = plan.steps[k];
    if (s.op == PlanStep::Op::Manipulate) X_at[k + 1][scene.movableIndex(s.object)] = s.final_pose;
  }

  // Blockers per Manipulate step, found once: the paths of its Navigate
  // approach and of the move itself against earlier-moved objects' poses
  // before their moves.
  const CollisionWorld world(scene, kBlockerPadding);
  // Bounding boxes (as 8-corner meshes) of the link and object meshes, for a
  // quick test before the exact one.
  auto boxMesh = [](const TriangleMesh& mesh) {
    TriangleMesh out;
    if (mesh.empty()) return out;
    const Eigen::AlignedBox3d b = mesh.bounds();
    for (int c = 0; c < 8; ++c)
      out.vertices.push_back(b.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
    return out;
  };
  std::vector<TriangleMesh> link_box, object_box;
  for (const auto& lm : link_meshes) link_box.push_back(boxMesh(lm));
  for (const auto& mo : scene.movables) object_box.push_back(boxMesh(mo.mesh));
  std::map<int, std::pair<std::vector<int>, std::vector<int>>>
      blockers_of;  // manipulate step -> (objects, steps)
  auto blockersOf = [&](int km) -> const std::pair<std::vector<int>, std::vector<int>>& {
    auto it = blockers_of.find(km);
    if (it != blockers_of.end()) return it->second;
    const PlanStep& s = plan.steps[km];
    const int m = scene.movableIndex(s.object);
    const bool navigate_before = km > 0 && plan.steps[km - 1].op == PlanStep::Op::Navigate;
    const int first = navigate_before ? km - 1 : km;
    // Per configuration of each leg: the link poses and the box around the
    // robot (and the carried object), so that only configurations whose box
    // meets a candidate's are checked exactly.
    struct Config {
      std::vector<Pose> X_WL;
      Eigen::AlignedBox3d box;
    };
    struct Leg {
      std::vector<Config> configs;
      bool carrying;
    };
    const Pose X_EO = scene.movables[m].grasps[s.grasp].inverse();
    auto leg = [&](const std::vector<Eigen::VectorXd>& path, bool carrying) {
      Leg out{{}, carrying};
      for (const auto& q : densePath(robot, path)) {
        Config c;
        robot.forwardKinematics(q, c.X_WL);
        for (int l = 0; l < robot.numLinks(); ++l) extendBox(c.box, link_box[l], c.X_WL[l]);
        if (carrying) extendBox(c.box, object_box[m], c.X_WL[robot.endEffector()] * X_EO);
        out.configs.push_back(std::move(c));
      }
      return out;
    };
    std::vector<Leg> legs;
    if (navigate_before) legs.push_back(leg(plan.steps[km - 1].path, false));
    legs.push_back(leg(s.path, true));
    std::pair<std::vector<int>, std::vector<int>> found;
    for (int j = 0; j < first; ++j) {
      const PlanStep& sj = plan.steps[j];
      if (sj.op != PlanStep::Op::Manipulate) continue;
      const int b = scene.movableIndex(sj.object);
      if (b == m || std::find(found.first.begin(), found.first.end(), b) != found.first.end())
        continue;
      Eigen::AlignedBox3d b_box;
      extendBox(b_box, object_box[b], X_at[j][b]);
      b_box.min().array() -= 2 * kBlockerPadding;
      b_box.max().array() += 2 * kBlockerPadding;
      RobotQuery query;
      query.statics = false;
      query.self = false;
      query.movables = {b};
      query.object_poses = {{b, X_at[j][b]}};  // where step j finds it
      bool hit = false;
      for (const Leg& leg : legs) {
        query.held = leg.carrying ? m : -1;
        query.X_EO = X_EO;
        for (const Config& c : leg.configs) {
          if (!c.box.intersects(b_box)) continue;
          if (world.robotInCollision(c.X_WL, query)) {
            hit = true;
            break;
          }
        }
        if (hit) break;
      }
      if (hit) {
        found.first.push_back(b);
        found.second.push_back(j);
      }
    }
    return blockers_of.emplace(km, std::move(found)).first->second;
  };

  std::vector<StepFocus> out(n);
  std::vector<Pose> X_WL;
  for (int k = 0; k < n; ++k) {
    StepFocus& f = out[k];
    const PlanStep& s = plan.steps[k];
    f.goals = goals;
    const int km = manipulateStepOf(plan, k);
    const Pose* X_EO = nullptr;
    Pose X_EO_value;
    if (km >= 0) {
      const PlanStep& sm = plan.steps[km];
      f.object = scene.movableIndex(sm.object);
      f.X_start = X_at[km][f.object];
      f.X_target = sm.final_pose;
      const auto& [objects, steps] = blockersOf(km);
      f.blockers = objects;
      f.blocker_step = steps;
      if (km == k) {
        X_EO_value = scene.movables[f.object].grasps[sm.grasp].inverse();
        X_EO = &X_EO_value;
      }
    }
    Eigen::AlignedBox3d& box = f.work_area;
    for (const auto& q : densePath(robot, s.path)) {
      robot.forwardKinematics(q, X_WL);
      for (int l = 0; l < robot.numLinks(); ++l) extendBox(box, link_meshes[l], X_WL[l]);
      if (X_EO) extendBox(box, scene.movables[f.object].mesh, X_WL[robot.endEffector()] * *X_EO);
    }
    if (f.object >= 0) {
      extendBox(box, scene.movables[f.object].mesh, f.X_start);
      extendBox(box, scene.movables[f.object].mesh, f.X_target);
    }
    for (int b : f.blockers) extendBox(box, scene.movables[b].mesh, X_at[k][b]);
  }
  return out;
}

Camera frameCamera(const Scene& scene, const Plan& plan, const std::vector<StepFocus>& foci,
                   int step, const FrameOptions& options) {
  if (options.view == FrameView::Step && step >= 0 && step < static_cast<int>(foci.size()) &&
      !foci[step].work_area.isEmpty()) {
    return framingCamera(foci[step].work_area, defaultViewDirection(), options.width,
                         options.height, 40.0, 0.06);
  }
  const std::vector<TriangleMesh> link_meshes = robotLinkMeshes(scene.robot_model);
  return framingCamera(overviewBox(scene, plan, link_meshes), defaultViewDirection(), options.width,
                       options.height, 40.0, 0.02);
}

RenderScene planFrameScene(const Scene& scene, const Plan& plan, const std::vector<StepFocus>& foci,
                           int step, bool at_end, const std::vector<TriangleMesh>& link_meshes,
                           bool panels) {
  const ScenePalette pal = scenePalette(scene);
  const int n = static_cast<int>(plan.steps.size());
  const PlanState st = planStateAt(scene, plan, step, at_end);
  RenderScene rs;
  rs.items = sceneItems(scene, link_meshes, st.X_WO, st.q, n == 0);
  const int first_movable = static_cast<int>(scene.statics.size());
  auto isGoal = [&scene](int m) { return scene.goalOf(m) >= 0; };

  if (n == 0) {
    if (panels) {
      rs.caption = {scene.name + ": plan " + plan.status + ", no steps"};
      for (std::size_t i = 0; i < scene.movables.size(); ++i) {
        rs.legend.emplace_back(pal.movables[i], scene.movables[i].name +
                                                    (isGoal(static_cast<int>(i)) ? " (goal)" : ""));
      }
    }
  } else {
    const StepFocus& f = foci.at(step);
    const PlanStep& s = plan.steps[step];
    // Everything but the step's object muted; its blockers and the goal
    // objects less so (they are labelled).
    for (std::size_t i = 0; i < scene.movables.size(); ++i) {
      const int m = static_cast<int>(i);
      RenderItem& it = rs.items[first_movable + m];
      const bool blocker = std::find(f.blockers.begin(), f.blockers.end(), m) != f.blockers.end();
      if (m == f.object) {
        it.colour = vivid(pal.movables[i]);
        it.label = scene.movables[i].name;
        it.label_priority = 3;
        it.label_highlight = true;
      } else if (blocker || isGoal(m)) {
        it.colour = muted(pal.movables[i], 0.45f);
        it.label = scene.movables[i].name;
        it.label_priority = blocker ? 2 : 1;
      } else {
        it.colour = muted(pal.movables[i], 0.2f);
      }
    }
    for (std::size_t i = 0; i < scene.statics.size(); ++i)
      rs.items[i].colour = muted(pal.statics[i], 0.7f);
    if (f.object >= 0) {
      const MovableObject& obj = scene.movables[f.object];
      const Colour c = vivid(pal.movables[f.object]);
      // Its other pose, where it is going or where it came from, as a ghost.
      const bool moved = s.op == PlanStep::Op::Manipulate && at_end;
      const Pose& X_ghost = moved ? f.X_start : f.X_target;
      const Pose& X_now = st.X_WO[f.object];
      if (!X_ghost.isApprox(X_now, 1e-9)) {
        RenderItem ghost;
        ghost.mesh = &obj.mesh;
        ghost.X_WM = X_ghost;
        ghost.colour = c;
        ghost.opacity = 0.35f;
        rs.items.push_back(ghost);
        addOutline(rs, obj.mesh, X_ghost, c * 0.7f, 1.5f);
      }
      addOutline(rs, obj.mesh, X_now, c * 0.35f, 2.5f);
      if (panels) {
        const std::string role =
            s.op == PlanStep::Op::Manipulate ? "moved in this step" : "grasped next";
        rs.legend.emplace_back(c, obj.name + (isGoal(f.object) ? " (goal, " : " (") + role + ")");
        if (!X_ghost.isApprox(X_now, 1e-9)) {
          rs.legend.emplace_back(muted(c, 0.45f),
                                 obj.name + (moved ? " where it was" : " where it goes"));
        }
      }
    }
    if (panels) {
      for (std::size_t b = 0; b < f.blockers.size(); ++b) {
        const int m = f.blockers[b];
        rs.legend.emplace_back(muted(pal.movables[m], 0.45f),
                               scene.movables[m].name + (isGoal(m) ? " (goal; " : " (") +
                                   "was in its way, step " + std::to_string(f.blocker_step[b] + 1) +
                                   ")");
      }
      for (int g : f.goals) {
        if (g == f.object || std::count(f.blockers.begin(), f.blockers.end(), g)) continue;
        rs.legend.emplace_back(muted(pal.movables[g], 0.45f), scene.movables[g].name + " (goal)");
      }
      char head[160];
      std::snprintf(head, sizeof head, "%s  step %d/%d %s", scene.name.c_str(), step + 1, n,
                    at_end ? "end" : "start");
      rs.caption = {head, stepLabel(scene, plan, step)};
    }
  }
  // Every goal pose, outlined in its goal object's colour.
  for (const GoalSpec& goal : scene.goals) {
    if (goal.object_index < 0) continue;
    addOutline(rs, scene.movables[goal.object_index].mesh, goal.X_WO,
               pal.movables[goal.object_index] * 0.8f, 2.0f);
  }
  return rs;
}

std::vector<fs::path> writePlanFrames(const Scene& scene, const Plan& plan,
                                      const std::string& plan_file, const fs::path& dir,
                                      const FrameOptions& options, OutputFiles* outputs) {
  if (options.sheet && options.sheet_width < 64) {
    throw std::invalid_argument("writePlanFrames: sheet_width must be at least 64");
  }
  const std::vector<StepFocus> foci = stepFoci(scene, plan, plan_file);
  OutputFiles local;
  OutputFiles& out = outputs ? *outputs : local;
  out.createDirectories(dir, "frames");

  const std::vector<TriangleMesh> link_meshes = robotLinkMeshes(scene.robot_model);
  RenderOptions ro;
  ro.supersample = options.supersample;
  ro.text_scale = options.width >= 800 ? 2 : 1;
  const int n = static_cast<int>(plan.steps.size());
  // The overview camera is the same for every frame: made once.
  FrameOptions overview = options;
  overview.view = FrameView::Overview;
  const Camera overview_cam = frameCamera(scene, plan, {}, -1, overview);
  auto cameraOf = [&](int k, const FrameOptions& o) {
    return o.view == FrameView::Overview || n == 0 ? frameCamera(scene, plan, {}, -1, o)
                                                   : frameCamera(scene, plan, foci, k, o);
  };

  std::vector<fs::path> files;
  for (int k = 0; k < std::max(1, n); ++k) {
    const Camera cam =
        options.view == FrameView::Overview || n == 0 ? overview_cam : cameraOf(k, options);
    for (bool at_end : {false, true}) {
      if (n == 0 && at_end) continue;
      const RenderScene rs = planFrameScene(scene, plan, foci, k, at_end, link_meshes);
      char name[64];
      if (n == 0) {
        std::snprintf(name, sizeof name, "scene.png");
      } else {
        std::snprintf(name, sizeof name, "step_%02d_%s.png", k + 1, at_end ? "end" : "start");
      }
      const fs::path file = dir / name;
      out.write(file, encodePng(renderScene(rs, cam, ro)));
      files.push_back(file);
    }
  }

  if (options.sheet && n > 0) {
    // Tiles in a grid of about 4:3 overall, captioned under each.
    const int cols = n <= 3 ? n : n <= 4 ? 2 : n <= 9 ? 3 : 4;
    const int rows = (n + cols - 1) / cols;
    const int gap = 8;
    const int tile_w = std::max(16, (options.sheet_width - (cols + 1) * gap) / cols);
    const int tile_h = std::max(16, static_cast<int>(std::lround(static_cast<double>(tile_w) *
                                                                 options.height / options.width)));
    const int cs = tile_w >= 360 ? 2 : 1;  // caption text scale
    const int caption_h = 12 * cs;
    const int head_h = 2 * 10 * cs + 2 * gap;
    Image sheet(options.sheet_width, head_h + rows * (tile_h + caption_h + gap) + gap,
                Rgb8{255, 255, 255});
    char head[200];
    std::snprintf(head, sizeof head, "%s: plan %s, %d steps, each at its end", scene.name.c_str(),
                  plan.status.c_str(), n);
    drawText(sheet, gap, gap, fitText(head, sheet.width - 2 * gap, cs), Rgb8{20, 20, 25}, cs);
    drawText(sheet, gap, gap + 10 * cs,
             fitText("bold: the step's object, translucent: its other pose; labels: it, its "
                     "blockers, the goals",
                     sheet.width - 2 * gap, cs),
             Rgb8{70, 78, 92}, cs);
    RenderOptions tro = ro;
    tro.text_scale = 1;
    FrameOptions to = options;
    to.width = tile_w;
    to.height = tile_h;
    for (int k = 0; k < n; ++k) {
      const Camera cam = cameraOf(k, to);
      const RenderScene rs = planFrameScene(scene, plan, foci, k, true, link_meshes, false);
      const Image tile = renderScene(rs, cam, tro);
      const int x = gap + (k % cols) * (tile_w + gap);
      const int y = head_h + (k / cols) * (tile_h + caption_h + gap);
      paste(sheet, tile, x, y);
      const PlanStep& s = plan.steps[k];
      std::string text = std::to_string(k + 1) + "  " +
                         (s.op == PlanStep::Op::Manipulate ? "manipulate " : "navigate ");
      if (foci[k].object >= 0) {
        text += (s.op == PlanStep::Op::Navigate ? "to " : "") + scene.movables[foci[k].object].name;
      }
      drawText(sheet, x, y + tile_h + 2 * cs, fitText(text, tile_w, cs), Rgb8{20, 20, 25}, cs);
    }
    const fs::path file = dir / "sheet.png";
    out.write(file, encodePng(sheet));
    files.push_back(file);
  }
  local.commit();
  return files;
}

}  // namespace rsc
