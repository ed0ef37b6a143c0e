#pragma once
// What rsc-preprocess computes and rsc-plan loads (DESIGN.md, "The offline
// stage"): support regions, placement candidates with grasp-approach flags,
// convex hulls of links and movable objects, lever-arm bounds. All poses are
// in the world frame unless the name says otherwise.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rsc/cache/fingerprint.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/mesh/sphere_cover.h"
#include "rsc/mesh/support_region.h"
#include "rsc/model/self_collision.h"

namespace rsc {

struct Scene;
class CacheReader;

// Bumped whenever the layout of the artefact sections, or what they mean,
// changes (3: placements keep the object's resting gap at the start, zero
// included, and may rest up to 2 mm into their support; 4: the params
// section holds support.max_triangles; 5: the link_spheres section; 6: the
// self_collision section, the self-collision matrix, and its two parameters;
// 7: the meshes and hulls sections, what rsc-plan starts from without
// parsing a mesh or running Qhull; 8: the triangle_trees and hull_covers
// sections).
inline constexpr std::uint32_t kArtifactsFormatVersion = 8;

// Every parameter of the offline stage; all of them enter the fingerprint.
struct PreprocessParams {
  SupportParams support;
  int placements_per_object = 200;  // stable placements kept per free object
  int max_placement_attempts = 20000;
  std::uint64_t seed = 1;
  // Draw placement points with the paper's bounding-box rejection sampler
  // (Eq. 2-3) instead of the exact alias-table sampler.
  bool rejection_sampler = false;
  // Rays across the gripper cross-section per side (n x n bundle).
  int approach_rays = 5;
  // Constrained objects: samples along their free coordinates.
  int constrained_samples = 24;
  // Placed objects rest this far (metres) above their support surface, so
  // that resting contact is not a collision.
  double placement_gap = 0.001;
  // Two objects touch (one rests on the other) when this close vertically.
  double resting_tolerance = 0.005;
  // The self-collision matrix (SelfCollisionParams; its seed is `seed`):
  // random configurations sampled, and the share of them a pair must be in
  // contact in to count as "always".
  int self_collision_samples = 10000;
  double self_collision_always = 0.95;
};

struct PlacementCandidate {
  Pose X_WO = Pose::Identity();
  int region = -1;  // index into SceneArtifacts::regions; -1 for constrained objects
  // Constrained objects: the free-coordinate values of this sample (size 6,
  // x y z roll pitch yaw of the constraint frame); empty otherwise.
  Eigen::VectorXd free_values;
  // Per grasp of the object: 1 when the approach corridor is clear of static
  // geometry (Embree), 0 when blocked (never try its inverse kinematics).
  std::vector<std::uint8_t> grasp_clear;
};

struct ObjectArtifacts {
  std::string name;
  TriangleMesh hull;  // object frame, closed and outward
  // Initial pose: per grasp, approach corridor clear of static geometry.
  std::vector<std::uint8_t> initial_grasp_clear;
  std::vector<PlacementCandidate> placements;
  // Movable objects this one rests on at the start (indices into Scene::movables),
  // and those resting on it. The planner moves a stacked object before its support.
  std::vector<int> rests_on;
  std::vector<int> supports;
};

struct LinkArtifacts {
  std::string name;
  TriangleMesh hull;  // link frame; empty for a link without collision geometry
  // Per planning joint j (index into RobotModel::planningJoints()): an upper
  // bound, valid for every configuration, on the distance of any hull point
  // from joint j's axis (revolute/continuous), or 1 for a prismatic joint (the
  // point moves exactly as far as the joint); 0 when joint j does not move
  // this link. A joint-space segment moves every hull point of the link at
  // most sum_j lever[j] * |dq_j|.
  std::vector<double> lever;
};

// Section "meshes": a mesh file of the scene (a static's, a movable's, a
// robot link's collision mesh) as loadScene made it: scaled and cleaned with
// the default MeshLoadOptions. rsc-plan takes it instead of parsing the file
// when the file's bytes still hash to `content` (CachedMeshes).
struct CachedMesh {
  std::string file;     // meshRecordName(path, scene directory)
  Fingerprint content;  // hashFileContent of the file
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  std::shared_ptr<const TriangleMesh> mesh;
};

// Section "hulls": a run-time convex hull (rsc/proximity fast_hull.h, whose
// ConvexHullEntry this mirrors: the cache links no Qhull) by the key of its
// input, the point count and the XXH3-128 hash of their coordinates.
struct CachedHull {
  std::uint64_t points = 0;
  std::array<std::uint8_t, 16> hash{};
  TriangleMesh hull;
};

// Section "triangle_trees": the layout of a large mesh's triangle tree
// (rsc/proximity collision.h TriangleTreeEntry, which this mirrors) by the
// key of its mesh, the mesh's XXH3-64 hash and its counts.
struct CachedTriangleTree {
  std::uint64_t mesh_hash = 0, vertices = 0, triangles = 0;
  std::vector<std::int32_t> order, topology;
};

// Section "hull_covers": a hull of a robot link's collision shape and the
// sphere filter's cover of its surface (rsc/proximity sphere_filter.h
// HullCover, which this mirrors).
struct CachedHullCover {
  TriangleMesh hull;
  SphereCover cover;
};

struct SceneArtifacts {
  Fingerprint fingerprint;
  PreprocessParams params;
  std::vector<SupportRegion> regions;
  std::vector<ObjectArtifacts> objects;  // one per Scene::movables entry, same order
  std::vector<LinkArtifacts> links;      // one per robot link, same order
  // Section "link_spheres": one sphere cover per robot link, same order
  // (computeLinkSpheres; empty when not computed; not used by the planner yet).
  std::vector<SphereCover> link_spheres;
  // The link pairs never tested by the planner, with their reasons (link
  // indices of the scene's robot model; stored by name).
  SelfCollisionMatrix self_collision;
  // Every distinct mesh file (and scale) of the scene (sceneMeshes).
  std::vector<CachedMesh> meshes;
  // The hulls the collision worlds of a default rsc-plan run compute
  // (recorded by rsc-preprocess; rsc-plan preloads them).
  std::vector<CachedHull> hulls;
  // The triangle trees of the large meshes of the same worlds (rsc-plan
  // preloads them: no tree of a 40,000-triangle hand is partitioned at start).
  std::vector<CachedTriangleTree> trees;
  // The sphere filter's covers of the link shapes' hulls (rsc-plan preloads
  // them: no sphere cover is computed at start).
  std::vector<CachedHullCover> hull_covers;
  std::map<std::string, double> timings;  // seconds per preprocessing stage
};

// The name a mesh file has in the "meshes" section: its path relative to
// the scene directory, both with symlinks resolved (fileRecordName), so that
// moving the whole scene keeps the entries.
std::string meshRecordName(const std::filesystem::path& path,
                           const std::filesystem::path& scene_dir);

// Every distinct (file, scale) of the scene's statics, movables and robot
// collision meshes with the mesh the scene holds for it and the file's
// content hash. Throws InputError when a file cannot be read.
std::vector<CachedMesh> sceneMeshes(const Scene& scene);

// The "meshes" section as a MeshSource for loadScene: a mesh is handed out
// when name, scale and default clean options match and the file's bytes hash
// to the stored content hash (so an edited mesh file is parsed again, and the
// cache is reported stale by loadArtifacts as before).
class CachedMeshes : public MeshSource {
 public:
  CachedMeshes() = default;
  CachedMeshes(std::vector<CachedMesh> meshes, std::filesystem::path scene_dir);
  std::shared_ptr<const TriangleMesh> find(const std::filesystem::path& path,
                                           const MeshLoadOptions& options) const override;
  std::size_t size() const { return meshes_.size(); }

 private:
  std::vector<CachedMesh> meshes_;
  std::filesystem::path scene_dir_;
};

// The scene directory a scene path names (a directory, or a YAML file's
// folder), as loadScene makes Scene::dir.
std::filesystem::path sceneDirOf(const std::filesystem::path& scene_path);

// defaultCachePath of the scene at `scene_path`, before it is loaded.
std::filesystem::path defaultCachePathFor(const std::filesystem::path& scene_path);

// What rsc-plan reads from a cache before it loads the scene: the container
// validated (magic, version, checksums; not the fingerprint, which needs the
// scene) and its meshes. Never throws: a cache that cannot be opened gives
// an empty result (no reader, no meshes), and loadArtifacts then reports the
// problem as it always did.
struct EarlyCache {
  std::shared_ptr<const CacheReader> reader;
  CachedMeshes meshes;
};
EarlyCache openEarlyCache(const std::filesystem::path& path,
                          const std::filesystem::path& scene_dir);

// Hash over the files of Scene::inputFiles and every parameter: every byte
// of each mesh, URDF and SRDF; of scene.yaml, its YAML content
// (sceneTextWithout) less the top-level `goal`, `goals` and `planner` keys,
// which preprocessing never reads. Editing a goal pose, adding a goal or
// changing a planner setting keeps the fingerprint (and the cache); editing a
// comment or the layout of scene.yaml does too.
Fingerprint computeFingerprint(const Scene& scene, const PreprocessParams& params);

// Default cache location of a scene: SCENE_DIR/.rsc-cache/artifacts.rsccache
std::filesystem::path defaultCachePath(const Scene& scene);

// Atomic write (CacheWriter::commit).
void saveArtifacts(const std::filesystem::path& path, const SceneArtifacts& artifacts);

// Loads and validates a cache against the current scene: wrong magic or
// version, truncation, corruption and a stale fingerprint (recomputed from the
// current inputs and the parameters stored in the cache) each throw CacheError
// with their own kind and message.
// With `opened` (openEarlyCache's reader of the same file), the file is not
// read again.
SceneArtifacts loadArtifacts(const std::filesystem::path& path, const Scene& scene,
                             const CacheReader* opened = nullptr);

// The SelfCollisionParams of `params`.
SelfCollisionParams selfCollisionParams(const PreprocessParams& params);

// Puts the cache's self-collision matrix into the scene (Scene::self_collision),
// so that every collision world built on it from now on skips those pairs
// (the planner) or all but the "never" ones (SelfCollisionUse::kCheckNever).
void useCachedSelfCollision(Scene& scene, const SceneArtifacts& artifacts);

}  // namespace rsc
