#pragma once
// The self-collision matrix, computed offline as MoveIt Setup Assistant does:
// the link pairs that never need a test, each with its reason. Light header
// (the types); the sampler is rsc/proximity/self_collision_sampling.h.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rsc {

class RobotModel;

// Why a link pair is not tested, in order of precedence (a pair gets the
// first that applies).
enum class SelfCollisionReason : std::uint8_t {
  kAdjacent = 0,     // parent/child bodies once fixed joints are merged (RobotModel::adjacent)
  kNeverMoving = 1,  // no planned joint changes their relative pose (RobotModel::relativelyFixed)
  kSrdf = 2,         // the SRDF's <disable_collisions>
  kScene = 3,        // the scene's robot.disable_collisions
  kDefault = 4,      // in contact in the default state (defaultConfiguration)
  kAlways = 5,       // in contact in at least always_fraction of the sampled configurations
  kNever = 6,        // in contact in none of them
};
inline constexpr int kNumSelfCollisionReasons = 7;

// "Adjacent", "NeverMoving", "SRDF", "Scene", "Default", "Always", "Never"
// (MoveIt's spelling where it has one).
const char* selfCollisionReasonName(SelfCollisionReason reason);

struct SelfCollisionPair {
  int link_a = -1, link_b = -1;  // link indices, link_a < link_b
  SelfCollisionReason reason = SelfCollisionReason::kNever;
  // Always: the share of the sampled configurations with the pair in
  // contact, of those tested until the pair was decided (at least
  // always_fraction); 0 for the others (Never: none in contact; the rest
  // are not sampled).
  double fraction = 0.0;
};

struct SelfCollisionParams {
  int samples = 10000;            // random configurations (0: no Always or Never pairs)
  double always_fraction = 0.95;  // in contact this often (or more): Always
  std::uint64_t seed = 1;
};

// Which of a scene's matrix pairs a collision world skips.
enum class SelfCollisionUse {
  kSkipAll,     // every pair (the planner)
  kCheckNever,  // every pair but the Never ones, which are tested (the
                // validator, the start check: DESIGN.md "Validity")
  kNone,        // only what the model and the scene say (adjacent, never
                // moving, SRDF, scene pairs): for computing a matrix
};

struct SelfCollisionMatrix {
  // Link pairs that both have collision geometry, each once, sorted by
  // (link_a, link_b). Pairs not listed are tested.
  std::vector<SelfCollisionPair> pairs;
  int samples = 0;  // configurations sampled
  // nullptr when the pair is not disabled.
  const SelfCollisionPair* find(int link_a, int link_b) const;
  // Number of pairs per reason, indexed by the enum's value.
  std::array<int, kNumSelfCollisionReasons> counts() const;
  bool empty() const { return pairs.empty(); }
};

// The default state: every planning joint at 0 clamped into its limits
// (joints off the planning chain hold their values, as always).
Eigen::VectorXd defaultConfiguration(const RobotModel& robot);

// Configuration k of the matrix's sample sequence: each planning joint
// uniform within its limits (continuous joints in [-pi, pi]), drawn from a
// counter-based generator keyed by (seed, k, joint), so that any sample can
// be drawn on its own, in any order, on any thread, with the same result.
Eigen::VectorXd selfCollisionSample(const RobotModel& robot, std::uint64_t seed, int k);

// One SRDF line per pair: <disable_collisions link1="a" link2="b" reason="Never"/>.
std::string srdfDisableLines(const RobotModel& robot, const SelfCollisionMatrix& matrix);

}  // namespace rsc
