// Convex hulls (CGAL convex_hull_3 behind hull.h): containment, closedness and
// convexity checked with CGAL's exact orientation predicate, known volumes, and
// the lever-arm bound used for conservative swept volumes.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/surfaces/hull.h"
#include "test_support.h"

namespace rsc {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;

Point3 cg(const Eigen::Vector3d& p) { return Point3(p.x(), p.y(), p.z()); }

// CGAL::orientation(a, b, c, p) is POSITIVE when p lies on the side the normal
// (b - a) x (c - a) points to: outside an outward face.
CGAL::Orientation side(const TriangleMesh& m, const std::array<int, 3>& t,
                       const Eigen::Vector3d& p) {
  return CGAL::orientation(cg(m.vertices[t[0]]), cg(m.vertices[t[1]]), cg(m.vertices[t[2]]), cg(p));
}

// Closed oriented 2-manifold of genus 0 with positive volume, convex by exact
// predicates; every point of `inside` on or behind every face plane.
void expectConvexHullOf(const TriangleMesh& hull, const std::vector<Eigen::Vector3d>& inside,
                        const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_FALSE(hull.triangles.empty());
  // Every directed edge once, and its reverse once: closed and consistently oriented.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : hull.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  int undirected = 0;
  for (const auto& [e, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << e.first << "-" << e.second << " used twice in one direction";
    EXPECT_EQ(directed.count({e.second, e.first}), 1u)
        << "edge " << e.first << "-" << e.second << " is a border";
    if (e.first < e.second) ++undirected;
  }
  EXPECT_TRUE(hull.isClosed());
  std::vector<char> used(hull.vertices.size(), 0);
  for (const auto& t : hull.triangles) {
    for (int v : t) used[v] = 1;
  }
  const int v_count = static_cast<int>(std::count(used.begin(), used.end(), 1));
  EXPECT_EQ(v_count, static_cast<int>(hull.vertices.size())) << "hull has unreferenced vertices";
  EXPECT_EQ(v_count - undirected + static_cast<int>(hull.triangles.size()), 2)
      << "Euler characteristic";
  EXPECT_GT(hull.signedVolume(), 0.0);

  int convexity_violations = 0, containment_violations = 0, degenerate_faces = 0;
  for (const auto& t : hull.triangles) {
    if (CGAL::collinear(cg(hull.vertices[t[0]]), cg(hull.vertices[t[1]]),
                        cg(hull.vertices[t[2]]))) {
      ++degenerate_faces;
      continue;
    }
    for (const auto& v : hull.vertices) convexity_violations += side(hull, t, v) == CGAL::POSITIVE;
    for (const auto& p : inside) containment_violations += side(hull, t, p) == CGAL::POSITIVE;
  }
  EXPECT_EQ(degenerate_faces, 0);
  EXPECT_EQ(convexity_violations, 0);
  EXPECT_EQ(containment_violations, 0);
}

[[maybe_unused]] Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

TEST(ConvexHull, OrientationPredicateSignConvention) {
  // Pins the convention the other tests rely on: outside an outward face is POSITIVE.
  const TriangleMesh hull = convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  ASSERT_EQ(hull.triangles.size(), 4u);
  for (const auto& t : hull.triangles) {
    EXPECT_EQ(side(hull, t, Eigen::Vector3d(0.1, 0.1, 0.1)), CGAL::NEGATIVE);
  }
  // A point beyond the slanted face is outside exactly that face.
  int outside = 0;
  for (const auto& t : hull.triangles)
    outside += side(hull, t, Eigen::Vector3d(0.5, 0.5, 0.5)) == CGAL::POSITIVE;
  EXPECT_EQ(outside, 1);
  EXPECT_NEAR(hull.signedVolume(), 1.0 / 6.0, 1e-15);
}

TEST(ConvexHull, RandomCloudsAreClosedConvexAndContainEveryPoint) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> count(4, 800);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> g;
    const int n = count(rng);
    const int kind = seed % 5;
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d p;
      if (kind == 0) {
        p = {u(rng), u(rng), u(rng)};
      } else if (kind == 1) {
        // On a sphere: nearly every point is extreme.
        p = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * 0.7;
      } else if (kind == 2) {
        p = {g(rng), 0.01 * g(rng), 3 * g(rng)};
      } else if (kind == 3) {
        // Integer lattice: many exactly coplanar and collinear hull points.
        std::uniform_int_distribution<int> k(-3, 3);
        p = Eigen::Vector3d(k(rng), k(rng), k(rng)) * 0.25;
      } else {
        // Far from the origin, so rounding in naive predicates would show.
        p = Eigen::Vector3d(1000.0, -2000.0, 500.0) +
            Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-3;
      }
      pts.push_back(p);
      if (i % 7 == 0) pts.push_back(p);  // duplicates
    }
    const TriangleMesh hull = convexHull(pts);
    expectConvexHullOf(hull, pts, "seed " + std::to_string(seed) + " kind " + std::to_string(kind));
    // Hull vertices are input points, exactly.
    for (const auto& v : hull.vertices) {
      EXPECT_TRUE(std::find(pts.begin(), pts.end(), v) != pts.end()) << "seed " << seed;
    }
    for (const auto& p : pts)
      EXPECT_TRUE(hullContains(hull, p, 1e-9 * (1 + p.norm()))) << "seed " << seed;
    if (HasFailure()) FAIL() << "failing seed " << seed;
  }
}

TEST(ConvexHull, CubePointsGiveTheCube) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  for (int i = 0; i < 300; ++i) {
    pts.emplace_back(u(rng), u(rng), u(rng));      // interior
    pts.emplace_back(u(rng), u(rng), i % 2);       // on a face
    pts.emplace_back(u(rng), i % 2, (i / 2) % 2);  // on an edge
  }
  const TriangleMesh hull = convexHull(pts);
  expectConvexHullOf(hull, pts, "cube");
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_NEAR(hull.signedVolume(), 1.0, 1e-12);
  EXPECT_NEAR(hull.surfaceArea(), 6.0, 1e-12);

  // The same under a rigid motion.
  const Pose X = poseFromXyzRpy({0.3, -2, 5}, {0.4, -1.1, 2.5});
  std::vector<Eigen::Vector3d> moved;
  for (const auto& p : pts) moved.push_back(X * p);
  const TriangleMesh moved_hull = convexHull(moved);
  expectConvexHullOf(moved_hull, moved, "moved cube");
  EXPECT_NEAR(moved_hull.signedVolume(), 1.0, 1e-12);
}

TEST(ConvexHull, HullOfMeshEqualsHullOfItsVertices) {
  std::mt19937 rng(11);
  const Pose X = poseFromXyzRpy({1, 2, 3}, {0.1, 0.2, 0.3});
  TriangleMesh mesh = makeCylinder(0.2, 0.5, 24).transformed(X);
  mesh.append(makeSphere(0.3, 2), poseFromXyzRpy({1.2, 2, 3.1}, {0, 0, 0}));
  const TriangleMesh from_vertices = convexHull(mesh.vertices);
  // An unreferenced vertex is not part of the mesh's geometry.
  mesh.vertices.emplace_back(50, 50, 50);
  const TriangleMesh from_mesh = convexHull(mesh);
  expectConvexHullOf(from_mesh,
                     std::vector<Eigen::Vector3d>(mesh.vertices.begin(), mesh.vertices.end() - 1),
                     "mesh");
  auto sorted = [](std::vector<Eigen::Vector3d> v) {
    std::sort(v.begin(), v.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    return v;
  };
  EXPECT_EQ(sorted(from_mesh.vertices), sorted(from_vertices.vertices));
  EXPECT_NEAR(from_mesh.signedVolume(), from_vertices.signedVolume(), 1e-12);

  // A convex mesh is its own hull: same volume.
  const TriangleMesh sphere = makeSphere(0.4, 2);
  EXPECT_NEAR(convexHull(sphere).signedVolume(), sphere.signedVolume(), 1e-12);
  const TriangleMesh box = makeBox({0.2, 0.3, 0.4});
  EXPECT_NEAR(convexHull(box).signedVolume(), 0.2 * 0.3 * 0.4, 1e-14);
}

TEST(ConvexHull, FlatInputIsThickenedIntoAClosedHull) {
  const double h = kFlatHullHalfThickness;
  const Pose X = poseFromXyzRpy({0.5, -0.2, 1.0}, {0.7, 0.3, -1.2});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);

  // Coplanar: a unit square (corners + interior) in a tilted plane.
  std::vector<Eigen::Vector3d> square;
  for (int i = 0; i < 4; ++i) square.push_back(X * Eigen::Vector3d(i & 1, (i >> 1) & 1, 0));
  for (int i = 0; i < 100; ++i) square.push_back(X * Eigen::Vector3d(u(rng), u(rng), 0));
  const TriangleMesh slab = convexHull(square);
  EXPECT_TRUE(slab.isClosed());
  EXPECT_NEAR(slab.signedVolume(), 2 * h, 1e-9 * 2 * h * 100);
  for (const auto& p : square) EXPECT_TRUE(hullContains(slab, p, 1e-12));
  EXPECT_EQ(slab.vertices.size(), 8u);

  // Three points: a thin triangular prism.
  const TriangleMesh tri = convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  EXPECT_TRUE(tri.isClosed());
  EXPECT_NEAR(tri.signedVolume(), 0.5 * 2 * h, 1e-9 * h);

  // Collinear: a thin box around the extreme points' segment.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 20; ++i) line.push_back(X * Eigen::Vector3d(0, 0, -1 + 0.1 * i));
  const TriangleMesh stick = convexHull(line);
  EXPECT_TRUE(stick.isClosed());
  // A box 2h across about the segment, h beyond each end (its volume is too
  // ill-conditioned to compare: 1e-4 relative rounding for slivers this thin).
  EXPECT_EQ(stick.vertices.size(), 8u);
  for (const auto& v : stick.vertices) {
    const Eigen::Vector3d v_local = X.inverse() * v;
    EXPECT_NEAR(v_local.head<2>().norm(), std::sqrt(2.0) * h, 1e-12);
    EXPECT_NEAR(std::abs(v_local.z() + 0.05), 0.95 + h, 1e-12);
  }
  for (const auto& p : line) EXPECT_TRUE(hullContains(stick, p, 1e-12));
  EXPECT_NEAR(maxDistanceFromAxis(stick, X.translation(), X.linear().col(2)), std::sqrt(2.0) * h,
              1e-12);

  // One point (repeated): a tiny cube.
  const TriangleMesh dot = convexHull({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}});
  EXPECT_TRUE(dot.isClosed());
  EXPECT_NEAR(dot.signedVolume(), std::pow(2 * h, 3), 1e-6 * std::pow(2 * h, 3));
  EXPECT_TRUE(hullContains(dot, {1, 2, 3}));
}

TEST(ConvexHull, BadInputThrowsInputError) {
  EXPECT_THROW_MSG(convexHull(std::vector<Eigen::Vector3d>{}), InputError, "empty point set");
  EXPECT_THROW_MSG(convexHull({{0, 0, 0}, {1, 0, 0}, {0, std::nan(""), 0}, {0, 0, 1}}), InputError,
                   "point 2: coordinates are not finite");
  EXPECT_THROW_MSG(convexHull(TriangleMesh{}), InputError, "without triangles");
  TriangleMesh bad = makeBox({1, 1, 1});
  bad.triangles[3][1] = 99;
  EXPECT_THROW_MSG(convexHull(bad), InputError, "face 3");
}

TEST(ConvexHull, HullContainsRespectsTolerance) {
  const TriangleMesh cube = convexHull(makeBox({1, 1, 1}));
  EXPECT_TRUE(hullContains(cube, {0, 0, 0}));
  EXPECT_TRUE(hullContains(cube, {0.5, 0.5, 0.5}));  // a corner
  EXPECT_FALSE(hullContains(cube, {0.5 + 1e-3, 0, 0}));
  EXPECT_FALSE(hullContains(cube, {0.5 + 1e-9, 0, 0}));
  EXPECT_TRUE(hullContains(cube, {0.5 + 1e-9, 0, 0}, 1e-8));
  EXPECT_FALSE(hullContains(TriangleMesh{}, {0, 0, 0}));
}

TEST(ConvexHull, MaxDistanceFromAxisKnownValues) {
  const TriangleMesh box = convexHull(makeBox({2, 4, 6}));
  // About the box's own axes: the half-diagonal of the perpendicular face.
  EXPECT_NEAR(maxDistanceFromAxis(box, {0, 0, 0}, {0, 0, 1}), std::sqrt(1.0 + 4.0), 1e-12);
  EXPECT_NEAR(maxDistanceFromAxis(box, {0, 0, 0}, {1, 0, 0}), std::sqrt(4.0 + 9.0), 1e-12);
  // Direction length does not matter; a point along the axis does not either.
  EXPECT_NEAR(maxDistanceFromAxis(box, {0, 0, 7}, {0, 0, -5}), std::sqrt(5.0), 1e-12);
  // An offset axis: the farthest corner is (-1, +-2).
  EXPECT_NEAR(maxDistanceFromAxis(box, {1, 0, 0}, {0, 0, 1}), std::sqrt(8.0), 1e-12);
  // Bounds every point of the body, not only the vertices.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d p_axis(0.3, -0.2, 0.1), d = Eigen::Vector3d(1, 2, 3).normalized();
  const double bound = maxDistanceFromAxis(box, p_axis, d);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p(u(rng), 2 * u(rng), 3 * u(rng));
    const Eigen::Vector3d r = p - p_axis;
    EXPECT_LE((r - r.dot(d) * d).norm(), bound + 1e-12);
  }
  EXPECT_THROW(maxDistanceFromAxis(box, {0, 0, 0}, {0, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace rsc
