// The crowd family (issue 25), by construction:
//
// - The Panda stands on the table of scenes/panda_table (1.3 x 1.1 m, top at
//   0.75 m), open hand, tool frame and approach as there.
// - The target, a 6.4 cm x 12 cm can, stands at (0.5, 0) on the table. Its
//   only grasps are two side grasps: the hand horizontal at 6.5 cm above the
//   table, approaching along +x (away from the robot), the jaws across (+-y).
//   The 21 cm wide hand, its fingers and link7 (rigid with the hand) sweep a
//   corridor from the can towards the robot.
// - The crowd: k objects on the cells of rows -2..1 (x, negative towards the
//   robot) by columns -4..4 (y) around the target, the k cells nearest the
//   target (ties in a seeded order). Each cell holds a can (diameter 6.2-6.4
//   cm) or a box (6.2-6.4 cm along x, 4.8-6.4 cm along y), half and half at
//   random, all 12 cm tall, resting on the table at zero gap. Rows are 6.4 cm
//   + 2.6-2.8 cm apart, so the gap between objects of neighbouring rows is
//   2.6-3.0 cm; along a row the gap to the next object is drawn from
//   1.5-3.0 cm, except that beside the target a box stands 1.5-2.3 cm and a
//   can 2.7-3.0 cm from it, and that in front of it column +-2 stands at
//   least 11 cm from the axis (clear of the hand's 21 cm): so that each object
//   clearly is or is not in the corridor (check 1). Nothing stands in front
//   of row -2, beside column +-4 or behind row 1: the free table in front and
//   on both sides takes the placements.
// - Crowd objects are grasped from above (top_grasps.h, the Panda hand open,
//   jaws every 90 deg for boxes and 45 deg for cans), high enough that only
//   the slim finger pads (not the wider finger roots) go down between the
//   objects: a finger then fits a gap of about 2.5 cm, so the jaws along x
//   reach down into the row gaps.
// - The target goes to the free table at the front right, at (0.17, -0.45),
//   turned to face away from the robot (its side grasps reached radially).
//
// The minimum number of moves (x-min-moves) is |N| + 1, the target included
// (as rsc-plan counts objects_moved), where N, the corridor, is the set of
// crowd objects that the rigid gripper (link7, hand, fingers) meets with
// exact geometry at every side grasp of the target, at the grasp or on its
// straight approach. Every valid plan grasps the target by one of its grasps
// after the straight approach (DESIGN.md), so it moves every object of N
// first: |N| + 1 is a lower bound. The generator checks, with the project's
// collision world, that it is also enough, and draws the layout again when
// a check fails:
//  1. a side grasp of the target is blocked by N alone, and the blocking sets
//     are the same at 4 mm clearance as with exact geometry (no object is
//     within 4 mm of the gripper without touching it: the sets do not depend
//     on a planner's small clearance);
//  2. taking N away outermost first (smallest x first), each object of N has
//     a top grasp whose gripper and straight approach are 2 mm clear of
//     every object still standing;
//  3. every crowd object has such a top grasp once the crowd objects farther
//     from the target are gone;
//  4. the target at its goal pose touches no crowd object and has a side
//     grasp there that is 2 mm clear of them.
// What the checks do not cover: the arm beyond the rigid gripper (link6 and
// up, whose pose at a grasp depends on the inverse kinematics) and the carry
// from the grasp to the goal. So |N| + 1 is proven a lower bound and proven
// enough for the gripper; that it is enough for the whole arm is measured:
// crowd_k08 (seed 1) is solved by rsc-plan --padding 0.002 with exactly 6 =
// |N| + 1 moves; with its corridor taken away, crowd_k16 (seed 1) is solved
// moving the target alone (seeds 2, 4, 5 of 1-6), so 9 = |N| + 1 moves do; for
// crowd_k32 (seed 1) no such plan was found (with the corridor taken away,
// rsc-plan still moved 7-18 more objects, seeds 1-6, mostly the block of columns -2, -3
// on the goal's side: probably the carry out of the corridor by the folded arm).
#include "rsc/scenegen/crowd.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <system_error>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/scenegen/shapes.h"
#include "rsc/scenegen/top_grasps.h"

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace rsc::crowd {
namespace {

constexpr double kTop = 0.75;  // table top
constexpr double kTargetX = 0.5;
constexpr double kTargetDiameter = 0.064;
constexpr double kHeight = 0.12;       // every object
constexpr double kSideGraspZ = 0.065;  // the target's side grasps above the table
constexpr double kRowGapMin = 0.026, kRowGapMax = 0.028;        // plus up to 2 mm from the sizes
constexpr double kGapMin = 0.015, kGapMax = 0.030;              // along a row
constexpr double kCanBesideMin = 0.027, kBoxBesideMax = 0.023;  // gaps beside the target
constexpr double kHandClear = 0.110;  // column +-2 in front: this far from the axis, at least
constexpr double kGoalX = 0.17, kGoalY = -0.45;
constexpr int kRowMin = -2, kRowMax = 1, kColMax = 4;
constexpr int kSegments = 32;  // cans: 32-gon prisms
constexpr int kAttempts = 200;

std::string num(double v, int digits = 5) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string poseYaml(const Pose& X) {
  const Vector3d t = X.translation(), rpy = rpyFromRotation(X.linear());
  return "{xyz: [" + num(t.x()) + ", " + num(t.y()) + ", " + num(t.z()) + "], rpy: [" +
         num(rpy.x(), 6) + ", " + num(rpy.y(), 6) + ", " + num(rpy.z(), 6) + "]}";
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

struct Item {
  std::string name;
  bool can = true;
  double ex = 0, ey = 0;  // footprint along x and y (a can: its diameter)
  double x = 0, y = 0;
  int row = 0, col = 0;
};

struct Layout {
  Item target;
  std::vector<Item> crowd;  // nearest the target first
};

Layout drawLayout(int k, std::mt19937_64& rng) {
  struct Cell {
    int row, col;
    double d2, tie;
  };
  std::vector<Cell> cells;
  for (int r = kRowMin; r <= kRowMax; ++r)
    for (int c = -kColMax; c <= kColMax; ++c)
      if (r != 0 || c != 0) cells.push_back({r, c, double(r * r + c * c), uniform01(rng)});
  std::sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return a.d2 != b.d2 ? a.d2 < b.d2 : a.tie < b.tie;
  });
  cells.resize(static_cast<std::size_t>(k));

  Layout L;
  L.target = {"target", true, kTargetDiameter, kTargetDiameter, kTargetX, 0.0, 0, 0};
  std::map<std::pair<int, int>, Item> grid;
  grid[{0, 0}] = L.target;
  for (const Cell& c : cells) {
    Item it;
    it.row = c.row;
    it.col = c.col;
    it.can = uniform01(rng) < 0.5;
    it.ex = uniform(rng, 0.062, 0.064);
    it.ey = it.can ? it.ex : uniform(rng, 0.048, 0.064);
    grid[{c.row, c.col}] = it;
  }
  // Row lines: 6.4 cm plus the row gap apart.
  std::map<int, double> row_x{{0, kTargetX}};
  for (int r = -1; r >= kRowMin; --r)
    row_x[r] = row_x[r + 1] - kTargetDiameter - uniform(rng, kRowGapMin, kRowGapMax);
  for (int r = 1; r <= kRowMax; ++r)
    row_x[r] = row_x[r - 1] + kTargetDiameter + uniform(rng, kRowGapMin, kRowGapMax);
  // Along each row outwards from column 0 (always taken before its
  // neighbours), each object a drawn gap beyond the previous one.
  for (int r = kRowMin; r <= kRowMax; ++r) {
    if (!grid.count({r, 0})) continue;
    grid[{r, 0}].x = row_x[r];
    grid[{r, 0}].y = 0.0;
    for (int side : {1, -1}) {
      for (int c = 1; c <= kColMax && grid.count({r, side * c}); ++c) {
        const Item& prev = grid[{r, side * (c - 1)}];
        Item& it = grid[{r, side * c}];
        it.x = row_x[r];
        double gap = uniform(rng, kGapMin, kGapMax);
        // Clear-cut corridor membership (checked exactly afterwards): beside
        // the target a box stands close enough for the finger roots to meet
        // it and a can far enough for the fingers to pass it; in the rows in
        // front, column +-2 stands clear of the hand's 21 cm width.
        if (r == 0 && c == 1)
          gap =
              it.can ? uniform(rng, kCanBesideMin, kGapMax) : uniform(rng, kGapMin, kBoxBesideMax);
        if (r < 0 && c == 2) gap = std::max(gap, kHandClear - (std::abs(prev.y) + 0.5 * prev.ey));
        it.y = prev.y + side * (0.5 * prev.ey + gap + 0.5 * it.ey);
      }
    }
  }
  int n_can = 0, n_box = 0;
  for (const Cell& c : cells) {
    Item it = grid[{c.row, c.col}];
    char name[32];
    std::snprintf(name, sizeof name, "%s_%02d", it.can ? "can" : "box", it.can ? ++n_can : ++n_box);
    it.name = name;
    L.crowd.push_back(it);
  }
  return L;
}

TriangleMesh itemMesh(const Item& it) {
  if (it.can) return shapes::extrude({shapes::circle(0.5 * it.ex, kSegments), {}}, kHeight);
  return shapes::boxFromCorners({-0.5 * it.ex, -0.5 * it.ey, 0.0},
                                {0.5 * it.ex, 0.5 * it.ey, kHeight});
}

// Top-down grasps of the open Panda hand (3.5 cm a finger): the palm 3 cm
// above the object's top, so that the wide roots of the fingers stay above
// the neighbours' tops (all objects are as tall) and only the 1.8 cm pads
// reach down, 1.6 cm along the object's sides.
std::vector<Pose> topGrasps(const Item& it, const TriangleMesh& mesh) {
  shapes::TopGraspParams p;
  p.palm_clearance = 0.03;
  p.side_clearance = 0.0025;
  p.yaw_step = it.can ? 0.25 * M_PI : 0.5 * M_PI;
  std::vector<Pose> g = shapes::topDownGrasps(mesh, shapes::pandaGripper(0.035), p);
  if (g.empty()) throw std::logic_error("crowd: no top-down grasp of '" + it.name + "'");
  return g;
}

// The target's side grasps (object frame): the tool frame on the can's axis
// at kSideGraspZ, its z axis (the approach) along the object's +x, its x axis
// (the jaws) along +-y.
std::vector<Pose> sideGrasps() {
  std::vector<Pose> out;
  for (double s : {1.0, -1.0}) {
    Pose X = Pose::Identity();
    Eigen::Matrix3d R;
    R.col(0) = Vector3d(0, s, 0);
    R.col(2) = Vector3d(1, 0, 0);
    R.col(1) = R.col(2).cross(R.col(0));
    X.linear() = R;
    X.translation() = Vector3d(0, 0, kSideGraspZ);
    out.push_back(X);
  }
  return out;
}

Pose atXY(double x, double y, double yaw = 0.0) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Vector3d(x, y, kTop);
  return X;
}

std::string graspsYaml(const std::vector<Pose>& grasps) {
  std::string s = "    grasps:\n";
  for (const Pose& g : grasps) s += "      - " + poseYaml(g) + "\n";
  return s;
}

// Copies the files of `from` missing under `to` (nothing is overwritten).
void copyMissing(const fs::path& from, const fs::path& to) {
  if (!fs::is_directory(from))
    throw InputError(from.string(), "the Panda description folder (--panda) does not exist");
  if (fs::exists(to) && fs::equivalent(from, to)) return;
  for (const auto& e : fs::recursive_directory_iterator(from)) {
    if (!e.is_regular_file()) continue;
    const fs::path dst = to / fs::relative(e.path(), from);
    if (fs::exists(dst)) continue;
    fs::create_directories(dst.parent_path());
    writeFileAtomically(dst, readInputFile(e.path(), "Panda description file"));
  }
}

struct Draft {
  Layout layout;
  std::string yaml_body;  // from `robot:` on
  std::vector<std::pair<std::string, TriangleMesh>> meshes;
};

Draft makeDraft(const Layout& L) {
  Draft d;
  std::ostringstream y;
  y << "robot:\n"
       "  urdf: ../common/panda_description/urdf/panda.urdf\n"
       "  srdf: ../common/panda_description/config/panda.srdf\n"
       "  gripper_state: open\n"
       "  # panda_link0 rests on the table top.\n"
       "  base_pose: {xyz: [0, 0, "
    << num(kTop, 4)
    << "], rpy: [0, 0, 0]}\n"
       "  start: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]\n"
       "  end_effector: panda_hand\n"
       "  # Grasps are given for a tool z-axis approach with the jaws along x.\n"
       "  tool_frame: {xyz: [0, 0, 0.1034], rpy: [0, 0, 1.5707963267948966]}\n"
       "  gripper_links: [panda_hand, panda_leftfinger, panda_rightfinger, rsc_tool_frame]\n"
       "  approach: {axis: [0, 0, 1], length: 0.06, width: 0.03, height: 0.03}\n";
  shapes::BenchParams table;
  table.length = 1.3;
  table.width = 1.1;
  table.height = kTop;
  d.meshes.push_back({"table.stl", shapes::workbench(table)});
  y << "static:\n"
       "  - {name: table, mesh: meshes/table.stl, pose: {xyz: [0.4000, 0.0000, 0.0000], rpy: [0, "
       "0, 0]}}\n";
  y << "movable:\n";
  const TriangleMesh target_mesh = itemMesh(L.target);
  d.meshes.push_back({"target.stl", target_mesh});
  y << "  - name: target   # side grasps only, along the corridor (+x)\n"
       "    mesh: meshes/target.stl\n"
       "    pose: "
    << poseYaml(atXY(L.target.x, L.target.y)) << "\n"
    << graspsYaml(sideGrasps());
  for (const Item& it : L.crowd) {
    const TriangleMesh m = itemMesh(it);
    d.meshes.push_back({it.name + ".stl", m});
    char role[96];
    std::snprintf(role, sizeof role, "   # row %d, column %d, %.1f x %.1f cm", it.row, it.col,
                  100 * it.ex, 100 * it.ey);
    y << "  - name: " << it.name << role << "\n"
      << "    mesh: meshes/" << it.name << ".stl\n"
      << "    pose: " << poseYaml(atXY(it.x, it.y)) << "\n"
      << graspsYaml(topGrasps(it, m));
  }
  y << "goal:\n"
       "  object: target\n"
       "  pose: "
    << poseYaml(atXY(kGoalX, kGoalY, std::atan2(kGoalY, kGoalX))) << "\n";
  d.yaml_body = y.str();
  d.layout = L;
  return d;
}

void writeDraft(const fs::path& dir, const Draft& d, const std::string& head) {
  fs::create_directories(dir / "meshes");
  for (const auto& [name, mesh] : d.meshes) writeBinaryStl(dir / "meshes" / name, mesh);
  writeFileAtomically(dir / "scene.yaml", head + d.yaml_body);
}

std::vector<int> allBut(int n, const std::set<int>& gone) {
  std::vector<int> v;
  for (int i = 0; i < n; ++i)
    if (!gone.count(i)) v.push_back(i);
  return v;
}

bool hasFreeGrasp(const Scene& s, const CollisionWorld& w, const RigidGripper& g, int o,
                  const std::vector<int>& present) {
  for (int i = 0; i < static_cast<int>(s.movables[o].grasps.size()); ++i)
    if (graspBlockers(s, w, g, o, i, present).empty()) return true;
  return false;
}

// The checks of the file comment; empty when they pass, else what failed.
// Fills `corridor` (indices into scene.movables, outermost first).
std::string checkConstruction(const Scene& s, std::vector<int>& corridor) {
  const int n = static_cast<int>(s.movables.size());
  const int target = s.movableIndex("target");
  const RigidGripper g = rigidGripper(s);
  CollisionWorld exact(s, 0.0), loose(s, 0.004), tight(s, 0.002);
  const std::vector<int> all = allBut(n, {});
  // 1. The corridor.
  std::vector<std::vector<int>> blocked;
  for (int i = 0; i < static_cast<int>(s.movables[target].grasps.size()); ++i) {
    blocked.push_back(graspBlockers(s, exact, g, target, i, all));
    for (int o : graspBlockers(s, loose, g, target, i, all))
      if (!std::binary_search(blocked.back().begin(), blocked.back().end(), o))
        return "'" + s.movables[o].name + "' is within 4 mm of the target's side grasp " +
               std::to_string(i) + " without touching it";
  }
  std::vector<int> N = blocked[0];
  for (const auto& b : blocked) {
    std::vector<int> both;
    std::set_intersection(N.begin(), N.end(), b.begin(), b.end(), std::back_inserter(both));
    N = both;
  }
  if (std::none_of(blocked.begin(), blocked.end(),
                   [&](const std::vector<int>& b) { return b == N; }))
    return "no side grasp of the target is blocked by the corridor alone";
  // 2. The corridor, outermost first.
  corridor = N;
  std::stable_sort(corridor.begin(), corridor.end(), [&](int a, int b) {
    return s.movables[a].X_WO.translation().x() < s.movables[b].X_WO.translation().x() - 1e-9;
  });
  std::set<int> gone;
  for (int o : corridor) {
    if (!hasFreeGrasp(s, tight, g, o, allBut(n, gone)))
      return "corridor object '" + s.movables[o].name +
             "' has no free top grasp once the ones before it are gone";
    gone.insert(o);
  }
  // 3. Every crowd object, once those farther from the target are gone.
  const Vector3d p_t = s.movables[target].X_WO.translation();
  auto dist = [&](int o) { return (s.movables[o].X_WO.translation() - p_t).head<2>().norm(); };
  for (int o = 0; o < n; ++o) {
    if (o == target) continue;
    std::set<int> outer;
    for (int q = 0; q < n; ++q)
      if (q != target && dist(q) > dist(o) + 1e-9) outer.insert(q);
    if (!hasFreeGrasp(s, tight, g, o, allBut(n, outer)))
      return "'" + s.movables[o].name +
             "' has no free top grasp once its outer neighbours are gone";
  }
  // 4. The goal.
  CollisionWorld at_goal(s, 0.002);
  at_goal.setObjectPose(target, s.goals.at(0).X_WO);
  ObjectQuery oq;
  oq.statics = false;
  oq.movables = allBut(n, {target});
  if (at_goal.objectInCollision(target, s.goals[0].X_WO, oq))
    return "the goal pose touches a crowd object";
  if (!hasFreeGrasp(s, at_goal, g, target, all))
    return "no side grasp of the target is free at its goal pose";
  return {};
}

std::string header(int k, std::uint64_t seed, const Layout& L, int min_moves,
                   const std::vector<std::string>& corridor) {
  int cans = 0;
  for (const Item& it : L.crowd) cans += it.can ? 1 : 0;
  std::ostringstream h;
  h << "# GENERATED by rsc-make-clutter --crowd (tools/scenegen/src/crowd.cpp); regenerate rather "
       "than "
       "edit.\n"
       "# The Panda on a table must take the can 'target' to the free table at its front right. "
       "The\n"
       "# target stands in a crowd of "
    << k << " objects (" << cans << " cans, " << k - cans
    << " boxes, all 12 cm tall, resting on the table):\n"
       "# rows 6.4 cm + 2.6-2.8 cm apart along x, gaps of 1.5-3 cm along a row. Its only grasps\n"
       "# are from the side, the hand coming in horizontally along +x, so the objects that the\n"
       "# hand, its fingers and link7 meet at those grasps or on their straight approach (the\n"
       "# corridor) must be moved first; each crowd object can be grasped from above (the hand\n"
       "# open, its finger pads in the gaps) once the objects farther out are gone.\n"
       "# x-min-moves = the corridor + the target: every valid plan moves at least these, and the\n"
       "# generator checked with exact geometry that they are enough for the hand and link7 (not\n"
       "# for the rest of the arm nor for the carry to the goal).\n"
       "# Corridor, outermost first:";
  for (const auto& c : corridor) h << " " << c;
  h << "\n";
  h << "name: " << sceneName(k) << "\n";
  h << "x-generator: \"rsc-make-clutter OUT_DIR --crowd --k " << k << " --seed " << seed << "\"\n";
  h << "x-min-moves: " << min_moves << "\n";
  h << "x-crowd: {k: " << k << ", seed: " << seed << ", corridor: " << corridor.size() << "}\n";
  return h.str();
}

}  // namespace

std::string sceneName(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "crowd_k%02d", k);
  return buf;
}

RigidGripper rigidGripper(const Scene& scene) {
  const RobotModel& robot = scene.robot_model;
  const Eigen::VectorXd q0 = scene.robot.start;
  Eigen::VectorXd q1 = q0;
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  for (int i = 0; i < q1.size(); ++i)
    q1[i] = std::clamp(q1[i] + 0.3 * (i % 2 ? -1 : 1), lo[i], hi[i]);
  std::vector<Pose> A, B;
  robot.forwardKinematics(q0, A);
  robot.forwardKinematics(q1, B);
  const int ee = robot.endEffector();
  RigidGripper g;
  for (int l = 0; l < robot.numLinks(); ++l) {
    const Pose a = A[ee].inverse() * A[l], b = B[ee].inverse() * B[l];
    if ((a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-9) {
      g.links.push_back(l);
      g.X_EL.push_back(a);
    }
  }
  return g;
}

std::vector<int> graspBlockers(const Scene& scene, const CollisionWorld& world,
                               const RigidGripper& gripper, int object, int grasp,
                               const std::vector<int>& present, double step) {
  const RobotModel& robot = scene.robot_model;
  const Pose X_WG = world.objectPose(object) * scene.movables[object].grasps.at(grasp);
  RobotQuery q;
  q.statics = false;
  q.self = false;
  q.all_contacts = true;
  for (int m : present)
    if (m != object) q.movables.push_back(m);
  // Links off the gripper far away from everything.
  Pose far = Pose::Identity();
  far.translation() = Vector3d(1e3, 1e3, 1e3);
  std::vector<Pose> X_WL(static_cast<std::size_t>(robot.numLinks()), far);
  const Vector3d axis = scene.robot.approach_axis.normalized();
  const double length = scene.robot.approach_length;
  const int n = std::max(1, static_cast<int>(std::ceil(length / step)));
  std::set<int> hit;
  CollisionReport report;
  for (int i = 0; i <= n; ++i) {
    Pose X_WE = X_WG;
    X_WE.translation() -= X_WG.linear() * axis * (length * i / n);
    for (std::size_t j = 0; j < gripper.links.size(); ++j)
      X_WL[gripper.links[j]] = X_WE * gripper.X_EL[j];
    report.clear();
    if (world.robotInCollision(X_WL, q, &report))
      for (const auto& [a, b] : report.pairs)
        for (const BodyRef& r : {a, b})
          if (r.kind == BodyRef::Kind::Movable) hit.insert(r.index);
  }
  return {hit.begin(), hit.end()};
}

Written writeCrowdScene(const fs::path& out_dir, int k, std::uint64_t seed,
                        const fs::path& panda_dir) {
  if (k < 1 || k > kMaxObjects)
    throw InputError("--k", "the crowd has cells for 1.." + std::to_string(kMaxObjects) +
                                " objects, not " + std::to_string(k));
  fs::create_directories(out_dir);
  copyMissing(panda_dir, out_dir / "common" / "panda_description");
  const std::string name = sceneName(k);
  const fs::path final_dir = out_dir / name;
  const fs::path tmp = out_dir / ("." + name + ".tmp");
  std::error_code ec;
  fs::remove_all(tmp, ec);
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 0xC0FFEEULL * static_cast<std::uint64_t>(k));
  std::string failure;
  for (int attempt = 1; attempt <= kAttempts; ++attempt) {
    const Draft d = makeDraft(drawLayout(k, rng));
    writeDraft(tmp, d, "name: " + name + "\n");
    std::vector<int> corridor;
    try {
      const Scene s = loadScene(tmp);
      failure = checkConstruction(s, corridor);
      if (failure.empty()) {
        Written w;
        for (int o : corridor) w.corridor.push_back(s.movables[o].name);
        w.min_moves = static_cast<int>(corridor.size()) + 1;
        w.attempts = attempt;
        w.dir = final_dir;
        writeFileAtomically(tmp / "scene.yaml",
                            header(k, seed, d.layout, w.min_moves, w.corridor) + d.yaml_body);
        // Into place: the earlier scene folder is removed only now.
        fs::remove_all(final_dir);
        fs::rename(tmp, final_dir);
        return w;
      }
    } catch (...) {
      fs::remove_all(tmp, ec);
      throw;
    }
    fs::remove_all(tmp, ec);
  }
  throw InputError(name, "no layout passed the construction's checks in " +
                             std::to_string(kAttempts) + " draws (last: " + failure + ")");
}

}  // namespace rsc::crowd
