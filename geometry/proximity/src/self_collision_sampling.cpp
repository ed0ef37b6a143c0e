// The self-collision matrix's sampling (self_collision_sampling.h) over a collision
// world; the types and the sample sequence are in self_collision.cpp.
#include "rsc/proximity/self_collision_sampling.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"

namespace rsc {
namespace {

bool hasGeometry(const RobotModel& robot, int link) { return !robot.link(link).collision.empty(); }

// Only the self-collision pairs, every contact.
RobotQuery selfQuery(const AllowedCollisions* acm) {
  RobotQuery q;
  q.statics = false;
  q.self = true;
  q.all_contacts = true;
  q.allowed = acm;
  return q;
}

void checkParams(const SelfCollisionParams& p) {
  if (p.samples < 0)
    throw std::invalid_argument(
        "self-collision matrix: the sample count must not be negative, got " +
        std::to_string(p.samples));
  if (!(p.always_fraction > 0.0 && p.always_fraction <= 1.0))
    throw std::invalid_argument("self-collision matrix: always_fraction must be in (0, 1], got " +
                                std::to_string(p.always_fraction));
}

// Samples in contact needed for Always.
int alwaysThreshold(const SelfCollisionParams& p) {
  return static_cast<int>(std::ceil(p.always_fraction * p.samples - 1e-9));
}

}  // namespace

SelfCollisionMatrix computeSelfCollisionMatrix(const CollisionWorld& world,
                                               const SelfCollisionParams& params) {
  checkParams(params);
  const Scene& scene = world.scene();
  const RobotModel& robot = scene.robot_model;
  const int n = robot.numLinks();
  // Per pair (a < b, both with geometry): its reason, or -1 while undecided.
  std::vector<int> reason(static_cast<std::size_t>(n) * n, -1);
  const auto at = [n](int a, int b) { return static_cast<std::size_t>(a) * n + b; };
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (!hasGeometry(robot, a) || !hasGeometry(robot, b)) continue;
      // Parent and child, or bodies joined by one joint once fixed joints
      // are merged (MoveIt's adjacency); links welded together or joined
      // through held joints, but not parent and child: never moving.
      const auto parentOf = [&](int l) {
        const int j = robot.link(l).parent_joint;
        return j < 0 ? -1 : robot.joint(j).parent_link;
      };
      const bool direct = parentOf(a) == b || parentOf(b) == a;
      if (direct)
        reason[at(a, b)] = static_cast<int>(SelfCollisionReason::kAdjacent);
      else if (robot.relativelyFixed(a, b))
        reason[at(a, b)] = static_cast<int>(SelfCollisionReason::kNeverMoving);
      else if (robot.adjacent(a, b))
        reason[at(a, b)] = static_cast<int>(SelfCollisionReason::kAdjacent);
    }
  const auto& named = scene.robot.disable_collisions;
  for (std::size_t i = 0; i < named.size(); ++i) {
    int a = robot.linkIndex(named[i].first), b = robot.linkIndex(named[i].second);
    if (a < 0 || b < 0 || a == b || !hasGeometry(robot, a) || !hasGeometry(robot, b)) continue;
    if (a > b) std::swap(a, b);
    if (reason[at(a, b)] >= 0) continue;
    const bool own = static_cast<int>(i) < scene.robot.scene_disable_collisions;
    reason[at(a, b)] =
        static_cast<int>(own ? SelfCollisionReason::kScene : SelfCollisionReason::kSrdf);
  }

  // Everything still undecided is tested by the world (kNone: it skips only
  // the pairs decided above). Default first: one configuration.
  AllowedCollisions acm = world.allowed();
  const RobotQuery query = selfQuery(&acm);
  const auto link = [](int i) { return BodyRef{BodyRef::Kind::RobotLink, i}; };
  CollisionReport report;
  std::vector<Pose> X_WL;
  robot.forwardKinematics(defaultConfiguration(robot), X_WL);
  world.robotInCollision(X_WL, query, &report);
  for (const auto& [x, y] : report.pairs) {
    const int a = std::min(x.index, y.index), b = std::max(x.index, y.index);
    if (reason[at(a, b)] < 0) reason[at(a, b)] = static_cast<int>(SelfCollisionReason::kDefault);
    acm.set(link(a), link(b), AllowedCollisions::kIgnored);
  }
  // Then the samples, in order. A pair is dropped from the queries once its
  // answer is known: Always at the threshold, "tested" once it has been in
  // contact and missed too often to reach it. Only the Never pairs (and
  // the few that stay near the threshold) see every sample; the pairs
  // near contact, whose narrowphase is the cost, leave early.
  const int always = alwaysThreshold(params);
  const int allowed_misses = params.samples - always;
  std::vector<int> hits(static_cast<std::size_t>(n) * n, 0), decided_at(hits.size(), 0);
  std::vector<std::pair<int, int>> seen;  // undecided pairs in contact at least once
  for (int k = 0; k < params.samples; ++k) {
    robot.forwardKinematics(selfCollisionSample(robot, params.seed, k), X_WL);
    if (world.robotInCollision(X_WL, query, &report)) {
      for (const auto& [x, y] : report.pairs) {
        const int a = std::min(x.index, y.index), b = std::max(x.index, y.index);
        if (hits[at(a, b)]++ == 0) seen.emplace_back(a, b);
      }
    }
    const int tested = k + 1;
    for (std::size_t i = 0; i < seen.size();) {
      const auto [a, b] = seen[i];
      const int h = hits[at(a, b)];
      const bool is_always = h >= always;
      if (is_always || tested - h > allowed_misses) {
        if (is_always) reason[at(a, b)] = static_cast<int>(SelfCollisionReason::kAlways);
        decided_at[at(a, b)] = tested;
        acm.set(link(a), link(b), AllowedCollisions::kIgnored);
        seen[i] = seen.back();
        seen.pop_back();
      } else {
        ++i;
      }
    }
  }

  SelfCollisionMatrix m;
  m.samples = params.samples;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (!hasGeometry(robot, a) || !hasGeometry(robot, b)) continue;
      SelfCollisionPair p{a, b, SelfCollisionReason::kNever, 0.0};
      const int r = reason[at(a, b)];
      const int h = hits[at(a, b)];
      if (r >= 0) {
        p.reason = static_cast<SelfCollisionReason>(r);
        // Always: the share of the samples seen until it was decided.
        if (p.reason == SelfCollisionReason::kAlways)
          p.fraction = static_cast<double>(h) / decided_at[at(a, b)];
      } else if (params.samples > 0 && h == 0) {
        p.reason = SelfCollisionReason::kNever;
      } else {
        continue;  // sometimes in contact: tested
      }
      m.pairs.push_back(p);
    }
  return m;
}

SelfCollisionReason classifySampledPair(const CollisionWorld& world, int link_a, int link_b,
                                        const SelfCollisionParams& params) {
  checkParams(params);
  const RobotModel& robot = world.scene().robot_model;
  if (link_a > link_b) std::swap(link_a, link_b);
  // The world's entries with every other link pair ignored.
  AllowedCollisions acm = world.allowed();
  const auto link = [](int i) { return BodyRef{BodyRef::Kind::RobotLink, i}; };
  const float entry = acm.get(link(link_a), link(link_b));
  for (int a = 0; a < robot.numLinks(); ++a)
    for (int b = a + 1; b < robot.numLinks(); ++b)
      acm.set(link(a), link(b), AllowedCollisions::kIgnored);
  acm.set(link(link_a), link(link_b),
          AllowedCollisions::ignored(entry) ? AllowedCollisions::kForbidden : entry);
  const RobotQuery query = selfQuery(&acm);
  std::vector<Pose> X_WL;
  robot.forwardKinematics(defaultConfiguration(robot), X_WL);
  if (world.robotInCollision(X_WL, query)) return SelfCollisionReason::kDefault;
  if (params.samples == 0) return SelfCollisionReason::kNever;
  const int needed = alwaysThreshold(params);
  int hits = 0;
  for (int k = 0; k < params.samples; ++k) {
    // Stop as soon as the rest cannot reach the threshold.
    if (hits + (params.samples - k) < needed) break;
    robot.forwardKinematics(selfCollisionSample(robot, params.seed, k), X_WL);
    if (world.robotInCollision(X_WL, query)) ++hits;
  }
  return hits >= needed ? SelfCollisionReason::kAlways : SelfCollisionReason::kNever;
}

}  // namespace rsc
