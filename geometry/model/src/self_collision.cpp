// The self-collision matrix (self_collision.h): MoveIt Setup Assistant's
// classification (adjacent, default, always, never) plus what rsc's model
// knows (links whose relative pose no planned joint changes).
#include "rsc/model/self_collision.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rsc/common/file_io.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"

namespace rsc {
namespace {

// SplitMix64's finaliser: a bijection that mixes every input bit into every
// output bit, so hash(seed, k, j) streams are independent per (k, j).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from 53 bits: the same on every platform.
double unit(std::uint64_t seed, std::uint64_t k, std::uint64_t j) {
  const std::uint64_t h = mix(mix(mix(seed) ^ k) ^ (j * 0xd1b54a32d192ed03ull));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace

const char* selfCollisionReasonName(SelfCollisionReason reason) {
  switch (reason) {
    case SelfCollisionReason::kAdjacent:
      return "Adjacent";
    case SelfCollisionReason::kNeverMoving:
      return "NeverMoving";
    case SelfCollisionReason::kSrdf:
      return "SRDF";
    case SelfCollisionReason::kScene:
      return "Scene";
    case SelfCollisionReason::kDefault:
      return "Default";
    case SelfCollisionReason::kAlways:
      return "Always";
    case SelfCollisionReason::kNever:
      return "Never";
  }
  return "Unknown";
}

const SelfCollisionPair* SelfCollisionMatrix::find(int link_a, int link_b) const {
  if (link_a > link_b) std::swap(link_a, link_b);
  const auto it = std::lower_bound(pairs.begin(), pairs.end(), std::make_pair(link_a, link_b),
                                   [](const SelfCollisionPair& p, const std::pair<int, int>& k) {
                                     return std::make_pair(p.link_a, p.link_b) < k;
                                   });
  if (it == pairs.end() || it->link_a != link_a || it->link_b != link_b) return nullptr;
  return &*it;
}

std::array<int, kNumSelfCollisionReasons> SelfCollisionMatrix::counts() const {
  std::array<int, kNumSelfCollisionReasons> c{};
  for (const SelfCollisionPair& p : pairs) ++c[static_cast<int>(p.reason)];
  return c;
}

Eigen::VectorXd defaultConfiguration(const RobotModel& robot) {
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) q[i] = std::clamp(0.0, lo[i], hi[i]);
  return q;
}

Eigen::VectorXd selfCollisionSample(const RobotModel& robot, std::uint64_t seed, int k) {
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const double a = std::isfinite(lo[i]) ? lo[i] : -M_PI;
    const double b = std::isfinite(hi[i]) ? hi[i] : M_PI;
    q[i] = a + (b - a) * unit(seed, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(i));
  }
  return q;
}

std::string srdfDisableLines(const RobotModel& robot, const SelfCollisionMatrix& matrix) {
  std::string out;
  for (const SelfCollisionPair& p : matrix.pairs) {
    out += "  <disable_collisions link1=\"" + markupEscape(robot.link(p.link_a).name) +
           "\" link2=\"" + markupEscape(robot.link(p.link_b).name) + "\" reason=\"" +
           selfCollisionReasonName(p.reason) + "\"/>\n";
  }
  return out;
}

}  // namespace rsc
