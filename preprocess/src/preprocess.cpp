#include "rsc/preprocess/preprocess.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "rsc/common/error.h"
#include "rsc/mesh/sampler.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/plan/planner_options.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/fast_hull.h"
#include "rsc/proximity/self_collision_sampling.h"
#include "rsc/proximity/sphere_filter.h"
#include "rsc/raycast/rays.h"
#include "rsc/surfaces/hull.h"
#include "rsc/surfaces/support.h"

namespace rsc {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// How deep an object may rest in its support (mesh noise), metres.
constexpr float kRestingDepth = 0.002f;

// How far the object's lowest point (world height z_lo_R relative to its
// origin, for its initial orientation) is above the static under its centre
// of gravity at the start: +inf when nothing is within `tolerance` below
// it; negative when it sinks into it.
double restingGap(const RayScene& rays, const MovableObject& obj, double z_lo_R, double tolerance) {
  const Eigen::Vector3d cog = obj.X_WO * obj.p_OCog;
  const double up = static_cast<double>(kRestingDepth) + 1e-4;
  const Eigen::Vector3d from(cog.x(), cog.y(), obj.X_WO.translation().z() + z_lo_R + up);
  const double d = rays.castRay(from, -Eigen::Vector3d::UnitZ(), 0.0, up + tolerance);
  return std::isfinite(d) ? d - up : std::numeric_limits<double>::infinity();
}

// Rotation about z by yaw, applied in the world frame.
Eigen::Matrix3d yawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::AlignedBox3d worldBox(const TriangleMesh& mesh, const Pose& X_WO) {
  Eigen::AlignedBox3d b;
  for (const auto& v : mesh.vertices) b.extend(X_WO * v);
  return b;
}

ApproachQuery approachQuery(const Scene& scene, const Pose& X_WG, int rays) {
  ApproachQuery q;
  q.X_WG = X_WG;
  q.approach_axis_G = scene.robot.approach_axis.normalized();
  // A width axis orthogonal to the approach: the EE axis least aligned with it.
  const Eigen::Vector3d a = q.approach_axis_G;
  Eigen::Vector3d w = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  w = (w - a * a.dot(w)).normalized();
  q.width_axis_G = w;
  q.length = scene.robot.approach_length;
  q.width = scene.robot.approach_width;
  q.height = scene.robot.approach_height;
  q.rays_across = rays;
  return q;
}

std::vector<std::uint8_t> graspFlags(const Scene& scene, const RayScene& rays,
                                     const MovableObject& obj, const Pose& X_WO, int n_rays) {
  std::vector<std::uint8_t> flags;
  for (const Pose& X_OG : obj.grasps)
    flags.push_back(rays.approachBlocked(approachQuery(scene, X_WO * X_OG, n_rays)) ? 0 : 1);
  return flags;
}

}  // namespace

std::vector<LinkArtifacts> computeLinkArtifacts(const RobotModel& robot) {
  const int n = robot.dof();
  const auto& pj = robot.planningJoints();
  std::vector<LinkArtifacts> out(robot.numLinks());
  for (int i = 0; i < robot.numLinks(); ++i) {
    const Link& link = robot.link(i);
    LinkArtifacts& la = out[i];
    la.name = link.name;
    la.lever.assign(n, 0.0);
    TriangleMesh all;
    for (const Shape& s : link.collision) all.append(s.toMesh());
    if (all.empty()) continue;
    la.hull = convexHull(all);
    // Radius of the hull about the link frame's origin.
    double radius = 0.0;
    for (const auto& v : la.hull.vertices) radius = std::max(radius, v.norm());
    // Walk up the chain: `offset` bounds the distance from the current joint's
    // origin to the link frame origin, over every configuration.
    double offset = 0.0;
    int cur = i;
    while (robot.link(cur).parent_joint >= 0) {
      const int ji = robot.link(cur).parent_joint;
      const Joint& J = robot.joint(ji);
      const auto it = std::find(pj.begin(), pj.end(), ji);
      if (it != pj.end()) {
        const int j = static_cast<int>(it - pj.begin());
        if (J.type == JointType::Prismatic) {
          la.lever[j] = 1.0;
        } else if (cur == i) {
          // The link's own joint: its axis passes through the link frame origin.
          la.lever[j] = maxDistanceFromAxis(la.hull, Eigen::Vector3d::Zero(), J.axis);
        } else {
          la.lever[j] = offset + radius;
        }
      }
      // From the parent link's frame to this joint's frame, then its travel.
      offset += J.X_PJ.translation().norm();
      if (J.type == JointType::Prismatic) offset += std::max(std::abs(J.lower), std::abs(J.upper));
      cur = J.parent_link;
    }
  }
  return out;
}

std::vector<CachedHull> runTimeHulls(const Scene& scene, std::vector<CachedTriangleTree>* trees) {
  const ConvexHullRecorder recorder;
  const PlannerOptions defaults;
  const auto addTrees = [trees](const CollisionWorld& world) {
    if (!trees) return;
    for (TriangleTreeEntry& e : world.triangleTreeLayouts()) {
      const auto same = [&e](const CachedTriangleTree& t) { return t.mesh_hash == e.mesh_hash; };
      if (std::none_of(trees->begin(), trees->end(), same))
        trees->push_back({e.mesh_hash, e.vertices, e.triangles, std::move(e.layout.order),
                          std::move(e.layout.topology)});
    }
  };
  // rsc-plan's exact checker (planWithChecks, the feasibility check and the
  // search's exact world have the same geometry), then the search's two
  // padded worlds (search.cpp makeWorld).
  {
    const CollisionWorld exact(scene, 0.0, false, SelfCollisionUse::kCheckNever);
    addTrees(exact);
  }
  for (const double padding :
       {defaults.padding, std::min(defaults.padding, defaults.grasp_clearance)}) {
    CollisionWorld padded(scene, padding, /*inflate_primitives=*/true);
    padded.cullUnreachableStatics();
    addTrees(padded);
  }
  std::vector<CachedHull> out;
  for (const ConvexHullEntry& e : recorder.entries())
    out.push_back({e.key.points, e.key.hash, e.hull});
  return out;
}

SceneArtifacts preprocessScene(const Scene& scene, const PreprocessParams& params,
                               const ProgressFn& progress) {
  const CollisionWorld world(scene, 0.0);
  return preprocessScene(world, params, progress);
}

SelfCollisionMatrix computeSelfCollision(const CollisionWorld& world,
                                         const PreprocessParams& params) {
  try {
    return computeSelfCollisionMatrix(world, selfCollisionParams(params));
  } catch (const std::invalid_argument& e) {
    throw InputError(world.scene().file.string(), e.what(), -1, "self-collision matrix");
  }
}

std::string describeSelfCollisionCounts(const SelfCollisionMatrix& matrix) {
  static const char* kNames[kNumSelfCollisionReasons] = {
      "adjacent", "never moving", "SRDF", "scene", "default", "always", "never"};
  const auto counts = matrix.counts();
  std::string out;
  for (int r = 0; r < kNumSelfCollisionReasons; ++r)
    out += (r ? ", " : "") + std::string(kNames[r]) + " " + std::to_string(counts[r]);
  return out + " (" + std::to_string(matrix.samples) + " samples)";
}

SceneArtifacts preprocessScene(const CollisionWorld& world, const PreprocessParams& params,
                               const ProgressFn& progress,
                               const SelfCollisionMatrix* self_collision) {
  const Scene& scene = world.scene();
  auto say = [&](const std::string& stage, const std::string& detail) {
    if (progress) progress(stage, detail);
  };
  if (params.placements_per_object < 0 || params.max_placement_attempts < 0)
    throw InputError(scene.file.string(), "placement counts must not be negative");
  if (params.placements_per_object > params.max_placement_attempts)
    throw InputError(scene.file.string(),
                     std::to_string(params.placements_per_object) +
                         " placements per object: at most " +
                         std::to_string(params.max_placement_attempts) +
                         " (the sampler makes that many attempts per object, each giving at "
                         "most one placement)");
  SceneArtifacts a;
  a.params = params;
  auto t0 = Clock::now();
  say("fingerprint", std::to_string(scene.inputFiles().size()) + " input files");
  a.fingerprint = computeFingerprint(scene, params);
  a.timings["fingerprint"] = since(t0);

  // Static geometry in the world frame.
  std::vector<TriangleMesh> statics_W;
  for (const auto& s : scene.statics) statics_W.push_back(s.mesh.transformed(s.X_WO));

  t0 = Clock::now();
  say("support", std::to_string(statics_W.size()) + " static obstacles");
  const int budget = params.support.max_triangles;
  for (std::size_t s = 0; s < statics_W.size(); ++s)
    if (budget > 0 && statics_W[s].triangles.size() > static_cast<std::size_t>(budget))
      say("support", "static '" + scene.statics[s].name +
                         "': " + std::to_string(statics_W[s].triangles.size()) +
                         " triangles simplified to at most " + std::to_string(budget) +
                         " for support extraction (--support-triangle-budget)");
  a.regions = extractSupportRegions(statics_W, params.support);
  a.timings["support"] = since(t0);

  t0 = Clock::now();
  if (self_collision) {
    a.self_collision = *self_collision;
  } else {
    say("self-collision", std::to_string(params.self_collision_samples) + " configurations");
    a.self_collision = computeSelfCollision(world, params);
  }
  a.timings["self_collision"] = since(t0);

  t0 = Clock::now();
  say("hulls", std::to_string(scene.robot_model.numLinks()) + " links, " +
                   std::to_string(scene.movables.size()) + " objects");
  a.links = computeLinkArtifacts(scene.robot_model);
  a.objects.resize(scene.movables.size());
  for (size_t i = 0; i < scene.movables.size(); ++i) {
    a.objects[i].name = scene.movables[i].name;
    a.objects[i].hull = convexHull(scene.movables[i].mesh);
  }
  a.timings["hulls"] = since(t0);

  // Sphere models of the links (issue 26; not used by the planner yet).
  t0 = Clock::now();
  say("spheres", std::to_string(scene.robot_model.numLinks()) + " links");
  a.link_spheres = computeLinkSpheres(scene.robot_model, a.links);
  a.timings["spheres"] = since(t0);

  // What rsc-plan starts from: the meshes as loaded, and the run-time hulls
  // of its collision worlds.
  t0 = Clock::now();
  a.meshes = sceneMeshes(scene);
  a.hulls = runTimeHulls(scene, &a.trees);
  for (HullCover& c : linkHullCovers(scene.robot_model))
    a.hull_covers.push_back({std::move(c.hull), std::move(c.cover)});
  say("start-up", std::to_string(a.meshes.size()) + " meshes, " + std::to_string(a.hulls.size()) +
                      " run-time hulls, " + std::to_string(a.trees.size()) + " triangle trees, " +
                      std::to_string(a.hull_covers.size()) + " sphere covers");
  a.timings["startup"] = since(t0);

  // Which objects rest on which at the start.
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const auto& m : scene.movables) boxes.push_back(worldBox(m.mesh, m.X_WO));
  for (size_t i = 0; i < scene.movables.size(); ++i) {
    const Eigen::Vector3d cog_W = scene.movables[i].X_WO * scene.movables[i].p_OCog;
    for (size_t j = 0; j < scene.movables.size(); ++j) {
      if (i == j) continue;
      const double gap = boxes[i].min().z() - boxes[j].max().z();
      const bool over = cog_W.x() >= boxes[j].min().x() && cog_W.x() <= boxes[j].max().x() &&
                        cog_W.y() >= boxes[j].min().y() && cog_W.y() <= boxes[j].max().y();
      if (over && gap > -params.resting_tolerance && gap < params.resting_tolerance) {
        a.objects[i].rests_on.push_back(static_cast<int>(j));
        a.objects[j].supports.push_back(static_cast<int>(i));
      }
    }
  }

  t0 = Clock::now();
  say("placements", std::to_string(params.placements_per_object) + " per object, " +
                        (params.rejection_sampler ? "rejection sampler (paper Eq. 2-3)"
                                                  : "exact area-weighted sampler"));
  std::mt19937_64 rng(params.seed);
  std::unique_ptr<PlacementSampler> exact;
  std::unique_ptr<RejectionSampler> rejection;
  if (params.rejection_sampler)
    rejection = std::make_unique<RejectionSampler>(a.regions);
  else
    exact = std::make_unique<PlacementSampler>(a.regions);
  const bool no_support = params.rejection_sampler ? rejection->empty() : exact->empty();
  // Placements may rest on their support: an object touches (or, as mesh
  // noise, sinks up to 2 mm into) the static it stands on.
  AllowedCollisions resting = world.allowed();
  for (size_t i = 0; i < scene.movables.size(); ++i)
    for (size_t s = 0; s < scene.statics.size(); ++s)
      resting.set({BodyRef::Kind::Movable, static_cast<int>(i)},
                  {BodyRef::Kind::Static, static_cast<int>(s)}, kRestingDepth);
  ObjectQuery statics_only;  // a constrained object hangs: nothing may touch
  ObjectQuery resting_on_statics;
  resting_on_statics.allowed = &resting;
  const RayScene rays(statics_W);
  for (size_t i = 0; i < scene.movables.size(); ++i) {
    const MovableObject& obj = scene.movables[i];
    ObjectArtifacts& oa = a.objects[i];
    if (obj.motion) {
      // Samples along the free coordinates, limits included; those where the
      // object meets a static obstacle (a door swung into a wall) are dropped.
      const MotionConstraint& m = *obj.motion;
      const int n = std::max(2, params.constrained_samples);
      for (int k = 0; k < n; ++k) {
        Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
        const double s = static_cast<double>(k) / (n - 1);
        for (int d = 0; d < 6; ++d)
          if (m.free[d]) v[d] = m.lower[d] + s * (m.upper[d] - m.lower[d]);
        PlacementCandidate pc;
        pc.X_WO = constrainedPose(obj, v);
        pc.free_values = v;
        if (world.objectInCollision(static_cast<int>(i), pc.X_WO, statics_only)) continue;
        oa.placements.push_back(std::move(pc));
      }
      continue;
    }
    if (no_support) continue;
    // Upright orientation = the initial one up to yaw; lowest point and height
    // do not depend on the yaw.
    const Eigen::Matrix3d R0 = obj.X_WO.linear();
    double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
    for (const auto& v : obj.mesh.vertices) {
      const double z = (R0 * v).z();
      z_lo = std::min(z_lo, z);
      z_hi = std::max(z_hi, z);
    }
    const double height = z_hi - z_lo;
    const Eigen::Vector3d cog_R = R0 * obj.p_OCog;  // COG offset in the rotated frame
    // Placements rest as the object does at the start when it stands on a
    // static closer than the placement gap (zero gap, as scenes exported
    // from simulators are): a grasp that reaches it there reaches it at
    // every placement of the same height (a planar arm's plane).
    // Embree's single precision: within 10 um of either end is that end.
    double gap = std::clamp(restingGap(rays, obj, z_lo, params.resting_tolerance), 0.0,
                            params.placement_gap);
    if (gap > params.placement_gap - 1e-5) gap = params.placement_gap;
    if (gap < 1e-5) gap = 0.0;
    int attempts = 0;
    while (static_cast<int>(oa.placements.size()) < params.placements_per_object &&
           attempts < params.max_placement_attempts) {
      ++attempts;
      const SupportSample p =
          params.rejection_sampler ? rejection->sample(rng) : exact->sample(rng);
      // Uniform in [-pi, pi) from 53 random bits: the same on every standard library.
      const double yaw = -M_PI + 2.0 * M_PI * static_cast<double>(rng() >> 11) * 0x1.0p-53;
      const SupportRegion& region = a.regions[p.region];
      if (height + gap > region.headroom) continue;
      Pose X = Pose::Identity();
      X.linear() = yawRotation(yaw) * R0;
      // The COG goes over the sampled point; the lowest point rests on the plane.
      const Eigen::Vector3d cog_W = yawRotation(yaw) * cog_R;
      X.translation() =
          Eigen::Vector3d(p.p_W.x() - cog_W.x(), p.p_W.y() - cog_W.y(), p.p_W.z() - z_lo + gap);
      if (world.objectInCollision(static_cast<int>(i), X, resting_on_statics)) continue;
      PlacementCandidate pc;
      pc.X_WO = X;
      pc.region = p.region;
      oa.placements.push_back(std::move(pc));
    }
  }
  a.timings["placements"] = since(t0);

  t0 = Clock::now();
  say("approach", "ray bundles over grasp approach corridors (Embree)");
  for (size_t i = 0; i < scene.movables.size(); ++i) {
    const MovableObject& obj = scene.movables[i];
    ObjectArtifacts& oa = a.objects[i];
    oa.initial_grasp_clear = graspFlags(scene, rays, obj, obj.X_WO, params.approach_rays);
    for (auto& pc : oa.placements)
      pc.grasp_clear = graspFlags(scene, rays, obj, pc.X_WO, params.approach_rays);
  }
  a.timings["approach"] = since(t0);
  return a;
}

}  // namespace rsc
