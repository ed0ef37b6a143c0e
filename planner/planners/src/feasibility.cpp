#include "rsc/planner/feasibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "rsc/cache/artifacts.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/motion/ik.h"
#include "rsc/planner/options.h"
#include "rsc/planner/planner_registry.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/start_check.h"

namespace rsc {
namespace {

std::string vec3(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.3f %.3f %.3f]", v.x(), v.y(), v.z());
  return buf;
}

// Where the end-effector frame can be at all, within the joint limits: a
// conservative box (interval forward kinematics), so a target outside it is
// certainly out of reach.
Eigen::AlignedBox3d endEffectorReach(const RobotModel& robot) {
  std::vector<std::vector<Eigen::Vector3d>> points(robot.numLinks());
  points[robot.endEffector()].push_back(Eigen::Vector3d::Zero());
  Eigen::AlignedBox3d box = reachableBoxes(robot, points)[robot.endEffector()];
  // Rounding: a planar arm's box is flat, and its targets lie on it.
  if (!box.isEmpty()) {
    box.min().array() -= 1e-4;
    box.max().array() += 1e-4;
  }
  return box;
}

// A sphere the end-effector frame never leaves: centred on the first
// planning joint's origin (no planning joint moves it), its radius the sum
// of the joint offsets after it up to the end effector plus the travel of
// every prismatic joint. Infinite radius when unbounded (a prismatic joint
// without limits) or when there is no planning joint.
struct ReachSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = std::numeric_limits<double>::infinity();
  std::string joint;
};

ReachSphere endEffectorSphere(const RobotModel& robot, const Eigen::VectorXd& q) {
  ReachSphere out;
  if (robot.dof() == 0) return out;
  const int j0 = robot.planningJoints().front();
  const Joint& first = robot.joint(j0);
  out.joint = first.name;
  out.centre = (robot.linkPose(q, first.parent_link) * first.X_PJ).translation();
  double r = 0.0;
  for (int cur = robot.endEffector(); robot.link(cur).parent_joint >= 0;) {
    const int ji = robot.link(cur).parent_joint;
    const Joint& J = robot.joint(ji);
    if (J.type == JointType::Prismatic) r += std::max(std::abs(J.lower), std::abs(J.upper));
    if (ji == j0) break;
    r += J.X_PJ.translation().norm();
    cur = J.parent_link;
  }
  if (std::isfinite(r)) out.radius = r;
  return out;
}

// The goal object at its goal pose against the statics, with resting
// contact allowed (DESIGN.md: up to 2 mm into its support).
std::string goalPoseCollision(const CollisionWorld& world, int goal, const Pose& X_goal) {
  AllowedCollisions acm = world.allowed();
  const BodyRef object{BodyRef::Kind::Movable, goal};
  for (int s = 0; s < acm.numStatics(); ++s)
    acm.set(object, {BodyRef::Kind::Static, s},
            static_cast<float>(AllowedCollisions::kContactDepth));
  ObjectQuery oq;
  oq.statics = true;
  oq.allowed = &acm;
  oq.all_contacts = true;
  CollisionReport report;
  if (!world.objectInCollision(goal, X_goal, oq, &report)) return {};
  return world.describe(report);
}

// One goal.
Feasibility checkOne(CollisionWorld& world, const GoalSpec& spec, const FeasibilityOptions& options,
                     const SceneArtifacts* artifacts) {
  const Scene& scene = world.scene();
  Feasibility out;
  const int goal = spec.object_index;
  if (goal < 0 || goal >= static_cast<int>(scene.movables.size())) return out;
  const MovableObject& obj = scene.movables[goal];
  const std::string object = "goal object '" + obj.name + "'";

  if (const std::string hit = goalPoseCollision(world, goal, spec.X_WO); !hit.empty()) {
    out.feasible = false;
    out.reason = object + ": its goal pose collides with static geometry: " + hit;
    return out;
  }

  const RobotModel& robot = scene.robot_model;
  IkOptions ik_options;
  ik_options.restarts = options.ik_restarts;
  const std::unique_ptr<IkSolver> ik = makeIkSolver(robot, ik_options);
  std::mt19937_64 rng(options.seed);
  const Eigen::AlignedBox3d reach = endEffectorReach(robot);
  const ReachSphere sphere = endEffectorSphere(robot, scene.robot.start);
  const std::vector<std::uint8_t>* clear =
      artifacts && options.approach_prefilter && goal < static_cast<int>(artifacts->objects.size())
          ? &artifacts->objects[goal].initial_grasp_clear
          : nullptr;

  // Statics, self and the goal object itself (where it stands, it cannot be
  // moved out of the way), the gripper allowed to touch it.
  AllowedCollisions acm = world.allowed();
  acm.allowCarry(gripperLinks(scene), goal);
  RobotQuery rq;
  rq.statics = true;
  rq.self = true;
  rq.movables = {goal};
  rq.allowed = &acm;
  rq.all_contacts = true;

  // Why grasp X_OG fails with the object at X_WO; empty when it does not.
  CollisionReport report, best;
  const auto failure = [&](const Pose& X_WO, const Pose& X_OG) -> std::string {
    const Pose X_WG = X_WO * X_OG;
    const Eigen::Vector3d p = X_WG.translation();
    const std::vector<Eigen::VectorXd> solutions =
        ik->solveAll(X_WG, scene.robot.start, rng, options.ik_solutions);
    if (solutions.empty()) {
      const double from_joint = (p - sphere.centre).norm();
      if (from_joint > sphere.radius + 1e-4) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "out of reach (gripper at %s m, %.3f m from joint '%s'; the arm reaches at "
                      "most %.3f m)",
                      vec3(p).c_str(), from_joint, sphere.joint.c_str(), sphere.radius);
        return buf;
      }
      if (!reach.isEmpty() && !reach.contains(p))
        return "out of reach (gripper at " + vec3(p) +
               " m, outside the end effector's reachable box " + vec3(reach.min()) + " - " +
               vec3(reach.max()) + ")";
      return "no IK solution within the joint limits (gripper at " + vec3(p) +
             " m: out of reach in this orientation, or beyond the joint limits)";
    }
    rq.object_poses = {{goal, X_WO}};  // the goal object there, for these queries only
    best.clear();
    bool found = false;
    for (const Eigen::VectorXd& q : solutions) {
      if (!world.robotInCollision(q, rq, &report)) {
        found = true;
        break;
      }
      if (best.pairs.empty() || report.pairs.size() < best.pairs.size()) best = report;
    }
    if (found) return {};
    char n[32];
    std::snprintf(n, sizeof n, "%zu", solutions.size());
    return std::string("colliding: ") + world.describe(best) + " (the best of " + n +
           " IK solution" + (solutions.size() == 1 ? "" : "s") + ")";
  };

  std::string per_grasp;
  bool start_ok = false, goal_ok = false;
  for (int g = 0; g < static_cast<int>(obj.grasps.size()); ++g) {
    const bool blocked = clear && g < static_cast<int>(clear->size()) && !(*clear)[g];
    const std::string at_start =
        blocked ? "approach corridor blocked by static geometry (rsc-preprocess's ray test; "
                  "check robot.approach, or --no-approach-prefilter tries it anyway)"
                : failure(obj.X_WO, obj.grasps[g]);
    const std::string at_goal = failure(spec.X_WO, obj.grasps[g]);
    if (at_start.empty() && at_goal.empty()) {
      out.feasible_grasp = g;
      out.failures.clear();
      return out;
    }
    // Moved more than once, the object may be grasped anew at a buffer.
    start_ok = start_ok || at_start.empty();
    goal_ok = goal_ok || at_goal.empty();
    std::string why;
    if (!at_start.empty()) {
      out.failures.push_back({g, false, at_start});
      why += "start pose: " + at_start;
    }
    if (!at_goal.empty()) {
      out.failures.push_back({g, true, at_goal});
      why += std::string(why.empty() ? "" : "; ") + "goal pose: " + at_goal;
    }
    per_grasp += "\n  grasp " + std::to_string(g) + ": " + why;
  }
  if (!options.same_grasp && start_ok && goal_ok) {
    out.failures.clear();
    return out;
  }
  out.feasible = false;
  out.reason =
      object +
      " has no grasp usable at both its start and its goal pose (a collision-free IK solution"
      " among the statics and itself, a clear approach corridor at the start):" +
      per_grasp;
  return out;
}

}  // namespace

Feasibility checkGoalFeasibility(CollisionWorld& world, const std::vector<PlanGoal>& goals,
                                 const FeasibilityOptions& options,
                                 const SceneArtifacts* artifacts) {
  const Scene& scene = world.scene();
  Feasibility first;
  for (size_t k = 0; k < goals.size(); ++k) {
    GoalSpec spec;
    spec.object_index = goals[k].object;
    if (spec.object_index >= 0 && spec.object_index < static_cast<int>(scene.movables.size())) {
      spec.object = scene.movables[static_cast<size_t>(spec.object_index)].name;
      // Met at the start: no grasp needs to reach it (an empty plan, or one
      // that leaves it where it stands).
      if (atGoalPose(scene.movables[static_cast<size_t>(spec.object_index)].X_WO, goals[k].X_WO))
        continue;
    }
    spec.X_WO = goals[k].X_WO;
    Feasibility f = checkOne(world, spec, options, artifacts);
    if (!f.feasible) return f;
    if (k == 0) first = std::move(f);
  }
  return first;
}

Feasibility checkGoalFeasibility(CollisionWorld& world, const FeasibilityOptions& options,
                                 const SceneArtifacts* artifacts) {
  return checkGoalFeasibility(world, PlanRequest::fromScene(world.scene()).goals, options,
                              artifacts);
}

Feasibility checkGoalFeasibility(const Scene& scene, const FeasibilityOptions& options,
                                 const SceneArtifacts* artifacts) {
  CollisionWorld world(scene, 0.0);
  return checkGoalFeasibility(world, options, artifacts);
}

FeasibilityOptions feasibilityOptions(const PlannerOptions& options, std::size_t goals) {
  FeasibilityOptions f;
  f.seed = options.seed;
  f.approach_prefilter = options.approach_prefilter;
  // A goal object is held by one grasp from its start to its goal unless it
  // may be parked on the way: by a planner that parks objects, with several
  // goals (with one goal every other object may go anywhere already).
  const PlannerInfo* planner = findPlanner(options.planner);
  f.same_grasp = !planner || !planner->properties.may_park_objects || goals < 2;
  return f;
}

namespace {

// The request within the numeric policy: what a scene file would have been
// refused for (a goal at 1e308 m) is refused from a library caller too.
void checkRequestNumbers(const Scene& scene, const PlanRequest& request) {
  for (Eigen::Index i = 0; i < request.start.size(); ++i)
    if (const std::string p = rangeProblem(request.start[i], kJointValueRange); !p.empty())
      throw InputError("", "value " + std::to_string(i) + ": " + p, -1, "start");
  for (const PlanGoal& g : request.goals) {
    const std::string who =
        g.object >= 0 && g.object < static_cast<int>(scene.movables.size())
            ? "the pose of '" + scene.movables[static_cast<size_t>(g.object)].name + "'"
            : "the pose of object index " + std::to_string(g.object);
    if (!g.X_WO.matrix().allFinite())
      throw InputError("", who + " is not finite (" + std::string(kCoordinateRange.what) + ")", -1,
                       "goals");
    for (int a = 0; a < 3; ++a)
      if (const std::string p = rangeProblem(g.X_WO.translation()[a], kCoordinateRange); !p.empty())
        throw InputError("", who + ": translation " + "xyz"[a] + ": " + p, -1, "goals");
  }
}

}  // namespace

PlanResult planWithChecks(const Scene& scene, const SceneArtifacts& artifacts,
                          const PlannerOptions& options) {
  // The matrix's "never" pairs are tested at the start (DESIGN.md "Validity").
  CollisionWorld exact(scene, 0.0, false, SelfCollisionUse::kCheckNever);
  requireCollisionFreeStart(exact);
  return planWithChecks(exact, artifacts, options, PlanRequest::fromScene(scene));
}

PlanResult planWithChecks(CollisionWorld& exact, const SceneArtifacts& artifacts,
                          const PlannerOptions& options, const PlanRequest& request) {
  checkPlanOptions(options);
  const Scene& scene = exact.scene();
  checkRequestNumbers(scene, request);
  if (options.feasibility_check) {
    const Feasibility feasible = checkGoalFeasibility(
        exact, request.goals, feasibilityOptions(options, request.goals.size()), &artifacts);
    if (!feasible.feasible) {
      PlanResult r;
      r.status = PlanStatus::Infeasible;
      r.plan.scene = scene.name;
      r.plan.status = "failed";
      r.plan.stats.seed = options.seed;
      r.message = "infeasible, found before searching: " + feasible.reason;
      return r;
    }
  }
  return planRequest(scene, artifacts, options, request);
}

}  // namespace rsc
