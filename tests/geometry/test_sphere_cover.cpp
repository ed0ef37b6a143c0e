// Sphere models of links (issue 26, point 1): the cover holds every point of
// every triangle of the collision geometry, on the Panda's real link meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "rsc/cache/artifacts.h"
#include "rsc/cache/cache_error.h"
#include "rsc/cache/cache_writer.h"
#include "rsc/mesh/sphere_cover.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/surfaces/hull.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

const fs::path kPanda = fs::path(RSC_SCENES_DIR) / "common/panda_description/urdf/panda.urdf";

// Points on every triangle: its vertices, edge points and uniform samples
// (about one per `spacing`^2 of area, at least 8 per triangle).
std::vector<Eigen::Vector3d> surfacePoints(const TriangleMesh& m, double spacing,
                                           std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    pts.insert(pts.end(), {a, b, c, 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)});
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const int n = std::max(8, static_cast<int>(area / (spacing * spacing)));
    for (int k = 0; k < n; ++k) {
      double s = u(rng), r = u(rng);
      if (s + r > 1) {
        s = 1 - s;
        r = 1 - r;
      }
      pts.push_back(a + s * (b - a) + r * (c - a));
    }
  }
  return pts;
}

TEST(SphereCover, CoversEveryPandaLinkSurface) {
  RobotModel robot = RobotModel::loadUrdf(kPanda);
  const auto links = computeLinkArtifacts(robot);
  const auto covers = computeLinkSpheres(robot, links);
  ASSERT_EQ(covers.size(), static_cast<std::size_t>(robot.numLinks()));
  std::mt19937_64 rng(7);
  int links_with_geometry = 0;
  for (int i = 0; i < robot.numLinks(); ++i) {
    const TriangleMesh mesh = linkCoveringMesh(robot.link(i));
    if (mesh.empty()) {
      EXPECT_TRUE(covers[i].spheres.empty());
      continue;
    }
    ++links_with_geometry;
    const SphereCover& c = covers[i];
    EXPECT_FALSE(c.spheres.empty()) << robot.link(i).name;
    const auto pts = surfacePoints(mesh, 0.002, rng);
    long long outside = 0, outside_bound = 0;
    for (const auto& p : pts) {
      outside += !insideSomeSphere(c.spheres, p);
      outside_bound += !c.bounding.contains(p);
    }
    EXPECT_EQ(outside, 0) << robot.link(i).name << ": " << outside << " of " << pts.size()
                          << " surface points outside every sphere (seed 7)";
    EXPECT_EQ(outside_bound, 0) << robot.link(i).name;
    // The samples are dense enough to see a cover 1 mm too small.
    std::vector<Sphere> smaller = c.spheres;
    for (auto& sp : smaller) sp.radius -= 1e-3;
    long long missed = 0;
    for (const auto& p : pts) missed += !insideSomeSphere(smaller, p);
    EXPECT_GT(missed, 0) << robot.link(i).name;
    // Not absurdly loose: the union stays within a few times the hull.
    const SphereCoverStats st = sphereCoverStats(c, links[i].hull);
    EXPECT_GT(st.union_volume, 0.5 * st.hull_volume) << robot.link(i).name;
    EXPECT_LT(st.union_volume, 6.0 * st.hull_volume) << robot.link(i).name;
    // The bounding sphere is near the smallest: it is no larger than the
    // half-diagonal of the mesh's box.
    EXPECT_LE(c.bounding.radius, 0.5 * mesh.bounds().sizes().norm() + 1e-6) << robot.link(i).name;
  }
  EXPECT_GE(links_with_geometry, 10);
}

// A heavy mesh (VAMP's UR5 force-torque sensor, 43k triangles): covered,
// with a sphere count set by the grid, not by the triangles.
TEST(SphereCover, CoversAHeavyFixtureMesh) {
  RSC_REQUIRE_FIXTURES(fixtures);
  const fs::path stl = fixtures / "robots/vamp_ur5/meshes/robotiq_fts300.stl";
  if (!fs::exists(stl)) GTEST_SKIP() << stl << " is absent; skipping";
  const TriangleMesh mesh = loadMesh(stl);
  ASSERT_GT(mesh.triangles.size(), 10000u);
  const SphereCover c = coverWithSpheres(mesh, convexHull(mesh));
  std::mt19937_64 rng(11);
  long long outside = 0;
  const auto pts = surfacePoints(mesh, 0.01, rng);
  for (const auto& p : pts) outside += !insideSomeSphere(c.spheres, p);
  EXPECT_EQ(outside, 0) << "of " << pts.size() << " (seed 11)";
  EXPECT_LT(c.spheres.size(), 200u);
}

// A triangle much larger than the voxels, and one inside a single voxel: both
// covered, and no sphere credited with a piece it does not hold.
TEST(SphereCover, CoversLargeAndTinyTriangles) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {0.3, 0.01, 0.02}, {0.05, 0.25, -0.04},
                {1, 1, 1}, {1.001, 1, 1},     {1, 1.002, 1.0005}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  SphereCoverParams p;
  p.voxel = 0.02;
  p.margin = 0.005;
  const SphereCover c = coverWithSpheres(m, TriangleMesh(), p);
  std::mt19937_64 rng(3);
  for (const auto& q : surfacePoints(m, 0.001, rng))
    EXPECT_TRUE(insideSomeSphere(c.spheres, q)) << q.transpose();
  EXPECT_THROW(coverWithSpheres(m, TriangleMesh(), SphereCoverParams{0.0, 0.01}),
               std::invalid_argument);
}

TEST(SphereCover, PrimitiveShapesAreCoveredNotInscribed) {
  // A cylinder link: toMesh's prism lies inside the cylinder; the covering
  // mesh, and so the spheres, contain the true surface.
  Link link;
  Shape s;
  s.kind = Shape::Kind::Cylinder;
  s.radius = 0.05;
  s.length = 0.2;
  link.collision.push_back(s);
  Shape b;
  b.kind = Shape::Kind::Sphere;
  b.radius = 0.04;
  b.X_LS.translation() = Eigen::Vector3d(0, 0, 0.15);
  link.collision.push_back(b);
  const TriangleMesh mesh = linkCoveringMesh(link);
  const SphereCover c = coverWithSpheres(mesh, convexHull(mesh));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double a = 2 * M_PI * u(rng);
    const Eigen::Vector3d on_cyl(0.05 * std::cos(a), 0.05 * std::sin(a), -0.1 + 0.2 * u(rng));
    EXPECT_TRUE(insideSomeSphere(c.spheres, on_cyl)) << on_cyl.transpose();
    Eigen::Vector3d d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    const Eigen::Vector3d on_ball = Eigen::Vector3d(0, 0, 0.15) + 0.04 * d.normalized();
    EXPECT_TRUE(insideSomeSphere(c.spheres, on_ball)) << on_ball.transpose();
  }
}

// The cache keeps the spheres (section link_spheres, format 5).
TEST(SphereCover, CacheRoundTrip) {
  const Scene scene = loadScene(fs::path(RSC_SCENES_DIR) / "panda_table");
  SceneArtifacts a;
  a.params = PreprocessParams();
  a.fingerprint = computeFingerprint(scene, a.params);
  a.links = computeLinkArtifacts(scene.robot_model);
  a.link_spheres = computeLinkSpheres(scene.robot_model, a.links);
  for (const auto& m : scene.movables) {
    ObjectArtifacts o;
    o.name = m.name;
    o.hull = convexHull(m.mesh);
    a.objects.push_back(o);
  }
  const fs::path path = fs::temp_directory_path() / "rsc_test_sphere_cache.rsccache";
  saveArtifacts(path, a);
  const SceneArtifacts b = loadArtifacts(path, scene);
  ASSERT_EQ(b.link_spheres.size(), a.link_spheres.size());
  for (std::size_t i = 0; i < a.link_spheres.size(); ++i) {
    ASSERT_EQ(b.link_spheres[i].spheres.size(), a.link_spheres[i].spheres.size());
    EXPECT_EQ(b.link_spheres[i].bounding.radius, a.link_spheres[i].bounding.radius);
    for (std::size_t k = 0; k < a.link_spheres[i].spheres.size(); ++k) {
      EXPECT_EQ(b.link_spheres[i].spheres[k].center, a.link_spheres[i].spheres[k].center);
      EXPECT_EQ(b.link_spheres[i].spheres[k].radius, a.link_spheres[i].spheres[k].radius);
    }
  }
  EXPECT_GE(kArtifactsFormatVersion, 5u);
  // A cache of the format before the spheres is refused (rebuild).
  CacheWriter old(a.fingerprint, 4);
  old.beginSection("params");
  old.endSection();
  old.commit(path);
  try {
    loadArtifacts(path, scene);
    FAIL() << "a format 4 cache was accepted";
  } catch (const CacheError& e) {
    EXPECT_EQ(e.kind(), CacheErrorKind::kVersionMismatch);
  }
  fs::remove(path);
}

}  // namespace
}  // namespace rsc
