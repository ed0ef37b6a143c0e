#include "rsc/proximity/start_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"

namespace rsc {
namespace {

// The scene's standing entries with every pair that is tested at all set to
// `tolerance`: exact geometry, overlap measured (a forbidden entry would be a
// boolean test that counts touching as a collision).
AllowedCollisions startMatrix(const CollisionWorld& world, double tolerance,
                              const SelfCollisionMatrix* matrix) {
  const Scene& scene = world.scene();
  AllowedCollisions acm = world.allowed();
  if (matrix) {
    for (const SelfCollisionPair& p : matrix->pairs)
      if (p.reason != SelfCollisionReason::kNever && p.link_a >= 0 && p.link_b < acm.numLinks())
        acm.set({BodyRef::Kind::RobotLink, p.link_a}, {BodyRef::Kind::RobotLink, p.link_b},
                AllowedCollisions::kIgnored);
  }
  const auto tol = static_cast<float>(tolerance);
  const int nl = acm.numLinks(), ns = acm.numStatics(), nm = acm.numMovables();
  std::vector<BodyRef> bodies;
  for (int i = 0; i < nl; ++i) bodies.push_back({BodyRef::Kind::RobotLink, i});
  for (int i = 0; i < ns; ++i) bodies.push_back({BodyRef::Kind::Static, i});
  for (int i = 0; i < nm; ++i) bodies.push_back({BodyRef::Kind::Movable, i});
  for (std::size_t x = 0; x < bodies.size(); ++x)
    for (std::size_t y = x + 1; y < bodies.size(); ++y)
      if (!AllowedCollisions::ignored(acm.get(bodies[x], bodies[y])))
        acm.set(bodies[x], bodies[y], tol);
  // allowed_contacts are ignored pairs whether or not the world's matrix has
  // them already (a mounted base on its table).
  for (const auto& [l, s] : scene.allowed_contacts)
    if (l >= 0 && l < nl && s >= 0 && s < ns)
      acm.set({BodyRef::Kind::RobotLink, l}, {BodyRef::Kind::Static, s},
              AllowedCollisions::kIgnored);
  return acm;
}

void collect(const CollisionWorld& world, const CollisionReport& report,
             const std::vector<Pose>& X_WL, double tolerance, std::vector<StartContact>& out) {
  for (std::size_t i = 0; i < report.pairs.size(); ++i) {
    const auto& [a, b] = report.pairs[i];
    double d =
        i < report.depths.size() ? report.depths[i] : std::numeric_limits<double>::quiet_NaN();
    if (std::isnan(d)) d = world.overlapDepth(a, b, X_WL);
    if (!(d > tolerance)) continue;
    out.push_back({a, b, d});
  }
}

// How far movable m must rise from its start pose to rest on static s
// (their overlap at most 0.01 mm), by bisection over [0, kSettleLimit]; NaN
// when even kSettleLimit leaves them overlapping.
double settleLift(const CollisionWorld& world, int m, int s) {
  const Scene& scene = world.scene();
  AllowedCollisions acm(scene.robot_model.numLinks(), static_cast<int>(scene.statics.size()),
                        static_cast<int>(scene.movables.size()));
  for (int k = 0; k < acm.numStatics(); ++k)
    acm.set({BodyRef::Kind::Movable, m}, {BodyRef::Kind::Static, k}, AllowedCollisions::kIgnored);
  constexpr float kTouch = 1e-5f;
  acm.set({BodyRef::Kind::Movable, m}, {BodyRef::Kind::Static, s}, kTouch);
  ObjectQuery q;
  q.statics = true;
  q.allowed = &acm;
  const Pose& X0 = scene.movables[m].X_WO;
  const auto overlaps = [&](double lift) {
    Pose X = X0;
    X.translation().z() += lift;
    return world.objectInCollision(m, X, q);
  };
  if (overlaps(kSettleLimit)) return std::numeric_limits<double>::quiet_NaN();
  double lo = 0.0, hi = kSettleLimit;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (overlaps(mid) ? lo : hi) = mid;
  }
  return hi;
}

std::string describeBody(const Scene& s, const BodyRef& body) {
  const int i = body.index;
  switch (body.kind) {
    case BodyRef::Kind::RobotLink:
      if (i >= 0 && i < s.robot_model.numLinks())
        return "link '" + s.robot_model.link(i).name + "'";
      return "link #" + std::to_string(i);
    case BodyRef::Kind::Static:
      if (i >= 0 && i < static_cast<int>(s.statics.size()))
        return "static '" + s.statics[i].name + "'";
      return "static #" + std::to_string(i);
    case BodyRef::Kind::Movable:
      if (i >= 0 && i < static_cast<int>(s.movables.size()))
        return "movable '" + s.movables[i].name + "'";
      return "movable #" + std::to_string(i);
  }
  return "unknown body";
}

}  // namespace

std::vector<StartContact> checkStartState(const CollisionWorld& world, double tolerance) {
  StartCheckOptions options;
  options.tolerance = tolerance;
  return checkStartState(world, options);
}

std::vector<StartContact> checkStartState(const CollisionWorld& world,
                                          const StartCheckOptions& options) {
  const Scene& scene = world.scene();
  const double tolerance = options.tolerance;
  const AllowedCollisions acm = startMatrix(world, tolerance, options.self_collision);
  std::vector<StartContact> out;
  CollisionReport report;

  std::vector<Pose> X_WL;
  scene.robot_model.forwardKinematics(scene.robot.start, X_WL);
  RobotQuery rq;
  rq.statics = true;
  rq.self = options.self;
  for (int m = 0; m < static_cast<int>(scene.movables.size()); ++m) rq.movables.push_back(m);
  rq.allowed = &acm;
  rq.all_contacts = true;
  if (world.robotInCollision(X_WL, rq, &report)) collect(world, report, X_WL, tolerance, out);

  // Each object against the statics and the objects after it: every pair once.
  for (int m = 0; m < static_cast<int>(scene.movables.size()); ++m) {
    ObjectQuery oq;
    oq.statics = true;
    for (int k = m + 1; k < static_cast<int>(scene.movables.size()); ++k) oq.movables.push_back(k);
    oq.allowed = &acm;
    oq.all_contacts = true;
    const std::size_t first = out.size();
    if (world.objectInCollision(m, world.objectPose(m), oq, &report))
      collect(world, report, X_WL, tolerance, out);
    // A movable sunk into the static under it: the lift that makes it rest.
    for (std::size_t i = first; i < out.size(); ++i) {
      StartContact& c = out[i];
      if (c.a.kind == BodyRef::Kind::Movable && c.b.kind == BodyRef::Kind::Static)
        c.lift = settleLift(world, c.a.index, c.b.index);
    }
  }
  return out;
}

std::vector<SettleChange> settleChanges(const std::vector<StartContact>& contacts,
                                        const CollisionWorld& world) {
  const Scene& scene = world.scene();
  std::vector<SettleChange> out;
  for (int m = 0; m < static_cast<int>(scene.movables.size()); ++m) {
    SettleChange change;
    for (const StartContact& c : contacts) {
      if (c.a.kind != BodyRef::Kind::Movable || c.a.index != m || !std::isfinite(c.lift)) continue;
      if (change.movable < 0 || c.lift > change.lift) {
        change.movable = m;
        change.lift = c.lift;
        change.support = c.b.index;
      }
    }
    if (change.movable < 0) continue;
    change.X_WO = scene.movables[m].X_WO;
    change.X_WO.translation().z() += change.lift;
    out.push_back(change);
  }
  return out;
}

std::vector<StartContact> fixedLinkContacts(const CollisionWorld& world) {
  const Scene& scene = world.scene();
  std::vector<StartContact> out;
  const std::vector<int> fixed = linksFixedToWorld(scene);
  if (fixed.empty() || scene.statics.empty()) return out;
  // Only the fixed links' pairs with the statics, forbidden: an exact test.
  AllowedCollisions acm = world.allowed();
  const int n = scene.robot_model.numLinks();
  for (int l = 0; l < n; ++l)
    for (int s = 0; s < static_cast<int>(scene.statics.size()); ++s)
      acm.set({BodyRef::Kind::RobotLink, l}, {BodyRef::Kind::Static, s},
              AllowedCollisions::kIgnored);
  for (int l : fixed)
    for (int s = 0; s < static_cast<int>(scene.statics.size()); ++s)
      acm.set({BodyRef::Kind::RobotLink, l}, {BodyRef::Kind::Static, s},
              AllowedCollisions::kForbidden);
  std::vector<Pose> X_WL;
  scene.robot_model.forwardKinematics(scene.robot.start, X_WL);
  RobotQuery rq;
  rq.self = false;
  rq.allowed = &acm;
  rq.all_contacts = true;
  CollisionReport report;
  if (!world.robotInCollision(X_WL, rq, &report)) return out;
  for (const auto& [a, b] : report.pairs) out.push_back({a, b, world.overlapDepth(a, b, X_WL)});
  return out;
}

std::vector<StartContact> checkStartState(const Scene& scene, double tolerance) {
  const CollisionWorld world(scene, 0.0);
  return checkStartState(world, tolerance);
}

std::string describeStartContacts(const Scene& scene, const std::vector<StartContact>& contacts) {
  if (contacts.empty()) return "no collision";
  std::string out;
  for (const StartContact& c : contacts) {
    if (!out.empty()) out += ", ";
    out += describeBody(scene, c.a) + " vs " + describeBody(scene, c.b);
    if (std::isinf(c.depth)) {
      out += " (one inside the other)";
    } else {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (overlap %.1f mm)", c.depth * 1000.0);
      out += buf;
    }
    if (std::isfinite(c.lift)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f", c.lift * 1000.0);
      const int m = c.a.index, st = c.b.index;
      out += "; lift '" + scene.movables[m].name + "' by " + buf + " mm to rest on '" +
             scene.statics[st].name + "'";
    }
  }
  return out;
}

std::string describeStartContacts(const CollisionWorld& world,
                                  const std::vector<StartContact>& contacts) {
  return describeStartContacts(world.scene(), contacts);
}

void requireCollisionFreeStart(const CollisionWorld& world, double tolerance) {
  StartCheckOptions options;
  options.tolerance = tolerance;
  requireCollisionFreeStart(world, options);
}

void requireCollisionFreeStart(const CollisionWorld& world, const StartCheckOptions& options) {
  const std::vector<StartContact> contacts = checkStartState(world, options);
  if (contacts.empty()) return;
  char tol[32];
  std::snprintf(tol, sizeof tol, "%.1f", options.tolerance * 1000.0);
  const bool settle = std::any_of(contacts.begin(), contacts.end(),
                                  [](const StartContact& c) { return std::isfinite(c.lift); });
  throw InputError(
      world.scene().file.string(),
      "start state in collision: " + describeStartContacts(world, contacts) +
          " (resting contact up to " + tol + " mm is allowed" +
          (settle ? "; rsc-preprocess --settle writes the lifted poses to a copy of the "
                    "scene file"
                  : "") +
          ")");
}

void requireCollisionFreeStart(const Scene& scene, double tolerance) {
  const CollisionWorld world(scene, 0.0);
  requireCollisionFreeStart(world, tolerance);
}

}  // namespace rsc
