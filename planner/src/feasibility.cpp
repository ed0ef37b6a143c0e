#include "rsc/planner/feasibility.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "rsc/geometry/allowed_collisions.h"
#include "rsc/geometry/collision.h"
#include "rsc/geometry/robot.h"
#include "rsc/geometry/scene.h"
#include "rsc/planner/ik.h"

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

// The goal object at its goal pose against the statics, with resting
// contact allowed (DESIGN.md: up to 2 mm into its support).
std::string goalPoseCollision(const CollisionWorld& world, int goal) {
  const Scene& scene = world.scene();
  AllowedCollisions acm = world.allowed();
  const BodyRef object{BodyRef::Kind::Movable, goal};
  for (int s = 0; s < acm.numStatics(); ++s)
    acm.set(object, {BodyRef::Kind::Static, s}, static_cast<float>(AllowedCollisions::kContactDepth));
  ObjectQuery oq;
  oq.statics = true;
  oq.allowed = &acm;
  oq.all_contacts = true;
  CollisionReport report;
  if (!world.objectInCollision(goal, scene.goal.X_WO, oq, &report)) return {};
  return world.describe(report);
}

}  // namespace

Feasibility checkGoalFeasibility(CollisionWorld& world, const FeasibilityOptions& options) {
  const Scene& scene = world.scene();
  Feasibility out;
  const int goal = scene.goal.object_index;
  if (goal < 0 || goal >= static_cast<int>(scene.movables.size())) return out;
  const MovableObject& obj = scene.movables[goal];
  const std::string object = "goal object '" + obj.name + "'";

  if (const std::string hit = goalPoseCollision(world, goal); !hit.empty()) {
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
      if (!reach.isEmpty() && !reach.contains(p))
        return "out of reach (gripper at " + vec3(p) +
               " m, outside the end effector's reachable box " + vec3(reach.min()) + " - " +
               vec3(reach.max()) + ")";
      return "no IK solution within the joint limits (gripper at " + vec3(p) +
             " m: out of reach in this orientation, or beyond the joint limits)";
    }
    world.setObjectPose(goal, X_WO);
    best.clear();
    bool found = false;
    for (const Eigen::VectorXd& q : solutions) {
      if (!world.robotInCollision(q, rq, &report)) {
        found = true;
        break;
      }
      if (best.pairs.empty() || report.pairs.size() < best.pairs.size()) best = report;
    }
    world.setObjectPose(goal, obj.X_WO);
    if (found) return {};
    char n[32];
    std::snprintf(n, sizeof n, "%zu", solutions.size());
    return std::string("colliding: ") + world.describe(best) + " (the best of " + n +
           " IK solution" + (solutions.size() == 1 ? "" : "s") + ")";
  };

  std::string per_grasp;
  for (int g = 0; g < static_cast<int>(obj.grasps.size()); ++g) {
    const std::string at_start = failure(obj.X_WO, obj.grasps[g]);
    const std::string at_goal = failure(scene.goal.X_WO, obj.grasps[g]);
    if (at_start.empty() && at_goal.empty()) {
      out.feasible_grasp = g;
      out.failures.clear();
      return out;
    }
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
  out.feasible = false;
  out.reason = object + " has no grasp with a collision-free IK solution at both its start and its goal pose (statics and self only):" +
               per_grasp;
  return out;
}

Feasibility checkGoalFeasibility(const Scene& scene, const FeasibilityOptions& options) {
  CollisionWorld world(scene, 0.0);
  return checkGoalFeasibility(world, options);
}

}  // namespace rsc
