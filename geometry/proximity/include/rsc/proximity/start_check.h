#pragma once
// Is the scene's start state collision-free? (MoveIt's "start state appears
// to be in collision", checked once at load.) The robot at robot.start
// against the statics, the movables at their initial poses and itself; each
// movable at its initial pose against the statics and the other movables.
// Exact geometry (no padding) with a tolerance for resting contact: an
// object may rest exactly on its support or up to 2 mm into it (mesh noise;
// DESIGN.md "Scene directory"). Pairs the scene's allowed-collision matrix
// ignores (adjacent links, links fixed to the world vs statics,
// allowed_contacts) are not tested.
#include <limits>
#include <string>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/collision_types.h"
#include "rsc/model/self_collision.h"

namespace rsc {

struct Scene;
class CollisionWorld;

// One offending pair of the start state.
struct StartContact {
  BodyRef a, b;
  // Overlap depth (metres, > tolerance); infinity when one body lies inside
  // the other's closed surface.
  double depth = 0.0;
  // A movable sunk into the static under it (a = the movable, b = the
  // static): how far up (metres, at most kSettleLimit) it must move to rest
  // on it; NaN when no such lift clears the pair.
  double lift = std::numeric_limits<double>::quiet_NaN();
};

// A movable sunk deeper than this into its support gets no settle hint.
inline constexpr double kSettleLimit = 0.02;

// Resting contact allowed at the start: 2 mm.
inline constexpr double kStartContactTolerance = AllowedCollisions::kContactDepth;

struct StartCheckOptions {
  double tolerance = kStartContactTolerance;
  // Link pairs of this matrix, but its "never" pairs, are not tested (a
  // matrix just computed, before the scene holds it; the scene's own matrix,
  // Scene::self_collision, is used as the world was built to use it).
  const SelfCollisionMatrix* self_collision = nullptr;
  // Test the robot's links against each other at all (false: rsc-plan
  // without a cache, whose matrix would decide the pairs).
  bool self = true;
};

// Every pair that overlaps by more than `tolerance`, robot pairs first, then
// object pairs (each pair once), in a deterministic order.
std::vector<StartContact> checkStartState(const Scene& scene,
                                          double tolerance = kStartContactTolerance);
std::vector<StartContact> checkStartState(const CollisionWorld& world,
                                          const StartCheckOptions& options);

// The same with a world already built for the scene; its padding is ignored
// (the tolerance entries are tested on exact geometry) but its object poses
// are used, so pass a world whose movables are at their initial poses.
std::vector<StartContact> checkStartState(const CollisionWorld& world,
                                          double tolerance = kStartContactTolerance);

// "link 'link2' vs static 'wall' (overlap 12.0 mm), movable 'a' vs movable
// 'b' (one inside the other)"; "no collision" when empty. A contact with a
// lift adds "; lift 'a' by 10.0 mm to rest on 'shelf'".
std::string describeStartContacts(const CollisionWorld& world,
                                  const std::vector<StartContact>& contacts);
std::string describeStartContacts(const Scene& scene, const std::vector<StartContact>& contacts);

// Links fixed to the world (no planning joint above them: a mounted base)
// that touch or overlap a static: they are never tested against statics
// (the answer never changes), and rsc-plan says once at load which these are.
std::vector<StartContact> fixedLinkContacts(const CollisionWorld& world);

// Throws InputError(scene.file, "start state in collision: <pairs>") when
// checkStartState finds any pair; the programs exit 2 with that message.
void requireCollisionFreeStart(const Scene& scene, double tolerance = kStartContactTolerance);
void requireCollisionFreeStart(const CollisionWorld& world,
                               double tolerance = kStartContactTolerance);
void requireCollisionFreeStart(const CollisionWorld& world, const StartCheckOptions& options);

// The movables' start poses with every settle hint applied (each object
// raised by the largest lift of its contacts): index into Scene::movables ->
// new pose, with the lift and the support named, in object order.
struct SettleChange {
  int movable = -1;
  Pose X_WO = Pose::Identity();
  double lift = 0.0;
  int support = -1;  // index into Scene::statics
};
std::vector<SettleChange> settleChanges(const std::vector<StartContact>& contacts,
                                        const CollisionWorld& world);

}  // namespace rsc
