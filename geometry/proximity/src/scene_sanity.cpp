#include "rsc/proximity/scene_sanity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "rsc/common/error.h"
#include "rsc/mesh/hull_queries.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/start_check.h"

namespace rsc {
namespace {

using Severity = SanityFinding::Severity;

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// How far below its start pose object m can be lowered before it touches a
// static or another movable (at their start poses): 0 when lowering it by
// `tolerance` already touches, +inf when nothing is within `range`. `below`
// gets what it would come to rest on.
double supportGap(const CollisionWorld& world, int m, double tolerance, double range,
                  std::string* below) {
  const Scene& scene = world.scene();
  // Every pair of the object tested, touching counts: a boolean overlap.
  AllowedCollisions acm = world.allowed();
  const BodyRef self{BodyRef::Kind::Movable, m};
  for (int s = 0; s < acm.numStatics(); ++s)
    acm.set(self, {BodyRef::Kind::Static, s}, AllowedCollisions::kForbidden);
  ObjectQuery q;
  q.statics = true;
  for (int k = 0; k < static_cast<int>(scene.movables.size()); ++k) {
    if (k == m) continue;
    q.movables.push_back(k);
    acm.set(self, {BodyRef::Kind::Movable, k}, AllowedCollisions::kForbidden);
  }
  q.allowed = &acm;
  const Pose X0 = world.objectPose(m);
  CollisionReport report;
  auto touchesAt = [&](double drop, CollisionReport* r) {
    Pose X = X0;
    X.translation().z() -= drop;
    return world.objectInCollision(m, X, q, r);
  };
  if (touchesAt(tolerance, nullptr)) return 0.0;
  // Doubling, then bisection to 0.1 mm.
  double lo = tolerance, hi = 2.0 * tolerance;
  while (!touchesAt(hi, &report)) {
    if (hi >= range) return std::numeric_limits<double>::infinity();
    lo = hi;
    hi = std::min(2.0 * hi, range);
  }
  while (hi - lo > 1e-4) {
    const double mid = 0.5 * (lo + hi);
    if (touchesAt(mid, &report))
      hi = mid;
    else
      lo = mid;
  }
  touchesAt(hi, &report);
  if (below && !report.pairs.empty()) {
    const auto& [a, b] = report.pairs.front();
    *below = world.describe(a == self ? b : a);
  }
  return lo;
}

void startFindings(const CollisionWorld& world, double tolerance, std::vector<SanityFinding>& out) {
  for (const StartContact& c : checkStartState(world, tolerance)) {
    std::string what;
    if (std::isinf(c.depth))
      what = "lies inside " + world.describe(c.b) + " at the start";
    else
      what = "overlaps " + world.describe(c.b) + fmt(" by %.1f mm at the start", c.depth * 1e3);
    // Two movables at one pose: say so, it is the usual copy-paste slip.
    const Scene& s = world.scene();
    if (c.a.kind == BodyRef::Kind::Movable && c.b.kind == BodyRef::Kind::Movable &&
        s.movables[c.a.index].X_WO.isApprox(s.movables[c.b.index].X_WO, 1e-9))
      what += " (both at the same pose)";
    what += fmt(" (resting contact up to %.1f mm is allowed)", tolerance * 1e3);
    out.push_back({Severity::Error, world.describe(c.a), what});
  }
}

}  // namespace

std::string SanityFinding::text() const { return object + ": " + message; }

double robotReach(const RobotModel& robot) {
  double r = 0.0;
  for (int j = 0; j < robot.numJoints(); ++j) {
    const Joint& J = robot.joint(j);
    r += J.X_PJ.translation().norm();
    if (J.type == JointType::Prismatic) {
      const double travel = std::max(std::abs(J.lower), std::abs(J.upper));
      if (std::isfinite(travel)) r += travel;
    }
  }
  return std::max(r, 0.5);
}

std::vector<SanityFinding> checkSceneSanity(const CollisionWorld& world,
                                            const std::vector<TriangleMesh>& object_hulls,
                                            const SanityOptions& options) {
  const Scene& scene = world.scene();
  std::vector<SanityFinding> out;
  if (options.start_state) startFindings(world, options.contact_tolerance, out);

  const bool hulls = object_hulls.size() == scene.movables.size();
  const double reach = robotReach(scene.robot_model);
  auto sizeFinding = [&](const std::string& object, const TriangleMesh& mesh) {
    const double diag = mesh.bounds().diagonal().norm();
    if (!(diag > options.size_factor * reach) || diag <= 10.0) return;
    out.push_back(
        {Severity::Warning, object,
         fmt("implausibly large: %.1f m across, %.0fx the robot's reach of %.2f m; a mesh in "
             "millimetres? (scale: [0.001, 0.001, 0.001])",
             diag, diag / reach, reach)});
  };
  for (std::size_t s = 0; s < scene.statics.size(); ++s)
    sizeFinding(world.describe({BodyRef::Kind::Static, static_cast<int>(s)}),
                scene.statics[s].mesh);

  for (int m = 0; m < static_cast<int>(scene.movables.size()); ++m) {
    const MovableObject& obj = scene.movables[m];
    const std::string name = world.describe({BodyRef::Kind::Movable, m});
    if (hulls) {
      const TriangleMesh& hull = object_hulls[m];
      const double area = hull.surfaceArea();
      const double thickness = area > 0 ? 2.0 * std::abs(hull.signedVolume()) / area : 0.0;
      if (thickness < options.min_thickness) {
        out.push_back(
            {Severity::Error, name,
             fmt("has no volume (its convex hull is %.4f mm thick, %.3g m^3): a movable object "
                 "must be a solid",
                 thickness * 1e3, std::abs(hull.signedVolume()))});
      } else if (const double d = hullDistance(hull, obj.p_OCog); d > options.cog_tolerance) {
        out.push_back({Severity::Error, name,
                       fmt("centre of gravity [%.3f %.3f %.3f]", obj.p_OCog.x(), obj.p_OCog.y(),
                           obj.p_OCog.z()) +
                           fmt(" (object frame) lies %.3f m outside its convex hull", d) +
                           (obj.cog_given ? "; check its cog" : "")});
      }
    }
    if (!obj.mesh.isClosed())
      out.push_back({Severity::Warning, name,
                     "mesh " + obj.mesh_path.filename().string() +
                         " is not watertight (an edge without exactly two faces): its volume and "
                         "default centre of gravity are approximations"});
    sizeFinding(name, obj.mesh);
    // A hanging object (a door on its hinge) needs nothing below it.
    if (!obj.motion) {
      std::string below;
      const double gap = supportGap(world, m, options.contact_tolerance, 10.0, &below);
      if (std::isinf(gap))
        out.push_back(
            {Severity::Warning, name,
             fmt("floats: nothing below it within %.0f m (resting contact within %.1f mm is "
                 "support)",
                 10.0, options.contact_tolerance * 1e3)});
      else if (gap > 0)
        out.push_back({Severity::Warning, name,
                       fmt("floats %.1f mm above ", gap * 1e3) + below +
                           fmt(" (resting contact within %.1f mm is support)",
                               options.contact_tolerance * 1e3)});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const SanityFinding& a, const SanityFinding& b) {
    return a.severity == Severity::Error && b.severity != Severity::Error;
  });
  return out;
}

std::vector<std::string> requireSaneScene(const CollisionWorld& world,
                                          const std::vector<TriangleMesh>& object_hulls,
                                          bool strict, const SanityOptions& options) {
  std::string errors;
  std::vector<std::string> warnings;
  int n = 0;
  for (const SanityFinding& f : checkSceneSanity(world, object_hulls, options)) {
    if (f.severity == Severity::Warning && !strict) {
      warnings.push_back(f.text());
      continue;
    }
    errors += (n++ ? "; " : "") + f.text() + (f.severity == Severity::Warning ? " (--strict)" : "");
  }
  if (n > 0) throw InputError(world.scene().file.string(), "scene sanity: " + errors);
  return warnings;
}

}  // namespace rsc
