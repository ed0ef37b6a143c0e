// rsc-make-scene-meshes: writes the meshes of the shipped scenes and, for all
// but planar_cubicle (tools, workshop, panda_table, planar_swap,
// panda_rearrange), their scene.yaml too. The shipped scenes use
// only geometry that this tool generates, so they can be rebuilt (and changed)
// from code: `rsc-make-scene-meshes scenes [--scene NAME]`.
//
// Grasps of the 3D scenes are computed here from the shapes' grasp sites
// (shapes.h) and a box model of the puma_mobile gripper, so that they are
// right by construction: tool0 at the site centre (backed off along the
// approach only as far as the fingertips need to clear the object's support
// or its other parts), tool0 +x along the jaws' closing direction, +z (the
// approach) perpendicular to it; each approach also turned 180 deg about z.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/scenegen/shapes.h"
#include "rsc/scenegen/top_grasps.h"

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace rsc {
namespace {

using shapes::boxFromCorners;

bool g_verbose = false;

// Binary STL: assimp reads it in one buffer, while its OBJ importer fills two
// 16 MB stream buffers per file (a third of a second for the workshop's 22
// meshes). Coordinates are float32 either way (assimp's ai_real).
void write(const fs::path& dir, const std::string& name, const TriangleMesh& mesh) {
  fs::create_directories(dir);
  writeBinaryStl(dir / name, mesh);
  std::printf("  %s (%zu triangles)\n", (dir / name).string().c_str(), mesh.triangles.size());
}

// Paper Fig. 7: table, a cubicle open towards -x, and 10 cm boxes.
void planarCubicle(const fs::path& scene_dir) {
  const fs::path dir = scene_dir / "meshes";
  // Table slab: top at z = 0.
  write(dir, "table.stl", boxFromCorners({-1.0, -1.2, -0.05}, {1.4, 1.2, 0.0}));
  // Cubicle walls standing on the table: back wall and two side walls, 15 cm tall.
  TriangleMesh cubicle;
  cubicle.append(boxFromCorners({1.05, -0.16, 0.0}, {1.10, 0.16, 0.15}));
  cubicle.append(boxFromCorners({0.76, 0.11, 0.0}, {1.05, 0.16, 0.15}));
  cubicle.append(boxFromCorners({0.76, -0.16, 0.0}, {1.05, -0.11, 0.15}));
  write(dir, "cubicle.stl", cubicle);
  write(dir, "box.stl", makeBox({0.1, 0.1, 0.1}));
}

// ---------------------------------------------------------------------------
// Poses

Pose pose(const Vector3d& xyz, double yaw = 0.0) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = xyz;
  return X;
}

// Objects rest this far above their support (the preprocessor's placement
// gap), so that resting contact is not a collision.
constexpr double kRestGap = 0.001;

// An object resting on a surface at height `top`: its frame (bottom at z = 0)
// at (x, y), turned by yaw.
Pose restingOn(double top, double x, double y, double yaw = 0.0) {
  return pose({x, y, top + kRestGap}, yaw);
}

// ---------------------------------------------------------------------------
// Exact-enough geometric probes on a closed triangle mesh, for checking a
// candidate grasp against the object it grasps.

// Separating-axis test of a triangle against the box [-h, h] (both in the
// box frame). Akenine-Moeller's 13 axes.
bool triangleOverlapsBox(const Vector3d& a, const Vector3d& b, const Vector3d& c,
                         const Vector3d& h) {
  for (int i = 0; i < 3; ++i) {
    const double lo = std::min({a[i], b[i], c[i]}), hi = std::max({a[i], b[i], c[i]});
    if (lo > h[i] || hi < -h[i]) return false;
  }
  const Vector3d e[3] = {b - a, c - b, a - c};
  const Vector3d n = e[0].cross(e[1]);
  auto separated = [&](const Vector3d& axis) {
    if (axis.squaredNorm() < 1e-24) return false;
    const double pa = axis.dot(a), pb = axis.dot(b), pc = axis.dot(c);
    const double r =
        h.x() * std::abs(axis.x()) + h.y() * std::abs(axis.y()) + h.z() * std::abs(axis.z());
    return std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r;
  };
  if (separated(n)) return false;
  for (const Vector3d& edge : e)
    for (int i = 0; i < 3; ++i)
      if (separated(Vector3d::Unit(i).cross(edge))) return false;
  return true;
}

class MeshProbe {
 public:
  explicit MeshProbe(const TriangleMesh& mesh) : mesh_(mesh) {}

  // Generalised winding number (solid angles, Van Oosterom & Strackee): about
  // 1 inside each closed component, so interpenetrating components count too.
  bool inside(const Vector3d& p) const {
    double w = 0.0;
    for (const auto& t : mesh_.triangles) {
      const Vector3d a = mesh_.vertices[t[0]] - p, b = mesh_.vertices[t[1]] - p,
                     c = mesh_.vertices[t[2]] - p;
      const double la = a.norm(), lb = b.norm(), lc = c.norm();
      const double num = a.dot(b.cross(c));
      const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
      w += 2.0 * std::atan2(num, den);
    }
    return w / (4.0 * M_PI) > 0.5;
  }

  // Does the solid box X_OB * [-half, half] meet the solid mesh?
  bool boxHits(const Pose& X_OB, const Vector3d& half) const {
    const Pose X_BO = X_OB.inverse();
    const double reach = half.norm();
    const Vector3d centre = X_OB.translation();
    for (const auto& t : mesh_.triangles) {
      const Vector3d& a = mesh_.vertices[t[0]];
      const Vector3d& b = mesh_.vertices[t[1]];
      const Vector3d& c = mesh_.vertices[t[2]];
      // Cheap reject: the triangle's bounding sphere against the box's.
      const Vector3d m = (a + b + c) / 3.0;
      const double rt = std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()});
      if ((m - centre).norm() > rt + reach) continue;
      if (triangleOverlapsBox(X_BO * a, X_BO * b, X_BO * c, half)) return true;
    }
    // No surface crosses the box: it is wholly inside or wholly outside.
    return inside(centre);
  }

  // Distance along the unit direction `dir` from p to the first surface, or
  // +inf (Moeller-Trumbore).
  double firstHit(const Vector3d& p, const Vector3d& dir) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh_.triangles) {
      const Vector3d& a = mesh_.vertices[t[0]];
      const Vector3d e1 = mesh_.vertices[t[1]] - a, e2 = mesh_.vertices[t[2]] - a;
      const Vector3d pv = dir.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-14) continue;
      const Vector3d tv = p - a;
      const double u = tv.dot(pv) / det;
      if (u < 0.0 || u > 1.0) continue;
      const Vector3d qv = tv.cross(e1);
      const double v = dir.dot(qv) / det;
      if (v < 0.0 || u + v > 1.0) continue;
      const double s = e2.dot(qv) / det;
      if (s > 1e-9 && s < best) best = s;
    }
    return best;
  }

 private:
  const TriangleMesh& mesh_;
};

// ---------------------------------------------------------------------------
// The puma_mobile gripper (scenes/common/puma_mobile/urdf) as boxes in the
// tool0 frame, for constructing grasps. tool0 is the grasp centre between the
// finger pads; +z the approach, +x the jaw closing direction.
struct GripperPart {
  const char* name;
  Vector3d lo, hi;
  // Clearance from the grasped object: negative lets a part touch it (the
  // finger pads), the wrist links keep the planner's padding and then some
  // (they are not gripper links, so they may never touch the object).
  double object_margin;
};
const GripperPart kGripperParts[] = {
    {"finger_l", {0.040, -0.0125, -0.035}, {0.055, 0.0125, 0.035}, -0.0005},
    {"finger_r", {-0.055, -0.0125, -0.035}, {-0.040, 0.0125, 0.035}, -0.0005},
    {"gripper", {-0.065, -0.025, -0.075}, {0.065, 0.025, -0.035}, 0.002},
    // link6, the flange (cylinder r 0.031).
    {"link6", {-0.031, -0.031, -0.112}, {0.031, 0.031, -0.075}, 0.015},
    // link5 at the wrist centre (0.131 behind tool0): a cylinder r 0.035, 0.09
    // long across the approach, turned by j6 about it: bounded by this box.
    {"link5", {-0.057, -0.057, -0.166}, {0.057, 0.057, -0.096}, 0.015},
};
// How far the fingertips reach past tool0 along the approach.
constexpr double kFingerReach = 0.035;
// Inner faces of the fingers: widest part the jaws can take.
constexpr double kJawOpening = 0.08;
// The planner pads robot links by 1 cm (an axis-aligned cube in the link
// frame, so up to sqrt(3) cm at a tilted corner); the gripper keeps this much
// more from the surface the object stands on.
constexpr double kPlannerPadding = 0.01;
constexpr double kSupportSlack = 0.004;

// Which grasps to make from a site.
struct GraspSpec {
  // Approach directions: angles (degrees) from straight down, turning about
  // the closing axis; 90 is horizontal.
  std::vector<double> tilts_deg = {0.0};
  // Grasp points along the site's axis, as fractions of its half length.
  std::vector<double> slides = {0.0};
  // Copies of the site turned about the object's z axis by 360/symmetry deg
  // (turned parts: gear windows, a round hub).
  int symmetry = 1;
  // Back-off of tool0 along the approach (metres): the least that clears,
  // but at least min_backoff.
  double min_backoff = 0.0;
  double max_backoff = 0.05;
};

struct GraspReport {
  int tried = 0;
  std::vector<std::string> lines;  // one per candidate, for --verbose
};

Pose frameFromAxes(const Vector3d& x, const Vector3d& z, const Vector3d& origin) {
  Pose X = Pose::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = z.cross(x);
  X.linear().col(2) = z;
  X.translation() = origin;
  return X;
}

// Empty when the gripper at X_OG (object frame, object upright on z = 0)
// clears the support plane and the object's other parts; else the offender.
std::string gripperProblem(const MeshProbe& probe, const Pose& X_OG) {
  for (const GripperPart& part : kGripperParts) {
    const Vector3d c = 0.5 * (part.lo + part.hi), h = 0.5 * (part.hi - part.lo);
    // Lowest corner above the support, with the planner's padding as it is
    // applied (a cube in the link frame).
    double z_lo = std::numeric_limits<double>::infinity();
    const Eigen::Vector3d rz = X_OG.linear().row(2).transpose();
    for (int i = 0; i < 8; ++i) {
      const Vector3d corner(i & 1 ? part.hi.x() : part.lo.x(), i & 2 ? part.hi.y() : part.lo.y(),
                            i & 4 ? part.hi.z() : part.lo.z());
      z_lo = std::min(z_lo, (X_OG * corner).z());
    }
    const double pad = kPlannerPadding * (std::abs(rz.x()) + std::abs(rz.y()) + std::abs(rz.z()));
    if (z_lo < pad + kSupportSlack) return std::string(part.name) + " too close to the support";
    Pose X_OB = X_OG;
    X_OB.translation() = X_OG * c;
    const Vector3d grown = (h.array() + part.object_margin).matrix();
    if (probe.boxHits(X_OB, grown)) return std::string(part.name) + " hits the object";
  }
  return {};
}

// Grasps X_OG (tool0 in the object frame) from the object's grasp sites.
// Throws when none is left: an object the robot could never pick up.
std::vector<Pose> makeGrasps(const std::string& object, const TriangleMesh& mesh,
                             const std::vector<shapes::GraspSite>& sites, const GraspSpec& spec) {
  const MeshProbe probe(mesh);
  std::vector<Pose> out;
  GraspReport report;
  for (const shapes::GraspSite& site0 : sites) {
    if (site0.width > kJawOpening - 0.01) continue;
    for (int k = 0; k < spec.symmetry; ++k) {
      const Matrix3d Rk =
          Eigen::AngleAxisd(2.0 * M_PI * k / spec.symmetry, Vector3d::UnitZ()).toRotationMatrix();
      const Vector3d c = (Rk * site0.close_O).normalized();
      const Vector3d axis = (Rk * site0.axis_O).normalized();
      // "Down" in the plane perpendicular to the closing axis.
      Vector3d down = -Vector3d::UnitZ() + c * c.z();
      if (down.norm() < 1e-6) continue;  // jaws closing vertically: not used here
      down.normalize();
      const Vector3d side = c.cross(down);
      for (double slide : spec.slides) {
        const Vector3d p = Rk * site0.p_OC + axis * (slide * 0.5 * site0.length);
        for (double tilt_deg : spec.tilts_deg) {
          const double tilt = tilt_deg * M_PI / 180.0;
          const Vector3d a = std::cos(tilt) * down + std::sin(tilt) * side;
          // How far the material reaches towards the gripper along -a between
          // the jaws: the fingertips must get 1 cm past it.
          double reach = 0.0;
          for (double u : {-0.6, -0.3, 0.0, 0.3, 0.6}) {
            for (double v : {-0.01, 0.0, 0.01}) {
              const Vector3d o = p + c * (u * 0.5 * site0.width) + a.cross(c) * v - a * 0.3;
              const double t = probe.firstHit(o, a);
              if (t < 0.35) reach = std::max(reach, 0.3 - t);
            }
          }
          const double max_d = std::min(spec.max_backoff, kFingerReach + reach - 0.01);
          // The jaws are fixed and wider than most parts: the part may sit
          // off centre between them (a rim squeezed with one jaw in a window).
          std::vector<double> shifts = {0.0};
          const double max_shift = 0.5 * kJawOpening - 0.5 * site0.width - 0.002;
          for (double e = 0.01; e <= max_shift + 1e-9; e += 0.01) {
            shifts.push_back(e);
            shifts.push_back(-e);
          }
          for (double s : {1.0, -1.0}) {
            ++report.tried;
            std::string why = "no back-off fits";
            std::optional<Pose> found;
            for (double shift : shifts) {
              for (double d = spec.min_backoff; d <= max_d + 1e-9 && !found; d += 0.0025) {
                const Pose X_OG = frameFromAxes(s * c, a, p + c * shift - a * d);
                const std::string w = gripperProblem(probe, X_OG);
                if (w.empty())
                  found = X_OG;
                else if (shift == 0.0 && d == spec.min_backoff)
                  why = w;
              }
              if (found) break;
            }
            char line[200];
            std::snprintf(line, sizeof line, "    %s %s k%d slide %+.2f tilt %+5.0f roll %s: %s",
                          object.c_str(), site0.name.c_str(), k, slide, tilt_deg,
                          s > 0 ? "0" : "pi", found ? "ok" : why.c_str());
            if (found && why != "no back-off fits")
              std::snprintf(line + std::strlen(line), sizeof line - std::strlen(line),
                            " (at the centre: %s)", why.c_str());
            report.lines.push_back(line);
            if (found) out.push_back(*found);
          }
        }
      }
    }
  }
  if (g_verbose)
    for (const auto& l : report.lines) std::printf("%s\n", l.c_str());
  std::printf("  %s: %zu of %d candidate grasps kept\n", object.c_str(), out.size(), report.tried);
  if (out.empty())
    throw InputError("rsc-make-scene-meshes",
                     "no grasp of '" + object + "' clears its own geometry");
  return out;
}

// ---------------------------------------------------------------------------
// scene.yaml

struct StaticItem {
  std::string name, mesh;
  Pose X_WO;
};

struct MotionItem {
  Pose X_OF;
  std::array<int, 6> free{};
  std::array<double, 6> lower{}, upper{};
};

struct MovableItem {
  std::string name, mesh;
  Pose X_WO;
  std::vector<Pose> grasps;
  std::optional<MotionItem> motion;
  std::string comment;
};

struct GoalItem {
  std::string object;
  Pose X_WO;
};

struct SceneSpec {
  std::string name;
  std::vector<std::string> header;  // comment lines (without '# ')
  std::vector<double> start;
  std::vector<StaticItem> statics;
  std::vector<MovableItem> movables;
  std::string goal_object;
  Pose goal;
  // Several goals, written as `goals:`; when empty, goal_object and goal are
  // written as `goal:`.
  std::vector<GoalItem> goals;
  // The robot section (with "robot:"); empty: the mobile PUMA.
  std::string robot_yaml;
  // Top-level keys written after the robot section (allowed_contacts, ...).
  std::string extra_yaml;
  // Applied to every pose on writing: the scene is laid out in whatever frame
  // is convenient, then turned so the default views (render.h) look into it.
  Pose X_WL = Pose::Identity();
};

std::string num(double v, int digits = 4) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;  // no "-0.0000"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string poseYaml(const Pose& X, int xyz_digits = 4) {
  const Vector3d t = X.translation();
  const Vector3d rpy = rpyFromRotation(X.linear());
  return "{xyz: [" + num(t.x(), xyz_digits) + ", " + num(t.y(), xyz_digits) + ", " +
         num(t.z(), xyz_digits) + "], rpy: [" + num(rpy.x(), 6) + ", " + num(rpy.y(), 6) + ", " +
         num(rpy.z(), 6) + "]}";
}

template <typename T, std::size_t N>
std::string listYaml(const std::array<T, N>& v, int digits) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) {
    if (i) s += ", ";
    s += digits < 0 ? std::to_string(static_cast<int>(v[i]))
                    : num(static_cast<double>(v[i]), digits);
  }
  return s + "]";
}

void writeScene(const fs::path& dir, const SceneSpec& spec) {
  std::ostringstream y;
  for (const auto& l : spec.header) y << (l.empty() ? "#" : "# " + l) << "\n";
  y << "name: " << spec.name << "\n";
  if (!spec.robot_yaml.empty()) {
    y << spec.robot_yaml << spec.extra_yaml;
  } else {
    y << "robot:\n";
    y << "  urdf: ../common/puma_mobile/urdf/puma_mobile.urdf\n";
    y << "  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n";
    y << "  start: [";
    for (std::size_t i = 0; i < spec.start.size(); ++i) y << (i ? ", " : "") << num(spec.start[i]);
    y << "]\n";
    y << "  end_effector: tool0\n";
    y << "  gripper_links: [gripper, tool0, finger_l, finger_r]\n";
    // The corridor the gripper travels through (tool0 frame): the palm's
    // cross-section, 13 x 5 cm, over the last 12 cm before the grasp. The
    // planner's paths are straight in joint space, not along the approach, so
    // the fingers may brush the object a little before they are in place: the
    // length is also how far from the grasp that is allowed.
    y << "  approach: {axis: [0, 0, 1], length: 0.12, width: 0.12, height: 0.04}\n";
    y << spec.extra_yaml;
  }
  y << "static:\n";
  for (const auto& s : spec.statics)
    y << "  - {name: " << s.name << ", mesh: " << s.mesh
      << ", pose: " << poseYaml(spec.X_WL * s.X_WO) << "}\n";
  y << "movable:\n";
  for (const auto& m : spec.movables) {
    if (!m.comment.empty()) y << "  # " << m.comment << "\n";
    y << "  - name: " << m.name << "\n";
    y << "    mesh: " << m.mesh << "\n";
    y << "    pose: " << poseYaml(spec.X_WL * m.X_WO) << "\n";
    y << "    grasps:\n";
    for (const Pose& g : m.grasps) y << "      - " << poseYaml(g, 5) << "\n";
    if (m.motion) {
      y << "    motion:\n";
      y << "      frame: " << poseYaml(m.motion->X_OF) << "\n";
      y << "      free: " << listYaml(m.motion->free, -1) << "\n";
      y << "      lower: " << listYaml(m.motion->lower, 4) << "\n";
      y << "      upper: " << listYaml(m.motion->upper, 4) << "\n";
    }
  }
  if (spec.goals.empty()) {
    y << "goal:\n";
    y << "  object: " << spec.goal_object << "\n";
    y << "  pose: " << poseYaml(spec.X_WL * spec.goal) << "\n";
  } else {
    y << "goals:\n";
    for (const GoalItem& g : spec.goals) {
      y << "  - object: " << g.object << "\n";
      y << "    pose: " << poseYaml(spec.X_WL * g.X_WO) << "\n";
    }
  }
  fs::create_directories(dir);
  const fs::path file = dir / "scene.yaml";
  std::ofstream out(file);
  out << y.str();
  if (!out) throw InputError(file.string(), "cannot write");
  std::printf("  %s (%zu static, %zu movable)\n", file.string().c_str(), spec.statics.size(),
              spec.movables.size());
}

// Meshes written once per scene, by file name.
class MeshSet {
 public:
  explicit MeshSet(fs::path dir) : dir_(std::move(dir)) {}
  std::string add(const std::string& file, const TriangleMesh& mesh) {
    if (!written_.count(file)) {
      write(dir_ / "meshes", file, mesh);
      written_.insert(file);
    }
    return "meshes/" + file;
  }

 private:
  fs::path dir_;
  std::set<std::string> written_;
};

// Turned parts with 24-32 facets around: enough to look round, and the
// planner checks a carried object's triangles, so fewer is faster.
constexpr int kTurnedSegments = 32;
constexpr int kSmallTurnedSegments = 24;

// Start: base at the origin, upper arm and forearm straight up.
const std::vector<double> kStart = {0, 0, 0, 1.5708, -1.5708, 0, 0, 0};

// Grasp sets used by both scenes.
GraspSpec hammerGrasps() {
  GraspSpec g;
  // Lying flat: from above, and tilted along the handle.
  g.tilts_deg = {0.0, 30.0, -30.0};
  g.slides = {0.0, 0.4, -0.4};
  return g;
}
GraspSpec standGrasps() {
  // Upright parts (fan stand, drill grip): from the side, level or tilted.
  GraspSpec g;
  g.tilts_deg = {90.0, 65.0, 115.0, -90.0};
  g.slides = {-0.45, -0.3, -0.15, 0.15};
  return g;
}
GraspSpec hubGrasps() {
  // Round hubs: from above and tilted, the closing direction every 45 deg.
  GraspSpec g;
  g.tilts_deg = {0.0, 35.0, -35.0};
  g.symmetry = 4;
  return g;
}

// ---------------------------------------------------------------------------
// Paper Fig. 1: the tools scene.
//
// A bay between two shelf units against the back wall holds a workbench. On
// it, from the front: a gear lying flat, a fan facing the robot, and behind
// the fan the hammer (lying flat, handle across the bay). The robot must put
// the hammer on the bench on its left. The bay is too narrow to reach past
// the fan, and too deep to reach over it, so the fan blocks every grasp of the
// hammer; the fan can be held only by its stand, from the front and low,
// under its guard, where the gear lies: the gear blocks the fan's removal only.
void toolsScene(const fs::path& scene_dir) {
  MeshSet meshes(scene_dir);
  SceneSpec spec;
  spec.name = "tools";
  spec.header = {
      "The paper's Fig. 1: the mobile PUMA must put the hammer on the bench to its",
      "left. A fan stands in front of the hammer in a narrow bay (the fan blocks",
      "every grasp of it), and a gear lies in front of the fan (the gear blocks",
      "only the fan's grasps, so it is an indirect blocker of the hammer).",
      "GENERATED by tools/scenegen/src/make_scene_meshes.cpp, meshes and grasps included;",
      "do not edit: change the generator and run",
      "  rsc-make-scene-meshes scenes --scene tools",
  };
  spec.start = kStart;

  // Bay bench: front edge at x = 0.65, 0.6 deep, 0.4 wide.
  const double x_front = 0.65, depth = 0.6, bay = 0.40;
  shapes::BenchParams bench_a;
  bench_a.length = depth;
  bench_a.width = bay;
  bench_a.height = 0.75;
  const std::string bench_a_mesh = meshes.add("bench_bay.stl", shapes::workbench(bench_a));
  spec.statics.push_back({"bench_bay", bench_a_mesh, pose({x_front + 0.5 * depth, 0.0, 0.0})});

  // The shelf units flanking the bay stand back from its front edge, leaving
  // room for the upper arm (which runs 0.09 m beside the forearm) when the
  // arm reaches into the bay.
  const double setback = 0.18;
  shapes::ShelfParams shelf;
  shelf.width = 0.7;
  shelf.depth = depth - setback;
  shelf.height = 1.2;
  shelf.boards = 3;
  const std::string shelf_mesh = meshes.add("shelf.stl", shapes::shelfUnit(shelf));
  const double y_shelf = 0.5 * bay + 0.005 + 0.5 * shelf.width;
  // Open side towards the robot (-x).
  const double x_shelf = x_front + setback + 0.5 * shelf.depth;
  spec.statics.push_back({"shelf_left", shelf_mesh, pose({x_shelf, y_shelf, 0.0}, M_PI)});
  spec.statics.push_back({"shelf_right", shelf_mesh, pose({x_shelf, -y_shelf, 0.0}, M_PI)});

  // Back wall, taller than the arm reaches (nothing is put on it).
  const double x_wall = x_front + depth + 0.01;
  spec.statics.push_back({"wall",
                          meshes.add("wall.stl", boxFromCorners({0, -1.0, 0}, {0.1, 1.0, 2.2})),
                          pose({x_wall, 0.0, 0.0})});

  // Goal bench along the left side, 0.65 m of aisle from the start.
  shapes::BenchParams bench_b;
  bench_b.length = 1.2;
  bench_b.width = 0.6;
  bench_b.height = 0.75;
  spec.statics.push_back(
      {"bench_left", meshes.add("bench.stl", shapes::workbench(bench_b)), pose({-0.2, 1.25, 0.0})});

  const double top = bench_a.height;
  // Fan facing the robot, its base 1.5 cm behind the gear (its stand 0.29 m
  // behind the bay's front edge). Its guard comes down to 0.12 m, so the
  // stand can be held from the front only below 0.1 m.
  shapes::FanParams fan;
  fan.segments = kSmallTurnedSegments;
  fan.axis_height = 0.24;
  fan.base_radius = 0.08;
  const TriangleMesh fan_mesh = shapes::fan(fan);
  // The gear: 0.2 m across, 6 cm to the top of its hub.
  shapes::GearParams gear;
  gear.segments = kTurnedSegments;
  gear.teeth = 24;  // coarse teeth: 0.18 m pitch diameter at module 7.5 mm
  gear.module = 0.0075;
  gear.thickness = 0.035;
  gear.hub_height = 0.025;
  const double gear_r = shapes::gearTipRadius(gear);
  const double x_gear = x_front + gear_r;
  const double x_fan = x_gear + gear_r + fan.base_radius + 0.015;
  MovableItem fan_item{"fan",
                       meshes.add("fan.stl", fan_mesh),
                       restingOn(top, x_fan, 0.0, M_PI),
                       makeGrasps("fan", fan_mesh, shapes::fanGraspSites(fan), standGrasps()),
                       std::nullopt,
                       "blocks every grasp of the hammer"};

  // Gear flat at the front edge, under the fan's only grasps.
  const TriangleMesh gear_mesh = shapes::gear(gear);
  GraspSpec gear_spec = hubGrasps();
  gear_spec.symmetry = gear.spokes;
  std::vector<Pose> gear_grasps =
      makeGrasps("gear", gear_mesh, shapes::gearGraspSites(gear), gear_spec);
  MovableItem gear_item{"gear",
                        meshes.add("gear.stl", gear_mesh),
                        restingOn(top, x_gear, 0.0, 0.0),
                        gear_grasps,
                        std::nullopt,
                        "blocks the fan's grasps (an indirect blocker of the hammer)"};

  // Hammer behind the fan, handle across the bay (along -y), claw to the back.
  shapes::HammerParams hammer;
  const TriangleMesh hammer_mesh = shapes::hammer(hammer);
  const double x_handle = x_fan + 0.115;
  MovableItem hammer_item{
      "hammer",
      meshes.add("hammer.stl", hammer_mesh),
      restingOn(top, x_handle + 0.5 * hammer.claw_length, 0.0, -M_PI / 2),
      makeGrasps("hammer", hammer_mesh, shapes::hammerGraspSites(hammer), hammerGrasps()),
      std::nullopt,
      "the goal object"};

  // Two tools out of the way, on the middle boards of the shelf units.
  const double board = shapes::shelfBoardHeights(shelf)[1];
  shapes::PulleyParams pulley;
  pulley.segments = kTurnedSegments;
  const TriangleMesh pulley_mesh = shapes::pulley(pulley);
  MovableItem pulley_item{
      "pulley",
      meshes.add("pulley.stl", pulley_mesh),
      restingOn(board, x_front + setback + 0.12, y_shelf + 0.1, 0.0),
      makeGrasps("pulley", pulley_mesh, shapes::pulleyGraspSites(pulley), hubGrasps()),
      std::nullopt,
      ""};
  shapes::DrillParams drill;
  drill.segments = kSmallTurnedSegments;
  const TriangleMesh drill_mesh = shapes::drill(drill);
  MovableItem drill_item{
      "drill",
      meshes.add("drill.stl", drill_mesh),
      restingOn(board, x_front + setback + 0.12, -y_shelf - 0.1, 0.0),
      makeGrasps("drill", drill_mesh, shapes::drillGraspSites(drill), standGrasps()),
      std::nullopt,
      ""};

  spec.movables = {hammer_item, fan_item, gear_item, pulley_item, drill_item};
  spec.goal_object = "hammer";
  spec.goal = restingOn(bench_b.height, 0.0, 1.15, 0.0);
  // Laid out with the robot facing +x; turned to face +y.
  spec.X_WL = pose(Vector3d::Zero(), M_PI / 2);
  spec.start[2] = M_PI / 2;  // j1: the arm faces the bay too
  writeScene(scene_dir, spec);
}

// A box (object frame: bottom centre at the origin) and its grasp site: the
// jaws close across its narrow side (y), the site on the box's centre.
TriangleMesh boxMesh(const Vector3d& size) {
  return boxFromCorners({-0.5 * size.x(), -0.5 * size.y(), 0.0},
                        {0.5 * size.x(), 0.5 * size.y(), size.z()});
}
std::vector<shapes::GraspSite> boxSites(const Vector3d& size) {
  shapes::GraspSite s;
  s.name = "box";
  s.p_OC = Vector3d(0.0, 0.0, 0.5 * size.z());
  s.axis_O = Vector3d::UnitX();
  s.close_O = Vector3d::UnitY();
  s.width = size.y();
  s.length = size.x();
  return {s};
}

// The mirror image of a mesh in the plane y = 0 (triangles turned over so
// that it stays outward oriented).
TriangleMesh mirrorY(const TriangleMesh& m) {
  TriangleMesh out = m;
  for (auto& v : out.vertices) v.y() = -v.y();
  for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}
std::vector<shapes::GraspSite> mirrorY(std::vector<shapes::GraspSite> sites) {
  for (auto& s : sites) {
    s.p_OC.y() = -s.p_OC.y();
    s.axis_O.y() = -s.axis_O.y();
    // The jaws' direction has no sign; -M c keeps the approach directions
    // (c x down) the mirror images of the original ones.
    s.close_O.x() = -s.close_O.x();
    s.close_O.z() = -s.close_O.z();
  }
  return sites;
}

// ---------------------------------------------------------------------------
// Paper Fig. 6: the workshop.
//
// 28 objects, 16 of them movable. A cabinet stands on a workbench against the
// back wall. Its door (a movable object constrained to turn about its hinge)
// is hinged on the left as the robot faces it, the mirror image of
// shapes::cabinetDoor: the door then opens towards the free floor on the left,
// and the PUMA's upper arm, which runs on the right of its forearm, stays
// clear of it while the arm reaches into the cabinet. Behind the door a drill
// stands facing in, and in front of the drill a pulley lies on a crate. The
// robot must bring the drill to the bench on the right. The door blocks
// everything in the cabinet; the crate and the pulley block every grasp of the
// drill; the pulley rests on the crate, so it must go first (the support
// rule). The other tools lie on benches, shelves and a tool chest.
void workshopScene(const fs::path& scene_dir) {
  MeshSet meshes(scene_dir);
  SceneSpec spec;
  spec.name = "workshop";
  spec.header = {
      "The paper's Fig. 6: the mobile PUMA must bring the drill from the cabinet",
      "to the bench on its right. The cabinet's hinged door (movable, constrained",
      "to its hinge: `motion`) closes the cabinet; inside, a pulley lies on a",
      "crate in front of the drill. Door, pulley and crate must move first, the",
      "pulley before the crate it rests on. 28 objects, 16 movable.",
      "GENERATED by tools/scenegen/src/make_scene_meshes.cpp, meshes and grasps included;",
      "do not edit: change the generator and run",
      "  rsc-make-scene-meshes scenes --scene workshop",
  };
  spec.start = kStart;

  // --- statics -------------------------------------------------------------
  // Room (layout frame: robot at the origin facing +x): back wall at x = 1.7,
  // left wall at y = 2.5; the right side is open. Thin walls, so that little
  // of their unreachable tops counts as support.
  const double x_back = 1.7, y_left = 2.5, wall_h = 2.2, wall_t = 0.04;
  spec.statics.push_back(
      {"wall_back",
       meshes.add("wall_back.stl", boxFromCorners({0, -2.3, 0}, {wall_t, y_left, wall_h})),
       pose({x_back, 0.0, 0.0})});
  spec.statics.push_back(
      {"wall_left",
       meshes.add("wall_left.stl", boxFromCorners({-1.9, 0, 0}, {x_back, wall_t, wall_h})),
       pose({0.0, y_left, 0.0})});

  // Cabinet bench against the back wall, 1.4 m long (y); the base can drive
  // under its top between the legs.
  shapes::BenchParams cab_bench;
  cab_bench.length = 0.6;
  cab_bench.width = 1.4;
  cab_bench.height = 0.75;
  const double x_cab_bench = x_back - 0.01 - 0.5 * cab_bench.length, y_cab_bench = 0.5;
  spec.statics.push_back({"bench_cabinet",
                          meshes.add("bench_cabinet.stl", shapes::workbench(cab_bench)),
                          pose({x_cab_bench, y_cab_bench, 0.0})});

  // The cabinet on the bench's left end, open towards the robot (-x). Left of
  // it (+y) the floor is free up to the wall: there the robot stands when the
  // door is open.
  shapes::CabinetParams cab;
  cab.width = 0.7;
  cab.depth = 0.55;
  cab.height = 0.6;
  cab.shelf_heights = {};
  cab.door_gap = 0.025;
  const double y_cab = y_cab_bench + 0.5 * cab_bench.width - 0.02 - 0.5 * cab.width;
  const Pose X_WC =
      pose({x_back - 0.01 - 0.5 * cab.depth, y_cab, cab_bench.height + kRestGap}, M_PI);
  spec.statics.push_back({"cabinet", meshes.add("cabinet.stl", shapes::cabinet(cab)), X_WC});
  // Points in the cabinet frame: x_C forwards (towards the robot), interior
  // floor at z_C = panel.
  const double cab_front = 0.5 * cab.depth, cab_floor = cab.panel;

  // The goal bench on the right; a second bench at the front left, with a
  // vise bolted to it.
  shapes::BenchParams bench;
  bench.length = 1.2;
  bench.width = 0.6;
  bench.height = 0.75;
  const std::string bench_mesh = meshes.add("bench.stl", shapes::workbench(bench));
  // The goal bench is 1.6 m long: the drill goes to one end, two tools stand
  // at the other.
  shapes::BenchParams long_bench = bench;
  long_bench.length = 1.6;
  const double x_goal_bench = 0.1, y_goal_bench = -1.9;
  spec.statics.push_back({"bench_goal", meshes.add("bench_long.stl", shapes::workbench(long_bench)),
                          pose({x_goal_bench, y_goal_bench, 0.0})});
  const double x_left_bench = -1.0, y_left_bench = y_left - 0.01 - 0.5 * bench.width;
  spec.statics.push_back({"bench_left", bench_mesh, pose({x_left_bench, y_left_bench, 0.0})});
  {
    TriangleMesh vise;
    vise.append(boxFromCorners({-0.09, -0.06, 0.0}, {0.09, 0.06, 0.03}));     // base
    vise.append(boxFromCorners({-0.07, -0.05, 0.03}, {-0.03, 0.05, 0.13}));   // fixed jaw
    vise.append(boxFromCorners({0.03, -0.05, 0.03}, {0.07, 0.05, 0.13}));     // moving jaw
    vise.append(boxFromCorners({0.07, -0.012, 0.06}, {0.16, 0.012, 0.085}));  // screw
    spec.statics.push_back(
        {"vise", meshes.add("vise.stl", vise),
         pose({x_left_bench + 0.35, y_left_bench + 0.1, bench.height}, -M_PI / 2)});
  }

  // Two shelf units against the back wall right of the cabinet bench, on
  // legs: boards at 0.62 and 1.15 m; a pegboard above them.
  shapes::ShelfParams shelf;
  shelf.width = 0.7;
  shelf.depth = 0.4;
  shelf.height = 1.15;
  shelf.boards = 2;
  shelf.bottom_clearance = 0.6;
  const std::string shelf_mesh = meshes.add("shelf.stl", shapes::shelfUnit(shelf));
  const double x_shelf = x_back - 0.01 - 0.5 * shelf.depth;
  const double y_shelf_a = -0.6, y_shelf_b = -1.4;
  spec.statics.push_back({"shelf_a", shelf_mesh, pose({x_shelf, y_shelf_a, 0.0}, M_PI)});
  spec.statics.push_back({"shelf_b", shelf_mesh, pose({x_shelf, y_shelf_b, 0.0}, M_PI)});
  const double board = shapes::shelfBoardHeights(shelf)[0];
  spec.statics.push_back(
      {"pegboard", meshes.add("pegboard.stl", boxFromCorners({-0.02, -0.8, 0}, {0.0, 0.8, 0.6})),
       pose({x_back, -1.0, 1.35})});

  // A tool chest (a closed box, 0.9 m tall) at the front right, and a drill
  // press (base plate, column, head) in the front left corner.
  // The chest's top is small and mostly taken by a fan: few placements fall
  // there, next to the fan (where placing an object would make the fan a
  // blocker).
  const Vector3d chest(0.45, 0.5, 0.9);
  const double x_chest = -1.5, y_chest = -1.5;
  spec.statics.push_back(
      {"tool_chest",
       meshes.add("tool_chest.stl", boxFromCorners({-0.5 * chest.x(), -0.5 * chest.y(), 0},
                                                   {0.5 * chest.x(), 0.5 * chest.y(), chest.z()})),
       pose({x_chest, y_chest, 0.0})});
  {
    TriangleMesh press;
    press.append(boxFromCorners({-0.2, -0.15, 0.0}, {0.2, 0.15, 0.05}));        // base plate
    press.append(boxFromCorners({0.1, -0.04, 0.05}, {0.18, 0.04, 1.6}));        // column
    press.append(boxFromCorners({-0.12, -0.1, 1.3}, {0.1, 0.1, 1.55}));         // head
    press.append(boxFromCorners({-0.05, -0.012, 1.15}, {-0.026, 0.012, 1.3}));  // spindle
    spec.statics.push_back(
        {"drill_press", meshes.add("drill_press.stl", press), pose({-1.65, 1.4, 0.0}, M_PI)});
  }

  // --- the cabinet's contents and its door ------------------------------------
  shapes::DrillParams drill;
  drill.segments = kSmallTurnedSegments;
  drill.bit_length = 0.04;
  const TriangleMesh drill_mesh = shapes::drill(drill);
  const Eigen::AlignedBox3d drill_box = drill_mesh.bounds();
  const std::vector<Pose> drill_grasps =
      makeGrasps("drill", drill_mesh, shapes::drillGraspSites(drill), standGrasps());
  // Facing into the cabinet (its chuck to the back), its back 0.2 m behind
  // the cabinet's front edge.
  const double drill_len = drill_box.max().x() - drill_box.min().x();
  const double drill_back = 0.2;
  if (drill_back + drill_len > cab.depth - cab.panel - 0.02)
    throw std::logic_error("workshop: the drill does not fit in the cabinet");
  const Pose X_WDrill =
      X_WC * restingOn(cab_floor, cab_front - drill_back - 0.5 * drill_len, 0.0, M_PI);
  MovableItem drill_item{"drill",      meshes.add("drill.stl", drill_mesh), X_WDrill, drill_grasps,
                         std::nullopt, "the goal object, in the cabinet"};

  // The crate is tall enough to be held from the front as well as from above.
  const Vector3d crate_size(0.14, 0.065, 0.12);
  const TriangleMesh crate_mesh = boxMesh(crate_size);
  GraspSpec crate_spec;
  crate_spec.tilts_deg = {0.0, 30.0, -30.0, 60.0, 90.0};
  crate_spec.slides = {0.0, 0.6};
  crate_spec.max_backoff = 0.07;
  const double x_crate = cab_front - 0.11;
  const Pose X_WCrate = X_WC * restingOn(cab_floor, x_crate, 0.0, 0.0);
  MovableItem crate_item{
      "crate",      meshes.add("crate.stl", crate_mesh),
      X_WCrate,     makeGrasps("crate", crate_mesh, boxSites(crate_size), crate_spec),
      std::nullopt, "in front of the drill, under the pulley"};

  shapes::PulleyParams pulley;
  pulley.segments = kTurnedSegments;
  const TriangleMesh pulley_mesh = shapes::pulley(pulley);
  const std::vector<Pose> pulley_grasps =
      makeGrasps("pulley", pulley_mesh, shapes::pulleyGraspSites(pulley), hubGrasps());
  MovableItem pulley_item{
      "pulley",
      meshes.add("pulley.stl", pulley_mesh),
      X_WC * restingOn(cab_floor + kRestGap + crate_size.z(), x_crate, 0.0, 0.0),
      pulley_grasps,
      std::nullopt,
      "rests on the crate"};

  // The door, hinged on its -y edge: shapes::door mirrored in y. Its hinge
  // frame is turned over (z down) so that, as for shapes::doorHingeFrame, a
  // positive turn about the frame's z opens it.
  const shapes::DoorParams door = shapes::cabinetDoor(cab);
  const TriangleMesh door_mesh = mirrorY(shapes::door(door));
  Pose X_DH = Pose::Identity();
  X_DH.linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  X_DH.translation() = Vector3d(-0.5 * door.thickness, -0.5 * door.width, 0.0);
  GraspSpec door_spec;
  door_spec.tilts_deg = {90.0, 70.0, 110.0};
  door_spec.slides = {0.0, 0.6, -0.6};
  // Fingertips 2.5 cm off the door's face rather than 1.2.
  door_spec.min_backoff = 0.013;
  MovableItem door_item{
      "door",
      meshes.add("door.stl", door_mesh),
      X_WC * shapes::cabinetDoorPose(cab),
      makeGrasps("door", door_mesh, mirrorY(shapes::doorGraspSites(door)), door_spec),
      MotionItem{X_DH, {0, 0, 0, 0, 0, 1}, {0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 1.6}},
      "the cabinet door: turns about its hinge only (frame: the hinge)"};

  // --- the other tools ------------------------------------------------------
  shapes::HammerParams hammer;
  const TriangleMesh hammer_mesh = shapes::hammer(hammer);
  const std::vector<Pose> hammer_grasps =
      makeGrasps("hammer", hammer_mesh, shapes::hammerGraspSites(hammer), hammerGrasps());
  shapes::HammerParams mallet;
  mallet.length = 0.28;
  mallet.head_length = 0.1;
  mallet.head_depth = 0.05;
  mallet.claw_length = 0.0;
  mallet.thickness = 0.035;
  const TriangleMesh mallet_mesh = shapes::hammer(mallet);
  shapes::FanParams fan;
  fan.segments = kSmallTurnedSegments;
  const TriangleMesh fan_mesh = shapes::fan(fan);
  const std::vector<Pose> fan_grasps =
      makeGrasps("fan", fan_mesh, shapes::fanGraspSites(fan), standGrasps());
  shapes::GearParams gear;
  gear.segments = kTurnedSegments;
  gear.teeth = 24;  // coarse teeth: 0.18 m pitch diameter at module 7.5 mm
  gear.module = 0.0075;
  const TriangleMesh gear_mesh = shapes::gear(gear);
  GraspSpec gear_spec = hubGrasps();
  gear_spec.symmetry = gear.spokes;
  const std::vector<Pose> gear_grasps =
      makeGrasps("gear", gear_mesh, shapes::gearGraspSites(gear), gear_spec);
  shapes::GearParams pinion;
  pinion.segments = kTurnedSegments;
  pinion.teeth = 14;
  pinion.module = 0.006;
  pinion.spokes = 0;
  pinion.hub_radius = 0.02;
  pinion.thickness = 0.025;
  const TriangleMesh pinion_mesh = shapes::gear(pinion);
  shapes::PulleyParams sheave;
  sheave.segments = kTurnedSegments;
  sheave.radius = 0.055;
  sheave.rim_inner_radius = 0.035;
  sheave.hub_radius = 0.018;
  sheave.width = 0.03;
  sheave.groove_depth = 0.01;
  sheave.hub_top = 0.065;
  const TriangleMesh sheave_mesh = shapes::pulley(sheave);
  const Vector3d bin_size(0.2, 0.065, 0.08);
  const TriangleMesh bin_mesh = boxMesh(bin_size);
  GraspSpec bin_spec;
  bin_spec.tilts_deg = {0.0, 30.0, -30.0};
  bin_spec.slides = {0.0, 0.5, -0.5};

  const double top = bench.height;
  auto add = [&](const std::string& name, const std::string& file, const TriangleMesh& mesh,
                 const Pose& X_WO, const std::vector<Pose>& grasps) {
    spec.movables.push_back({name, meshes.add(file, mesh), X_WO, grasps, std::nullopt, ""});
  };
  // Listed innermost first: the search tries blockers in the order found,
  // which follows this order when several are found at once.
  spec.movables = {drill_item, crate_item, pulley_item, door_item};
  // The cabinet bench is left free: it is where the robot puts things down
  // first. Front left bench, beside the vise.
  add("hammer", "hammer.stl", hammer_mesh,
      restingOn(top, x_left_bench - 0.1, y_left_bench + 0.12, 0.0), hammer_grasps);
  add("mallet", "mallet.stl", mallet_mesh,
      restingOn(top, x_left_bench + 0.05, y_left_bench - 0.15, 0.0),
      makeGrasps("mallet", mallet_mesh, shapes::hammerGraspSites(mallet), hammerGrasps()));
  add("pinion", "pinion.stl", pinion_mesh, restingOn(top, x_left_bench - 0.4, y_left_bench + 0.1),
      makeGrasps("pinion", pinion_mesh, shapes::gearGraspSites(pinion), hubGrasps()));
  // Goal bench: the drill goes to its near end; a fan and a parts bin stand at
  // its far end.
  add("fan", "fan.stl", fan_mesh,
      restingOn(top, x_goal_bench - 0.65, y_goal_bench - 0.05, M_PI / 2), fan_grasps);
  add("parts_bin", "parts_bin.stl", bin_mesh,
      restingOn(top, x_goal_bench - 0.65, y_goal_bench - 0.22, 0.0),
      makeGrasps("parts_bin", bin_mesh, boxSites(bin_size), bin_spec));
  // Shelves.
  add("drill_spare", "drill.stl", drill_mesh,
      restingOn(board, x_shelf - 0.05, y_shelf_a + 0.15, 0.0), drill_grasps);
  add("sheave", "sheave.stl", sheave_mesh, restingOn(board, x_shelf - 0.08, y_shelf_a - 0.05),
      makeGrasps("sheave", sheave_mesh, shapes::pulleyGraspSites(sheave), hubGrasps()));
  add("gear", "gear.stl", gear_mesh, restingOn(board, x_shelf - 0.05, y_shelf_a - 0.22),
      gear_grasps);
  add("pulley_spare", "pulley.stl", pulley_mesh, restingOn(board, x_shelf - 0.08, y_shelf_b + 0.15),
      pulley_grasps);
  add("hammer_spare", "hammer.stl", hammer_mesh,
      restingOn(board, x_shelf - 0.1, y_shelf_b - 0.12, M_PI / 2), hammer_grasps);
  // Tool chest; one more gear on the front left bench.
  add("fan_spare", "fan.stl", fan_mesh, restingOn(chest.z(), x_chest, y_chest, 0.0), fan_grasps);
  add("gear_spare", "gear.stl", gear_mesh, restingOn(top, x_left_bench - 0.3, y_left_bench - 0.17),
      gear_grasps);

  spec.goal_object = "drill";
  spec.goal = restingOn(top, x_goal_bench + 0.5, y_goal_bench + 0.1, -M_PI / 2);
  // Laid out with the robot facing +x; turned to face +y.
  spec.X_WL = pose(Vector3d::Zero(), M_PI / 2);
  spec.start[2] = M_PI / 2;
  writeScene(scene_dir, spec);
}

// ---------------------------------------------------------------------------
// The Panda on a table (scenes/panda_table).
//
// The Panda stands on the table top (its base link resting on it, zero gap).
// At the back of the table a low backstop; against it, in reach, a can (the
// goal object) between two tall boxes, 1.5 cm from each. Every grasp is
// top-down, with the hand open (SRDF group_state "open", 3.5 cm a finger):
// jaws along x the hand and the rear finger hit the backstop, jaws along y
// the fingers go down between the can and both boxes, and the 21 cm long
// hand covers both: the two boxes must be moved before the can. The boxes
// stand 3 cm forward of the can, so that their own grasps (jaws along x)
// clear the backstop (the hand passes above it). The can goes to the front
// right of the table. Objects rest exactly on the table (zero gap) unless
// --rest-gap says otherwise.
double g_panda_table_gap = 0.0;

// The open Panda standing on a table top at height `top` (scenes/panda_table,
// scenes/panda_rearrange), panda.srdf's "ready" pose.
std::string pandaRobotYaml(double top) {
  return "robot:\n"
         "  urdf: ../common/panda_description/urdf/panda.urdf\n"
         "  srdf: ../common/panda_description/config/panda.srdf\n"
         "  gripper_state: open\n"
         "  # panda_link0 rests on the table top.\n"
         "  base_pose: {xyz: [0, 0, " +
         num(top) +
         "], rpy: [0, 0, 0]}\n"
         "  start: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]\n"
         "  end_effector: panda_hand\n"
         "  # Grasps are given for a tool z-axis approach with the jaws along x.\n"
         "  tool_frame: {xyz: [0, 0, 0.1034], rpy: [0, 0, 1.5707963267948966]}\n"
         "  gripper_links: [panda_hand, panda_leftfinger, panda_rightfinger, rsc_tool_frame]\n"
         "  approach: {axis: [0, 0, 1], length: 0.06, width: 0.03, height: 0.03}\n";
}

// The Panda's table, 1.3 x 1.1 m, its top at `top`; placed with its centre
// 0.4 m in front of the robot.
TriangleMesh pandaTable(double top) {
  shapes::BenchParams table;
  table.length = 1.3;
  table.width = 1.1;
  table.height = top;
  return shapes::workbench(table);
}

// Top-down grasps of the open Panda hand (3.5 cm a finger, panda.srdf's
// "open") of an object resting `gap` above its support, the jaws' direction
// every `yaw_step`.
std::vector<Pose> pandaTopGrasps(const std::string& name, const TriangleMesh& m, double yaw_step,
                                 double gap) {
  const shapes::JawGripper hand = shapes::pandaGripper(0.035);
  shapes::TopGraspParams p;
  p.support_z = -gap;
  p.yaw_step = yaw_step;
  std::vector<Pose> g = shapes::topDownGrasps(m, hand, p);
  std::printf("  %s: %zu top-down grasps\n", name.c_str(), g.size());
  if (g.empty()) throw InputError("rsc-make-scene-meshes", "no top-down grasp of '" + name + "'");
  return g;
}

void pandaTableScene(const fs::path& scene_dir) {
  MeshSet meshes(scene_dir);
  SceneSpec spec;
  spec.name = "panda_table";
  spec.header = {
      "The Panda on a table must bring the can to the front right of the table.",
      "The can stands against a backstop between two tall boxes: its grasps",
      "(top-down, the hand open) fit only with the jaws across the row, where",
      "the fingers and the hand reach both boxes, so both must be moved first.",
      "GENERATED by tools/scenegen/src/make_scene_meshes.cpp, meshes and grasps included;",
      "do not edit: change the generator and run",
      "  rsc-make-scene-meshes scenes --scene panda_table",
  };
  // panda.srdf's "ready".
  spec.start = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
  const double top = 0.75, gap = g_panda_table_gap;
  spec.robot_yaml = pandaRobotYaml(top);
  spec.statics.push_back(
      {"table", meshes.add("table.stl", pandaTable(top)), pose({0.4, 0.0, 0.0})});

  const double can_r = 0.029, can_h = 0.12, box_w = 0.05, box_h = 0.16, gap_side = 0.015;
  const double x_can = 0.55;
  // Backstop: 3 cm behind the can, 14 cm tall (above the can's grasps, below
  // the boxes').
  const double x_stop = x_can + can_r + 0.03;
  spec.statics.push_back(
      {"backstop", meshes.add("backstop.stl", boxFromCorners({0.0, -0.3, 0.0}, {0.02, 0.3, 0.14})),
       pose({x_stop, 0.0, top})});

  // Boxes every 90 deg (at 45 deg only a corner fits between the jaws), the
  // can every 45.
  auto grasps = [&](const std::string& name, const TriangleMesh& m, double yaw_step) {
    return pandaTopGrasps(name, m, yaw_step, gap);
  };
  const TriangleMesh can = shapes::extrude({shapes::circle(can_r, kTurnedSegments), {}}, can_h);
  const TriangleMesh box =
      boxFromCorners({-0.5 * box_w, -0.5 * box_w, 0.0}, {0.5 * box_w, 0.5 * box_w, box_h});
  const std::string can_mesh = meshes.add("can.stl", can), box_mesh = meshes.add("box.stl", box);
  const double y_box = can_r + gap_side + 0.5 * box_w, x_box = x_can - 0.03;
  const auto grasps_box = grasps("box", box, 0.5 * M_PI);
  spec.movables.push_back(
      {"box_left", box_mesh, pose({x_box, y_box, top + gap}), grasps_box, std::nullopt, ""});
  spec.movables.push_back(
      {"box_right", box_mesh, pose({x_box, -y_box, top + gap}), grasps_box, std::nullopt, ""});
  spec.movables.push_back({"can", can_mesh, pose({x_can, 0.0, top + gap}),
                           grasps("can", can, 0.25 * M_PI), std::nullopt, ""});
  spec.goal_object = "can";
  spec.goal = pose({0.35, -0.35, top + gap});
  writeScene(scene_dir, spec);
}

// ---------------------------------------------------------------------------
// Non-monotone scenes (issue #15): goals that form a cycle, so that whichever
// object moves first finds its goal taken and every plan moves some object
// twice, parking it at an intermediate placement (a buffer) first.

// Two boxes trade places in a cubicle (scenes/planar_swap). The planar arm of
// planar_cubicle; a cubicle open towards the robot (-x) just wide and deep
// enough for two 10 cm boxes side by side (3 cm from its walls, 6 cm apart),
// so it has no room for a third: the buffer is the free table outside. Only
// the grasp from the open side reaches a box in the cubicle. Boxes rest
// exactly on the table (zero gap): the arm's plane z = 0.05 is their centres'.
void planarSwapScene(const fs::path& scene_dir) {
  MeshSet meshes(scene_dir);
  SceneSpec spec;
  spec.name = "planar_swap";
  spec.header = {
      "Two boxes in a cubicle open towards the planar arm must trade places:",
      "box_a goes to box_b's place and box_b to box_a's. Each stands on the",
      "other's goal, so no plan moves each box once (monotone RSC fails), and",
      "the cubicle holds only the two: one box is parked on the free table",
      "outside and moved again (box_a out, box_b in its place, box_a in box_b's).",
      "Boxes rest exactly on the table; the arm moves in their plane (z = 0.05).",
      "GENERATED by tools/scenegen/src/make_scene_meshes.cpp, meshes included;",
      "do not edit: change the generator and run",
      "  rsc-make-scene-meshes scenes --scene planar_swap",
  };
  spec.start = {-1.2, 0.5, 0.5};
  spec.robot_yaml =
      "robot:\n"
      "  urdf: ../planar_cubicle/robot/planar3.urdf\n"
      "  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n"
      "  start: [-1.2, 0.5, 0.5]\n"
      "  end_effector: tool\n"
      "  gripper_links: [link3, tool]\n"
      "  approach: {axis: [1, 0, 0], length: 0.06, width: 0.03, height: 0.03}\n";

  // Table slab as planar_cubicle's: top at z = 0.
  spec.statics.push_back(
      {"table", meshes.add("table.stl", boxFromCorners({-1.0, -1.2, -0.05}, {1.4, 1.2, 0.0})),
       Pose::Identity()});
  const double box = 0.1, x_box = 0.9, y_box = 0.08, wall = 0.05, clear = 0.03, height = 0.15;
  const double x_back = x_box + 0.5 * box + clear, y_in = y_box + 0.5 * box + clear;
  // Its side walls reach 3 cm in front of the boxes: the slots are short
  // corridors (a box is carried into one beside the other box).
  const double x_open = x_box - 0.5 * box - 0.03;
  TriangleMesh cubicle;
  cubicle.append(boxFromCorners({x_back, -y_in - wall, 0.0}, {x_back + wall, y_in + wall, height}));
  cubicle.append(boxFromCorners({x_open, y_in, 0.0}, {x_back, y_in + wall, height}));
  cubicle.append(boxFromCorners({x_open, -y_in - wall, 0.0}, {x_back, -y_in, height}));
  spec.statics.push_back({"cubicle", meshes.add("cubicle.stl", cubicle), Pose::Identity()});

  // From each side, the tool (its x-axis the approach) 1 cm off the face, in
  // the box's mid-plane.
  std::vector<Pose> grasps;
  for (int k = 0; k < 4; ++k) {
    const double yaw = 0.5 * M_PI * k;
    grasps.push_back(pose({-0.06 * std::cos(yaw), -0.06 * std::sin(yaw), 0.0}, yaw));
  }
  const std::string mesh = meshes.add("box.stl", makeBox({box, box, box}));
  const Pose place_a = pose({x_box, y_box, 0.5 * box}), place_b = pose({x_box, -y_box, 0.5 * box});
  spec.movables.push_back({"box_a", mesh, place_a, grasps, std::nullopt, "left, +y"});
  spec.movables.push_back({"box_b", mesh, place_b, grasps, std::nullopt, "right, -y"});
  spec.goals = {{"box_a", place_b}, {"box_b", place_a}};
  writeScene(scene_dir, spec);
}

// Three objects trade places on the Panda's table (scenes/panda_rearrange): a
// can, a tall box and a low block stand in a row across the table 18 cm
// apart, each on the next one's goal (can -> the box's spot, box -> the
// block's, block -> the can's: a 3-cycle). The first object moved must be
// parked on the free table (in front of the row or beside it) and moved again.
// Grasps top-down with the hand open, as in panda_table; objects rest exactly
// on the table (zero gap).
void pandaRearrangeScene(const fs::path& scene_dir) {
  MeshSet meshes(scene_dir);
  SceneSpec spec;
  spec.name = "panda_rearrange";
  spec.header = {
      "The Panda must rotate three objects standing in a row across the table:",
      "the can goes to the box's spot, the box to the block's and the block to",
      "the can's. Each stands on another's goal, so whichever moves first must",
      "be parked on the free table (in front of the row or beside it) and moved",
      "again: no plan moves each object once.",
      "GENERATED by tools/scenegen/src/make_scene_meshes.cpp, meshes and grasps included;",
      "do not edit: change the generator and run",
      "  rsc-make-scene-meshes scenes --scene panda_rearrange",
  };
  spec.start = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};
  const double top = 0.75;
  spec.robot_yaml = pandaRobotYaml(top);
  spec.statics.push_back(
      {"table", meshes.add("table.stl", pandaTable(top)), pose({0.4, 0.0, 0.0})});

  const double can_r = 0.029, can_h = 0.12, x_row = 0.5, y_spot = 0.18;
  const Vector3d box_size(0.05, 0.05, 0.16), block_size(0.08, 0.045, 0.09);
  const TriangleMesh can = shapes::extrude({shapes::circle(can_r, kTurnedSegments), {}}, can_h);
  const TriangleMesh box = boxMesh(box_size), block = boxMesh(block_size);
  // The can's spot (left), the box's (middle, turned) and the block's (right).
  const Pose spot_can = pose({x_row, y_spot, top}), spot_box = pose({x_row, 0.0, top}, 0.3),
             spot_block = pose({x_row, -y_spot, top});
  // The can every 45 deg, the boxes every 90 (the block only across its
  // narrow side: the other is wider than the open hand).
  spec.movables.push_back({"can", meshes.add("can.stl", can), spot_can,
                           pandaTopGrasps("can", can, 0.25 * M_PI, 0.0), std::nullopt, ""});
  spec.movables.push_back({"box", meshes.add("box.stl", box), spot_box,
                           pandaTopGrasps("box", box, 0.5 * M_PI, 0.0), std::nullopt, ""});
  spec.movables.push_back({"block", meshes.add("block.stl", block), spot_block,
                           pandaTopGrasps("block", block, 0.5 * M_PI, 0.0), std::nullopt, ""});
  spec.goals = {{"can", spot_box}, {"box", spot_block}, {"block", spot_can}};
  writeScene(scene_dir, spec);
}

// ---------------------------------------------------------------------------
// Robots as their users have them (issue 27): the upstream descriptions in
// the scene folder (robot/), unchanged; only the furniture and the objects are
// generated here.

// Side grasps of an upright object (O: z up, resting on z = 0) by a parallel
// jaw gripper whose tool frame has +z the approach and +x the jaw direction:
// the approach horizontal, from the robot's side (+x of the world, when the
// object is not turned), within +-max_yaw of it, at each of `heights`, each
// also rolled half a turn about the approach.
std::vector<Pose> sideGrasps(const std::vector<double>& heights, double max_yaw, int yaw_steps) {
  std::vector<Pose> grasps;
  for (double h : heights) {
    for (int k = 0; k < yaw_steps; ++k) {
      const double a = yaw_steps == 1 ? 0.0 : -max_yaw + 2.0 * max_yaw * k / (yaw_steps - 1);
      for (int flip = 0; flip < 2; ++flip) {
        const Vector3d z(std::cos(a), std::sin(a), 0.0);  // approach: away from the robot
        Vector3d x(-std::sin(a), std::cos(a), 0.0);       // jaws: horizontal, across
        if (flip) x = -x;
        Pose X = Pose::Identity();
        X.linear().col(0) = x;
        X.linear().col(1) = z.cross(x);
        X.linear().col(2) = z;
        X.translation() = Vector3d(0, 0, h);
        grasps.push_back(X);
      }
    }
  }
  return grasps;
}

// A shelf unit open towards -x: bottom board at `board` (its top), a top board
// `clearance` above it, side walls and a back wall; x from 0 (front) to depth.
TriangleMesh shelfUnit(double depth, double width, double board, double clearance) {
  const double t = 0.02, hw = 0.5 * width;
  TriangleMesh m = boxFromCorners({0.0, -hw, 0.0}, {depth, hw, board});  // cabinet under the board
  m.append(boxFromCorners({0.0, -hw, board + clearance}, {depth, hw, board + clearance + t}));
  m.append(boxFromCorners({0.0, -hw - t, 0.0}, {depth, -hw, board + clearance + t}));
  m.append(boxFromCorners({0.0, hw, 0.0}, {depth, hw + t, board + clearance + t}));
  m.append(boxFromCorners({depth, -hw - t, 0.0}, {depth + t, hw + t, board + clearance + t}));
  return m;
}

// The VAMP UR5 with its Robotiq 85 (open, fingers fixed) on its 0.9144 m
// pedestal takes a can from the back of a shelf: two cans stand in front of
// it, so close together that the hand passes between them nowhere; every
// grasp of the target comes from the front (within 30 deg), so both must be
// moved first. The target goes to the shelf's right end.
void ur5ShelfScene(const fs::path& scene_dir) {
  MeshSet meshes(scene_dir);
  SceneSpec spec;
  spec.name = "ur5_shelf";
  spec.header = {
      "The UR5 with a Robotiq 85 hand (KavrakiLab/vamp resources/ur5, Apache-2.0:",
      "robot/LICENSE.txt; URDF, SRDF and collision meshes unchanged) must take the",
      "can from the back of the shelf: two cans stand in front of it, closer",
      "together than the open hand is wide, and it is grasped from the front only.",
      "GENERATED by tools/scenegen/src/make_scene_meshes.cpp, meshes and grasps included;",
      "do not edit: change the generator and run",
      "  rsc-make-scene-meshes scenes --scene ur5_shelf",
  };
  spec.robot_yaml =
      "robot:\n"
      "  urdf: robot/ur5.urdf\n"
      "  srdf: robot/ur5.srdf\n"
      "  # The SRDF's planning group; its end_effector (ee_link) is replaced by the\n"
      "  # hand's base link, the grasp frame between the finger pads (jaws along x).\n"
      "  group: manipulator\n"
      "  end_effector: robotiq_85_base_link\n"
      "  tool_frame: {xyz: [0, 0, 0.14], rpy: [0, 0, 0]}\n"
      "  gripper_links: [robotiq_85_base_link, robotiq_85_left_knuckle_link, "
      "robotiq_85_left_finger_link,\n"
      "                  robotiq_85_left_inner_knuckle_link, robotiq_85_left_finger_tip_link,\n"
      "                  robotiq_85_right_knuckle_link, robotiq_85_right_finger_link,\n"
      "                  robotiq_85_right_inner_knuckle_link, robotiq_85_right_finger_tip_link, "
      "rsc_tool_frame]\n"
      "  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n"
      "  start: [0, -1.57, 1.2, -1.2, -1.57, 0]\n"
      "  approach: {axis: [0, 0, 1], length: 0.08, width: 0.03, height: 0.03}\n";
  const double board = 0.8, clearance = 0.6, x_front = 0.42, depth = 0.35, width = 1.2;
  spec.statics.push_back({"shelf",
                          meshes.add("shelf.stl", shelfUnit(depth, width, board, clearance)),
                          pose({x_front, 0.0, 0.0})});
  const double can_r = 0.03, can_h = 0.2;
  const TriangleMesh can = shapes::extrude({shapes::circle(can_r, kTurnedSegments), {}}, can_h);
  const std::string can_mesh = meshes.add("can.stl", can);
  const std::vector<Pose> grasps = sideGrasps({0.12}, 30.0 * M_PI / 180.0, 5);
  const double x_target = x_front + 0.17, x_block = x_front + 0.06, y_block = 0.075;
  spec.movables.push_back({"can_left", can_mesh, pose({x_block, y_block, board}), grasps,
                           std::nullopt, "in front of the target, left"});
  spec.movables.push_back({"can_right", can_mesh, pose({x_block, -y_block, board}), grasps,
                           std::nullopt, "in front of the target, right"});
  spec.movables.push_back({"target", can_mesh, pose({x_target, 0.0, board}), grasps, std::nullopt,
                           "the goal object, at the back of the shelf"});
  spec.goal_object = "target";
  spec.goal = pose({x_front + 0.1, -0.33, board});
  writeScene(scene_dir, spec);
}

// MoveIt's PR2 (moveit_resources pr2_description, BSD; URDF and SRDF
// unchanged) plans with the SRDF's groups base and right_arm: the planar
// virtual joint world_joint moves the base within robot.base_bounds. The
// target can stands at the back of a kitchen counter 1.9 m in front of the
// robot, far out of the arm's reach from the start, behind two cans; the
// other arm is tucked and held (joint_values), the torso held up.
void pr2KitchenScene(const fs::path& scene_dir) {
  MeshSet meshes(scene_dir);
  SceneSpec spec;
  spec.name = "pr2_kitchen";
  spec.header = {
      "MoveIt's PR2 (moveit_resources pr2_description, BSD: robot/LICENSE.md; URDF",
      "and SRDF unchanged, collision meshes only) must take the can from the back",
      "of the kitchen counter, out of reach from where it starts: its base moves",
      "(the SRDF's planar virtual joint, within base_bounds). Two cans stand in",
      "front of the target, closer together than the open gripper is wide.",
      "GENERATED by tools/scenegen/src/make_scene_meshes.cpp, meshes and grasps included;",
      "do not edit: change the generator and run",
      "  rsc-make-scene-meshes scenes --scene pr2_kitchen",
  };
  spec.robot_yaml =
      "robot:\n"
      "  urdf: robot/urdf/robot.xml\n"
      "  srdf: robot/srdf/robot.xml\n"
      "  # The SRDF's groups, united: base (the planar virtual joint world_joint,\n"
      "  # planned as world_joint/x, /y, /theta) and right_arm (7 joints); the end\n"
      "  # effector is the SRDF's r_end_effector (parent link r_wrist_roll_link,\n"
      "  # gripper links from its group). Every other joint is held.\n"
      "  group: [base, right_arm]\n"
      "  base_bounds: {x: [-0.5, 1.8], y: [-1.0, 1.0], theta: [-3.14159, 3.14159]}\n"
      "  # The grasp frame r_gripper_tool_frame (18 cm along the wrist's x), z the\n"
      "  # approach, x the direction the jaws close along.\n"
      "  tool_frame: {xyz: [0.18, 0, 0], rpy: [1.5707963267948966, 0, 1.5707963267948966]}\n"
      "  # Torso up, the left arm folded at the robot's left side, the gripper open.\n"
      "  joint_values: {torso_lift_joint: 0.2, l_shoulder_pan_joint: 1.5, l_elbow_flex_joint: "
      "-1.8,\n"
      "                 l_wrist_flex_joint: -0.5, r_gripper_l_finger_joint: 0.5}\n"
      "  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n"
      "  # Base at the origin facing the counter (+x), the right arm folded at its right side.\n"
      "  start: [0, 0, 0, -1.5, 0, 0, -1.8, 0, -0.5, 0]\n"
      "  approach: {axis: [0, 0, 1], length: 0.08, width: 0.03, height: 0.03}\n";
  const double top = 0.85, x_counter = 1.9, depth = 0.6, width = 1.6;
  spec.statics.push_back({"counter",
                          meshes.add("counter.stl", boxFromCorners({0.0, -0.5 * width, 0.0},
                                                                   {depth, 0.5 * width, top})),
                          pose({x_counter, 0.0, 0.0})});
  spec.statics.push_back(
      {"wall",
       meshes.add("wall.stl", boxFromCorners({0.0, -0.5 * width, 0.0}, {0.05, 0.5 * width, 1.6})),
       pose({x_counter + depth, 0.0, 0.0})});
  const double can_r = 0.03, can_h = 0.14;
  const TriangleMesh can = shapes::extrude({shapes::circle(can_r, kTurnedSegments), {}}, can_h);
  const std::string can_mesh = meshes.add("can.stl", can);
  const std::vector<Pose> grasps = sideGrasps({0.06, 0.08}, 30.0 * M_PI / 180.0, 5);
  const double x_target = x_counter + 0.25, x_block = x_counter + 0.12, y_block = 0.075;
  spec.movables.push_back({"can_left", can_mesh, pose({x_block, y_block, top}), grasps,
                           std::nullopt, "in front of the target, left"});
  spec.movables.push_back({"can_right", can_mesh, pose({x_block, -y_block, top}), grasps,
                           std::nullopt, "in front of the target, right"});
  spec.movables.push_back({"target", can_mesh, pose({x_target, 0.0, top}), grasps, std::nullopt,
                           "the goal object, at the back of the counter"});
  spec.goal_object = "target";
  spec.goal = pose({x_counter + 0.12, -0.45, top});
  writeScene(scene_dir, spec);
}

}  // namespace
}  // namespace rsc

int main(int argc, char** argv) {
  CLI::App app{"Writes the generated meshes (and 3D scene files) of the shipped scenes."};
  std::string scenes_dir = "scenes";
  std::string only;
  app.add_option("SCENES_DIR", scenes_dir, "the scenes/ folder")->capture_default_str();
  app.add_option("--scene", only, "only this scene");
  app.add_flag("-v,--verbose", rsc::g_verbose,
               "print every candidate grasp and why it was dropped");
  app.add_option("--rest-gap", rsc::g_panda_table_gap,
                 "panda_table: objects rest this far above the table (metres; default 0, resting "
                 "exactly on it)");
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;

  const std::map<std::string, std::function<void(const fs::path&)>> generators = {
      {"planar_cubicle", rsc::planarCubicle}, {"tools", rsc::toolsScene},
      {"workshop", rsc::workshopScene},       {"panda_table", rsc::pandaTableScene},
      {"planar_swap", rsc::planarSwapScene},  {"panda_rearrange", rsc::pandaRearrangeScene},
      {"ur5_shelf", rsc::ur5ShelfScene},      {"pr2_kitchen", rsc::pr2KitchenScene},
  };
  if (!only.empty() && !generators.count(only)) {
    std::fprintf(stderr, "rsc-make-scene-meshes: unknown scene '%s'\n", only.c_str());
    return rsc::kExitBadInput;
  }
  return rsc::cli::run("rsc-make-scene-meshes", [&] {
    for (const auto& [name, gen] : generators) {
      if (!only.empty() && only != name) continue;
      std::printf("%s:\n", name.c_str());
      gen(fs::path(scenes_dir) / name);
    }
    return int{rsc::kExitOk};
  });
}
