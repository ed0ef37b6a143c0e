#include "rsc/validate/validator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "rsc/common/error.h"
#include "rsc/common/numeric_policy.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/self_collision_sampling.h"

namespace rsc {
namespace {

std::string fmtVec(const Eigen::VectorXd& q) {
  std::ostringstream os;
  os << "[";
  for (int i = 0; i < q.size(); ++i) os << (i ? ", " : "") << q[i];
  os << "]";
  return os.str();
}

// Upward-facing static triangles in world coordinates.
struct UpwardTriangle {
  Eigen::Vector3d a, b, c;
};

std::vector<UpwardTriangle> upwardTriangles(const Scene& scene, double tol_deg) {
  std::vector<UpwardTriangle> out;
  const double cos_tol = std::cos(tol_deg * M_PI / 180.0);
  for (const auto& s : scene.statics) {
    for (const auto& t : s.mesh.triangles) {
      const Eigen::Vector3d a = s.X_WO * s.mesh.vertices[t[0]];
      const Eigen::Vector3d b = s.X_WO * s.mesh.vertices[t[1]];
      const Eigen::Vector3d c = s.X_WO * s.mesh.vertices[t[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-14 || n.normalized().z() < cos_tol) continue;
      out.push_back({a, b, c});
    }
  }
  return out;
}

// Height of the triangle's plane at p_xy if p_xy projects inside it.
std::optional<double> heightAt(const UpwardTriangle& t, const Eigen::Vector2d& p) {
  const Eigen::Vector2d a = t.a.head<2>(), b = t.b.head<2>(), c = t.c.head<2>();
  const double d = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (std::abs(d) < 1e-16) return std::nullopt;
  const double u = ((p - a).x() * (c - a).y() - (p - a).y() * (c - a).x()) / d;
  const double v = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / d;
  const double eps = 1e-9;
  if (u < -eps || v < -eps || u + v > 1 + eps) return std::nullopt;
  return t.a.z() + u * (t.b.z() - t.a.z()) + v * (t.c.z() - t.a.z());
}

// States on the segment a -> b at options.resolution, by checked conversion:
// nullopt when more than options.max_states (or NaN).
std::optional<std::int64_t> segmentStates(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                          const ValidateOptions& options) {
  const double d = a.size() == 0 ? 0.0 : (b - a).cwiseAbs().maxCoeff();
  return checkedStepCount(d, options.resolution, options.max_states);
}

// Counts the states the replay will check (every path, again along its
// straight approach and retreat) before checking any, and refuses a plan and
// resolution that need more than options.max_states: an input error, not a
// replay of minutes or a count that overflows.
void requireBoundedWork(const Plan& plan, const ValidateOptions& options) {
  std::int64_t total = 0;
  bool over = false;
  for (const PlanStep& st : plan.steps) {
    const int passes = 1 + (st.approach_from >= 0) + (st.retreat_to >= 0);
    for (std::size_t i = 0; i + 1 < st.path.size() && !over; ++i) {
      const auto n = segmentStates(st.path[i], st.path[i + 1], options);
      over = !n || (total += passes * *n) > options.max_states;
    }
    over = over || ++total > options.max_states;
    if (over) break;
  }
  if (!over) return;
  std::ostringstream os;
  os << "validating this plan at resolution " << options.resolution << " would check more than "
     << options.max_states / 1000000.0 << " million states (the limit); use a coarser --resolution";
  throw InputError("", os.str(), -1, "resolution");
}

// A grasp whose straight approach (or retreat) the gripper may be on: there,
// and only there, the gripper links may touch the object (overlap at most
// ValidateOptions::contact_depth).
struct Touch {
  int object = -1;
  Pose X_WG = Pose::Identity();
  // Waypoint positions (segment + s) where the plan says the straight part
  // is: at or after `from` for an approach, at or before `to` for a retreat;
  // unbounded when the plan does not say.
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
};

class Replay {
 public:
  Replay(const Scene& scene, const Plan& plan, const ValidateOptions& opt)
      : scene_(scene),
        plan_(plan),
        opt_(opt),
        robot_(scene.robot_model),
        world_(scene, 0.0, false, SelfCollisionUse::kCheckNever),
        upward_(upwardTriangles(scene, opt.support_normal_tolerance_deg)),
        acm_(world_.allowed()),
        gripper_(gripperLinks(scene)) {
    for (const auto& m : scene.movables) X_WO_.push_back(m.X_WO);
  }

  ValidationResult run();

 private:
  // Returns false when the replay should stop.
  bool violation(int step, int segment, double s, const std::string& rule, const std::string& msg) {
    result_.valid = false;
    result_.violations.push_back({step, segment, s, rule, msg});
    return !opt_.stop_at_first;
  }
  bool checkState(int step, int segment, double s, const Eigen::VectorXd& q, int held,
                  const Pose& X_EO, const std::vector<Touch>& touch);
  // States checked between two waypoints at the resolution. validatePlan
  // has counted them all (requireBoundedWork), so each count fits.
  int stepsBetween(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return static_cast<int>(segmentStates(a, b, opt_).value());
  }
  bool checkPath(int step, const std::vector<Eigen::VectorXd>& path, int held, const Pose& X_EO,
                 const std::vector<Touch>& touch);
  bool checkConstraint(int step, int segment, double s, int obj, const Pose& X_WO);
  // The parts a navigate step declares straight (approach_from, retreat_to)
  // keep the end effector on the approach line of their grasp.
  bool checkStraightParts(int step, const PlanStep& st, const std::vector<Touch>& touch);
  bool checkPlacement(int step, int obj, const Pose& X_WO);

  const Scene& scene_;
  const Plan& plan_;
  ValidateOptions opt_;
  const RobotModel& robot_;
  CollisionWorld world_;
  std::vector<UpwardTriangle> upward_;
  std::vector<Pose> X_WO_;  // current object poses
  ValidationResult result_;
  AllowedCollisions acm_;  // the scene's entries, changed per state
  // The carried object's pose at the start and at the end of the current
  // manipulate step (lift-off and set-down).
  Pose lift_from_ = Pose::Identity(), set_down_at_ = Pose::Identity();
  std::vector<int> gripper_;
  // Link pairs found in contact, decided once: may they touch (the
  // matrix's default and always pairs)?
  std::map<std::pair<int, int>, bool> may_touch_;
  bool mayTouch(int a, int b);

  // Is the end effector at q on the straight approach line of X_WG?
  bool onApproachLine(const Pose& X_WE, const Pose& X_WG, double* lateral = nullptr) const;
};

bool Replay::onApproachLine(const Pose& X_WE, const Pose& X_WG, double* lateral) const {
  const Pose X_GE = X_WG.inverse() * X_WE;
  const Eigen::Vector3d& a = scene_.robot.approach_axis;
  const double along = -X_GE.translation().dot(a);
  const double off = (X_GE.translation() + along * a).norm();
  if (lateral) *lateral = off;
  const double tol = opt_.approach_line_tolerance;
  return off <= tol && along >= -tol && along <= scene_.robot.approach_length + tol &&
         rotationDistance(X_GE.linear(), Eigen::Matrix3d::Identity()) <=
             opt_.approach_rotation_tolerance;
}

bool Replay::mayTouch(int a, int b) {
  const auto key = std::minmax(a, b);
  const auto it = may_touch_.find(key);
  if (it != may_touch_.end()) return it->second;
  SelfCollisionParams p;
  p.samples = opt_.self_collision_samples;
  p.always_fraction = opt_.self_collision_always;
  p.seed = opt_.self_collision_seed;
  const SelfCollisionReason r = classifySampledPair(world_, key.first, key.second, p);
  const bool touch = r == SelfCollisionReason::kDefault || r == SelfCollisionReason::kAlways;
  may_touch_.emplace(key, touch);
  return touch;
}

bool Replay::checkState(int step, int segment, double s, const Eigen::VectorXd& q, int held,
                        const Pose& X_EO, const std::vector<Touch>& touch) {
  ++result_.states_checked;
  if (!robot_.withinLimits(q, 1e-9)) {
    const Eigen::VectorXd lo = robot_.lowerLimits(), hi = robot_.upperLimits();
    const auto names = robot_.planningJointNames();
    for (int i = 0; i < q.size(); ++i)
      if (q[i] < lo[i] - 1e-9 || q[i] > hi[i] + 1e-9) {
        std::ostringstream os;
        os << "joint '" << names[i] << "' = " << q[i] << " is outside its limits [" << lo[i] << ", "
           << hi[i] << "]";
        return violation(step, segment, s, "joint-limit", os.str());
      }
  }
  // What may touch what in this state: the held object is carried by the
  // gripper; an object whose grasp the gripper is on the straight approach
  // (or retreat) of may be touched by the gripper links, up to contact_depth.
  const Pose X_WE = robot_.endEffectorPose(q);
  const double pos = segment < 0 ? 0.0 : segment + s;
  AllowedCollisions::Scope scope(acm_);  // this state's entries, undone after it
  std::vector<int> touched;
  if (held >= 0) {
    scope.setLinks(gripper_, {BodyRef::Kind::Movable, held}, AllowedCollisions::kIgnored);
    // Lift-off and set-down: resting contact with what is under it.
    const Pose X_WH = X_WE * X_EO;
    const auto near = [&](const Pose& X) {
      return (X.translation() - X_WH.translation()).norm() <= opt_.lift_zone;
    };
    // Anywhere else it may only touch (a planar arm slides what it carries
    // over the table it rests on), not overlap.
    const double depth =
        near(lift_from_) || near(set_down_at_) ? opt_.resting_max_penetration : opt_.touch_depth;
    const BodyRef h{BodyRef::Kind::Movable, held};
    for (int st = 0; st < static_cast<int>(scene_.statics.size()); ++st)
      scope.set(h, {BodyRef::Kind::Static, st}, static_cast<float>(depth));
    for (int m = 0; m < static_cast<int>(scene_.movables.size()); ++m)
      if (m != held) scope.set(h, {BodyRef::Kind::Movable, m}, static_cast<float>(depth));
  }
  for (const auto& t : touch) {
    if (pos < t.from - 1e-12 || pos > t.to + 1e-12) continue;
    if (!onApproachLine(X_WE, t.X_WG)) continue;
    scope.setLinks(gripper_, {BodyRef::Kind::Movable, t.object},
                   static_cast<float>(opt_.contact_depth));
    touched.push_back(t.object);
  }
  CollisionReport report;
  RobotQuery rq;
  rq.all_contacts = true;
  rq.allowed = &acm_;
  for (int m = 0; m < static_cast<int>(scene_.movables.size()); ++m)
    if (m != held) rq.movables.push_back(m);
  // Robot vs statics and movables, without self-collision, to name the rule.
  rq.self = false;
  if (held >= 0) {
    rq.held = held;
    rq.X_EO = X_EO;
  }
  const bool hit = world_.robotInCollision(q, rq, &report);
  if (hit) {
    // Every overlap gets its depth, forbidden pairs too.
    std::vector<Pose> X_WL;
    robot_.forwardKinematics(q, X_WL);
    for (std::size_t i = 0; i < report.pairs.size(); ++i)
      if (i < report.depths.size() && std::isnan(report.depths[i]))
        report.depths[i] =
            world_.overlapDepth(report.pairs[i].first, report.pairs[i].second, X_WL, held, X_EO);
    bool held_involved = false;
    bool gripper_touch = false;
    for (const auto& [a, b] : report.pairs) {
      held_involved |= (a.kind == BodyRef::Kind::Movable && a.index == held) ||
                       (b.kind == BodyRef::Kind::Movable && b.index == held);
      for (int m : touched) gripper_touch |= (b.kind == BodyRef::Kind::Movable && b.index == m);
    }
    std::string why = world_.describe(report);
    if (gripper_touch) {
      char buf[96];
      std::snprintf(
          buf, sizeof buf,
          " (on the straight approach or retreat the gripper may touch it by at most %.1f mm)",
          opt_.contact_depth * 1000.0);
      why += buf;
    }
    return violation(step, segment, s, held_involved ? "held-object-collision" : "collision",
                     why + " at q = " + fmtVec(q));
  }
  RobotQuery sq;
  sq.statics = false;
  sq.self = true;
  sq.all_contacts = true;
  if (world_.robotInCollision(q, sq, &report)) {
    // Pairs in contact in the default state or nearly always may touch.
    CollisionReport kept;
    for (std::size_t i = 0; i < report.pairs.size(); ++i) {
      const auto& [a, b] = report.pairs[i];
      if (a.kind == BodyRef::Kind::RobotLink && b.kind == BodyRef::Kind::RobotLink &&
          mayTouch(a.index, b.index))
        continue;
      kept.pairs.push_back(report.pairs[i]);
      kept.depths.push_back(i < report.depths.size() ? report.depths[i]
                                                     : std::numeric_limits<double>::quiet_NaN());
    }
    if (!kept.pairs.empty())
      return violation(step, segment, s, "self-collision",
                       world_.describe(kept) + " at q = " + fmtVec(q));
  }
  if (held >= 0 && scene_.movables[held].motion)
    return checkConstraint(step, segment, s, held, robot_.endEffectorPose(q) * X_EO);
  return true;
}

bool Replay::checkPath(int step, const std::vector<Eigen::VectorXd>& path, int held,
                       const Pose& X_EO, const std::vector<Touch>& touch) {
  if (path.size() == 1) return checkState(step, -1, 0.0, path[0], held, X_EO, touch);
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::VectorXd d = path[i + 1] - path[i];
    const int n = stepsBetween(path[i], path[i + 1]);
    for (int k = (i == 0 ? 0 : 1); k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      if (!checkState(step, static_cast<int>(i), s, path[i] + d * s, held, X_EO, touch))
        return false;
    }
  }
  return true;
}

bool Replay::checkStraightParts(int step, const PlanStep& st, const std::vector<Touch>& touch) {
  const int last = static_cast<int>(st.path.size()) - 1;
  for (const Touch& t : touch) {
    const bool approach = std::isfinite(t.from);
    if (!approach && !std::isfinite(t.to)) continue;
    const int first_wp = approach ? static_cast<int>(t.from) : 0;
    const int last_wp = approach ? last : static_cast<int>(t.to);
    for (int i = first_wp; i <= last_wp; ++i) {
      const int n = i < last_wp ? stepsBetween(st.path[i], st.path[i + 1]) : 1;
      for (int k = 0; k < n; ++k) {
        if (i == last_wp && k > 0) break;
        const double s = i < last_wp ? static_cast<double>(k) / n : 0.0;
        const Eigen::VectorXd q =
            i < last_wp ? st.path[i] + (st.path[i + 1] - st.path[i]) * s : st.path[i];
        double lateral = 0;
        if (onApproachLine(robot_.endEffectorPose(q), t.X_WG, &lateral)) continue;
        std::ostringstream os;
        os << "the " << (approach ? "approach to" : "retreat from") << " '"
           << scene_.movables[t.object].name << "' is not straight: the end effector is "
           << lateral * 1000.0 << " mm off the approach line (at most "
           << opt_.approach_line_tolerance * 1000.0
           << " mm), or turned, or beyond the approach length";
        return violation(step, i, s, "approach", os.str());
      }
    }
  }
  return true;
}

bool Replay::checkConstraint(int step, int segment, double s, int obj, const Pose& X_WO) {
  const MovableObject& m = scene_.movables[obj];
  const MotionConstraint& c = *m.motion;
  const Pose delta = c.X_OF.inverse() * m.X_WO.inverse() * X_WO * c.X_OF;
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = delta.translation();
  v.tail<3>() = rpyFromRotation(delta.linear());
  static const char* kNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i) {
    const double lo = c.free[i] ? c.lower[i] : 0.0, hi = c.free[i] ? c.upper[i] : 0.0;
    if (v[i] < lo - opt_.constraint_tolerance || v[i] > hi + opt_.constraint_tolerance) {
      std::ostringstream os;
      os << "'" << m.name << "' leaves its motion constraint: " << kNames[i] << " = " << v[i]
         << (c.free[i]
                 ? " outside the limits [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"
                 : " but that coordinate is not free");
      return violation(step, segment, s, "motion-constraint", os.str());
    }
  }
  return true;
}

bool Replay::checkPlacement(int step, int obj, const Pose& X_WO) {
  const MovableObject& m = scene_.movables[obj];
  if (m.motion) return checkConstraint(step, -1, 1.0, obj, X_WO);
  // Orientation may differ from the start only by a yaw.
  const Eigen::Vector3d z0 = m.X_WO.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d z1 = X_WO.linear() * Eigen::Vector3d::UnitZ();
  const double tilt = std::acos(std::clamp(z0.dot(z1), -1.0, 1.0));
  if (tilt > opt_.grasp_rotation_tolerance) {
    std::ostringstream os;
    os << "'" << m.name << "' is placed tilted by " << tilt * 180.0 / M_PI
       << " degrees from its initial orientation (only a yaw is stable)";
    return violation(step, -1, 1.0, "placement", os.str());
  }
  double z_lo = std::numeric_limits<double>::infinity();
  for (const auto& v : m.mesh.vertices) z_lo = std::min(z_lo, (X_WO * v).z());
  const Eigen::Vector3d cog = X_WO * m.p_OCog;
  // The support under the centre of gravity closest below the lowest point.
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  for (const auto& t : upward_) {
    const auto h = heightAt(t, cog.head<2>());
    if (!h) continue;
    const double gap = z_lo - *h;
    if (gap < -opt_.resting_max_penetration) continue;
    found = true;
    best = std::min(best, gap);
  }
  if (!found || best > opt_.resting_max_gap) {
    std::ostringstream os;
    os << "'" << m.name << "' does not rest on a static upward surface: ";
    if (!found)
      os << "no static upward surface lies under its centre of gravity";
    else
      os << "its lowest point floats " << best
         << " m above the surface under its centre of gravity";
    return violation(step, -1, 1.0, "placement", os.str());
  }
  return true;
}

ValidationResult Replay::run() {
  const auto names = robot_.planningJointNames();
  if (plan_.joints != names) {
    violation(-1, -1, 0, "joints", "plan joints do not match the robot's planning joints");
    return result_;
  }
  if (plan_.status != "solved") {
    violation(-1, -1, 0, "status", "plan status is '" + plan_.status + "', not 'solved'");
    return result_;
  }
  // No steps: valid exactly when every goal is met where the objects start
  // (rsc-plan's answer then), checked below like any plan's end.
  Eigen::VectorXd prev_end = scene_.robot.start;
  for (size_t i = 0; i < plan_.steps.size(); ++i) {
    const PlanStep& st = plan_.steps[i];
    const int step = static_cast<int>(i);
    if ((st.path.front() - prev_end).cwiseAbs().maxCoeff() > opt_.continuity_tolerance) {
      const std::string what =
          i == 0 ? "the robot's start configuration " : "the end of the previous step ";
      if (!violation(step, 0, 0, "gap",
                     "path starts at " + fmtVec(st.path.front()) + " but " + what + "is " +
                         fmtVec(prev_end)))
        return result_;
    }
    prev_end = st.path.back();
    if (st.op == PlanStep::Op::Navigate) {
      std::vector<Touch> touch;
      // The object just released (retreat) and the one grasped next (approach).
      auto addTouch = [&](const PlanStep* m, bool approach) {
        if (!m || m->op != PlanStep::Op::Manipulate) return;
        const int o = scene_.movableIndex(m->object);
        if (o < 0 || m->grasp < 0 || m->grasp >= static_cast<int>(scene_.movables[o].grasps.size()))
          return;
        Touch t{o, X_WO_[o] * scene_.movables[o].grasps[m->grasp]};
        if (approach && st.approach_from >= 0) t.from = st.approach_from;
        if (!approach && st.retreat_to >= 0) t.to = st.retreat_to;
        touch.push_back(t);
      };
      addTouch(i > 0 ? &plan_.steps[i - 1] : nullptr, false);
      addTouch(i + 1 < plan_.steps.size() ? &plan_.steps[i + 1] : nullptr, true);
      if (!checkPath(step, st.path, -1, Pose::Identity(), touch)) return result_;
      if (!checkStraightParts(step, st, touch)) return result_;
      continue;
    }
    const int obj = scene_.movableIndex(st.object);
    if (obj < 0) {
      if (!violation(step, -1, 0, "object", "unknown object '" + st.object + "'")) return result_;
      continue;
    }
    const MovableObject& m = scene_.movables[obj];
    if (st.grasp < 0 || st.grasp >= static_cast<int>(m.grasps.size())) {
      if (!violation(step, -1, 0, "grasp",
                     "grasp " + std::to_string(st.grasp) + " of '" + m.name +
                         "' does not exist (it has " + std::to_string(m.grasps.size()) + ")"))
        return result_;
      continue;
    }
    // The grasp at the start must be the declared one.
    const Pose X_WE0 = robot_.endEffectorPose(st.path.front());
    const Pose X_OG_actual = X_WO_[obj].inverse() * X_WE0;
    const Pose& X_OG = m.grasps[st.grasp];
    const double dp = (X_OG_actual.translation() - X_OG.translation()).norm();
    const double dr = rotationDistance(X_OG_actual.linear(), X_OG.linear());
    if (dp > opt_.grasp_position_tolerance || dr > opt_.grasp_rotation_tolerance) {
      std::ostringstream os;
      os << "the end effector is " << dp << " m and " << dr << " rad away from grasp " << st.grasp
         << " of '" << m.name << "' at the start of the step";
      if (!violation(step, 0, 0, "grasp", os.str())) return result_;
    }
    const Pose X_EO = X_OG.inverse();
    lift_from_ = X_WO_[obj];
    set_down_at_ = robot_.endEffectorPose(st.path.back()) * X_EO;
    if (!checkPath(step, st.path, obj, X_EO, {})) return result_;
    const Pose X_end = robot_.endEffectorPose(st.path.back()) * X_EO;
    const double ep = (X_end.translation() - st.final_pose.translation()).norm();
    const double er = rotationDistance(X_end.linear(), st.final_pose.linear());
    if (ep > opt_.grasp_position_tolerance || er > opt_.grasp_rotation_tolerance) {
      std::ostringstream os;
      os << "final_pose of '" << m.name << "' is " << ep << " m / " << er
         << " rad from where the grasp carries it";
      if (!violation(step, static_cast<int>(st.path.size()) - 1, 1.0, "final-pose", os.str()))
        return result_;
    }
    if (!checkPlacement(step, obj, X_end)) return result_;
    X_WO_[obj] = X_end;
    world_.setObjectPose(obj, X_end);
  }
  // Every goal, where the objects end (an object may have been moved more
  // than once: X_WO_ holds its last pose); one violation per goal missed.
  for (const GoalSpec& goal : scene_.goals) {
    const int g = goal.object_index;
    const double gp = (X_WO_[g].translation() - goal.X_WO.translation()).norm();
    const double gr = rotationDistance(X_WO_[g].linear(), goal.X_WO.linear());
    if (gp > opt_.goal_position_tolerance || gr > opt_.goal_rotation_tolerance) {
      std::ostringstream os;
      os << "the goal object '" << scene_.movables[g].name << "' ends " << gp << " m and " << gr
         << " rad from its goal pose";
      if (plan_.steps.empty()) os << " (the plan has no steps: it stays where it starts)";
      if (!violation(-1, -1, 0, "goal", os.str())) break;
    }
  }
  return result_;
}

}  // namespace

const std::vector<OptionSpec<ValidateOptions>>& validateOptionTable() {
  using O = ValidateOptions;
  static const std::vector<OptionSpec<O>> table = {
      {"resolution",
       "--resolution",
       "largest joint change between checked states (rad or m)",
       {{0.0, 1.0, "a joint step is at most 1 rad or 1 m"}, true, ""},
       &O::resolution},
      {"stop_at_first", "--all", "stop at the first violation", {}, &O::stop_at_first},
  };
  return table;
}

ValidationResult validatePlan(const Scene& scene, const Plan& plan,
                              const ValidateOptions& options) {
  checkOptions(options, validateOptionTable());
  requireBoundedWork(plan, options);
  Replay replay(scene, plan, options);
  return replay.run();
}

std::string describe(const Violation& v, const Plan& plan) {
  std::ostringstream os;
  if (v.step >= 0 && v.step < static_cast<int>(plan.steps.size())) {
    const PlanStep& st = plan.steps[v.step];
    os << "step " << v.step << " ("
       << (st.op == PlanStep::Op::Navigate ? std::string("navigate")
                                           : "manipulate '" + st.object + "'")
       << ")";
    if (v.segment >= 0) os << ", segment " << v.segment << " at s=" << v.s;
    os << ": ";
  } else {
    os << "plan: ";
  }
  os << v.rule << ": " << v.message;
  return os.str();
}

}  // namespace rsc
