// Embree ray scene (rays.h): single rays against known geometry, the grasp
// approach corridor on hand-built cases, and a seeded cross-check of
// approachBlocked against an independent FCL reference (the corridor as a box,
// collided with the obstacles as FCL boxes and convex polytopes).
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/raycast/rays.h"
#include "test_support.h"

namespace rsc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Pose translation(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(RayScene, CastRayHitsABoxAtTheKnownDistance) {
  const TriangleMesh far_box = makeBox({1, 1, 1}).transformed(translation(0, 10, 0));
  const TriangleMesh box = makeBox({1, 1, 1}).transformed(translation(3, 0, 0));
  const RayScene scene({far_box, box});
  EXPECT_EQ(scene.meshCount(), 2);
  const Eigen::Vector3d o(0, 0.1, -0.2);
  EXPECT_NEAR(scene.castRay(o, {1, 0, 0}), 2.5, 1e-6);
  EXPECT_NEAR(scene.castRay(o, {2, 0, 0}), 2.5, 1e-6);  // distances, not ray parameters
  EXPECT_EQ(scene.castRay(o, {-1, 0, 0}), kInf);
  EXPECT_EQ(scene.castRay(o, {1, 0, 0}, 0, 2.0), kInf);
  EXPECT_NEAR(scene.castRay(o, {1, 0, 0}, 2.6, kInf), 3.5, 1e-6);  // the far face, from inside
  // A slanted ray: enters the face x = 2.5 at distance 2.5 / cos.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 0.1, 0).normalized();
  EXPECT_NEAR(scene.castRay(o, d), 2.5 / d.x(), 1e-6);

  const RayHit hit = scene.intersect(o, {1, 0, 0});
  ASSERT_TRUE(hit.hit());
  EXPECT_EQ(hit.mesh, 1);
  ASSERT_GE(hit.triangle, 0);
  EXPECT_TRUE(box.faceNormal(hit.triangle).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  EXPECT_EQ(scene.intersect(o, {0, 1, 0}).mesh, 0);
  EXPECT_FALSE(scene.intersect(o, {0, -1, 0}).hit());

  const RayScene empty({});
  EXPECT_EQ(empty.castRay(o, {1, 0, 0}), kInf);
  EXPECT_THROW(scene.castRay(o, {0, 0, 0}), std::invalid_argument);
}

TEST(RayScene, MovedSceneStillAnswers) {
  RayScene a({makeBox({1, 1, 1})});
  RayScene b(std::move(a));
  EXPECT_NEAR(b.castRay({-5, 0, 0}, {1, 0, 0}), 4.5, 1e-6);
  RayScene c({});
  c = std::move(b);
  EXPECT_NEAR(c.castRay({-5, 0, 0}, {1, 0, 0}), 4.5, 1e-6);
}

TEST(RayScene, BadMeshesThrowInputError) {
  TriangleMesh bad = makeBox({1, 1, 1});
  bad.triangles[5][2] = 8;
  EXPECT_THROW_MSG(RayScene({makeBox({1, 1, 1}), bad}), InputError, "ray scene mesh 1 face 5");
  TriangleMesh nan = makeBox({1, 1, 1});
  nan.vertices[2].x() = std::nan("");
  EXPECT_THROW_MSG(RayScene({nan}), InputError, "vertex 2 is not finite");
  // A mesh without triangles is allowed and never hit.
  TriangleMesh points_only;
  points_only.vertices.emplace_back(0, 0, 0);
  EXPECT_EQ(RayScene({points_only}).castRay({-1, 0, 0}, {1, 0, 0}), kInf);
}

TEST(RayScene, InsideClosedMeshUsesWindingNumbers) {
  TriangleMesh two = makeBox({1, 1, 1});
  two.append(makeBox({1, 1, 1}), translation(0.5, 0, 0));  // overlapping parts of one mesh
  TriangleMesh inward = makeBox({1, 1, 1}).transformed(translation(0, 5, 0));
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  TriangleMesh open = makeBox({1, 1, 1}).transformed(translation(0, -5, 0));
  open.triangles.pop_back();
  const RayScene scene({two, inward, open});
  EXPECT_TRUE(scene.insideClosedMesh({0.25, 0.1, 0.1}));  // in both parts
  EXPECT_TRUE(scene.insideClosedMesh({-0.3, 0.1, 0.1}));  // in the first only
  EXPECT_TRUE(scene.insideClosedMesh({0.9, -0.2, 0.3}));  // in the second only
  EXPECT_FALSE(scene.insideClosedMesh({1.2, 0, 0}));
  EXPECT_TRUE(scene.insideClosedMesh({0.1, 5.2, -0.1}));  // orientation does not matter
  EXPECT_FALSE(scene.insideClosedMesh({0, -5, 0}));       // open meshes contain nothing
  EXPECT_FALSE(scene.insideClosedMesh({0, 2, 0}));
}

TEST(ApproachCorridor, FrameAndSpacing) {
  ApproachQuery q;
  EXPECT_TRUE(approachCorridorFrame(q).isApprox(Pose::Identity(), 1e-15));
  q.X_WG = poseFromXyzRpy({1, 2, 3}, {0.3, -0.2, 1.0});
  q.approach_axis_G = {1, 0, 0};  // parallel to the width axis: another axis is used
  const Pose X_WC = approachCorridorFrame(q);
  const Eigen::Matrix3d R_GC = q.X_WG.linear().transpose() * X_WC.linear();
  EXPECT_TRUE((R_GC.transpose() * R_GC).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(R_GC.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(R_GC.col(2).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE(X_WC.translation().isApprox(q.X_WG.translation()));

  ApproachQuery s;
  s.width = 0.1, s.height = 0.03, s.rays_across = 5;
  EXPECT_NEAR(approachRaySpacing(s), 0.025, 1e-15);  // height gets 3 rays, 0.015 apart
  s.height = 0.1;
  EXPECT_NEAR(approachRaySpacing(s), 0.025, 1e-15);  // height gets 5 rays
  s.rays_high = 2;
  EXPECT_NEAR(approachRaySpacing(s), 0.1, 1e-15);
  s.width = 0, s.height = 0;
  EXPECT_EQ(approachRaySpacing(s), 0.0);  // a single ray

  ApproachQuery bad;
  bad.length = 0;
  EXPECT_THROW(approachRaySpacing(bad), std::invalid_argument);
  bad = ApproachQuery{};
  bad.rays_across = 1;
  EXPECT_THROW(RayScene({}).approachBlocked(bad), std::invalid_argument);
  bad = ApproachQuery{};
  bad.approach_axis_G.setZero();
  EXPECT_THROW(RayScene({}).approachBlocked(bad), std::invalid_argument);
}

TEST(ApproachCorridor, KnownCases) {
  // Corridor: x in [-0.05, 0.05], y in [-0.015, 0.015], z in [-0.2, 0] (grasp at the origin).
  ApproachQuery q;
  q.length = 0.2;
  q.width = 0.1;
  q.height = 0.03;
  auto blockedBy = [&](const TriangleMesh& m) { return RayScene({m}).approachBlocked(q); };
  const TriangleMesh plate = makeBox({1, 1, 0.01});
  EXPECT_FALSE(RayScene({}).approachBlocked(q));
  EXPECT_FALSE(blockedBy(makeBox({1, 1, 1}).transformed(translation(0, 0, 2))));
  EXPECT_TRUE(blockedBy(plate.transformed(translation(0, 0, -0.1))));    // a wall across it
  EXPECT_FALSE(blockedBy(plate.transformed(translation(0, 0, 0.01))));   // just past the grasp
  EXPECT_FALSE(blockedBy(plate.transformed(translation(0, 0, -0.21))));  // just behind the start
  // The same wall for a gripper travelling along another axis, at another pose.
  {
    ApproachQuery r = q;
    r.X_WG = poseFromXyzRpy({0.4, -0.3, 1.2}, {0.5, 0.4, -0.9});
    r.approach_axis_G = {0, 1, 0};
    const Pose X_WC = approachCorridorFrame(r);
    EXPECT_TRUE(RayScene({plate.transformed(X_WC * translation(0, 0, -0.1))}).approachBlocked(r));
    EXPECT_FALSE(RayScene({plate.transformed(X_WC * translation(0, 0, 0.01))}).approachBlocked(r));
  }
  // A side wall along the whole corridor: clear when 5 mm away, blocked when it
  // cuts 5 mm into the side (every long ray of that side starts and ends inside
  // the wall; the end-face rays see it).
  const TriangleMesh side = makeBox({0.01, 1, 1});
  EXPECT_FALSE(blockedBy(side.transformed(translation(0.05 + 0.01, 0, 0))));
  EXPECT_TRUE(blockedBy(side.transformed(translation(0.05, 0, 0))));
  // A box enclosing the whole corridor blocks it; an open shell does not count.
  TriangleMesh shell = makeBox({1, 1, 1});
  EXPECT_TRUE(blockedBy(shell));
  shell.triangles.pop_back();
  EXPECT_FALSE(blockedBy(shell));
  // An obstacle that lies entirely inside the corridor, hit by the central ray.
  EXPECT_TRUE(blockedBy(makeBox({0.004, 0.004, 0.004}).transformed(translation(0, 0, -0.1))));
  // The documented blind spot: a 2 mm rod along the approach between the rays
  // (x = 0.0125 is midway between the ray columns at 0 and 0.025).
  EXPECT_FALSE(
      blockedBy(makeBox({0.002, 0.002, 0.1}).transformed(translation(0.0125, 0.0075, -0.1))));
}

// --- Embree against FCL ------------------------------------------------------

struct Obstacle {
  TriangleMesh mesh_W;
  std::unique_ptr<fcl::CollisionObjectd> object;
};

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
}

Obstacle makeObstacle(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-0.4, 0.4);
  std::uniform_int_distribution<int> kind(0, 3);
  Pose X_WO = Pose::Identity();
  X_WO.linear() = randomRotation(rng);
  X_WO.translation() = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
  Obstacle o;
  std::shared_ptr<fcl::CollisionGeometryd> geom;
  TriangleMesh local;
  const int k = kind(rng);
  // Every obstacle is at least 0.08 across: more than twice the largest ray
  // spacing used below, so none can pass between the rays (DESIGN: thin
  // obstacles are the documented blind spot, tested separately).
  if (k <= 1) {
    std::uniform_real_distribution<double> size(0.08, 0.5);
    const Eigen::Vector3d s(size(rng), size(rng), size(rng));
    local = makeBox(s);
    geom = std::make_shared<fcl::Boxd>(s);
  } else {
    if (k == 2) {
      local = makeSphere(std::uniform_real_distribution<double>(0.05, 0.25)(rng), 1);
    } else {
      local = makeCylinder(std::uniform_real_distribution<double>(0.04, 0.2)(rng),
                           std::uniform_real_distribution<double>(0.08, 0.5)(rng), 16);
    }
    auto verts = std::make_shared<std::vector<Eigen::Vector3d>>(local.vertices);
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& t : local.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    geom = std::make_shared<fcl::Convexd>(verts, static_cast<int>(local.triangles.size()), faces);
  }
  o.mesh_W = local.transformed(X_WO);
  o.object = std::make_unique<fcl::CollisionObjectd>(geom, X_WO);
  return o;
}

// The corridor of q as a box grown by `pad` on every face (shrunk when pad < 0),
// collided with every obstacle.
bool fclCorridorHits(const ApproachQuery& q, double pad, const std::vector<Obstacle>& obstacles) {
  const Eigen::Vector3d size(q.width + 2 * pad, q.height + 2 * pad, q.length + 2 * pad);
  // A shrunk corridor of zero width is still a plane of the real one; keep it a sliver.
  const Eigen::Vector3d safe = size.cwiseMax(1e-9);
  if (pad < 0 && (size.array() <= 0).any()) return false;
  auto box = std::make_shared<fcl::Boxd>(safe);
  const fcl::CollisionObjectd corridor(
      box, approachCorridorFrame(q) * translation(0, 0, -0.5 * q.length));
  for (const auto& o : obstacles) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(&corridor, o.object.get(), request, result) > 0) return true;
  }
  return false;
}

TEST(ApproachCorridor, AgreesWithFclReferenceOnRandomCases) {
  // The band: numerically near contact (1e-4 m, far above Embree's float error
  // of ~1e-7 m at this scale) in either direction; and, for "rays clear, box
  // hits", an intrusion between neighbouring rays no deeper than half the ray
  // spacing (rays.h). Anything else fails.
  constexpr double kNumericBand = 1e-4;
  constexpr unsigned kSeed = 20240607;
  constexpr int kWorlds = 80, kQueriesPerWorld = 20;
  std::mt19937 rng(kSeed);
  std::uniform_real_distribution<double> pos(-0.6, 0.6);
  std::uniform_real_distribution<double> length(0.03, 0.4), width(0.02, 0.15), height(0.005, 0.08);
  std::uniform_int_distribution<int> obstacle_count(1, 5), rays(5, 7), coin(0, 3);
  std::uniform_real_distribution<double> unit(0, 1), offset(-0.02, 0.05);
  std::normal_distribution<double> g;

  int cases = 0, blocked = 0, numeric_band = 0, spacing_band = 0, failures = 0;
  double ray_seconds = 0;
  for (int w = 0; w < kWorlds; ++w) {
    std::vector<Obstacle> obstacles;
    const int n = obstacle_count(rng);
    std::vector<TriangleMesh> meshes;
    for (int i = 0; i < n; ++i) {
      obstacles.push_back(makeObstacle(rng));
      meshes.push_back(obstacles.back().mesh_W);
    }
    const RayScene scene(meshes);
    for (int k = 0; k < kQueriesPerWorld; ++k, ++cases) {
      ApproachQuery q;
      q.X_WG.linear() = randomRotation(rng);
      if (coin(rng) < 2) {
        q.X_WG.translation() = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
      } else {
        // Near an obstacle's surface, where the answers are hardest.
        const TriangleMesh& m = meshes[std::uniform_int_distribution<int>(0, n - 1)(rng)];
        const int f =
            std::uniform_int_distribution<int>(0, static_cast<int>(m.triangles.size()) - 1)(rng);
        double b0 = unit(rng), b1 = unit(rng);
        if (b0 + b1 > 1) b0 = 1 - b0, b1 = 1 - b1;
        const auto& t = m.triangles[f];
        const Eigen::Vector3d p_WS = m.vertices[t[0]] + b0 * (m.vertices[t[1]] - m.vertices[t[0]]) +
                                     b1 * (m.vertices[t[2]] - m.vertices[t[0]]);
        q.X_WG.translation() = p_WS + offset(rng) * m.faceNormal(f);
      }
      q.length = length(rng);
      q.width = width(rng);
      q.height = height(rng);
      q.rays_across = rays(rng);
      if (coin(rng) == 0) q.approach_axis_G = Eigen::Vector3d(g(rng), g(rng), g(rng));
      if (coin(rng) == 0) q.width_axis_G = Eigen::Vector3d(g(rng), g(rng), g(rng));

      const auto t0 = std::chrono::steady_clock::now();
      const bool by_rays = scene.approachBlocked(q);
      ray_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const bool by_fcl = fclCorridorHits(q, 0, obstacles);
      blocked += by_fcl;
      if (by_rays == by_fcl) continue;
      const double half_spacing = 0.5 * approachRaySpacing(q);
      if (by_rays && fclCorridorHits(q, kNumericBand, obstacles)) {
        ++numeric_band;
      } else if (!by_rays && !fclCorridorHits(q, -kNumericBand, obstacles)) {
        ++numeric_band;
      } else if (!by_rays && !fclCorridorHits(q, -(half_spacing + kNumericBand), obstacles)) {
        ++spacing_band;
      } else {
        ++failures;
        ADD_FAILURE() << "seed " << kSeed << " world " << w << " query " << k << ": rays say "
                      << (by_rays ? "blocked" : "clear") << ", FCL says "
                      << (by_fcl ? "blocked" : "clear") << " beyond the band; length " << q.length
                      << " width " << q.width << " height " << q.height << " rays_across "
                      << q.rays_across << "\nX_WG =\n"
                      << q.X_WG.matrix();
      }
    }
  }
  std::printf(
      "[ approach ] seed %u: %d cases, %d blocked by FCL; disagreements: %d within %.0e m of "
      "contact, "
      "%d within half the ray spacing, %d outside the band; %.2f us wall-clock per "
      "approachBlocked\n",
      kSeed, cases, blocked, numeric_band, kNumericBand, spacing_band, failures,
      1e6 * ray_seconds / cases);
  EXPECT_GE(cases, 1000);
  EXPECT_EQ(failures, 0);
  // Both outcomes are well represented, so agreement is not trivial.
  EXPECT_GT(blocked, cases / 5);
  EXPECT_LT(blocked, cases * 4 / 5);
}

}  // namespace
}  // namespace rsc
