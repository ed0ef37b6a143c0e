#pragma once
// The offline stage: scene -> SceneArtifacts (DESIGN.md, "The offline stage").
#include <functional>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"

namespace rsc {

struct Scene;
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
SelfCollisionMatrix computeSelfCollision(const CollisionWorld& world, const PreprocessParams& params);

// "adjacent 12, never moving 40, SRDF 2, scene 0, default 3, always 1,
// never 310 (10000 samples)".
std::string describeSelfCollisionCounts(const SelfCollisionMatrix& matrix);

// Per robot link: hull of its collision geometry and lever-arm bounds about
// every planning joint (see LinkArtifacts).
std::vector<LinkArtifacts> computeLinkArtifacts(const RobotModel& robot);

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
