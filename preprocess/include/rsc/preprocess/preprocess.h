#pragma once
// The offline stage: scene -> SceneArtifacts (DESIGN.md, "The offline stage").
#include <functional>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"

namespace rsc {

struct Scene;
struct Link;
class CollisionWorld;
class RobotModel;

// Called at the start of each stage with its name and a one-line detail.
using ProgressFn = std::function<void(const std::string& stage, const std::string& detail)>;

// Support regions (CGAL), placement candidates per movable object (exact
// area-weighted sampler, or the paper's rejection sampler), convex hulls and
// lever-arm bounds of links and objects, grasp-approach flags (Embree), and
// the input fingerprint. Deterministic for params.seed.
SceneArtifacts preprocessScene(const Scene& scene, const PreprocessParams& params,
                               const ProgressFn& progress = {});
// The same with the scene's exact collision world (padding 0, movables at
// their initial poses) already built: a large static mesh's BVH is built once.
// `self_collision`: the matrix already computed for these parameters
// (computeSelfCollision), which is then not computed again.
SceneArtifacts preprocessScene(const CollisionWorld& world, const PreprocessParams& params,
                               const ProgressFn& progress = {},
                               const SelfCollisionMatrix* self_collision = nullptr);

// The self-collision matrix of the world's robot for params
// (selfCollisionParams): the world must not skip matrix pairs already
// (build it with SelfCollisionUse::kNone, or on a scene without a matrix).
// Throws InputError naming the scene file for a negative sample count or
// a fraction outside (0, 1].
SelfCollisionMatrix computeSelfCollision(const CollisionWorld& world,
                                         const PreprocessParams& params);

// "adjacent 12, never moving 40, SRDF 2, scene 0, default 3, always 1,
// never 310 (10000 samples)".
std::string describeSelfCollisionCounts(const SelfCollisionMatrix& matrix);

// The run-time hulls (rsc/proximity fast_hull.h) that the collision worlds
// of a default rsc-plan run compute on the scene: its exact checker's and
// the search's two padded worlds (the default padding and grasp clearance).
// rsc-plan preloads them from the cache; with other paddings it computes the
// missing ones itself.
// With `trees`, also the layouts of those worlds' triangle trees of at least
// kCachedTreeMinTriangles triangles (CollisionWorld::triangleTreeLayouts).
std::vector<CachedHull> runTimeHulls(const Scene& scene,
                                     std::vector<CachedTriangleTree>* trees = nullptr);

// Per robot link: hull of its collision geometry and lever-arm bounds about
// every planning joint (see LinkArtifacts).
std::vector<LinkArtifacts> computeLinkArtifacts(const RobotModel& robot);

// Per robot link (issue 26): spheres covering every point of its collision
// geometry (sphere_cover.h, link frame), candidates placed by its hull in
// `links` (computeLinkArtifacts); an empty cover for a link without geometry.
// Not used by the planner yet.
std::vector<SphereCover> computeLinkSpheres(const RobotModel& robot,
                                            const std::vector<LinkArtifacts>& links,
                                            const SphereCoverParams& params = {});

// One mesh (link frame) containing every collision shape of `link`: meshes
// and boxes as they are, cylinders and spheres as polyhedra circumscribed
// about them (Shape::toMesh's are inscribed).
TriangleMesh linkCoveringMesh(const Link& link);

// How a link's spheres compare with its hull, for the report: the sum of
// their volumes and their union's (sampled, seeded), each over the hull's.
struct SphereCoverStats {
  int spheres = 0;
  double bounding_radius = 0;
  double hull_volume = 0, sphere_volume_sum = 0, union_volume = 0;
};
SphereCoverStats sphereCoverStats(const SphereCover& cover, const TriangleMesh& hull);

// What the grasp-approach flags say about the scene, for a person to read:
// per object whose grasp/placement pairs are all blocked by static geometry
// along the approach corridor (or whose every grasp at its start pose is, or,
// for an object that has no goal (Scene::goalOf), every grasp at every placement),
// one line naming the object, the counts, the corridor (robot.approach), the
// statics the corridors run into and the likely cause ("object 'box3': all
// 32 grasp/placement pairs are blocked ...; check
// robot.approach"; the programs prefix "warning: "). Empty when every
// object keeps a clear pair.
std::vector<std::string> approachWarnings(const Scene& scene, const SceneArtifacts& artifacts);

}  // namespace rsc
