// rsc::preprocess: preprocessScene on hand-made scenes with known answers
// (tests/data/preprocess), lever-arm bounds of computeLinkArtifacts against
// forward kinematics, and the artefact cache (fingerprint, round trip, stale).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"
#include "rsc/cache/cache_error.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"
#include "rsc/scenegen/shapes.h"
#include "test_support.h"

namespace rsc {
namespace {

namespace fs = std::filesystem;

fs::path dataRoot() { return test::dataDir() / "preprocess"; }

Scene load(const std::string& name) { return loadScene(dataRoot() / name); }

PreprocessParams smallParams() {
  PreprocessParams p;
  p.placements_per_object = 60;
  p.max_placement_attempts = 2000;
  p.constrained_samples = 5;
  return p;
}

// The table of table_box: top 1.2 x 0.8 m at z = 0.75, turned about z.
constexpr double kTableW = 1.2, kTableD = 0.8, kTableH = 0.75;

// Copies tests/data/preprocess to a fresh temporary directory (scenes refer to
// ../meshes and ../robot, so the whole folder goes).
fs::path copyData(const std::string& tag) {
  const fs::path dir = test::tempDir("preprocess_" + tag);
  fs::copy(dataRoot(), dir, fs::copy_options::recursive);
  return dir;
}

// Changes one byte of a file (the first character of its first line, a '#').
void touchByte(const fs::path& p) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  ASSERT_TRUE(f) << p;
  char c = 0;
  f.get(c);
  f.seekp(0);
  f.put(c == '#' ? '%' : '#');
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

// --- placements and support regions -----------------------------------------------

TEST(Preprocess, BoxTableHasOneRegionOfTheTopsArea) {
  const Scene scene = load("table_box");
  const SceneArtifacts a = preprocessScene(scene, smallParams());
  ASSERT_EQ(a.regions.size(), 1u);
  const SupportRegion& r = a.regions[0];
  EXPECT_EQ(r.owner, 0);
  // assimp reads OBJ coordinates as float (0.6 -> 0.6000000238): the exact
  // area of the loaded top is w * d only to float precision.
  EXPECT_NEAR(r.area, kTableW * kTableD, 1e-6);
  EXPECT_EQ(r.height, kTableH);  // 0.75 is exact in float
  EXPECT_TRUE(r.plane == Eigen::Vector3d(0, 0, kTableH)) << r.plane.transpose();
  EXPECT_TRUE(std::isinf(r.headroom)) << r.headroom;
  ASSERT_EQ(a.objects.size(), 1u);
  EXPECT_EQ(a.objects[0].name, "box");
  EXPECT_EQ(a.links.size(), static_cast<size_t>(scene.robot_model.numLinks()));
  for (const char* stage : {"fingerprint", "support", "hulls", "placements", "approach"})
    EXPECT_EQ(a.timings.count(stage), 1u) << stage;
}

// Cost cap: a table tessellated into 20,000 triangles is simplified for
// support extraction when over the budget, says so, and keeps its top.
TEST(Preprocess, TableOverTheTriangleBudgetIsSimplifiedAndSaysSo) {
  const fs::path dir = copyData("budget");
  const Eigen::AlignedBox3d box = loadMesh(dir / "meshes" / "table.obj").bounds();
  writeObj(dir / "meshes" / "table.obj", shapes::tessellatedBox(box.min(), box.max(), 20000));
  const Scene scene = loadScene(dir / "table_box");
  ASSERT_GT(scene.statics[0].mesh.triangles.size(), 19000u);
  PreprocessParams params = smallParams();
  params.support.max_triangles = 1000;
  std::string said;
  const SceneArtifacts a =
      preprocessScene(scene, params, [&](const std::string& stage, const std::string& detail) {
        said += stage + ": " + detail + "\n";
      });
  EXPECT_NE(said.find("static 'table': "), std::string::npos) << said;
  EXPECT_NE(said.find(" triangles simplified to at most 1000 for support extraction "
                      "(--support-triangle-budget)"),
            std::string::npos)
      << said;
  ASSERT_EQ(a.regions.size(), 1u);
  EXPECT_NEAR(a.regions[0].area, kTableW * kTableD, 0.01 * kTableW * kTableD);
  EXPECT_NEAR(a.regions[0].height, kTableH, 1e-6);
  EXPECT_FALSE(a.objects[0].placements.empty());
}

// Every placement, with either sampler: upright (initial orientation up to
// yaw), lowest point at h + placement_gap, centre of gravity over the table
// top, free of the table; and the yaws cover the circle.
TEST(Preprocess, PlacementsRestOnTheTopWithCogOverItAndVaryInYaw) {
  const Scene scene = load("table_box");
  const MovableObject& box = scene.movables[0];
  const CollisionWorld world(scene, 0.0);
  const Pose X_TW = scene.statics[0].X_WO.inverse();
  for (const bool rejection : {false, true}) {
    SCOPED_TRACE(rejection ? "rejection sampler" : "exact sampler");
    PreprocessParams params = smallParams();
    params.rejection_sampler = rejection;
    const SceneArtifacts a = preprocessScene(scene, params);
    ASSERT_EQ(a.regions.size(), 1u);
    const auto& placements = a.objects[0].placements;
    ASSERT_EQ(placements.size(), static_cast<size_t>(params.placements_per_object));
    std::vector<int> yaw_bins(8, 0);
    for (size_t k = 0; k < placements.size(); ++k) {
      SCOPED_TRACE("placement " + std::to_string(k));
      const PlacementCandidate& pc = placements[k];
      EXPECT_EQ(pc.region, 0);
      EXPECT_TRUE(pc.free_values.size() == 0);
      EXPECT_EQ(pc.grasp_clear.size(), box.grasps.size());
      // Upright: R * R0^T is a rotation about z.
      const Eigen::Matrix3d dR = pc.X_WO.linear() * box.X_WO.linear().transpose();
      EXPECT_NEAR((dR * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
      double z_lo = INFINITY;
      for (const auto& v : box.mesh.vertices) z_lo = std::min(z_lo, (pc.X_WO * v).z());
      EXPECT_NEAR(z_lo, kTableH + params.placement_gap, 1e-12);
      const Eigen::Vector3d cog_W = pc.X_WO * box.p_OCog;
      const Eigen::Vector3d cog_T = X_TW * cog_W;
      EXPECT_LE(std::abs(cog_T.x()), kTableW / 2 + 1e-9) << cog_T.transpose();
      EXPECT_LE(std::abs(cog_T.y()), kTableD / 2 + 1e-9) << cog_T.transpose();
      EXPECT_TRUE(regionContains(a.regions[0], cog_W.head<2>())) << cog_W.transpose();
      EXPECT_FALSE(world.objectInCollision(0, pc.X_WO, ObjectQuery{}));
      const double yaw = yawOf(dR);
      yaw_bins[std::min(7, static_cast<int>((yaw + M_PI) / (2 * M_PI) * 8))]++;
    }
    // 60 uniform yaws: every eighth of the circle gets some (p of an empty bin < 1e-3).
    for (int b = 0; b < 8; ++b) EXPECT_GT(yaw_bins[b], 0) << "yaw bin " << b;
  }
  // The collision check above can fail: the box 5 mm lower is in the table.
  Pose X = scene.movables[0].X_WO;
  X.translation().z() -= 0.005;
  EXPECT_TRUE(world.objectInCollision(0, X, ObjectQuery{}));
}

TEST(Preprocess, DeterministicForASeedAndSeedMatters) {
  const Scene scene = load("table_box");
  const PreprocessParams params = smallParams();
  const SceneArtifacts a = preprocessScene(scene, params);
  const SceneArtifacts b = preprocessScene(scene, params);
  ASSERT_EQ(a.objects[0].placements.size(), b.objects[0].placements.size());
  for (size_t k = 0; k < a.objects[0].placements.size(); ++k)
    EXPECT_TRUE(a.objects[0].placements[k].X_WO.matrix() ==
                b.objects[0].placements[k].X_WO.matrix())
        << k;
  PreprocessParams other = params;
  other.seed = params.seed + 1;
  const SceneArtifacts c = preprocessScene(scene, other);
  EXPECT_FALSE(a.objects[0].placements[0].X_WO.matrix() ==
               c.objects[0].placements[0].X_WO.matrix());
}

// --- grasp approach flags, constrained objects ------------------------------------

TEST(Preprocess, GraspCorridorThroughAWallIsBlockedAndTheOpenOneClear) {
  const Scene scene = load("wall_grasp");
  const SceneArtifacts a = preprocessScene(scene, smallParams());
  ASSERT_EQ(a.objects.size(), 2u);
  EXPECT_EQ(a.objects[0].initial_grasp_clear, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(a.objects[1].initial_grasp_clear, (std::vector<std::uint8_t>{1}));
  for (const auto& pc : a.objects[0].placements) EXPECT_EQ(pc.grasp_clear.size(), 2u);
}

TEST(Preprocess, ConstrainedObjectIsSampledAlongItsFreeCoordinate) {
  const Scene scene = load("wall_grasp");
  const PreprocessParams params = smallParams();
  const SceneArtifacts a = preprocessScene(scene, params);
  const MovableObject& slider = scene.movables[1];
  const auto& pcs = a.objects[1].placements;
  ASSERT_EQ(pcs.size(), static_cast<size_t>(params.constrained_samples));
  for (size_t k = 0; k < pcs.size(); ++k) {
    const double x = 0.2 * static_cast<double>(k) / (pcs.size() - 1);  // limits included
    ASSERT_EQ(pcs[k].free_values.size(), 6);
    EXPECT_NEAR(pcs[k].free_values[0], x, 1e-12) << k;
    EXPECT_EQ(pcs[k].free_values.tail<5>().norm(), 0.0) << k;
    EXPECT_EQ(pcs[k].region, -1);
    const Eigen::Vector3d expect = slider.X_WO.translation() + Eigen::Vector3d(x, 0, 0);
    EXPECT_NEAR((pcs[k].X_WO.translation() - expect).norm(), 0.0, 1e-12) << k;
    EXPECT_TRUE(pcs[k].X_WO.linear().isApprox(slider.X_WO.linear(), 1e-12)) << k;
    EXPECT_EQ(pcs[k].grasp_clear.size(), 1u);
  }
}

// --- stacking ---------------------------------------------------------------------

TEST(Preprocess, StackedBoxRestsOnItsSupportAndNothingElseDoes) {
  const Scene scene = load("stacked");
  const SceneArtifacts a = preprocessScene(scene, smallParams());
  const int bottom = scene.movableIndex("bottom"), top = scene.movableIndex("top");
  ASSERT_GE(bottom, 0);
  ASSERT_GE(top, 0);
  for (size_t i = 0; i < scene.movables.size(); ++i) {
    SCOPED_TRACE(scene.movables[i].name);
    const auto& o = a.objects[i];
    EXPECT_EQ(o.rests_on,
              (static_cast<int>(i) == top ? std::vector<int>{bottom} : std::vector<int>{}));
    EXPECT_EQ(o.supports,
              (static_cast<int>(i) == bottom ? std::vector<int>{top} : std::vector<int>{}));
  }
}

// A hinged door's samples are spread over its range, limits included, and
// those where it meets a static obstacle are dropped: with the range widened
// to swing the door back into the cubicle's side wall, the kept samples are
// exactly the collision-free ones of the evenly spaced angles.
TEST(Preprocess, DoorSamplesClearTheStatics) {
  Scene scene = loadScene(test::dataDir() / "rsc" / "door");
  const int door = scene.movableIndex("door");
  ASSERT_GE(door, 0);
  ASSERT_TRUE(scene.movables[door].motion.has_value());
  MotionConstraint& m = *scene.movables[door].motion;
  m.lower[5] = -3.0;
  m.upper[5] = 3.0;
  PreprocessParams params = smallParams();
  params.constrained_samples = 61;
  const SceneArtifacts a = preprocessScene(scene, params);
  const CollisionWorld exact(scene, 0.0);
  int free = 0;
  for (int k = 0; k < params.constrained_samples; ++k) {
    Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
    v[5] = -3.0 + 6.0 * k / (params.constrained_samples - 1);
    free += exact.objectInCollision(door, constrainedPose(scene.movables[door], v), ObjectQuery())
                ? 0
                : 1;
  }
  ASSERT_GT(free, 0);
  ASSERT_LT(free, params.constrained_samples) << "no angle of the widened range meets a static";
  const auto& kept = a.objects[door].placements;
  EXPECT_EQ(static_cast<int>(kept.size()), free);
  for (const auto& pc : kept) {
    EXPECT_FALSE(exact.objectInCollision(door, pc.X_WO, ObjectQuery()))
        << "angle " << pc.free_values[5];
    EXPECT_GE(pc.free_values[5], -3.0);
    EXPECT_LE(pc.free_values[5], 3.0);
  }
}

// --- lever-arm bounds -------------------------------------------------------------

// For random configurations (continuous joints well beyond one turn), the
// world distance of every hull vertex of a link from the world axis of each
// upstream revolute/continuous planning joint is at most lever[j]; the bound
// about the link's own joint is attained; prismatic upstream joints give 1
// and joints that do not move the link 0.
TEST(LinkArtifacts, LeverBoundsHoldForRandomConfigurations) {
  RobotModel robot = RobotModel::loadUrdf(dataRoot() / "robot" / "chain.urdf");
  robot.setEndEffector("tool");
  robot.setBasePose(
      poseFromXyzRpy(Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(0.1, -0.2, 0.7)));
  ASSERT_EQ(robot.dof(), 4);
  const std::vector<LinkArtifacts> links = computeLinkArtifacts(robot);
  ASSERT_EQ(links.size(), static_cast<size_t>(robot.numLinks()));
  const auto& pj = robot.planningJoints();

  // upstream[i][j]: planning joint j lies on the path from link i to the root.
  std::vector<std::vector<bool>> upstream(robot.numLinks(), std::vector<bool>(pj.size(), false));
  for (int i = 0; i < robot.numLinks(); ++i) {
    for (int cur = i; robot.link(cur).parent_joint >= 0;
         cur = robot.joint(robot.link(cur).parent_joint).parent_link) {
      for (size_t j = 0; j < pj.size(); ++j)
        if (pj[j] == robot.link(cur).parent_joint) upstream[i][j] = true;
    }
  }

  for (int i = 0; i < robot.numLinks(); ++i) {
    SCOPED_TRACE("link " + robot.link(i).name);
    EXPECT_EQ(links[i].name, robot.link(i).name);
    EXPECT_EQ(links[i].hull.empty(), robot.link(i).collision.empty());
    ASSERT_EQ(links[i].lever.size(), pj.size());
    for (size_t j = 0; j < pj.size(); ++j) {
      const Joint& J = robot.joint(pj[j]);
      if (!upstream[i][j] || links[i].hull.empty())
        EXPECT_EQ(links[i].lever[j], 0.0) << "joint " << J.name;
      else if (J.type == JointType::Prismatic)
        EXPECT_EQ(links[i].lever[j], 1.0) << "joint " << J.name;
      else
        EXPECT_GT(links[i].lever[j], 0.0) << "joint " << J.name;
    }
  }
  // Spot checks of the URDF: link3 sits behind the prismatic j3; the sensor
  // hangs off link1 and only j1 moves it.
  const int sensor = robot.linkIndex("sensor"), link3 = robot.linkIndex("link3");
  EXPECT_EQ(links[sensor].lever[1], 0.0);
  EXPECT_GT(links[sensor].lever[0], 0.0);
  EXPECT_EQ(links[link3].lever[2], 1.0);

  const std::uint64_t seed = 20240611;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  std::vector<Pose> X_WL;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::VectorXd q(robot.dof());
    for (int d = 0; d < robot.dof(); ++d) {
      const double l = std::isfinite(lo[d]) ? lo[d] : -3 * M_PI;
      const double h = std::isfinite(hi[d]) ? hi[d] : 3 * M_PI;
      // Every tenth configuration at the limits (where prismatic offsets peak).
      q[d] = trial % 10 == 0 ? (u(rng) < 0.5 ? l : h) : l + u(rng) * (h - l);
    }
    robot.forwardKinematics(q, X_WL);
    for (int i = 0; i < robot.numLinks(); ++i) {
      for (size_t j = 0; j < pj.size(); ++j) {
        const Joint& J = robot.joint(pj[j]);
        if (!upstream[i][j] || J.type == JointType::Prismatic) continue;
        const Pose X_WJ = X_WL[J.parent_link] * J.X_PJ;
        const Eigen::Vector3d p_WJ = X_WJ.translation();
        const Eigen::Vector3d a_W = (X_WJ.linear() * J.axis).normalized();
        double worst = 0.0;
        for (const auto& v : links[i].hull.vertices) {
          const Eigen::Vector3d r = X_WL[i] * v - p_WJ;
          worst = std::max(worst, (r - a_W * a_W.dot(r)).norm());
        }
        EXPECT_LE(worst, links[i].lever[j] + 1e-9)
            << "seed " << seed << " trial " << trial << " link " << robot.link(i).name << " joint "
            << J.name << " q = " << q.transpose();
        // About the link's own joint the distance does not depend on q: tight.
        if (robot.link(i).parent_joint == pj[j]) {
          EXPECT_NEAR(worst, links[i].lever[j], 1e-9) << "link " << robot.link(i).name;
        }
      }
    }
  }
}

// --- fingerprint and cache ----------------------------------------------------------

// Each parameter of PreprocessParams, changed on its own, changes the
// fingerprint; a mesh byte does too; the same inputs give the same one.
TEST(PreprocessCache, FingerprintChangesWithEveryParameterAndMeshByte) {
  const fs::path dir = copyData("fingerprint");
  const Scene scene = loadScene(dir / "table_box");
  const PreprocessParams base;
  const Fingerprint fp0 = computeFingerprint(scene, base);
  EXPECT_EQ(computeFingerprint(scene, base), fp0);
  EXPECT_EQ(preprocessScene(scene, smallParams()).fingerprint,
            computeFingerprint(scene, smallParams()));

  const std::vector<std::pair<std::string, std::function<void(PreprocessParams&)>>> changes = {
      {"support.normal_tolerance_deg",
       [](PreprocessParams& p) { p.support.normal_tolerance_deg += 1; }},
      {"support.height_tolerance", [](PreprocessParams& p) { p.support.height_tolerance *= 2; }},
      {"support.min_region_area", [](PreprocessParams& p) { p.support.min_region_area *= 2; }},
      {"support.min_headroom", [](PreprocessParams& p) { p.support.min_headroom *= 2; }},
      {"support.headroom_resolution",
       [](PreprocessParams& p) { p.support.headroom_resolution *= 2; }},
      {"support.headroom_relative_resolution",
       [](PreprocessParams& p) { p.support.headroom_relative_resolution *= 0.5; }},
      {"support.max_headroom_levels",
       [](PreprocessParams& p) { p.support.max_headroom_levels += 1; }},
      {"support.clean_input",
       [](PreprocessParams& p) { p.support.clean_input = !p.support.clean_input; }},
      {"support.max_triangles", [](PreprocessParams& p) { p.support.max_triangles /= 2; }},
      {"placements_per_object", [](PreprocessParams& p) { p.placements_per_object += 1; }},
      {"max_placement_attempts", [](PreprocessParams& p) { p.max_placement_attempts += 1; }},
      {"seed", [](PreprocessParams& p) { p.seed += 1; }},
      {"rejection_sampler",
       [](PreprocessParams& p) { p.rejection_sampler = !p.rejection_sampler; }},
      {"approach_rays", [](PreprocessParams& p) { p.approach_rays += 1; }},
      {"constrained_samples", [](PreprocessParams& p) { p.constrained_samples += 1; }},
      {"placement_gap", [](PreprocessParams& p) { p.placement_gap *= 2; }},
      {"resting_tolerance", [](PreprocessParams& p) { p.resting_tolerance *= 2; }},
  };
  for (const auto& [name, change] : changes) {
    PreprocessParams p = base;
    change(p);
    EXPECT_NE(computeFingerprint(scene, p), fp0)
        << "parameter " << name << " is not in the fingerprint";
  }

  touchByte(dir / "meshes" / "table.obj");
  EXPECT_NE(computeFingerprint(scene, base), fp0) << "a mesh byte changed";
  fs::remove_all(dir);
}

void expectSameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) EXPECT_TRUE(a.vertices[i] == b.vertices[i]) << i;
  EXPECT_EQ(a.triangles, b.triangles);
}

void expectSameParams(const PreprocessParams& a, const PreprocessParams& b) {
  EXPECT_EQ(a.support.normal_tolerance_deg, b.support.normal_tolerance_deg);
  EXPECT_EQ(a.support.height_tolerance, b.support.height_tolerance);
  EXPECT_EQ(a.support.min_region_area, b.support.min_region_area);
  EXPECT_EQ(a.support.min_headroom, b.support.min_headroom);
  EXPECT_EQ(a.support.headroom_resolution, b.support.headroom_resolution);
  EXPECT_EQ(a.support.headroom_relative_resolution, b.support.headroom_relative_resolution);
  EXPECT_EQ(a.support.max_headroom_levels, b.support.max_headroom_levels);
  EXPECT_EQ(a.support.clean_input, b.support.clean_input);
  EXPECT_EQ(a.placements_per_object, b.placements_per_object);
  EXPECT_EQ(a.max_placement_attempts, b.max_placement_attempts);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.rejection_sampler, b.rejection_sampler);
  EXPECT_EQ(a.approach_rays, b.approach_rays);
  EXPECT_EQ(a.constrained_samples, b.constrained_samples);
  EXPECT_EQ(a.placement_gap, b.placement_gap);
  EXPECT_EQ(a.resting_tolerance, b.resting_tolerance);
}

void expectSameArtifacts(const SceneArtifacts& a, const SceneArtifacts& b) {
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  expectSameParams(a.params, b.params);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (size_t r = 0; r < a.regions.size(); ++r) {
    SCOPED_TRACE("region " + std::to_string(r));
    const SupportRegion &x = a.regions[r], &y = b.regions[r];
    EXPECT_EQ(x.owner, y.owner);
    EXPECT_EQ(x.surface, y.surface);
    EXPECT_EQ(x.height, y.height);
    EXPECT_TRUE(x.plane == y.plane) << x.plane.transpose() << " vs " << y.plane.transpose();
    EXPECT_EQ(x.area, y.area);
    EXPECT_EQ(x.headroom, y.headroom);
    ASSERT_EQ(x.polygons.size(), y.polygons.size());
    for (size_t k = 0; k < x.polygons.size(); ++k) {
      EXPECT_EQ(x.polygons[k].outer, y.polygons[k].outer);
      EXPECT_EQ(x.polygons[k].holes, y.polygons[k].holes);
    }
    EXPECT_EQ(x.triangles, y.triangles);
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    SCOPED_TRACE("object " + a.objects[i].name);
    const ObjectArtifacts &x = a.objects[i], &y = b.objects[i];
    EXPECT_EQ(x.name, y.name);
    expectSameMesh(x.hull, y.hull);
    EXPECT_EQ(x.initial_grasp_clear, y.initial_grasp_clear);
    EXPECT_EQ(x.rests_on, y.rests_on);
    EXPECT_EQ(x.supports, y.supports);
    ASSERT_EQ(x.placements.size(), y.placements.size());
    for (size_t k = 0; k < x.placements.size(); ++k) {
      const PlacementCandidate &p = x.placements[k], &q = y.placements[k];
      EXPECT_TRUE(p.X_WO.matrix() == q.X_WO.matrix()) << "placement " << k;
      EXPECT_EQ(p.region, q.region) << "placement " << k;
      EXPECT_TRUE(p.free_values.size() == q.free_values.size() && p.free_values == q.free_values)
          << "placement " << k;
      EXPECT_EQ(p.grasp_clear, q.grasp_clear) << "placement " << k;
    }
  }
  ASSERT_EQ(a.links.size(), b.links.size());
  for (size_t i = 0; i < a.links.size(); ++i) {
    SCOPED_TRACE("link " + a.links[i].name);
    EXPECT_EQ(a.links[i].name, b.links[i].name);
    expectSameMesh(a.links[i].hull, b.links[i].hull);
    EXPECT_EQ(a.links[i].lever, b.links[i].lever);
  }
}

// A cache with every kind of content (regions, free and constrained
// placements, grasp flags, stacking, links) and non-default values of every
// parameter comes back field for field, bit for bit.
TEST(PreprocessCache, SaveLoadRoundTripsExactly) {
  const fs::path dir = copyData("roundtrip");
  for (const char* name : {"wall_grasp", "stacked"}) {
    SCOPED_TRACE(name);
    const Scene scene = loadScene(dir / name);
    PreprocessParams params = smallParams();
    params.seed = 77;
    params.approach_rays = 4;
    params.placement_gap = 0.0015;
    params.resting_tolerance = 0.004;
    params.support.normal_tolerance_deg = 4.0;
    params.support.min_headroom = 0.03;
    params.support.headroom_relative_resolution = 0.25;
    params.support.max_headroom_levels = 4;
    const SceneArtifacts built = preprocessScene(scene, params);
    const fs::path path = dir / (std::string(name) + ".rsccache");
    saveArtifacts(path, built);
    const SceneArtifacts loaded = loadArtifacts(path, scene);
    expectSameArtifacts(built, loaded);
    EXPECT_EQ(built.timings, loaded.timings);
  }
  fs::remove_all(dir);
}

// After a mesh byte changes, loading the old cache fails as stale (and names
// the fix); the cache itself is intact.
TEST(PreprocessCache, StaleCacheIsRejected) {
  const fs::path dir = copyData("stale");
  const Scene scene = loadScene(dir / "table_box");
  const fs::path path = defaultCachePath(scene);
  EXPECT_EQ(path, scene.dir / ".rsc-cache" / "artifacts.rsccache");
  saveArtifacts(path, preprocessScene(scene, smallParams()));
  EXPECT_NO_THROW(loadArtifacts(path, scene));

  touchByte(dir / "meshes" / "box.obj");
  try {
    loadArtifacts(path, scene);
    ADD_FAILURE() << "a stale cache was accepted";
  } catch (const CacheError& e) {
    EXPECT_EQ(e.kind(), CacheErrorKind::kStaleFingerprint) << e.what();
    EXPECT_NE(std::string(e.what()).find("rsc-preprocess --force"), std::string::npos) << e.what();
  }
  // Restoring the byte makes the same cache valid again.
  touchByte(dir / "meshes" / "box.obj");
  EXPECT_NO_THROW(loadArtifacts(path, scene));
  fs::remove_all(dir);
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// `text` with its one occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the scene any more";
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' is there twice";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The fingerprint covers what preprocessing reads: the goals and the
// planner's settings in scene.yaml are not among it, so editing them keeps a
// cache built before; a movable object's pose and a static's mesh are.
TEST(PreprocessCache, GoalsAndPlannerSettingsAreNotInTheFingerprint) {
  const fs::path dir = copyData("goals");
  const fs::path file = dir / "stacked" / "scene.yaml";
  const std::string original = readText(file);
  const Scene scene = loadScene(file);
  const PreprocessParams params = smallParams();
  const Fingerprint fp0 = computeFingerprint(scene, params);
  const fs::path path = defaultCachePath(scene);
  saveArtifacts(path, preprocessScene(scene, params));

  const std::string goal_pose = "pose: {xyz: [0.3, 0.2, 0.791], rpy: [0, 0, 0]}";
  const std::string goal = "goal:\n  object: top\n  " + goal_pose;
  const std::vector<std::pair<std::string, std::string>> kept = {
      {"a goal pose",
       replaced(original, goal_pose, "pose: {xyz: [0.35, 0.25, 0.8], rpy: [0, 0, 1]}")},
      {"a second goal (goals: a list)",
       replaced(original, goal,
                "goals:\n  - {object: top, " + goal_pose +
                    "}\n"
                    "  - {object: side, pose: {xyz: [-0.3, 0.2, 0.791], rpy: [0, 0, 0]}}")},
      {"planner settings", original + "planner:\n  padding: 0.02\n  rrt: {range: 0.5}\n"},
      {"a comment", "# edited\n" + original},
  };
  for (const auto& [what, text] : kept) {
    SCOPED_TRACE(what);
    writeText(file, text);
    const Scene edited = loadScene(file);
    EXPECT_EQ(computeFingerprint(edited, params), fp0);
    EXPECT_NO_THROW(loadArtifacts(path, edited));
  }

  const std::vector<std::pair<std::string, std::string>> changed = {
      {"a movable object's pose",
       replaced(original, "pose: {xyz: [0.3, 0, 0.921]", "pose: {xyz: [0.3, 0.01, 0.921]")},
      {"a static's mesh",
       replaced(original, "mesh: ../meshes/table.obj", "mesh: ../meshes/table2.obj")},
      {"the scene's preprocess settings", original + "preprocess:\n  support: {min_area: 0.01}\n"},
  };
  // The same table, other bytes: the scene still loads.
  writeText(dir / "meshes" / "table2.obj", readText(dir / "meshes" / "table.obj") + "# a copy\n");
  for (const auto& [what, text] : changed) {
    SCOPED_TRACE(what);
    writeText(file, text);
    const Scene edited = loadScene(file);
    EXPECT_NE(computeFingerprint(edited, params), fp0);
    try {
      loadArtifacts(path, edited);
      ADD_FAILURE() << "a stale cache was accepted";
    } catch (const CacheError& e) {
      EXPECT_EQ(e.kind(), CacheErrorKind::kStaleFingerprint) << e.what();
    }
  }
  // The same mesh edited in place, under the scene as it was.
  writeText(file, original);
  touchByte(dir / "meshes" / "table.obj");
  EXPECT_NE(computeFingerprint(loadScene(file), params), fp0);
  fs::remove_all(dir);
}

TEST(Preprocess, NegativeCountsAreInputErrors) {
  const Scene scene = load("table_box");
  PreprocessParams params = smallParams();
  params.placements_per_object = -1;
  EXPECT_THROW_MSG(preprocessScene(scene, params), InputError, "must not be negative");
}

}  // namespace
}  // namespace rsc
