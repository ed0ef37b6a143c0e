#pragma once
// Collision world over FCL: robot links, static obstacles and movable objects.
// FCL stays inside collision.cpp. Every query resets its report. Queries
// (the const methods) write nothing another query reads: one world may be
// queried from several threads at once, as long as no thread calls a
// non-const method (setObjectPose, setPadding, ...) meanwhile.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/collision_types.h"
#include "rsc/proximity/triangle_tree.h"

namespace rsc {

struct Scene;
struct SphereCover;

// The triangle tree (triangle_tree.h) of one mesh by the mesh's key: its
// XXH3-64 hash over the coordinates and indices, and its counts.
struct TriangleTreeEntry {
  std::uint64_t mesh_hash = 0;
  std::uint64_t vertices = 0, triangles = 0;
  TriangleTreeLayout layout;
};

// Meshes of at least this many triangles have their trees cached
// (CollisionWorld::triangleTreeLayouts); smaller ones build in well under a
// millisecond.
inline constexpr std::size_t kCachedTreeMinTriangles = 2000;

// Registers tree layouts (e.g. from a cache) for the process: a tree asked
// for a mesh with a registered key is rebuilt from its layout
// (treeFromLayout) instead of partitioned again. An entry that does not fit
// its mesh is ignored (the tree is built). Call before building worlds.
void preloadTriangleTrees(std::vector<TriangleTreeEntry> entries);
// How many trees of at least kCachedTreeMinTriangles triangles this process
// has partitioned (not rebuilt from a registered layout).
std::uint64_t triangleTreesBuilt();

// A movable object at another pose than its stored one, for one query:
// (index into Scene::movables, X_WO).
using ObjectPoses = std::vector<std::pair<int, Pose>>;

// What a robot-configuration query checks.
struct RobotQuery {
  bool statics = true;
  bool self = true;
  // Movable objects to check at their current poses (indices into Scene::movables).
  std::vector<int> movables;
  // Poses used instead of the stored ones (CollisionWorld::objectPose) for
  // this query only: the same answers as setObjectPose before the query and
  // a restore after, without writing the world. An object listed twice takes
  // its last entry; the held object's entry is ignored (as its stored pose).
  ObjectPoses object_poses;
  // A held object (index into Scene::movables, -1 for none) carried rigidly at
  // X_EO (object in end-effector frame). It is checked against statics, the
  // listed movables and the robot links, each pair as `allowed` says (a carry
  // ignores the gripper links: AllowedCollisions::allowCarry). Its current
  // world pose is ignored.
  int held = -1;
  Pose X_EO = Pose::Identity();
  // What may touch what in this query; null: the world's own (the scene's
  // standing entries, CollisionWorld::allowed()). Not owned; must outlive
  // the call.
  const AllowedCollisions* allowed = nullptr;
  // Collect every colliding pair rather than stop at the first.
  bool all_contacts = false;
  // Per link: tested against statics, movables and the held object when
  // non-zero (null: every link). Self-collision pairs are not masked. Lets a
  // caller check some links in one world (the arm, padded) and the others in
  // another (the gripper, with a small clearance). Not owned.
  const std::vector<char>* links = nullptr;
};

struct ObjectQuery {
  bool statics = true;
  std::vector<int> movables;  // the object itself is always skipped
  ObjectPoses object_poses;   // as in RobotQuery (the object's own: ignored)
  bool all_contacts = false;
  const AllowedCollisions* allowed = nullptr;  // as in RobotQuery
};

class CollisionWorld {
 public:
  // Builds collision geometry for every robot link, static and movable of the
  // scene (which must outlive the world). Movables start at their initial poses.
  // What collides: a body made of convex parts (a mesh whose vertex-connected
  // parts are convex: boxes, cylinders, most objects) by its volume, so that
  // a body inside it collides (MPR on the parts; another mesh by its
  // triangles against them, down a box tree); two bodies neither of which is
  // made of convex parts, by their surfaces (FCL's BVH test); two robot links
  // by their surfaces always (as the self-collision matrix is sampled, and
  // unless one is padded). With padding, bodies closer than it. Pieces covering
  // each body's surface (surface_cover.h) prove most far pairs apart first.
  // `padding` (metres): bodies closer than this count as colliding, by a
  // separation distance. With `inflate_primitives`, robot links made of
  // primitives are instead padded by inflating them (the hull of each shape
  // grown by a cube of half-size `padding`: a superset of the padded shape, up
  // to sqrt(3) * padding at corners) so that their checks stay boolean and
  // fast; conservative, for planning.
  // `use`: which pairs of the scene's self-collision matrix
  // (Scene::self_collision) are never tested; the planner skips them all, a
  // checker tests the "never" pairs (DESIGN.md "Validity").
  explicit CollisionWorld(const Scene& scene, double padding = 0.0, bool inflate_primitives = false,
                          SelfCollisionUse use = SelfCollisionUse::kSkipAll);
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  const Scene& scene() const;

  // The scene's standing allowed-collision entries (AllowedCollisions::
  // fromScene), used by queries that name no matrix of their own.
  const AllowedCollisions& allowed() const;

  // How deeply two bodies overlap (metres, 0 when they do not; infinity when
  // one lies inside the other's closed surface): the largest MPR penetration
  // depth between their convex pieces (a link: the convex hull of each
  // collision shape; an object: its convex parts, or its triangles when it is
  // not a union of convex parts). Exact geometry, no padding. The robot at
  // link poses X_WL; the held object, when one of the bodies is
  // Movable `held`, at X_WL[end effector] * X_EO.
  double overlapDepth(const BodyRef& a, const BodyRef& b, const std::vector<Pose>& X_WL,
                      int held = -1, const Pose& X_EO = Pose::Identity()) const;

  void setPadding(double padding);

  // From now on, each robot link is checked only against the statics it can
  // reach for some configuration within the joint limits (reachableBoxes in
  // robot.h): a planar arm never tests the table it moves over. Sound for
  // configurations within the limits; an independent checker should not
  // call this.
  void cullUnreachableStatics();

  // The tests above on convex parts, triangle trees and covers (MPR) instead
  // of FCL's BVH traversal: the same answers for surfaces, and a body nested
  // in a convex one counts as colliding. On by default; off: FCL only (its
  // surface test, plus the nesting test of padded hulls), for measuring what
  // the fast paths buy and for cross-checks.
  void setConvexFastPath(bool on);
  double padding() const;

  // The two-level check (sphere_filter.h): before the exact test of a
  // forbidden link-static, link-movable or link-held pair, the link's sphere
  // model against boxes around the other body's pieces; the exact test runs
  // only when the spheres cannot prove the pair apart; self pairs by the
  // links' bounding balls first. Same answers (and reports) either way. On
  // by default; off: exact tests only, pair by pair (the cross-check
  // compares the two).
  void setSphereFilter(bool on);
  // The sphere models' spheres, per link (link frame): a cover of the
  // surface of the convex hull of each of the link's collision shapes
  // (Shape::toMesh), e.g. read from a cache. Links with an empty cover (or
  // all, for an empty vector) get one from coverWithSpheres at first use.
  // Throws std::invalid_argument for a count other than one per link, or
  // (at first use) for a cover that misses a hull vertex.
  void setLinkHullSpheres(const std::vector<SphereCover>& per_link);
  // The trees of every body's mesh (links, statics, movables, padded ones
  // included) with at least min_triangles triangles, each mesh once, built
  // where they were not yet: what rsc-preprocess caches for rsc-plan.
  std::vector<TriangleTreeEntry> triangleTreeLayouts(
      std::size_t min_triangles = kCachedTreeMinTriangles) const;
  // Pairs put to the sphere filter and pairs it proved apart, since
  // construction (by every thread).
  std::pair<long long, long long> sphereFilterCounts() const;

  // The stored poses of movables, used by queries that do not override them
  // (RobotQuery::object_poses). For a pose that holds only for a while, see
  // ScopedObjectPose.
  void setObjectPose(int movable, const Pose& X_WO);
  const Pose& objectPose(int movable) const;
  void resetObjectPoses();  // back to the scene's initial poses

  // Robot at planning-joint configuration q.
  bool robotInCollision(const Eigen::VectorXd& q, const RobotQuery& query,
                        CollisionReport* report = nullptr) const;

  // The same for link poses already computed (RobotModel::forwardKinematics
  // with the scene's base pose), so that a caller needing them too computes
  // forward kinematics once.
  bool robotInCollision(const std::vector<Pose>& X_WL, const RobotQuery& query,
                        CollisionReport* report = nullptr) const;

  // Movable object `movable` at X_WO (its stored pose is not changed).
  bool objectInCollision(int movable, const Pose& X_WO, const ObjectQuery& query,
                         CollisionReport* report = nullptr) const;

  // Text for messages: "link 'forearm'", "static 'bench'", "movable 'fan'";
  // a report as "link 'l2' vs static 'cubicle', ..." ("no collision" when empty).
  std::string describe(const BodyRef& body) const;
  std::string describe(const CollisionReport& report) const;

 private:
  struct Impl;
  struct Scratch;  // what one query writes (collision.cpp)
  bool robotInCollision(Scratch& scratch, const std::vector<Pose>& X_WL, const RobotQuery& query,
                        CollisionReport* report) const;
  std::unique_ptr<Impl> impl_;
};

// Sets a movable's stored pose in a world for the guard's life and restores
// the pose it had when the guard goes, also when an exception leaves the
// scope. Not copyable; the world must outlive the guard. `World`: anything
// with objectPose(movable) and setObjectPose(movable, X_WO) (a
// CollisionWorld; the planner's Workspace, which sets all of its worlds).
template <class World>
class BasicScopedObjectPose {
 public:
  BasicScopedObjectPose(World& world, int movable, const Pose& X_WO)
      : world_(world), movable_(movable), saved_(world.objectPose(movable)) {
    world_.setObjectPose(movable_, X_WO);
  }
  ~BasicScopedObjectPose() { world_.setObjectPose(movable_, saved_); }
  BasicScopedObjectPose(const BasicScopedObjectPose&) = delete;
  BasicScopedObjectPose& operator=(const BasicScopedObjectPose&) = delete;

 private:
  World& world_;
  int movable_;
  Pose saved_;
};
using ScopedObjectPose = BasicScopedObjectPose<CollisionWorld>;

}  // namespace rsc
