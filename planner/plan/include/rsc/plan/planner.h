#pragma once
// The planner interface, in the style of OMPL's base::Planner: a request
// (where the robot starts, what must end where), a workspace holding one
// run's state (search.h), and one result type whose status every planner
// shares. The planners are rows of the registry (rsc/planner/planner_registry.h),
// which makes them by name (rsc-plan --planner, rsc-bench modes, the Python
// module).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/plan/plan.h"

namespace rsc {

struct Scene;
class Workspace;

struct PlanGoal {
  int object = -1;  // index into Scene::movables
  Pose X_WO = Pose::Identity();
};

// What to plan: separate from the world (the scene and its artefacts), so
// that a caller can ask for other goals without reloading or preprocessing.
struct PlanRequest {
  Eigen::VectorXd start;        // robot configuration, one value per planning joint
  std::vector<PlanGoal> goals;  // each object at most once
  // scene.yaml's request: robot.start and goal/goals.
  static PlanRequest fromScene(const Scene& scene);
};

// EffortLimit: the effort budget (PlannerOptions::max_rounds) was used up
// before the time limit.
enum class PlanStatus { Solved, TimeLimit, Infeasible, Cancelled, EffortLimit };
// "solved", "time-limit", "infeasible", "cancelled", "effort-limit".
const char* toString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::Infeasible;
  Plan plan;            // steps empty unless solved; stats always filled
  std::string message;  // why, for a failure: what was tried, or what proves it impossible
};

class Planner {
 public:
  virtual ~Planner() = default;
  // Its registry name (planner_registry.h, where its description is).
  virtual std::string name() const = 0;
  // Plans the request from the workspace's world state (normally the
  // scene's initial poses) within the workspace's deadline and options.
  // Deterministic for the options' seed. Throws InputError for a request
  // that does not fit the scene (a goal object index out of range, a start
  // of the wrong size).
  virtual PlanResult solve(const PlanRequest& request, Workspace& ws) = 0;
};

// Whether an object at X_WO counts as at its goal pose X_goal (within
// 1e-4 m and 1e-3 rad: a scene that states the same pose twice): the
// planners' test, and the feasibility check's for a goal met at the start.
bool atGoalPose(const Pose& X_WO, const Pose& X_goal);

// "rsc-buffers" (rsc_buffers_planner.h).
inline constexpr const char* kDefaultPlanner = "rsc-buffers";
}  // namespace rsc
