// The triangle tree's exact surface tests (triangle_tree.h): the triangle
// pair test against a segment-crossing reference, coplanar cases with known
// answers, the two-tree walk against every triangle pair and against FCL's
// mesh-mesh test on the UR5's scanned hand, and the structure check that a
// tree read from a file passes before use.
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "rsc/mesh/mesh.h"
#include "rsc/proximity/triangle_tree.h"
#include "test_support.h"

namespace rsc {
namespace {

using V3 = Eigen::Vector3d;

// Does the closed segment ab cross the triangle t (not coplanar with it)?
// Moeller-Trumbore with the segment's parameter in [0, 1].
bool segmentCrossesTriangle(const V3& a, const V3& b, const V3* t) {
  const V3 d = b - a, e1 = t[1] - t[0], e2 = t[2] - t[0];
  const V3 h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::fabs(det) < 1e-15) return false;
  const V3 s = a - t[0];
  const double u = s.dot(h) / det;
  if (u < 0.0 || u > 1.0) return false;
  const V3 q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return false;
  const double w = e2.dot(q) / det;
  return w >= 0.0 && w <= 1.0;
}

// Two triangles in general position share a point exactly when an edge of
// one crosses the other.
bool referenceIntersect(const V3* p, const V3* q) {
  for (int k = 0; k < 3; ++k) {
    if (segmentCrossesTriangle(p[k], p[(k + 1) % 3], q)) return true;
    if (segmentCrossesTriangle(q[k], q[(k + 1) % 3], p)) return true;
  }
  return false;
}

TEST(TrianglesIntersect, AgreesWithTheEdgeCrossingReferenceOnRandomPairs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int n = 0; n < 200000; ++n) {
    V3 p[3], q[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = V3(u(rng), u(rng), u(rng));
      q[k] = V3(u(rng), u(rng), u(rng)) * 0.8 + V3(0.3, 0.0, 0.0);
    }
    const bool expected = referenceIntersect(p, q);
    ASSERT_EQ(trianglesIntersect(p, q), expected) << "pair " << n;
    ASSERT_EQ(trianglesIntersect(q, p), expected) << "pair " << n << " swapped";
    (expected ? hits : misses) += 1;
  }
  // Both answers are well represented (the test can fail either way).
  EXPECT_GT(hits, 20000);
  EXPECT_GT(misses, 20000);
}

TEST(TrianglesIntersect, CoplanarAndTouchingCasesHaveTheirKnownAnswers) {
  const V3 t[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  // Overlapping in the plane z = 0 (edges cross).
  const V3 overlap[3] = {{0.2, -0.5, 0}, {0.4, 0.8, 0}, {-0.3, 0.3, 0}};
  EXPECT_TRUE(trianglesIntersect(t, overlap));
  // One wholly inside the other: no edge crosses.
  const V3 inside[3] = {{0.1, 0.1, 0}, {0.3, 0.1, 0}, {0.1, 0.3, 0}};
  EXPECT_TRUE(trianglesIntersect(t, inside));
  EXPECT_TRUE(trianglesIntersect(inside, t));
  // Coplanar and apart.
  const V3 apart[3] = {{1, 1, 0}, {2, 1, 0}, {1, 2, 0}};
  EXPECT_FALSE(trianglesIntersect(t, apart));
  // Coplanar, sharing the edge from (1,0) to (0,1).
  const V3 neighbour[3] = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_TRUE(trianglesIntersect(t, neighbour));
  // Parallel planes 1 mm apart.
  const V3 above[3] = {{0, 0, 1e-3}, {1, 0, 1e-3}, {0, 1, 1e-3}};
  EXPECT_FALSE(trianglesIntersect(t, above));
  // A vertical triangle standing on t's interior (touching at a segment),
  // and one through it.
  const V3 standing[3] = {{0.2, 0.2, 0}, {0.4, 0.2, 0}, {0.3, 0.2, 0.5}};
  EXPECT_TRUE(trianglesIntersect(t, standing));
  const V3 through[3] = {{0.2, 0.2, -0.2}, {0.4, 0.2, -0.2}, {0.3, 0.2, 0.5}};
  EXPECT_TRUE(trianglesIntersect(t, through));
  // Through the plane, outside the triangle.
  const V3 beside[3] = {{0.8, 0.8, -0.2}, {0.9, 0.8, -0.2}, {0.85, 0.8, 0.5}};
  EXPECT_FALSE(trianglesIntersect(t, beside));
  // A zero-area triangle meets nothing.
  const V3 sliver[3] = {{0.1, 0.1, -1}, {0.1, 0.1, 1}, {0.1, 0.1, 0.5}};
  EXPECT_FALSE(trianglesIntersect(t, sliver));
}

// A closed UV sphere (radius r, centre c).
TriangleMesh sphereMesh(double r, const V3& c, int rings = 10, int segments = 16) {
  TriangleMesh m;
  m.vertices.push_back(c + V3(0, 0, r));
  for (int i = 1; i < rings; ++i) {
    const double th = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * M_PI * j / segments;
      m.vertices.push_back(
          c + r * V3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  }
  m.vertices.push_back(c - V3(0, 0, r));
  const int south = static_cast<int>(m.vertices.size()) - 1;
  const auto at = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.triangles.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j)
    m.triangles.push_back({south, at(rings - 1, j + 1), at(rings - 1, j)});
  return m;
}

// A soup of random small triangles in a box (no structure the tree could
// rely on).
TriangleMesh triangleSoup(int n, double size, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-size, size), s(-0.05, 0.05);
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    const V3 c(u(rng), u(rng), u(rng));
    const int base = static_cast<int>(m.vertices.size());
    for (int k = 0; k < 3; ++k) m.vertices.push_back(c + V3(s(rng), s(rng), s(rng)));
    m.triangles.push_back({base, base + 1, base + 2});
  }
  return m;
}

Pose randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread), a(-M_PI, M_PI);
  Pose X = Pose::Identity();
  X.linear() = (Eigen::AngleAxisd(a(rng), V3::UnitZ()) * Eigen::AngleAxisd(a(rng), V3::UnitY()) *
                Eigen::AngleAxisd(a(rng), V3::UnitX()))
                   .toRotationMatrix();
  X.translation() = V3(u(rng), u(rng), u(rng));
  return X;
}

// Every triangle pair, world frame.
bool bruteForce(const TriangleMesh& a, const Pose& X_A, const TriangleMesh& b, const Pose& X_B) {
  for (const auto& ta : a.triangles) {
    const V3 p[3] = {X_A * a.vertices[ta[0]], X_A * a.vertices[ta[1]], X_A * a.vertices[ta[2]]};
    for (const auto& tb : b.triangles) {
      const V3 q[3] = {X_B * b.vertices[tb[0]], X_B * b.vertices[tb[1]], X_B * b.vertices[tb[2]]};
      if (trianglesIntersect(p, q)) return true;
    }
  }
  return false;
}

TEST(TreesIntersect, AgreesWithEveryTrianglePairAtRandomPoses) {
  std::mt19937 rng(5);
  const TriangleMesh sphere = sphereMesh(0.3, V3(0.1, 0, 0));
  const TriangleMesh soup = triangleSoup(300, 0.4, rng);
  const TriangleTree t_sphere = buildTriangleTree(sphere), t_soup = buildTriangleTree(soup);
  ASSERT_TRUE(t_sphere.wellFormed());
  ASSERT_TRUE(t_soup.wellFormed());
  EXPECT_EQ(t_sphere.size(), static_cast<int>(sphere.triangles.size()));
  int hits = 0, misses = 0;
  for (int n = 0; n < 600; ++n) {
    const Pose X_A = randomPose(rng, 0.3), X_B = randomPose(rng, 0.9);
    const bool expected = bruteForce(sphere, X_A, soup, X_B);
    ASSERT_EQ(treesIntersect(t_sphere, X_A, t_soup, X_B), expected) << "pose " << n;
    ASSERT_EQ(treesIntersect(t_soup, X_B, t_sphere, X_A), expected) << "pose " << n << " swapped";
    (expected ? hits : misses) += 1;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
  // A sphere inside a larger one crosses none of its triangles.
  const TriangleMesh big = sphereMesh(1.0, V3::Zero());
  EXPECT_FALSE(
      treesIntersect(buildTriangleTree(big), Pose::Identity(), t_sphere, Pose::Identity()));
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> fclModel(const TriangleMesh& m) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> v(m.vertices.begin(), m.vertices.end());
  std::vector<fcl::Triangle> t;
  for (const auto& tri : m.triangles) t.emplace_back(tri[0], tri[1], tri[2]);
  model->beginModel();
  model->addSubModel(v, t);
  model->endModel();
  return model;
}

// The Robotiq base (43,000 triangles, a scan) against a shelf-like board
// and a sphere: the same answers as FCL's mesh-mesh test.
TEST(TreesIntersect, AgreesWithFclOnTheScannedHand) {
  const auto path = test::scenesDir() / "ur5_shelf" / "robot" / "meshes" / "robotiq" /
                    "robotiq_85_base_link_fine.STL";
  const TriangleMesh hand = loadMesh(path);
  ASSERT_GT(hand.triangles.size(), 40000u);
  const TriangleMesh board = makeBox(V3(0.3, 0.3, 0.02));
  const TriangleMesh ball = sphereMesh(0.03, V3::Zero());
  const TriangleTree t_hand = buildTriangleTree(hand);
  ASSERT_TRUE(t_hand.wellFormed());
  const auto f_hand = fclModel(hand);
  std::mt19937 rng(3);
  int hits = 0, misses = 0;
  for (const TriangleMesh* other : {&board, &ball}) {
    const TriangleTree t_other = buildTriangleTree(*other);
    const auto f_other = fclModel(*other);
    for (int n = 0; n < 400; ++n) {
      const Pose X_H = Pose::Identity(), X_O = randomPose(rng, 0.08);
      fcl::CollisionObjectd a(f_hand, X_H), b(f_other, X_O);
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(&a, &b, request, result);
      const bool expected = result.isCollision();
      ASSERT_EQ(treesIntersect(t_hand, X_H, t_other, X_O), expected) << "pose " << n;
      (expected ? hits : misses) += 1;
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_GT(misses, 50);
}

// A layout (what the cache stores) rebuilds the tree bit for bit; one that
// does not fit its mesh is refused.
TEST(TriangleTree, LayoutRebuildsTheTreeBitForBitAndBadLayoutsAreRefused) {
  const TriangleMesh hand = loadMesh(test::scenesDir() / "ur5_shelf" / "robot" / "meshes" /
                                     "robotiq" / "robotiq_85_base_link_fine.STL");
  const TriangleTree built = buildTriangleTree(hand);
  const TriangleTreeLayout layout = layoutOf(built);
  EXPECT_EQ(layout.order.size(), hand.triangles.size());
  EXPECT_EQ(layout.topology.size(), 2 * built.nodes.size());
  TriangleTree rebuilt;
  ASSERT_TRUE(treeFromLayout(hand, layout, rebuilt));
  ASSERT_EQ(rebuilt.nodes.size(), built.nodes.size());
  for (std::size_t k = 0; k < built.nodes.size(); ++k) {
    ASSERT_EQ(rebuilt.nodes[k].c, built.nodes[k].c) << k;
    ASSERT_EQ(rebuilt.nodes[k].h, built.nodes[k].h) << k;
    ASSERT_EQ(rebuilt.nodes[k].first, built.nodes[k].first) << k;
    ASSERT_EQ(rebuilt.nodes[k].count, built.nodes[k].count) << k;
  }
  EXPECT_EQ(rebuilt.corners, built.corners);
  EXPECT_EQ(rebuilt.box_c, built.box_c);
  EXPECT_EQ(rebuilt.box_h, built.box_h);
  EXPECT_EQ(rebuilt.source, built.source);

  const auto refused = [&](const TriangleTreeLayout& bad) {
    TriangleTree out;
    out.nodes.resize(1);
    const bool ok = treeFromLayout(hand, bad, out);
    return !ok && out.nodes.size() == 1;  // and `out` untouched
  };
  TriangleTreeLayout bad = layout;
  bad.order[10] = bad.order[11];  // not a permutation
  EXPECT_TRUE(refused(bad));
  bad = layout;
  bad.order.pop_back();  // another length
  EXPECT_TRUE(refused(bad));
  bad = layout;
  bad.topology.pop_back();  // half a node
  EXPECT_TRUE(refused(bad));
  bad = layout;
  for (std::size_t k = 0; k < bad.topology.size(); k += 2)
    if (bad.topology[k + 1] > 1) {
      bad.topology[k + 1] -= 1;  // a leaf that drops a triangle: never tested
      break;
    }
  EXPECT_TRUE(refused(bad));
  bad = layout;
  bad.topology[0] = 0;  // the root its own child
  EXPECT_TRUE(refused(bad));
  // Another mesh of the same size (the triangles reversed) is not refused
  // by the structure, and the tree is that mesh's.
  TriangleMesh other = hand;
  std::reverse(other.triangles.begin(), other.triangles.end());
  TriangleTree for_other;
  ASSERT_TRUE(treeFromLayout(other, layout, for_other));
  EXPECT_EQ(for_other.size(), built.size());
}

TEST(TriangleTree, WellFormedRejectsBrokenStructure) {
  std::mt19937 rng(1);
  const TriangleTree good = buildTriangleTree(triangleSoup(50, 0.5, rng));
  ASSERT_TRUE(good.wellFormed());
  EXPECT_TRUE(TriangleTree{}.wellFormed());  // empty mesh
  TriangleTree t = good;
  t.nodes[0].first = static_cast<int>(t.nodes.size());  // children out of range
  EXPECT_FALSE(t.wellFormed());
  t = good;
  t.nodes[0].first = 0;  // a node its own child: a cycle
  EXPECT_FALSE(t.wellFormed());
  t = good;
  for (auto& node : t.nodes)
    if (node.count > 0) node.count = 1000;  // a leaf past the triangles
  EXPECT_FALSE(t.wellFormed());
  t = good;
  t.box_h.pop_back();  // arrays of different sizes
  EXPECT_FALSE(t.wellFormed());
}

}  // namespace
}  // namespace rsc
