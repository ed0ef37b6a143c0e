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
#include <string>
#include <vector>

#include "rsc/geometry/allowed_collisions.h"
#include "rsc/geometry/collision_types.h"

namespace rsc {

struct Scene;
class CollisionWorld;

// One offending pair of the start state.
struct StartContact {
  BodyRef a, b;
  // Overlap depth (metres, > tolerance); infinity when one body lies inside
  // the other's closed surface.
  double depth = 0.0;
};

// Resting contact allowed at the start: 2 mm.
inline constexpr double kStartContactTolerance = AllowedCollisions::kContactDepth;

// Every pair that overlaps by more than `tolerance`, robot pairs first, then
// object pairs (each pair once), in a deterministic order.
std::vector<StartContact> checkStartState(const Scene& scene,
                                          double tolerance = kStartContactTolerance);

// The same with a world already built for the scene; its padding is ignored
// (the tolerance entries are tested on exact geometry) but its object poses
// are used, so pass a world whose movables are at their initial poses.
std::vector<StartContact> checkStartState(const CollisionWorld& world,
                                          double tolerance = kStartContactTolerance);

// "link 'link2' vs static 'wall' (overlap 12.0 mm), movable 'a' vs movable
// 'b' (one inside the other)"; "no collision" when empty.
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

}  // namespace rsc
