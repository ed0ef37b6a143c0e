#pragma once
// The sphere filter's cross-check (issue 26, point 3): random robot states
// on a scene, each checked by the two-level check (CollisionWorld's sphere
// filter on) and by the plain exact check (the same world, filter off); any
// difference in the verdict or the reported pairs is a disagreement. States
// are uniform within the joint limits (seeded) and, between a free and a
// colliding one, the states of a bisection of the segment (near the
// obstacles, where the filter's margins matter). Each state is checked in one
// of the configurations in turn: the planner's worlds (primitives inflated,
// unreachable statics culled) at padding 0.01, at the grasp clearance 0.002
// and at 0, the validator's exact world (0, no inflation); against statics
// alone, statics and the robot's self pairs, the self pairs alone, statics
// and every movable, and
// those plus a held object (movable 0 at its first grasp, the gripper
// ignoring it as in a carry). "Filter off" is the plain exact check: every
// pair by itself, as before the two-level check existed.
#include <cstdint>
#include <string>
#include <vector>

namespace rsc {
struct Scene;
}

namespace rsc::bench {

struct SphereCheckConfig {
  long long states = 20000;  // per scene, over every configuration
  std::uint64_t seed = 1;
  int bisection_steps = 12;  // per free/colliding pair
};

struct SphereCheckRow {
  std::string config;  // "padding 0.01 planner, statics+movables+held", ...
  long long states = 0, colliding = 0, disagreements = 0;
  long long filter_asked = 0, filter_cleared = 0;
  // Thread CPU seconds of all the states, exact only and two-level.
  double exact_seconds = 0.0, filtered_seconds = 0.0;
  std::string first_disagreement;  // the state and both reports, when any
};

struct SphereCheckResult {
  std::vector<SphereCheckRow> rows;
  long long states() const;
  long long disagreements() const;
};

SphereCheckResult crossCheckSpheres(const Scene& scene, const SphereCheckConfig& config);

}  // namespace rsc::bench
