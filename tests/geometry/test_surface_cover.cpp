// Convex covers of a surface (surface_cover.h) hold every point of every
// triangle and are tighter than the one hull where the body bends; and the
// collision world's tests built on them (covers, a mesh's triangle tree
// against convex volumes) give the exact test's answers, a mesh inside a
// convex body counting as a collision.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "rsc/mesh/mesh.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/fast_hull.h"
#include "rsc/proximity/surface_cover.h"
#include "test_support.h"

namespace rsc {
namespace {

// A closed L: the outline (0,0) (0.4,0) (0.4,0.1) (0.1,0.1) (0.1,0.4) (0,0.4)
// extruded 10 cm along z, outward-oriented; 0.007 m^3, its hull 0.0125.
TriangleMesh lShape() {
  const double xy[6][2] = {{0, 0}, {0.4, 0}, {0.4, 0.1}, {0.1, 0.1}, {0.1, 0.4}, {0, 0.4}};
  TriangleMesh m;
  for (const double z : {0.0, 0.1})
    for (const auto& p : xy) m.vertices.emplace_back(p[0], p[1], z);
  // The outline (counter-clockwise seen from +z) as a fan from its reflex
  // corner 3; bottom (0-5) reversed, top (6-11) as is.
  for (const int i : {4, 5, 0, 1}) {
    const int j = i == 5 ? 0 : i + 1;
    m.triangles.push_back({3, j, i});
    m.triangles.push_back({9, 6 + i, 6 + j});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    m.triangles.push_back({i, j, 6 + j});
    m.triangles.push_back({i, 6 + j, 6 + i});
  }
  return m;
}

// Is p inside the closed convex mesh (every face plane, a small tolerance)?
bool insideHull(const TriangleMesh& hull, const Eigen::Vector3d& p, double tol = 1e-9) {
  for (int f = 0; f < static_cast<int>(hull.triangles.size()); ++f) {
    const Eigen::Vector3d n = hull.faceNormal(f);
    if (n.isZero()) continue;
    if (n.dot(p - hull.vertices[hull.triangles[f][0]]) > tol) return false;
  }
  return true;
}

// Every corner and `per_triangle` random points of every triangle lie in
// some piece; returns how many points were tested.
int expectCovers(const TriangleMesh& mesh, const std::vector<TriangleMesh>& cover,
                 int per_triangle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int tested = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]],
                          &c = mesh.vertices[t[2]];
    std::vector<Eigen::Vector3d> points{a, b, c};
    for (int k = 0; k < per_triangle; ++k) {
      double s = u(rng), r = u(rng);
      if (s + r > 1.0) s = 1.0 - s, r = 1.0 - r;
      points.push_back(a + s * (b - a) + r * (c - a));
    }
    for (const Eigen::Vector3d& p : points) {
      bool in = false;
      for (const TriangleMesh& piece : cover) in = in || insideHull(piece, p);
      EXPECT_TRUE(in) << "point " << p.transpose() << " is in no piece";
      ++tested;
    }
  }
  return tested;
}

double volume(const std::vector<TriangleMesh>& pieces) {
  double v = 0.0;
  for (const TriangleMesh& p : pieces) v += p.signedVolume();
  return v;
}

TEST(SurfaceCover, ConvexMeshKeepsItsOneHull) {
  const TriangleMesh box = makeBox({0.3, 0.2, 0.1});
  const std::vector<TriangleMesh> cover = convexSurfaceCover(box);
  ASSERT_EQ(cover.size(), 1u);
  EXPECT_NEAR(cover[0].signedVolume(), 0.3 * 0.2 * 0.1, 1e-12);
  const TriangleMesh cylinder = makeCylinder(0.05, 0.4);
  EXPECT_EQ(convexSurfaceCover(cylinder).size(), 1u);
  EXPECT_TRUE(convexSurfaceCover(TriangleMesh()).empty());
}

TEST(SurfaceCover, BentMeshGetsPiecesThatHoldEveryTriangle) {
  const TriangleMesh l = lShape();
  const double hull = fastConvexHull(l).signedVolume();
  const std::vector<TriangleMesh> cover = convexSurfaceCover(l);
  ASSERT_GE(cover.size(), 2u);
  EXPECT_LE(cover.size(), 4u);  // max_depth 2
  EXPECT_LT(volume(cover), 0.7 * hull);
  ASSERT_TRUE(l.isClosed());
  EXPECT_NEAR(l.signedVolume(), 0.007, 1e-12);
  EXPECT_GT(expectCovers(l, cover, 20), 400);
  // One level only: at most two pieces, still a cover.
  SurfaceCoverOptions one;
  one.max_depth = 1;
  const std::vector<TriangleMesh> halves = convexSurfaceCover(l, one);
  EXPECT_LE(halves.size(), 2u);
  expectCovers(l, halves, 5);
}

TEST(SurfaceCover, UpstreamArmLinkIsCoveredTighterThanByItsHull) {
  // The UR5's upper arm as VAMP ships it (scenes/ur5_shelf/robot): a tube
  // with a joint housing at each end; its hull is 1.46 times its volume.
  const TriangleMesh arm =
      loadMesh(test::scenesDir() / "ur5_shelf/robot/meshes/ur5/collision/upperarm.stl");
  const double hull = fastConvexHull(arm).signedVolume();
  const std::vector<TriangleMesh> cover = convexSurfaceCover(arm);
  EXPECT_GE(cover.size(), 2u);
  EXPECT_LT(volume(cover), 0.8 * hull);
  expectCovers(arm, cover, 3);
}

// A scene of the collision test's arm (out of the way), a 60 cm box as a
// static (x 0.7-1.3, y -0.3-0.3, z 0-0.6) and the L as a movable.
Scene boxAndLScene() {
  const std::filesystem::path dir = test::tempDir("surface_cover_scene");
  std::filesystem::create_directories(dir / "meshes");
  writeObj(dir / "meshes/box.obj", makeBox({0.6, 0.6, 0.6}));
  writeObj(dir / "meshes/l.obj", lShape());
  std::ofstream(dir / "scene.yaml")
      << "name: cover_test\n"
         "robot:\n"
         "  urdf: "
      << (test::dataDir() / "collision/robot.urdf").string()
      << "\n"
         "  base_pose: {xyz: [-3, 0, 0], rpy: [0, 0, 0]}\n"
         "  start: [0, 0, 0, 0]\n"
         "  end_effector: tool\n"
         "  gripper_links: [tool, finger_l, finger_r]\n"
         "static:\n"
         "  - {name: box, mesh: meshes/box.obj, pose: {xyz: [1, 0, 0.3], rpy: [0, 0, 0]}}\n"
         "movable:\n"
         "  - name: l\n"
         "    mesh: meshes/l.obj\n"
         "    pose: {xyz: [0, 1, 0], rpy: [0, 0, 0]}\n"
         "    grasps: [{xyz: [0, 0, 0], rpy: [0, 0, 0]}]\n"
         "goal:\n"
         "  object: l\n"
         "  pose: {xyz: [0, 1.5, 0], rpy: [0, 0, 0]}\n";
  return loadScene(dir);
}

TEST(SurfaceCover, MeshAgainstConvexBodyMatchesTheSurfaceTestAndCatchesNesting) {
  const Scene scene = boxAndLScene();
  CollisionWorld fast(scene, 0.0), surfaces(scene, 0.0);
  surfaces.setConvexFastPath(false);  // FCL's surface test only
  ObjectQuery q;
  // The L spans 0.4 x 0.4 x 0.1 from its origin.
  const auto at = [](double x, double y, double z, double yaw = 0.0) {
    return poseFromXyzRpy({x, y, z}, {0, 0, yaw});
  };
  // Wholly inside the box: the surfaces do not cross, the volumes do.
  const Pose inside = poseFromXyzRpy({0.8, -0.2, 0.2}, {0, 0, 0});
  ASSERT_FALSE(surfaces.objectInCollision(0, inside, q));
  EXPECT_TRUE(fast.objectInCollision(0, inside, q));
  // Elsewhere the two agree: through a face, beside it, and over random poses
  // around the box.
  EXPECT_TRUE(fast.objectInCollision(0, at(0.5, 0.0, 0.1), q));
  EXPECT_TRUE(surfaces.objectInCollision(0, at(0.5, 0.0, 0.1), q));
  EXPECT_FALSE(fast.objectInCollision(0, at(0.29, 0.0, 0.1), q));
  EXPECT_FALSE(surfaces.objectInCollision(0, at(0.29, 0.0, 0.1), q));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0.2, 1.7), y(-0.7, 0.6), z(-0.4, 0.7), yaw(-3.2, 3.2);
  int hits = 0, agree = 0, nested = 0;
  for (int i = 0; i < 4000; ++i) {
    const Pose X = at(x(rng), y(rng), z(rng), yaw(rng));
    const bool f = fast.objectInCollision(0, X, q), s = surfaces.objectInCollision(0, X, q);
    if (f == s) {
      ++agree;
      hits += f;
      continue;
    }
    // The only difference allowed: the L inside the box.
    ASSERT_TRUE(f && !s) << "fast free, surfaces colliding at case " << i;
    const Eigen::Vector3d c = X * Eigen::Vector3d(0.05, 0.05, 0.05);
    EXPECT_LT((c - Eigen::Vector3d(1, 0, 0.3)).cwiseAbs().maxCoeff(), 0.3) << "case " << i;
    ++nested;
  }
  EXPECT_GT(hits, 400);
  EXPECT_GT(agree - hits, 400);
  EXPECT_GT(nested, 10);
  std::printf("  %d agreeing (%d colliding), %d nested\n", agree, hits, nested);
}

TEST(SurfaceCover, PaddingGrowsTheCoverNotTheAnswer) {
  // At a padding, the L 1 cm from the box collides; 3 cm away it does not,
  // with the fast paths as without.
  const Scene scene = boxAndLScene();
  CollisionWorld fast(scene, 0.02), plain(scene, 0.02);
  plain.setConvexFastPath(false);
  ObjectQuery q;
  for (const double gap : {0.01, 0.03}) {
    const Pose X = poseFromXyzRpy({0.7 - 0.4 - gap, 0.0, 0.1}, {0, 0, 0});
    EXPECT_EQ(fast.objectInCollision(0, X, q), gap < 0.02) << "gap " << gap;
    EXPECT_EQ(plain.objectInCollision(0, X, q), gap < 0.02) << "gap " << gap;
  }
}

}  // namespace
}  // namespace rsc
