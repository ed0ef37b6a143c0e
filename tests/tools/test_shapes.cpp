// Procedural scene meshes (tools/shapes.h): every generator's output is a
// closed, outward-oriented 2-manifold without degenerate triangles, has the
// volume its parameters imply (area * height for prisms, Pappus for lathe
// parts, sums of parts for boxes and for concatenated components), the
// bounding box it documents, its lowest point on z = 0, the concavities it is
// meant to have (convex hull clearly larger), grasp sites that lie on real
// material of the documented width, and survives writeObj + loadMesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/mesh/mesh.h"
#include "rsc/scenegen/shapes.h"
#include "rsc/surfaces/hull.h"
#include "test_support.h"

namespace rsc::shapes {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;
using Eigen::Vector3d;

// Area factor of a regular N-gon inscribed in a circle: N sin(2 pi/N) / (2 pi).
double ngon(int n) { return n * std::sin(2.0 * M_PI / n) / (2.0 * M_PI); }

// ---------------------------------------------------------------------------
// Independent checks

struct Topology {
  bool ok = false;
  std::string problem;
  int components = 0;
  std::vector<double> component_volumes;
};

// Closed 2-manifold: every directed edge exactly once and its reverse once
// (each undirected edge in exactly two triangles, opposite orientation); the
// triangles around every vertex form a single fan. Components by shared edges.
Topology topology(const TriangleMesh& m) {
  Topology t;
  std::map<std::pair<int, int>, int> directed;
  for (const auto& tri : m.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{tri[k], tri[(k + 1) % 3]}];
  }
  for (const auto& [e, n] : directed) {
    if (n != 1) {
      t.problem = "directed edge " + std::to_string(e.first) + "-" + std::to_string(e.second) +
                  " used " + std::to_string(n) + " times";
      return t;
    }
    if (directed.count({e.second, e.first}) != 1) {
      t.problem =
          "edge " + std::to_string(e.first) + "-" + std::to_string(e.second) + " has no opposite";
      return t;
    }
  }
  std::vector<std::map<int, int>> link(m.vertices.size());
  for (const auto& tri : m.triangles) {
    for (int k = 0; k < 3; ++k) link[tri[k]][tri[(k + 1) % 3]] = tri[(k + 2) % 3];
  }
  for (std::size_t v = 0; v < link.size(); ++v) {
    if (link[v].empty()) {
      t.problem = "unreferenced vertex " + std::to_string(v);
      return t;
    }
    const int start = link[v].begin()->first;
    int at = start;
    std::size_t steps = 0;
    do {
      auto it = link[v].find(at);
      if (it == link[v].end()) break;
      at = it->second;
      ++steps;
    } while (at != start && steps <= link[v].size());
    if (at != start || steps != link[v].size()) {
      t.problem = "vertex " + std::to_string(v) + " is not a manifold vertex";
      return t;
    }
  }
  std::vector<int> parent(m.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int i) {
    return parent[i] == i ? i : parent[i] = find(parent[i]);
  };
  for (const auto& tri : m.triangles) {
    parent[find(tri[1])] = find(tri[0]);
    parent[find(tri[2])] = find(tri[0]);
  }
  std::map<int, double> six_v;
  for (const auto& tri : m.triangles) {
    const Vector3d& a = m.vertices[tri[0]];
    six_v[find(tri[0])] += a.dot(m.vertices[tri[1]].cross(m.vertices[tri[2]]));
  }
  for (const auto& [root, v] : six_v) t.component_volumes.push_back(v / 6.0);
  t.components = static_cast<int>(six_v.size());
  t.ok = true;
  return t;
}

// Generalised winding number of a closed mesh about p (solid angles,
// Van Oosterom-Strackee): 1 inside, 0 outside, 2 where components overlap.
double winding(const TriangleMesh& m, const Vector3d& p) {
  double sum = 0.0;
  for (const auto& t : m.triangles) {
    const Vector3d a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * M_PI);
}

bool inside(const TriangleMesh& m, const Vector3d& p) { return winding(m, p) > 0.5; }

std::string str(const Vector3d& p) {
  return "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
         ")";
}

void expectBox(const TriangleMesh& m, const Vector3d& lo, const Vector3d& hi, double tol) {
  const Eigen::AlignedBox3d b = m.bounds();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.min()[k], lo[k], tol) << "bounding box min, axis " << k;
    EXPECT_NEAR(b.max()[k], hi[k], tol) << "bounding box max, axis " << k;
  }
}

// Everything every generated mesh promises (shapes.h): closed 2-manifold,
// each component outward, no degenerate triangle (smallest altitude >= 10 um),
// the expected number of components, and an OBJ round trip through loadMesh
// that welds nothing of ours and drops no face.
void expectSolid(const TriangleMesh& m, const std::string& name, int components) {
  SCOPED_TRACE(name);
  ASSERT_FALSE(m.triangles.empty());
  const Topology t = topology(m);
  ASSERT_TRUE(t.ok) << t.problem;
  EXPECT_EQ(t.components, components);
  for (double v : t.component_volumes) EXPECT_GT(v, 0.0) << "a component is inside out";
  EXPECT_GT(m.signedVolume(), 0.0);
  EXPECT_TRUE(m.isClosed());
  double min_altitude = INFINITY;
  for (const auto& tri : m.triangles) {
    const Vector3d& a = m.vertices[tri[0]];
    const Vector3d& b = m.vertices[tri[1]];
    const Vector3d& c = m.vertices[tri[2]];
    const double twice_area = (b - a).cross(c - a).norm();
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    min_altitude = std::min(min_altitude, twice_area / longest);
  }
  EXPECT_GE(min_altitude, 1e-5) << "a triangle is (nearly) degenerate";

  const fs::path dir = test::tempDir("shapes_" + name);
  writeObj(dir / (name + ".obj"), m);
  MeshCleanReport report;
  const TriangleMesh back = loadMesh(dir / (name + ".obj"), {}, &report);
  EXPECT_EQ(back.triangles.size(), m.triangles.size()) << report.summary();
  EXPECT_EQ(back.vertices.size(), m.vertices.size()) << "vertices of ours were welded";
  EXPECT_EQ(report.degenerate_faces + report.duplicate_faces + report.flipped_faces, 0)
      << report.summary();
  const Topology tb = topology(back);
  EXPECT_TRUE(tb.ok) << "after loadMesh: " << tb.problem;
  EXPECT_NEAR(back.signedVolume(), m.signedVolume(), 1e-6 * (1.0 + m.signedVolume()));
  fs::remove_all(dir);
}

void expectRestsOnFloor(const TriangleMesh& m) { EXPECT_NEAR(m.bounds().min().z(), 0.0, 1e-12); }

// The convex hull is larger than the mesh by at least `ratio`.
void expectConcave(const TriangleMesh& m, double ratio) {
  const double hull = convexHull(m).signedVolume();
  EXPECT_GT(hull, ratio * m.signedVolume()) << "hull " << hull << " vs mesh " << m.signedVolume();
}

// The jaws' contacts lie on material, just beyond them is air, and the part
// continues for length/2 both ways along its axis (checked on the -close side,
// which for the gear rim is the rim band rather than the teeth).
void expectGraspSite(const TriangleMesh& m, const GraspSite& s) {
  SCOPED_TRACE("grasp site " + s.name);
  EXPECT_NEAR(s.axis_O.norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.close_O.norm(), 1.0, 1e-12);
  EXPECT_NEAR(s.axis_O.dot(s.close_O), 0.0, 1e-12);
  EXPECT_GE(s.width, 0.02) << "thinner than the gripper can hold";
  EXPECT_LE(s.width, 0.06) << "wider than the gripper opening allows";
  EXPECT_GT(s.length, 0.0);
  constexpr double kMargin = 0.001;
  for (double side : {-1.0, 1.0}) {
    const Vector3d in = s.p_OC + side * (0.5 * s.width - kMargin) * s.close_O;
    const Vector3d out = s.p_OC + side * (0.5 * s.width + kMargin) * s.close_O;
    EXPECT_TRUE(inside(m, in)) << "no material at " << str(in);
    EXPECT_FALSE(inside(m, out)) << "material beyond the width at " << str(out);
    const Vector3d along =
        s.p_OC + side * 0.45 * s.length * s.axis_O - (0.5 * s.width - kMargin) * s.close_O;
    EXPECT_TRUE(inside(m, along)) << "the part does not continue to " << str(along);
  }
}

GraspSite site(const std::vector<GraspSite>& sites, const std::string& name) {
  for (const auto& s : sites) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no grasp site " << name;
  return {};
}

// ---------------------------------------------------------------------------
// extrude

TEST(Extrude, SquareWithSquareHole) {
  Polygon2 s;
  s.outer = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
  s.holes = {{{-0.25, -0.25}, {0.25, -0.25}, {0.25, 0.25}, {-0.25, 0.25}}};
  const TriangleMesh m = extrude(s, 0.3);
  expectSolid(m, "extrude_square", 1);
  EXPECT_NEAR(m.signedVolume(), 0.75 * 0.3, 1e-14);
  expectBox(m, {-0.5, -0.5, 0.0}, {0.5, 0.5, 0.3}, 0.0);
  // Caps use the section's 8 vertices only; walls 2 triangles per edge.
  EXPECT_EQ(m.vertices.size(), 16u);
  EXPECT_FALSE(inside(m, {0.0, 0.0, 0.15}));
  EXPECT_TRUE(inside(m, {0.4, 0.0, 0.15}));
}

TEST(Extrude, AnnulusHasTheNgonArea) {
  const int n = 48;
  Polygon2 s;
  s.outer = circle(0.05, n);
  // A clockwise outer boundary and a counter-clockwise hole are accepted too.
  std::reverse(s.outer.begin(), s.outer.end());
  s.holes = {circle(0.02, n, Vector2d::Zero(), 0.1)};
  const TriangleMesh m = extrude(s, 0.01);
  expectSolid(m, "extrude_annulus", 1);
  const double area = ngon(n) * M_PI * (0.05 * 0.05 - 0.02 * 0.02);
  EXPECT_NEAR(m.signedVolume(), area * 0.01, 1e-15);
}

TEST(Extrude, ConcaveCombWithSeveralHoles) {
  // A comb: a spine y in [0, 0.03] and 5 teeth up to y = 0.1, two holes in the
  // spine; the area from the shoelace formula.
  Polygon2 s;
  s.outer.push_back({0.0, 0.0});
  s.outer.push_back({0.18, 0.0});
  for (int k = 4; k >= 0; --k) {
    const double x0 = 0.04 * k, x1 = x0 + 0.02;
    s.outer.push_back({x1, 0.1});
    s.outer.push_back({x0, 0.1});
    if (k > 0) {
      s.outer.push_back({x0, 0.03});
      s.outer.push_back({x0 - 0.02, 0.03});
    }
  }
  s.holes = {circle(0.006, 12, {0.05, 0.015}), circle(0.006, 12, {0.13, 0.015})};
  const TriangleMesh m = extrude(s, 0.05);
  expectSolid(m, "extrude_comb", 1);
  const double area = std::abs(signedArea(s.outer)) - 2.0 * ngon(12) * M_PI * 0.006 * 0.006;
  EXPECT_NEAR(m.signedVolume(), area * 0.05, 1e-15);
  expectConcave(m, 1.3);
}

TEST(Extrude, RandomStarPolygonsWithHoles) {
  const unsigned seed = 20240605;
  std::mt19937 rng(seed);
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::uniform_real_distribution<double> radius(0.3, 1.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 5 + static_cast<int>(unit(rng) * 40);
    std::vector<double> angles;
    for (int i = 0; i < n; ++i) angles.push_back(2.0 * M_PI * unit(rng));
    std::sort(angles.begin(), angles.end());
    angles.erase(
        std::unique(angles.begin(), angles.end(), [](double a, double b) { return b - a < 1e-3; }),
        angles.end());
    if (angles.size() < 3 || 2.0 * M_PI - angles.back() + angles.front() < 1e-3) continue;
    Polygon2 s;
    for (double a : angles) s.outer.push_back(radius(rng) * Vector2d(std::cos(a), std::sin(a)));
    // A star polygon about the origin keeps the disc of radius 0.3*cos(max gap/2) inside.
    double max_gap = 2.0 * M_PI - angles.back() + angles.front();
    for (std::size_t i = 1; i < angles.size(); ++i)
      max_gap = std::max(max_gap, angles[i] - angles[i - 1]);
    if (max_gap >= M_PI * 0.9) continue;
    const double r_hole = 0.25 * std::cos(0.5 * max_gap);
    s.holes = {circle(r_hole, 16, Vector2d::Zero(), unit(rng))};
    const double h = 0.01 + unit(rng);
    const TriangleMesh m = extrude(s, h);
    const Topology t = topology(m);
    ASSERT_TRUE(t.ok) << "trial " << trial << ": " << t.problem;
    EXPECT_EQ(t.components, 1);
    const double area = std::abs(signedArea(s.outer)) - std::abs(signedArea(s.holes[0]));
    EXPECT_NEAR(m.signedVolume(), area * h, 1e-12) << "trial " << trial;
  }
}

TEST(Extrude, RejectsBadSections) {
  const std::vector<Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  Polygon2 bowtie;
  bowtie.outer = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  EXPECT_THROW_MSG(extrude(bowtie, 1.0), InputError, "not a simple polygon");
  Polygon2 outside{square, {{{2, 2}, {3, 2}, {3, 3}}}};
  EXPECT_THROW_MSG(extrude(outside, 1.0), InputError, "outside the outer boundary");
  Polygon2 crossing{square, {{{0.5, 0.5}, {1.5, 0.5}, {1.5, 0.7}, {0.5, 0.7}}}};
  EXPECT_THROW_MSG(extrude(crossing, 1.0), InputError, "cross or touch");
  Polygon2 nested{square,
                  {{{0.1, 0.1}, {0.9, 0.1}, {0.9, 0.9}, {0.1, 0.9}},
                   {{0.3, 0.3}, {0.6, 0.3}, {0.6, 0.6}, {0.3, 0.6}}}};
  EXPECT_THROW_MSG(extrude(nested, 1.0), InputError, "inside another hole");
  Polygon2 touching{square, {{{0.5, 0.0}, {0.7, 0.5}, {0.3, 0.5}}}};  // vertex on the outer edge
  EXPECT_THROW_MSG(extrude(touching, 1.0), InputError, "touch");
  Polygon2 shared{square, {{{1, 1}, {0.5, 0.7}, {0.7, 0.5}}}};  // shares the corner (1, 1)
  EXPECT_THROW_MSG(extrude(shared, 1.0), InputError, "share the vertex");
  Polygon2 dup{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}, {}};
  EXPECT_THROW_MSG(extrude(dup, 1.0), InputError, "shorter than 1e-6");
  Polygon2 two{{{0, 0}, {1, 0}}, {}};
  EXPECT_THROW_MSG(extrude(two, 1.0), InputError, "at least 3");
  EXPECT_THROW_MSG(extrude(Polygon2{square, {}}, 0.0), InputError, "extrude.height");
  Polygon2 nan_pt{{{0, 0}, {NAN, 0}, {0, 1}}, {}};
  EXPECT_THROW_MSG(extrude(nan_pt, 1.0), InputError, "not finite");
}

// ---------------------------------------------------------------------------
// revolve

TEST(Revolve, CylinderFromALatheOutline) {
  const int n = 40;
  // The open outline (0,0) -> (R,0) -> (R,h) -> (0,h); its closing edge is on the axis.
  const TriangleMesh m = revolve({{0.0, 0.0}, {0.03, 0.0}, {0.03, 0.1}, {0.0, 0.1}}, n);
  expectSolid(m, "revolve_cylinder", 1);
  EXPECT_NEAR(m.signedVolume(), ngon(n) * M_PI * 0.03 * 0.03 * 0.1, 1e-15);
  EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(2 * n + 2));
  expectBox(m, {-0.03, -0.03, 0.0}, {0.03, 0.03, 0.1}, 1e-15);
  // Clockwise input gives the same solid, still outward.
  const TriangleMesh cw = revolve({{0.0, 0.1}, {0.03, 0.1}, {0.03, 0.0}, {0.0, 0.0}}, n);
  EXPECT_NEAR(cw.signedVolume(), m.signedVolume(), 1e-15);
}

TEST(Revolve, PappusForOffAxisProfiles) {
  const int n = 64;
  // A tube.
  const TriangleMesh tube = revolve({{0.01, 0.0}, {0.02, 0.0}, {0.02, 0.05}, {0.01, 0.05}}, n);
  expectSolid(tube, "revolve_tube", 1);
  EXPECT_NEAR(tube.signedVolume(), ngon(n) * M_PI * (4e-4 - 1e-4) * 0.05, 1e-15);
  EXPECT_FALSE(inside(tube, {0.0, 0.0, 0.025}));
  // A ring of triangular section: V = 2 pi A r_c.
  const std::vector<Vector2d> tri = {{0.05, 0.0}, {0.08, 0.01}, {0.06, 0.04}};
  const double area = std::abs(signedArea(tri));
  const double r_c = (0.05 + 0.08 + 0.06) / 3.0;
  const TriangleMesh ring = revolve(tri, n);
  expectSolid(ring, "revolve_ring", 1);
  EXPECT_NEAR(ring.signedVolume(), ngon(n) * 2.0 * M_PI * area * r_c, 1e-15);
  expectConcave(ring, 2.0);
}

TEST(Revolve, ProfileWithTwoAxisEdgesEnclosesACavity) {
  // Outer cylinder r <= 0.04, z in [0, 0.1] minus a cavity r < 0.02, z in (0.03, 0.07):
  // two shells, the cavity's facing inwards.
  const TriangleMesh m = revolve({{0.0, 0.0},
                                  {0.04, 0.0},
                                  {0.04, 0.1},
                                  {0.0, 0.1},
                                  {0.0, 0.07},
                                  {0.02, 0.07},
                                  {0.02, 0.03},
                                  {0.0, 0.03}},
                                 32);
  const Topology t = topology(m);
  ASSERT_TRUE(t.ok) << t.problem;
  EXPECT_EQ(t.components, 2);
  const double k = ngon(32) * M_PI;
  EXPECT_NEAR(m.signedVolume(), k * (0.04 * 0.04 * 0.1 - 0.02 * 0.02 * 0.04), 1e-15);
  EXPECT_FALSE(inside(m, {0.0, 0.0, 0.05}));
  EXPECT_TRUE(inside(m, {0.03, 0.0, 0.05}));
}

TEST(Revolve, RejectsBadProfiles) {
  EXPECT_THROW_MSG(revolve({{-0.01, 0.0}, {0.02, 0.0}, {0.02, 0.1}}), InputError, "r < 0");
  EXPECT_THROW_MSG(revolve({{0.01, 0.0}, {0.03, 0.1}, {0.03, 0.0}, {0.01, 0.1}}), InputError,
                   "not a simple polygon");
  // A cone touching the axis only at its tip.
  EXPECT_THROW_MSG(revolve({{0.0, 0.1}, {0.02, 0.0}, {0.04, 0.0}}), InputError, "single vertex");
  EXPECT_THROW_MSG(revolve({{1e-8, 0.0}, {0.02, 0.0}, {0.02, 0.1}}), InputError,
                   "closer than 1e-6");
  EXPECT_THROW_MSG(revolve({{0.0, 0.0}, {0.02, 0.0}, {0.02, 0.1}}, 2), InputError, "segments");
}

// ---------------------------------------------------------------------------
// unionOfBoxes

using Box = Eigen::AlignedBox3d;

TEST(UnionOfBoxes, DisjointOverlappingAndTouching) {
  const TriangleMesh apart = unionOfBoxes(
      {Box(Vector3d(0, 0, 0), Vector3d(1, 1, 1)), Box(Vector3d(2, 0, 0), Vector3d(3, 2, 1))});
  expectSolid(apart, "union_apart", 2);
  EXPECT_NEAR(apart.signedVolume(), 3.0, 1e-12);
  // Overlapping: inclusion-exclusion, one solid, no internal faces.
  const TriangleMesh overlap = unionOfBoxes(
      {Box(Vector3d(0, 0, 0), Vector3d(2, 2, 2)), Box(Vector3d(1, 1, 1), Vector3d(3, 3, 3))});
  expectSolid(overlap, "union_overlap", 1);
  EXPECT_NEAR(overlap.signedVolume(), 8.0 + 8.0 - 1.0, 1e-12);
  EXPECT_NEAR(overlap.surfaceArea(), 2.0 * 24.0 - 6.0, 1e-12);
  // Face contact merges: two unit cubes side by side have the area of a 2x1x1 box.
  const TriangleMesh touch = unionOfBoxes(
      {Box(Vector3d(0, 0, 0), Vector3d(1, 1, 1)), Box(Vector3d(1, 0, 0), Vector3d(2, 1, 1))});
  expectSolid(touch, "union_touch", 1);
  EXPECT_NEAR(touch.surfaceArea(), 10.0, 1e-12);
  // Faces within 1e-6 m snap together instead of leaving slivers.
  const TriangleMesh snap = unionOfBoxes({Box(Vector3d(0, 0, 0), Vector3d(1, 1, 1)),
                                          Box(Vector3d(1 + 5e-7, 0, 0), Vector3d(2, 1, 1))});
  expectSolid(snap, "union_snap", 1);
}

TEST(UnionOfBoxes, RejectsNonManifoldContacts) {
  EXPECT_THROW_MSG(unionOfBoxes({Box(Vector3d(0, 0, 0), Vector3d(1, 1, 1)),
                                 Box(Vector3d(1, 1, 0), Vector3d(2, 2, 1))}),
                   InputError, "not a 2-manifold");
  EXPECT_THROW_MSG(unionOfBoxes({Box(Vector3d(0, 0, 0), Vector3d(1, 1, 1)),
                                 Box(Vector3d(1, 1, 1), Vector3d(2, 2, 2))}),
                   InputError, "not a 2-manifold");
  EXPECT_THROW_MSG(unionOfBoxes({}), InputError, "no boxes");
  EXPECT_THROW_MSG(unionOfBoxes({Box(Vector3d(0, 0, 0), Vector3d(1, 1, 0))}), InputError,
                   "thinner than 1e-6");
}

// Voxel cross-check: random boxes on an integer grid. The union's volume is the
// number of covered voxels, its area the number of voxel faces between covered
// and empty, and it is a 2-manifold exactly when, in every 2x2x2 block of
// voxels around a grid vertex, the covered and the empty voxels are each
// face-connected.
TEST(UnionOfBoxes, MatchesVoxelCountingOnRandomBoxes) {
  const unsigned seed = 77;
  std::mt19937 rng(seed);
  SCOPED_TRACE("seed " + std::to_string(seed));
  constexpr int kN = 5;
  std::uniform_int_distribution<int> coord(0, kN);
  int manifold_cases = 0, rejected_cases = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Box> boxes;
    const int count = 1 + trial % 4;
    std::vector<char> vox(kN * kN * kN, 0);
    auto at = [&](int i, int j, int k) -> char {
      if (i < 0 || j < 0 || k < 0 || i >= kN || j >= kN || k >= kN) return 0;
      return vox[(k * kN + j) * kN + i];
    };
    for (int b = 0; b < count; ++b) {
      std::array<int, 3> lo{}, hi{};
      for (int a = 0; a < 3; ++a) {
        do {
          lo[a] = coord(rng);
          hi[a] = coord(rng);
        } while (lo[a] == hi[a]);
        if (lo[a] > hi[a]) std::swap(lo[a], hi[a]);
      }
      boxes.emplace_back(Vector3d(lo[0], lo[1], lo[2]) * 0.1, Vector3d(hi[0], hi[1], hi[2]) * 0.1);
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j)
          for (int i = lo[0]; i < hi[0]; ++i) vox[(k * kN + j) * kN + i] = 1;
    }
    int covered = 0, faces = 0;
    for (int k = 0; k < kN; ++k)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) {
          if (!at(i, j, k)) continue;
          ++covered;
          faces += !at(i - 1, j, k) + !at(i + 1, j, k) + !at(i, j - 1, k) + !at(i, j + 1, k) +
                   !at(i, j, k - 1) + !at(i, j, k + 1);
        }
    bool manifold = true;
    for (int k = 0; k <= kN && manifold; ++k)
      for (int j = 0; j <= kN && manifold; ++j)
        for (int i = 0; i <= kN && manifold; ++i) {
          // Voxel c = (bx, by, bz) in {0,1}^3 of the block around vertex (i, j, k).
          auto cell = [&](int c) {
            return at(i - 1 + (c & 1), j - 1 + ((c >> 1) & 1), k - 1 + (c >> 2));
          };
          for (char value : {char(0), char(1)}) {
            int members = 0, first = -1;
            for (int c = 0; c < 8; ++c) {
              if (cell(c) == value) {
                ++members;
                if (first < 0) first = c;
              }
            }
            if (members == 0) continue;
            int reached = 1, mask = 1 << first;
            for (bool grew = true; grew;) {
              grew = false;
              for (int c = 0; c < 8; ++c) {
                if (!(mask >> c & 1)) continue;
                for (int bit : {1, 2, 4}) {
                  const int d = c ^ bit;
                  if (!(mask >> d & 1) && cell(d) == value) {
                    mask |= 1 << d;
                    ++reached;
                    grew = true;
                  }
                }
              }
            }
            if (reached != members) manifold = false;
          }
        }
    if (manifold) {
      ++manifold_cases;
      TriangleMesh m;
      ASSERT_NO_THROW(m = unionOfBoxes(boxes)) << "trial " << trial;
      const Topology t = topology(m);
      ASSERT_TRUE(t.ok) << "trial " << trial << ": " << t.problem;
      EXPECT_NEAR(m.signedVolume(), covered * 1e-3, 1e-12) << "trial " << trial;
      EXPECT_NEAR(m.surfaceArea(), faces * 1e-2, 1e-12) << "trial " << trial;
    } else {
      ++rejected_cases;
      EXPECT_THROW_MSG(unionOfBoxes(boxes), InputError, "not a 2-manifold");
    }
  }
  // Both branches were exercised.
  EXPECT_GT(manifold_cases, 100);
  EXPECT_GT(rejected_cases, 10);
}

// ---------------------------------------------------------------------------
// Gear

TEST(Gear, DefaultIsAToothedPlateWithBoreWindowsAndHub) {
  const GearParams p;
  const TriangleMesh m = gear(p);
  expectSolid(m, "gear", 2);  // plate and hub
  expectRestsOnFloor(m);
  const double ra = gearTipRadius(p), rf = gearRootRadius(p), rp = gearPitchRadius(p);
  EXPECT_DOUBLE_EQ(rp, 0.09);
  EXPECT_DOUBLE_EQ(ra, 0.095);
  EXPECT_DOUBLE_EQ(rf, 0.08375);
  // Tooth 0 is centred on +x: the tip reaches x = ra; the height is plate + hub.
  const Eigen::AlignedBox3d b = m.bounds();
  EXPECT_NEAR(b.max().x(), ra, 1e-12);
  EXPECT_NEAR(b.max().z(), p.thickness + p.hub_height, 1e-12);
  double r_max = 0.0;
  for (const auto& v : m.vertices) r_max = std::max(r_max, v.head<2>().norm());
  EXPECT_NEAR(r_max, ra, 1e-12);

  // Volume: the section's area (shoelace here) times the thickness, plus the hub tube.
  const Polygon2 s = gearSection(p);
  double area = std::abs(signedArea(s.outer));
  for (const auto& h : s.holes) area -= std::abs(signedArea(h));
  const double hub = ngon(p.segments) * M_PI *
                     (p.hub_radius * p.hub_radius - p.bore_radius * p.bore_radius) * p.hub_height;
  EXPECT_NEAR(m.signedVolume(), area * p.thickness + hub, 1e-12);
  // The toothed outline lies between the root and tip circles.
  EXPECT_GT(std::abs(signedArea(s.outer)), M_PI * rf * rf);
  EXPECT_LT(std::abs(signedArea(s.outer)), M_PI * ra * ra);
  ASSERT_EQ(s.holes.size(), 1u + p.spokes);
  EXPECT_NEAR(std::abs(signedArea(s.holes[0])),
              ngon(p.segments) * M_PI * p.bore_radius * p.bore_radius, 1e-15);

  // Teeth: count the runs of outline vertices beyond the pitch circle.
  int runs = 0;
  const int n = static_cast<int>(s.outer.size());
  for (int i = 0; i < n; ++i) {
    const bool out = s.outer[i].norm() > 0.5 * (rp + ra);
    const bool prev_out = s.outer[(i + n - 1) % n].norm() > 0.5 * (rp + ra);
    runs += out && !prev_out;
  }
  EXPECT_EQ(runs, p.teeth);
  // On the pitch circle the teeth are half the circumference (thickness pi*m/2).
  auto inOutline = [&s](const Vector2d& q) {
    bool in = false;
    for (std::size_t i = 0, j = s.outer.size() - 1; i < s.outer.size(); j = i++) {
      const Vector2d& a = s.outer[i];
      const Vector2d& c = s.outer[j];
      if ((a.y() > q.y()) != (c.y() > q.y()) &&
          q.x() < (c.x() - a.x()) * (q.y() - a.y()) / (c.y() - a.y()) + a.x()) {
        in = !in;
      }
    }
    return in;
  };
  int hits = 0;
  constexpr int kSamples = 7200;
  for (int i = 0; i < kSamples; ++i) {
    const double a = 2.0 * M_PI * (i + 0.5) / kSamples;
    hits += inOutline(rp * Vector2d(std::cos(a), std::sin(a)));
  }
  EXPECT_NEAR(static_cast<double>(hits) / kSamples, 0.5, 0.01);
  EXPECT_TRUE(inOutline({ra - 0.0005, 0.0}));  // tooth 0
  EXPECT_FALSE(
      inOutline((ra - 0.0005) * Vector2d(std::cos(M_PI / p.teeth), std::sin(M_PI / p.teeth))));

  // The bore goes through plate and hub; the plate is solid beside it.
  for (double z : {-0.01, 0.015, 0.04, 0.06}) EXPECT_FALSE(inside(m, {0.0, 0.0, z})) << z;
  EXPECT_TRUE(inside(m, {p.bore_radius + 0.002, 0.0, 0.015}));
  // Window 0 is centred on +x, spoke 0 at angle pi/spokes.
  const double r_window = 0.5 * (p.hub_radius + 0.01 + rf - p.rim_width);
  EXPECT_FALSE(inside(m, {r_window, 0.0, 0.015}));
  EXPECT_TRUE(inside(
      m, {r_window * std::cos(M_PI / p.spokes), r_window * std::sin(M_PI / p.spokes), 0.015}));
  expectConcave(m, 1.3);

  const auto sites = gearGraspSites(p);
  ASSERT_EQ(sites.size(), 2u);
  for (const auto& g : sites) expectGraspSite(m, g);
  EXPECT_NEAR(site(sites, "rim").width, ra - (rf - p.rim_width), 1e-12);
  EXPECT_NEAR(site(sites, "hub").width, 2.0 * p.hub_radius, 1e-12);
}

TEST(Gear, VariantsStayValid) {
  // Few teeth (radial flank foot), many teeth (root above the base circle),
  // no hub and no windows, 3 spokes.
  GearParams few;
  few.teeth = 17;
  few.module = 0.008;
  few.spokes = 0;
  few.hub_height = 0.0;
  const TriangleMesh m17 = gear(few);
  expectSolid(m17, "gear17", 1);
  const Polygon2 s17 = gearSection(few);
  ASSERT_EQ(s17.holes.size(), 1u);
  EXPECT_NEAR(
      m17.signedVolume(),
      (std::abs(signedArea(s17.outer)) - std::abs(signedArea(s17.holes[0]))) * few.thickness,
      1e-12);
  EXPECT_TRUE(gearGraspSites(few).empty());

  GearParams many;
  many.teeth = 60;
  many.module = 0.003;
  many.spokes = 3;
  const TriangleMesh m60 = gear(many);
  expectSolid(m60, "gear60", 2);
  EXPECT_GT(gearRootRadius(many), gearPitchRadius(many) * std::cos(many.pressure_angle));
  for (const auto& g : gearGraspSites(many)) expectGraspSite(m60, g);
}

TEST(Gear, RejectsBadParameters) {
  GearParams p;
  p.teeth = 3;
  EXPECT_THROW_MSG(gear(p), InputError, "gear.teeth");
  p = {};
  p.bore_radius = 0.2;
  EXPECT_THROW_MSG(gear(p), InputError, "gear.");
  p = {};
  p.rim_width = 0.08;
  EXPECT_THROW_MSG(gear(p), InputError, "gear.rim_width");
  p = {};
  p.module = -1.0;
  EXPECT_THROW_MSG(gear(p), InputError, "gear.module");
}

// ---------------------------------------------------------------------------
// Pulley

TEST(Pulley, GroovedWheelByPappus) {
  const PulleyParams p;
  const TriangleMesh m = pulley(p);
  expectSolid(m, "pulley", 1);
  expectRestsOnFloor(m);
  expectBox(m, {-p.radius, -p.radius, 0.0}, {p.radius, p.radius, p.hub_top}, 1e-12);
  // Pappus on the profile: area and centroid radius computed here.
  const std::vector<Vector2d> prof = pulleyProfile(p);
  double a2 = 0.0, mr = 0.0;
  for (std::size_t i = 0; i < prof.size(); ++i) {
    const Vector2d& u = prof[i];
    const Vector2d& w = prof[(i + 1) % prof.size()];
    const double cross = u.x() * w.y() - w.x() * u.y();
    a2 += cross;
    mr += (u.x() + w.x()) * cross;
  }
  const double area = 0.5 * a2, r_c = mr / (3.0 * a2);
  EXPECT_GT(area, 0.0) << "profile is documented counter-clockwise";
  const double k = ngon(p.segments);
  EXPECT_NEAR(m.signedVolume(), k * 2.0 * M_PI * area * r_c, 1e-12);
  // The same volume from the parameters: the rim block, minus the groove (a
  // trapezoid by Pappus), minus the recess over the web, plus the hub above.
  auto ring = [](double r0, double r1, double h) { return M_PI * (r1 * r1 - r0 * r0) * h; };
  const double flank = p.width - 2.0 * p.land;
  const double groove_area = 0.5 * p.groove_depth * (flank + p.groove_bottom);
  const double groove_rc =
      p.radius - p.groove_depth +
      p.groove_depth * (p.groove_bottom + 2.0 * flank) / (3.0 * (p.groove_bottom + flank));
  const double v = ring(p.bore_radius, p.radius, p.width) - 2.0 * M_PI * groove_area * groove_rc -
                   ring(p.hub_radius, p.rim_inner_radius, p.width - p.web_top) +
                   ring(p.bore_radius, p.hub_radius, p.hub_top - p.width);
  EXPECT_NEAR(m.signedVolume(), k * v, 1e-12);
  // Groove and recess are concavities; the bore goes through.
  EXPECT_FALSE(inside(m, {p.radius - 0.5 * p.groove_depth, 0.0, 0.5 * p.width}));
  EXPECT_TRUE(inside(m, {p.radius - 0.5 * p.groove_depth, 0.0, 0.5 * p.land}));
  EXPECT_FALSE(inside(m, {0.0, 0.0, 0.5 * p.width}));
  expectConcave(m, 1.2);
  const auto sites = pulleyGraspSites(p);
  ASSERT_EQ(sites.size(), 1u);
  expectGraspSite(m, sites[0]);
  EXPECT_NEAR(sites[0].width, 0.04, 1e-12);
}

TEST(Pulley, RejectsBadParameters) {
  PulleyParams p;
  p.hub_radius = 0.05;
  EXPECT_THROW_MSG(pulley(p), InputError, "pulley.rim_inner_radius");
  p = {};
  p.groove_depth = 0.03;
  EXPECT_THROW_MSG(pulley(p), InputError, "pulley.groove_depth");
}

// ---------------------------------------------------------------------------
// Hammer

TEST(Hammer, HandleAndClawHead) {
  const HammerParams p;
  const TriangleMesh m = hammer(p);
  expectSolid(m, "hammer", 1);
  expectRestsOnFloor(m);
  const double a = 0.5 * (p.head_length - p.claw_length);
  const double hy = a + 0.5 * p.claw_length;
  expectBox(m, {-0.5 * p.length, -hy, 0.0}, {0.5 * p.length, hy, p.thickness}, 1e-12);
  const double v = (p.length - p.head_depth) * p.handle_width * p.thickness +
                   2.0 * a * p.head_depth * p.thickness +
                   p.claw_length * p.head_depth * (p.thickness - p.claw_slot);
  EXPECT_NEAR(m.signedVolume(), v, 1e-12);
  // The claw's slot is open; its tines are solid.
  const double x_head = 0.5 * p.length - 0.5 * p.head_depth, y_claw = hy - 0.5 * p.claw_length;
  EXPECT_FALSE(inside(m, {x_head, y_claw, 0.5 * p.thickness}));
  EXPECT_TRUE(inside(m, {x_head, y_claw, 0.25 * (p.thickness - p.claw_slot)}));
  expectConcave(m, 2.0);
  const auto sites = hammerGraspSites(p);
  ASSERT_EQ(sites.size(), 1u);
  expectGraspSite(m, sites[0]);
  EXPECT_NEAR(sites[0].p_OC.y(), -0.5 * p.claw_length, 1e-12);
  EXPECT_NEAR(sites[0].p_OC.z(), 0.5 * p.thickness, 1e-12);
  EXPECT_EQ(sites[0].axis_O, Vector3d::UnitX());
}

// ---------------------------------------------------------------------------
// Drill

TEST(Drill, BatteryGripAndBodyAsThreeComponents) {
  const DrillParams p;
  const TriangleMesh m = drill(p);
  expectSolid(m, "drill", 3);
  expectRestsOnFloor(m);
  const double za = p.battery_height + p.grip_height + p.body_radius;
  const double x_top = std::tan(p.grip_tilt) * (za - p.battery_height);
  const double x_back = x_top - p.body_back;
  const double x_tip = x_back + p.body_length + p.chuck_length + p.bit_length;
  const double x_min = std::min(-0.5 * p.battery_length, x_back);
  const double hx = 0.5 * (x_tip - x_min), hy = std::max(0.5 * p.battery_width, p.body_radius);
  expectBox(m, {-hx, -hy, 0.0}, {hx, hy, za + p.body_radius}, 1e-12);
  // Components add (the grip's top overlaps the body and is counted twice).
  const double R = p.body_radius, c = p.body_chamfer;
  const double body = ngon(p.segments) * M_PI *
                      (R * R * p.body_length - c * c * (R - c / 3.0) +
                       p.chuck_radius * p.chuck_radius * p.chuck_length +
                       p.bit_radius * p.bit_radius * p.bit_length);
  const double v = p.battery_length * p.battery_width * p.battery_height +
                   p.grip_depth * (za - p.battery_height) * p.grip_width + body;
  EXPECT_NEAR(m.signedVolume(), v, 1e-12);
  // The pistol shape: air in front of the grip, under the body.
  const GraspSite g = site(drillGraspSites(p), "grip");
  EXPECT_FALSE(inside(m, g.p_OC + Vector3d(p.grip_depth, 0.0, 0.0)));
  expectConcave(m, 1.5);
  expectGraspSite(m, g);
  EXPECT_NEAR(g.axis_O.x(), std::sin(p.grip_tilt), 1e-12);
}

// ---------------------------------------------------------------------------
// Fan

TEST(Fan, BaseStandMotorBladesGuard) {
  const FanParams p;
  const TriangleMesh m = fan(p);
  expectSolid(m, "fan", 3 + p.blades + p.struts);
  expectRestsOnFloor(m);
  const double x_front =
      std::max({p.base_radius, p.motor_length - p.motor_back + p.spinner_length, p.guard_front});
  expectBox(m, {-std::max(p.base_radius, p.motor_back), -p.guard_radius, 0.0},
            {x_front, p.guard_radius, p.axis_height + p.guard_radius}, 1e-12);
  const double k = ngon(p.segments) * M_PI;
  const double rgi = p.guard_radius - p.guard_width;
  const double v = k * (p.base_radius * p.base_radius * p.base_height +
                        p.stand_radius * p.stand_radius * (p.axis_height - p.base_height)) +
                   k * (p.motor_radius * p.motor_radius * p.motor_length +
                        p.spinner_radius * p.spinner_radius * p.spinner_length) +
                   p.blades * 0.5 * (p.blade_root_width + p.blade_tip_width) *
                       (p.blade_tip - p.blade_root) * p.blade_thickness +
                   k * (p.guard_radius * p.guard_radius - rgi * rgi) * p.guard_depth +
                   p.struts * p.strut_size * p.strut_size *
                       (p.guard_radius - 0.5 * p.guard_width - 0.5 * p.motor_radius);
  EXPECT_NEAR(m.signedVolume(), v, 1e-12);
  // Air between the guard ring and the motor, in front of the housing.
  EXPECT_FALSE(inside(m, {p.guard_front - 0.001, 0.0, p.axis_height + 0.5 * (p.blade_tip + rgi)}));
  expectConcave(m, 3.0);
  const auto sites = fanGraspSites(p);
  ASSERT_EQ(sites.size(), 1u);
  expectGraspSite(m, sites[0]);

  FanParams three;
  three.blades = 3;
  three.struts = 0;
  expectSolid(fan(three), "fan3", 3 + 3);
}

TEST(Fan, RejectsBladesThatHitTheGuard) {
  FanParams p;
  p.blade_tip = 0.118;
  EXPECT_THROW_MSG(fan(p), InputError, "fan.blade_tip");
  p = {};
  p.segments = 30;
  EXPECT_THROW_MSG(fan(p), InputError, "fan.segments");
}

// ---------------------------------------------------------------------------
// Door and cabinet

TEST(Door, PanelWithBarHandle) {
  const DoorParams p;
  const TriangleMesh m = door(p);
  expectSolid(m, "door", 1);
  expectRestsOnFloor(m);
  const double x_max = 0.5 * p.thickness + p.handle_clearance + p.handle_bar;
  expectBox(m, {-0.5 * p.thickness, -0.5 * p.width, 0.0}, {x_max, 0.5 * p.width, p.height}, 1e-12);
  const double bar2 = p.handle_bar * p.handle_bar;
  EXPECT_NEAR(
      m.signedVolume(),
      p.width * p.height * p.thickness + bar2 * p.handle_length + 2.0 * bar2 * p.handle_clearance,
      1e-12);
  // Room for fingers behind the bar.
  const GraspSite h = site(doorGraspSites(p), "handle");
  EXPECT_FALSE(inside(m, {0.5 * p.thickness + 0.5 * p.handle_clearance, h.p_OC.y(), h.p_OC.z()}));
  EXPECT_LT(h.p_OC.y(), 0.0) << "handle near the free (-y) edge";
  expectGraspSite(m, h);
  // Genus 1 (the handle's loop): Euler characteristic V - E + F = 0.
  EXPECT_EQ(static_cast<int>(m.vertices.size()) - static_cast<int>(m.triangles.size()) * 3 / 2 +
                static_cast<int>(m.triangles.size()),
            0);
  const Pose X_DH = doorHingeFrame(p);
  EXPECT_TRUE(X_DH.linear().isIdentity());
  EXPECT_TRUE(X_DH.translation().isApprox(Vector3d(-0.5 * p.thickness, 0.5 * p.width, 0.0)));
}

TEST(Cabinet, OpenBoxWithShelfClosedByTheHingedDoor) {
  const CabinetParams p;
  const TriangleMesh m = cabinet(p);
  expectSolid(m, "cabinet", 1);
  expectRestsOnFloor(m);
  expectBox(m, {-0.5 * p.depth, -0.5 * p.width, 0.0}, {0.5 * p.depth, 0.5 * p.width, p.height},
            0.0);
  const double t = p.panel, wi = p.width - 2.0 * t;
  double v = 2.0 * p.depth * t * p.height + wi * t * p.height + 2.0 * wi * (p.depth - t) * t;
  for (std::size_t i = 0; i < p.shelf_heights.size(); ++i)
    v += wi * (p.depth - t - p.shelf_setback) * t;
  EXPECT_NEAR(m.signedVolume(), v, 1e-12);
  // Open front, two compartments split by the shelf.
  const double zs = p.shelf_heights[0];
  EXPECT_FALSE(inside(m, {0.0, 0.0, 0.5 * (t + zs - t)}));
  EXPECT_FALSE(inside(m, {0.0, 0.0, 0.5 * (zs + p.height - t)}));
  EXPECT_TRUE(inside(m, {0.0, 0.0, zs - 0.5 * t}));
  expectConcave(m, 4.0);

  // The door covers the opening, a gap in front of it, and its hinge is the +y front edge.
  const DoorParams d = cabinetDoor(p);
  const Pose X_CD = cabinetDoorPose(p);
  const TriangleMesh closed = door(d).transformed(X_CD);
  const Eigen::AlignedBox3d db = closed.bounds();
  EXPECT_NEAR(db.min().x(), 0.5 * p.depth + p.door_gap, 1e-12);
  EXPECT_LE(db.min().y(), -0.5 * p.width + 1e-12);
  EXPECT_GE(db.max().y(), 0.5 * p.width - 1e-12);
  EXPECT_NEAR(db.min().z(), p.door_gap, 1e-12);
  EXPECT_NEAR(db.max().z(), p.height, 1e-12);
  const Pose X_CH = X_CD * doorHingeFrame(d);
  EXPECT_TRUE(
      X_CH.translation().isApprox(Vector3d(0.5 * p.depth + p.door_gap, 0.5 * p.width, p.door_gap)));
  // Opening (positive angle about the hinge's z) swings the door outwards and
  // never into the cabinet up to 90 degrees: every door vertex (so the convex
  // panel and handle) stays in front of the cabinet's front plane.
  const TriangleMesh in_hinge = door(d).transformed(doorHingeFrame(d).inverse());
  double free_edge_x_prev = -INFINITY;
  for (int i = 0; i <= 18; ++i) {
    const double angle = M_PI / 2.0 * i / 18;
    const Pose X_CDa = X_CH * Pose(Eigen::AngleAxisd(angle, Vector3d::UnitZ()));
    const TriangleMesh open = in_hinge.transformed(X_CDa);
    EXPECT_GE(open.bounds().min().x(), 0.5 * p.depth + p.door_gap - 1e-9) << "angle " << angle;
    const double free_edge_x = (X_CDa * Vector3d(0.5 * d.thickness, -d.width, 0.0)).x();
    EXPECT_GT(free_edge_x, free_edge_x_prev);
    free_edge_x_prev = free_edge_x;
  }
}

// ---------------------------------------------------------------------------
// Bench and shelves

TEST(Workbench, TopOnFourLegsOpenUnderneath) {
  const BenchParams p;
  const TriangleMesh m = workbench(p);
  expectSolid(m, "workbench", 1);
  expectRestsOnFloor(m);
  expectBox(m, {-0.5 * p.length, -0.5 * p.width, 0.0}, {0.5 * p.length, 0.5 * p.width, p.height},
            0.0);
  EXPECT_NEAR(m.signedVolume(),
              p.length * p.width * p.top_thickness +
                  4.0 * p.leg_size * p.leg_size * (p.height - p.top_thickness),
              1e-12);
  EXPECT_FALSE(inside(m, {0.0, 0.0, 0.5 * p.height}));
  const double leg = 0.5 * p.length - p.leg_inset - 0.5 * p.leg_size;
  EXPECT_TRUE(inside(m, {leg, 0.5 * p.width - p.leg_inset - 0.5 * p.leg_size, 0.1}));
  expectConcave(m, 5.0);
}

TEST(ShelfUnit, BoardsSidesAndBackOpenFront) {
  for (int boards : {3, 5}) {
    ShelfParams p;
    p.boards = boards;
    const TriangleMesh m = shelfUnit(p);
    expectSolid(m, "shelf" + std::to_string(boards), 1);
    expectRestsOnFloor(m);
    expectBox(m, {-0.5 * p.depth, -0.5 * p.width, 0.0}, {0.5 * p.depth, 0.5 * p.width, p.height},
              0.0);
    const double wi = p.width - 2.0 * p.side_thickness;
    EXPECT_NEAR(m.signedVolume(),
                2.0 * p.depth * p.side_thickness * p.height + wi * p.back_thickness * p.height +
                    boards * wi * (p.depth - p.back_thickness) * p.board_thickness,
                1e-12);
    const std::vector<double> z = shelfBoardHeights(p);
    ASSERT_EQ(z.size(), static_cast<std::size_t>(boards));
    EXPECT_NEAR(z.front(), p.bottom_clearance + p.board_thickness, 1e-12);
    EXPECT_NEAR(z.back(), p.height, 1e-12);
    for (std::size_t i = 0; i < z.size(); ++i) {
      EXPECT_TRUE(inside(m, {0.0, 0.0, z[i] - 0.5 * p.board_thickness})) << "board " << i;
      if (i + 1 < z.size()) {
        EXPECT_NEAR(z[i + 1] - z[i], z[1] - z[0], 1e-12);
        EXPECT_FALSE(inside(m, {0.0, 0.0, 0.5 * (z[i] + z[i + 1])})) << "compartment " << i;
      }
    }
    expectConcave(m, 4.0);
  }
  ShelfParams crowded;
  crowded.boards = 40;
  EXPECT_THROW_MSG(shelfUnit(crowded), InputError, "shelf.boards");
}

// Grasp widths of the defaults: what the gripper (about 8 cm opening) squeezes.
TEST(GraspSites, DefaultsFitTheGripper) {
  std::vector<GraspSite> all;
  for (const auto& v : {gearGraspSites(), pulleyGraspSites(), hammerGraspSites(), drillGraspSites(),
                        fanGraspSites(), doorGraspSites()}) {
    all.insert(all.end(), v.begin(), v.end());
  }
  ASSERT_EQ(all.size(), 7u);
  for (const auto& s : all) {
    EXPECT_GE(s.width, 0.02) << s.name;
    EXPECT_LE(s.width, 0.06) << s.name;
  }
}

}  // namespace
}  // namespace rsc::shapes
