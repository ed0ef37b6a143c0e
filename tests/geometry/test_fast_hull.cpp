// fastConvexHull (Qhull, run time) against convexHull (CGAL, offline): the
// same solid for random clouds and meshes, closed and outward, vertices taken
// from the input; flat sets become thin solids that contain them.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "rsc/proximity/fast_hull.h"
#include "rsc/surfaces/hull.h"

namespace rsc {
namespace {

// Every edge of a closed, consistently oriented mesh is used once in each
// direction.
bool closedAndOriented(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : edges)
    if (n != 1 || !edges.count({e.second, e.first})) return false;
  return true;
}

TEST(FastHull, RandomCloudsGiveTheExactHullsSolid) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 0.2);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> pts(20 + 30 * trial);
    for (auto& p : pts) p = Eigen::Vector3d(g(rng), g(rng), 0.5 * g(rng));
    const TriangleMesh fast = fastConvexHull(pts), exact = convexHull(pts);
    ASSERT_FALSE(fast.empty());
    EXPECT_TRUE(closedAndOriented(fast)) << "trial " << trial;
    EXPECT_NEAR(fast.signedVolume(), exact.signedVolume(), 1e-12) << "trial " << trial;
    EXPECT_EQ(fast.vertices.size(), exact.vertices.size()) << "trial " << trial;
    for (const auto& v : fast.vertices) {
      bool input = false;
      for (const auto& p : pts) input = input || p == v;
      EXPECT_TRUE(input) << "a hull vertex that is no input point";
    }
    for (const auto& p : pts) EXPECT_TRUE(hullContains(fast, p, 1e-12));
  }
}

TEST(FastHull, MeshHullIgnoresUnusedVerticesAndKeepsACubesVolume) {
  TriangleMesh cube;
  for (int c = 0; c < 8; ++c)
    cube.vertices.emplace_back(c & 1 ? 1.0 : 0.0, c & 2 ? 2.0 : 0.0, c & 4 ? 0.5 : 0.0);
  cube.vertices.emplace_back(10.0, 10.0, 10.0);  // used by no triangle
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const TriangleMesh hull = fastConvexHull(cube);
  EXPECT_NEAR(hull.signedVolume(), 1.0, 1e-12);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_TRUE(closedAndOriented(hull));
}

TEST(FastHull, FlatSetsBecomeThinSolidsAroundThem) {
  const std::vector<std::vector<Eigen::Vector3d>> flats = {
      {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0.5, 0.5, 1}},  // a square
      {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}},                            // a line
      {{3, 4, 5}},                                                  // a point
  };
  for (const auto& pts : flats) {
    const TriangleMesh hull = fastConvexHull(pts);
    ASSERT_FALSE(hull.empty()) << pts.size() << " points";
    EXPECT_TRUE(closedAndOriented(hull));
    EXPECT_GT(hull.signedVolume(), 0.0);
    for (const auto& p : pts) EXPECT_TRUE(hullContains(hull, p, 0.0));
    // Thin: the unit square grown by the padding on both sides, at most.
    EXPECT_LT(hull.signedVolume(),
              1.01 * std::pow(1 + 2 * kFastHullFlatPadding, 2) * 2 * kFastHullFlatPadding);
  }
}

TEST(FastHull, EmptyOrNonFiniteInputGivesNoHull) {
  EXPECT_TRUE(fastConvexHull(std::vector<Eigen::Vector3d>{}).empty());
  EXPECT_TRUE(fastConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}}).empty());
}

// The memo (issue 26 point 6): a hull handed in under an input's key is what
// fastConvexHull returns for that input, with no Qhull run; an input whose
// coordinates differ in one bit has another key and is computed; a recorder
// sees both, each once, in first-use order.
TEST(FastHull, PreloadedHullsAreServedByTheirInputsKey) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 50; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  // A stand-in no Qhull run gives for these points: a tetrahedron far away.
  TriangleMesh marker;
  marker.vertices = {{10, 0, 0}, {11, 0, 0}, {10, 1, 0}, {10, 0, 1}};
  marker.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  preloadConvexHulls({{convexHullKey(points), marker}});

  const ConvexHullRecorder recorder;
  const std::uint64_t computed = convexHullsComputed();
  const TriangleMesh served = fastConvexHull(points);
  EXPECT_EQ(convexHullsComputed(), computed);
  EXPECT_EQ(served.vertices, marker.vertices);
  EXPECT_EQ(served.triangles, marker.triangles);

  std::vector<Eigen::Vector3d> other = points;
  other[7].x() = std::nextafter(other[7].x(), 2.0);
  EXPECT_FALSE(convexHullKey(other) == convexHullKey(points));
  const TriangleMesh hull = fastConvexHull(other);
  EXPECT_EQ(convexHullsComputed(), computed + 1);
  EXPECT_TRUE(closedAndOriented(hull));
  // Again: from the memo now.
  EXPECT_EQ(fastConvexHull(other).vertices, hull.vertices);
  EXPECT_EQ(convexHullsComputed(), computed + 1);

  const std::vector<ConvexHullEntry> seen = recorder.entries();
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].key, convexHullKey(points));
  EXPECT_EQ(seen[0].hull.vertices, marker.vertices);
  EXPECT_EQ(seen[1].key, convexHullKey(other));
  EXPECT_EQ(seen[1].hull.triangles, hull.triangles);
}

}  // namespace
}  // namespace rsc
