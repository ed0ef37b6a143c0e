// rsc-make-clutter OUT_DIR --m 4,8,16 --k 1,2,4: seeded clutter scenes for the
// scaling study (issue 6), one folder per (m, k): the paper's three-link planar
// arm (Fig. 7) on a table with two cubicles, the goal box at the back of one
// and its goal pose at the back of the other.
//
// m counts every movable object (the goal and the k blockers included, like
// the paper's m in O(m!(pe)^m)); combinations with k + 1 > m are skipped.
// Blockers, by construction:
//  - direct (ceil(k/2), at most 4): in the goal's Navigate path (in front of
//    the goal cubicle, then in its mouth) or in its Manipulate path (in front
//    of the goal-pose cubicle, then in its mouth). Each can be grasped from
//    one side only.
//  - indirect (the other k - direct, at most 6): rows of up to three beside the
//    two front blockers, on the side of their only grasp, so that a row must
//    be cleared before its blocker can be grasped.
// The remaining m - 1 - k boxes are clutter, placed at random (seeded) on the
// table away from the working area (x <= -0.5 or farther than 1.3 m from the
// base) and from the arm's start, so that they cost collision checks and
// placement space but never block by construction (a sampled path may still
// run into them: then they are moved too, and objects moved exceeds k + 1).
//
// rsc-make-clutter OUT_DIR --crowd --k 8,16,32 [--seed S]: the crowd family
// (issue 25), one folder OUT_DIR/crowd_kKK per k: the Panda on a table takes a
// can from the middle of a crowd of k cans and boxes, grasping it from the
// side only (tools/scenegen/src/crowd.cpp: the construction and its minimum number of
// moves, written into the scene as x-min-moves).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/scenegen/crowd.h"
#include "rsc/scenegen/shapes.h"

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace rsc {
namespace {

using shapes::boxFromCorners;

constexpr double kBox = 0.1;           // edge of every movable box (m)
constexpr double kRestZ = 0.051;       // box centre: 1 mm above the table top
constexpr double kGraspOffset = 0.06;  // tool frame from the box centre
constexpr double kPi = 3.14159265358979323846;
constexpr double kTableHalf = 1.6;
constexpr double kClutterSpacing = 0.17;  // between box centres (a rotated box reaches 0.0707)

// Faces of a box, by the outward direction of the face the tool approaches.
enum Face { kMinusX = 0, kMinusY = 1, kPlusX = 2, kPlusY = 3 };

// Tool frame in the object frame for a grasp on `face`: the tool's x axis (the
// approach axis) points into the box.
std::string graspYaml(Face f) {
  static const char* rows[] = {
      "{xyz: [-0.0600, 0.0000, -0.001], rpy: [0, 0, 0.000000]}",
      "{xyz: [0.0000, -0.0600, -0.001], rpy: [0, 0, 1.570796]}",
      "{xyz: [0.0600, 0.0000, -0.001], rpy: [0, 0, 3.141593]}",
      "{xyz: [0.0000, 0.0600, -0.001], rpy: [0, 0, -1.570796]}",
  };
  static_assert(kGraspOffset == 0.06, "grasp rows are written for 6 cm");
  return rows[f];
}

struct Box {
  std::string name;
  double x = 0, y = 0, yaw = 0;
  std::vector<Face> grasps;
  std::string role;  // goal, direct, indirect, clutter
};

// Uniform in [0, 1) from the top 53 bits: the same numbers on every platform
// (std::uniform_real_distribution is not specified bit for bit).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Default start: the arm stretched out along the diagonal between the two
// cubicles, away from the rows of blockers. rsc-plan is sensitive to it
// (issue 6 notes): with the arm starting in the -y half, a row of two indirect
// blockers on the -y side is not solved in minutes (0.3 s from here); with it
// in the -x half, the same holds for the row on the -x side.
const std::vector<double> kDefaultStart = {0.785, 0.0, 0.0};
constexpr double kLinkLengths[3] = {0.5, 0.4, 0.3};
constexpr double kJ2Limit = 2.8;          // |q2| at most (planar3.urdf)
constexpr double kApproachLength = 0.06;  // the scene's approach length
constexpr double kReachMargin = 0.01;     // the wrist this far inside the reach

double segmentDistance(double x, double y, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(x - (ax + t * dx), y - (ay + t * dy));
}

// Distance of (x, y) from the arm's links at the start configuration.
double startArmDistance(const std::vector<double>& start, double x, double y) {
  double px = 0, py = 0, angle = 0, d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    angle += start[i];
    const double qx = px + kLinkLengths[i] * std::cos(angle),
                 qy = py + kLinkLengths[i] * std::sin(angle);
    d = std::min(d, segmentDistance(x, y, px, py, qx, qy));
    px = qx;
    py = qy;
  }
  return d;
}

struct Layout {
  std::vector<Box> boxes;
  int direct = 0, indirect = 0, clutter = 0;
};

Layout makeLayout(int m, int k, std::uint64_t seed, const std::vector<double>& start) {
  Layout L;
  L.direct = std::min((k + 1) / 2, 4);
  L.indirect = k - L.direct;
  L.clutter = m - 1 - k;
  L.boxes.push_back({"goal_box", 0.95, 0.0, 0.0, {kMinusX, kMinusY, kPlusX, kPlusY}, "goal"});

  // Direct slots in the order they are used; each has one grasp only.
  struct Slot {
    double x, y;
    Face grasp;
  };
  const Slot slots[4] = {
      {0.66, 0.0, kMinusY},  // in front of the goal cubicle, grasped from -y
      {0.0, 0.66, kMinusX},  // in front of the goal-pose cubicle, grasped from -x
      {0.80, 0.0, kMinusX},  // in the goal cubicle's mouth, in front of the goal
      {0.0, 0.80, kMinusY},  // in the goal-pose cubicle's mouth
  };
  for (int d = 0; d < L.direct; ++d) {
    const Slot& s = slots[d];
    L.boxes.push_back({"direct_" + std::to_string(d + 1), s.x, s.y, 0.0, {s.grasp}, "direct"});
  }
  // Rows of indirect blockers beside the two front blockers, filled
  // round-robin. Element l stands in the way of element l - 1's only grasp
  // (the blocker's for l = 0); every element but the last has one grasp, the
  // one the next element blocks; the last can be grasped from any side it can
  // be reached from. The rows turn where a straight row would leave the arm's
  // reach (three-link arm, 1.2 m).
  struct RowElement {
    double x, y;
    Face grasp;  // the only grasp while not last
  };
  // The first element 4 cm nearer the base than the blocker (still across
  // link3's way to it): at the blocker's 0.66 its pre-grasp would need the
  // wrist 0.906 m out, beyond the 0.9 m links 1-2 reach (checkReach).
  const std::vector<RowElement> rows[2] = {
      {{0.62, -0.20, kMinusY}, {0.62, -0.32, kMinusX}, {0.44, -0.32, kMinusY}},
      {{-0.20, 0.62, kMinusX}, {-0.32, 0.62, kMinusY}, {-0.32, 0.44, kMinusX}},
  };
  const int fronts = std::min(L.direct, 2);
  std::vector<int> row_length(2, 0);
  for (int i = 0; i < L.indirect; ++i) row_length[i % fronts]++;
  for (int r = 0; r < fronts; ++r) {
    for (int l = 0; l < row_length[r]; ++l) {
      const RowElement& e = rows[r][l];
      Box b{"indirect_" + std::to_string(r + 1) + "_" + std::to_string(l + 1),
            e.x,
            e.y,
            0.0,
            {},
            "indirect"};
      if (l + 1 == row_length[r])
        b.grasps = {kMinusX, kMinusY, kPlusX, kPlusY};
      else
        b.grasps = {e.grasp};
      L.boxes.push_back(b);
    }
  }

  // Clutter: rejection sampling (seeded) in the allowed area.
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(m) * 1000003ULL +
                      static_cast<std::uint64_t>(k));
  const double lim = kTableHalf - 0.08;
  for (int c = 0; c < L.clutter; ++c) {
    bool placed = false;
    for (int attempt = 0; attempt < 200000 && !placed; ++attempt) {
      const double x = -lim + 2 * lim * uniform01(rng);
      const double y = -lim + 2 * lim * uniform01(rng);
      const double yaw = -kPi + 2 * kPi * uniform01(rng);
      if (!(x <= -0.5 || std::hypot(x, y) >= 1.3)) continue;
      if (startArmDistance(start, x, y) < kClutterSpacing) continue;
      bool free = true;
      for (const Box& b : L.boxes)
        if (std::hypot(b.x - x, b.y - y) < kClutterSpacing) free = false;
      if (!free) continue;
      char name[32];
      std::snprintf(name, sizeof name, "clutter_%02d", c + 1);
      L.boxes.push_back({name, x, y, yaw, {kMinusX, kMinusY, kPlusX, kPlusY}, "clutter"});
      placed = true;
    }
    if (!placed)
      throw InputError("rsc-make-clutter", "no room for " + std::to_string(L.clutter) +
                                               " clutter boxes (placed " + std::to_string(c) + ")");
  }
  return L;
}

// The wrist (joint 3) for the tool at a grasp on face f of a box at (x, y),
// the tool backed off `back` metres along its approach axis.
void wristAt(const Box& b, Face f, double back, double& wx, double& wy) {
  static const double dir[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};  // approach, into the box
  const double* a = dir[f];
  const double tool_x = b.x - kGraspOffset * a[0], tool_y = b.y - kGraspOffset * a[1];
  wx = tool_x - (back + kLinkLengths[2]) * a[0];
  wy = tool_y - (back + kLinkLengths[2]) * a[1];
}

// Whether the planar arm reaches a grasp on face f of b and its pre-grasp
// (the tool kApproachLength back): the wrist within what links 1-2 reach
// (the annulus between |l1 - l2 e^{i q2max}| and l1 + l2), with kReachMargin.
bool graspReachable(const Box& b, Face f) {
  const double l1 = kLinkLengths[0], l2 = kLinkLengths[1];
  const double outer = l1 + l2 - kReachMargin;
  const double inner =
      std::sqrt(l1 * l1 + l2 * l2 + 2 * l1 * l2 * std::cos(kJ2Limit)) + kReachMargin;
  for (double back : {0.0, kApproachLength}) {
    double wx = 0, wy = 0;
    wristAt(b, f, back, wx, wy);
    const double r = std::hypot(wx, wy);
    if (r > outer || r < inner) return false;
  }
  return true;
}

// Refuses a layout with an object the arm cannot take: a box none of whose
// grasps (grasp and pre-grasp) is within reach, or a row element whose only
// grasp is not (the construction needs it).
void checkReach(const Layout& L) {
  for (const Box& b : L.boxes) {
    if (b.role == "clutter") continue;  // clutter never has to move
    bool any = false;
    for (Face f : b.grasps) any |= graspReachable(b, f);
    if (!any)
      throw std::logic_error("rsc-make-clutter: layout error: no grasp of '" + b.name +
                             "' is within the arm's reach (grasp and pre-grasp)");
  }
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string(), "cannot read the robot URDF");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string sceneName(int m, int k) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "clutter_m%02d_k%d", m, k);
  return buf;
}

void writeScene(const fs::path& dir, int m, int k, std::uint64_t seed,
                const std::vector<double>& start, const std::string& urdf_text,
                std::size_t table_triangles) {
  const Layout L = makeLayout(m, k, seed, start);
  checkReach(L);
  fs::create_directories(dir / "meshes");
  fs::create_directories(dir / "robot");
  // Table top at z = 0.
  const Eigen::Vector3d table_lo(-kTableHalf, -kTableHalf, -0.05),
      table_hi(kTableHalf, kTableHalf, 0.0);
  writeBinaryStl(dir / "meshes" / "table.stl",
                 table_triangles > 12 ? shapes::tessellatedBox(table_lo, table_hi, table_triangles)
                                      : boxFromCorners(table_lo, table_hi));
  // Two cubicles open towards the base, 15 cm walls, the size of the shipped
  // Fig. 7 cubicle: the goal's along +x and the goal pose's along +y.
  TriangleMesh walls;
  walls.append(boxFromCorners({1.05, -0.16, 0.0}, {1.10, 0.16, 0.15}));
  walls.append(boxFromCorners({0.76, 0.11, 0.0}, {1.05, 0.16, 0.15}));
  walls.append(boxFromCorners({0.76, -0.16, 0.0}, {1.05, -0.11, 0.15}));
  walls.append(boxFromCorners({-0.16, 1.05, 0.0}, {0.16, 1.10, 0.15}));
  walls.append(boxFromCorners({0.11, 0.76, 0.0}, {0.16, 1.05, 0.15}));
  walls.append(boxFromCorners({-0.16, 0.76, 0.0}, {-0.11, 1.05, 0.15}));
  writeBinaryStl(dir / "meshes" / "walls.stl", walls);
  writeBinaryStl(dir / "meshes" / "box.stl", makeBox({kBox, kBox, kBox}));
  writeFileAtomically(dir / "robot" / "planar3.urdf", urdf_text);

  std::ostringstream y;
  y << "# Generated by rsc-make-clutter (seed " << seed << "): m = " << m
    << " movable objects, k = " << k << " blockers\n# (" << L.direct << " direct, " << L.indirect
    << " indirect), " << L.clutter << " clutter boxes. Regenerate rather than edit.\n";
  y << "name: " << sceneName(m, k) << "\n";
  y << "x-clutter: {m: " << m << ", k: " << k << ", direct: " << L.direct
    << ", indirect: " << L.indirect << ", clutter: " << L.clutter << ", seed: " << seed << "}\n";
  y << "robot:\n"
       "  urdf: robot/planar3.urdf\n"
       "  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\n"
    << "  start: [" << start[0] << ", " << start[1] << ", " << start[2]
    << "]\n"
       "  end_effector: tool\n"
       "  gripper_links: [link3, tool]\n"
       "  approach: {axis: [1, 0, 0], length: 0.06, width: 0.03, height: 0.03}\n";
  y << "static:\n"
       "  - {name: table, mesh: meshes/table.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n"
       "  - {name: walls, mesh: meshes/walls.stl, pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}}\n";
  y << "movable:\n";
  char buf[160];
  for (const Box& b : L.boxes) {
    y << "  - name: " << b.name << "   # " << b.role << "\n";
    y << "    mesh: meshes/box.stl\n";
    std::snprintf(buf, sizeof buf, "    pose: {xyz: [%.4f, %.4f, %.3f], rpy: [0, 0, %.4f]}\n", b.x,
                  b.y, kRestZ, b.yaw);
    y << buf;
    y << "    grasps:\n";
    for (Face f : b.grasps) y << "      - " << graspYaml(f) << "\n";
  }
  y << "goal:\n"
       "  object: goal_box\n";
  std::snprintf(buf, sizeof buf, "  pose: {xyz: [0.0000, 0.9500, %.3f], rpy: [0, 0, 1.5708]}\n",
                kRestZ);
  y << buf;
  writeFileAtomically(dir / "scene.yaml", y.str());
}

}  // namespace
}  // namespace rsc

int main(int argc, char** argv) {
  CLI::App app{
      "Writes seeded clutter scenes for rsc-bench's scaling study: one folder "
      "OUT_DIR/clutter_mMM_kK\n"
      "per combination of --m (movable objects, goal and blockers included) and --k (blocking\n"
      "objects: ceil(k/2) direct (at most 4), the rest indirect; k <= 10); combinations with\n"
      "k + 1 > m are skipped. The robot is the paper's three-link planar arm (Fig. 7).\n"
      "With --crowd: one folder OUT_DIR/crowd_kKK per --k (1..35 crowd objects; default 8,16,32):\n"
      "the Panda on a table takes a can from the middle of a crowd of k cans and boxes, from the\n"
      "side only; the scene's x-min-moves is the construction's minimum number of objects moved\n"
      "(a proven lower bound: what the hand meets at the target's grasps, and the target).\n"
      "Exit codes: 0 success, 2 bad input or usage, 1 internal error."};
  std::string out_dir, urdf = RSC_PLANAR_URDF;
  std::vector<int> ms{4, 8, 16, 32, 64}, ks{1, 2, 4, 8};
  std::uint64_t seed = 1;
  std::vector<double> start = rsc::kDefaultStart;
  bool quiet = false;
  std::size_t table_triangles = 12;
  app.add_option("OUT_DIR", out_dir, "folder to write the scene folders into")->required();
  app.add_option("--m", ms, "movable objects per scene (comma-separated)")
      ->delimiter(',')
      ->capture_default_str()
      ->check(CLI::Range(1, 500));
  auto* k_opt = app.add_option("--k", ks,
                               "blocking objects per scene (comma-separated, 0..10; with --crowd: "
                               "crowd objects, 1..35, default 8,16,32)")
                    ->delimiter(',')
                    ->capture_default_str();
  bool crowd = false;
  std::string panda_dir = RSC_PANDA_DIR;
  app.add_flag("--crowd", crowd, "write the crowd family (the Panda on a table) instead");
  app.add_option("--panda", panda_dir,
                 "with --crowd: the panda_description folder to copy beside the scenes")
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the clutter positions")
      ->capture_default_str()
      ->check(rsc::cli::unsigned64());
  app.add_option("--start", start,
                 "start configuration of the arm (3 joint angles, comma-separated)")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str()
      ->check(rsc::cli::number(rsc::kAngleRange, "rad"));
  app.add_option("--urdf", urdf, "robot URDF to copy into each scene (the planar arm)")
      ->capture_default_str();
  app.add_option(
         "--table-triangles", table_triangles,
         "tessellate the table into about this many triangles (a large mesh for measuring what "
         "its size costs; 12: a plain box)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{12}, std::size_t{50000000}));
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;
  if (crowd) {
    for (const char* planar_only : {"--m", "--start", "--urdf", "--table-triangles"}) {
      if (app.count(planar_only)) {
        std::fprintf(stderr, "rsc-make-clutter: %s applies to the planar family, not to --crowd\n",
                     planar_only);
        return rsc::kExitBadInput;
      }
    }
    if (!k_opt->count()) ks = {8, 16, 32};
  }
  for (int k : ks) {
    const int lo = crowd ? 1 : 0, hi = crowd ? rsc::crowd::kMaxObjects : 10;
    if (k < lo || k > hi) {
      std::fprintf(stderr, "rsc-make-clutter: --k: %d is not in %d..%d%s\n", k, lo, hi,
                   crowd ? " (--crowd)" : "");
      return rsc::kExitBadInput;
    }
  }
  if (crowd) {
    return rsc::cli::run("rsc-make-clutter", [&]() -> int {
      for (int k : ks) {
        const rsc::crowd::Written w = rsc::crowd::writeCrowdScene(out_dir, k, seed, panda_dir);
        if (!quiet)
          std::printf("%s (x-min-moves %d, %d layout draw%s)\n", w.dir.string().c_str(),
                      w.min_moves, w.attempts, w.attempts == 1 ? "" : "s");
      }
      return rsc::kExitOk;
    });
  }
  return rsc::cli::run("rsc-make-clutter", [&]() -> int {
    const std::string urdf_text = rsc::readText(urdf);
    int written = 0;
    for (int m : ms) {
      for (int k : ks) {
        if (k + 1 > m) {
          if (!quiet) std::printf("skipped m = %d, k = %d: k + 1 > m\n", m, k);
          continue;
        }
        const fs::path dir = fs::path(out_dir) / rsc::sceneName(m, k);
        rsc::writeScene(dir, m, k, seed, start, urdf_text, table_triangles);
        ++written;
        if (!quiet) std::printf("%s\n", dir.string().c_str());
      }
    }
    if (written == 0) {
      std::fprintf(stderr, "rsc-make-clutter: no combination of --m and --k has k + 1 <= m\n");
      return rsc::kExitBadInput;
    }
    return rsc::kExitOk;
  });
}
