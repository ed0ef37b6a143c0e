#pragma once
// The machinery the RSC planners (rsc_planner.h, rsc_buffers_planner.h)
// share: the sampling rounds of ResolveSpatialConstraints (paper Fig. 4) over
// the goals of a request, the proof that monotone planning cannot solve a
// request, the lazy planner of the blocking graph tried first, and the
// message of a failed search. Internal to rsc::planner.
#include <string>
#include <vector>

#include "rsc/plan/planner.h"
#include "rsc/search/search.h"

namespace rsc::rsc_rounds {

// Sampling rounds in a row without an RRT call after which a search stops.
constexpr int kMaxIdleRounds = 500;

// Where an object may go when a sub-search moves it.
enum class Destination {
  Free,       // any stable placement (a non-goal object; a buffer)
  GoalOnly,   // its goal pose only (the target; a goal object in monotone RSC)
  GoalFirst,  // its goal pose, else any placement (a goal object with buffers)
  Fixed,      // nowhere: it stays where it is, an obstacle to every path
};

// One goal object brought to its goal pose from the workspace's world state,
// everything else placed as `where` allows.
struct SubProblem {
  int target = -1;
  std::vector<Destination> where;  // per movable
  std::vector<Pose> goal;          // per movable: its goal pose (GoalOnly, GoalFirst)
  // A later sub-problem follows: the target's release needs a valid retreat.
  bool retreat_at_end = false;
};

// What makes monotone planning (each object moved at most once, so a goal
// object straight to its goal) impossible, from where the objects stand:
// a goal pose that another goal object's goal pose overlaps (impossible
// for every planner: `all`), one where a goal object already at its goal
// stands, or a cycle of goal objects each standing in the next one's goal
// pose. Empty when none.
struct Obstruction {
  std::string reason;
  bool all = false;
};

Obstruction monotoneObstruction(Workspace& ws, const PlanRequest& request);

// The rounds of a planner: each round one sequence of sub-searches, one per
// goal still to reach, in an order that changes from round to round; all
// objects back at the request's start whenever a round fails.
class Rounds {
 public:
  // buffers: objects may be parked and moved again (rsc-buffers); false:
  // every object moves at most once (monotone RSC).
  Rounds(const PlanRequest& request, Workspace& ws, bool buffers);

  // Runs rounds until solved, the workspace's deadline, options.max_rounds
  // rounds of this run, or kMaxIdleRounds rounds in a row without an RRT
  // call (stuck).
  bool run(std::vector<PlanStep>& steps);
  bool stuck() const { return stuck_; }
  // The round budget (options.max_rounds) ended the run.
  bool outOfRounds() const { return out_of_rounds_; }

 private:
  bool reached(const WorldState& s, int k) const;
  SubProblem subProblem(int k, const std::vector<int>& pending, bool disturb) const;
  bool subSearch(const SubProblem& sub, std::vector<PlanStep>& part);
  bool sequence(const std::vector<int>& order, std::vector<PlanStep>& steps);

  const PlanRequest& request_;
  Workspace& ws_;
  const Scene& scene_;
  const bool buffers_;
  const WorldState start_;
  std::vector<std::vector<int>> orders_;
  bool stuck_ = false;
  bool out_of_rounds_ = false;
};

// The result of a search that found no plan: cancelled, stuck (Infeasible),
// out of rounds (EffortLimit) or out of time (TimeLimit), with what was tried
// and what failed most, after `prefix`.
PlanResult failedResult(const PlanRequest& request, Workspace& ws, const Rounds& rounds,
                        const std::string& prefix = {});

// One goal not reached yet: the lazy planner of the blocking graph first
// (options.blocking_graph); the world back at the request's start when it
// fails.
bool tryRemovals(const PlanRequest& request, Workspace& ws, std::vector<PlanStep>& steps);

}  // namespace rsc::rsc_rounds
