#pragma once
// The parts RSC (paper Fig. 4) is built from, taken apart so that a second
// planner can use them without copying the search:
//
//   SearchContext  what never changes during a run: scene, artefacts,
//                  options, joint limits and lever-arm weights (const, may
//                  be shared by runs on several threads);
//   WorldState     where the objects and the robot are between two steps of
//                  a plan (objects moved so far, the last release);
//   Workspace      one run's mutable state: collision world (at the world
//                  state's poses), C_V, the seeded generator, statistics,
//                  deadline and memo tables;
//   Primitives     the operations of one RSC node on a workspace: plan a
//                  grasp, find placements, plan the transfer (Manipulate) and
//                  the transit (Navigate), identify blocking objects.
//
// The recursion over orderings lives in rsc_rounds.cpp (planners "rsc" and
// "rsc-buffers", planner_registry.h).
#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/model/allowed_collisions.h"
#include "rsc/motion/ik.h"
#include "rsc/motion/motion_planner.h"
#include "rsc/motion/swept_volume.h"
#include "rsc/plan/plan.h"
#include "rsc/plan/planner_options.h"
#include "rsc/proximity/collision.h"

namespace rsc {

struct Scene;
struct SceneArtifacts;
class RobotModel;

using Config = Eigen::VectorXd;

class SearchContext {
 public:
  // Throws InputError when the artefacts do not match the scene (object or
  // link count).
  SearchContext(const Scene& scene, const SceneArtifacts& artifacts, const PlannerOptions& options);

  const Scene& scene;
  const SceneArtifacts& artifacts;
  const PlannerOptions options;
  const RobotModel& robot;
  // Joint limits, an unbounded joint's taken as [-pi, pi] widened to the start.
  Config lower, upper;
  // Per-joint bounds on how far any robot point (weights) or any point of a
  // held object in any grasp (held_weights) moves per unit of that joint:
  // the weighted L1 metric bounds displacement.
  Config weights, held_weights;
  // The path metric (RRT distances, range and shortcuts; the IK step):
  // weights and held_weights with a mobile base's joints scaled by
  // robot.base_weight. Checked states stay spaced by weights/held_weights.
  Config metric_weights, held_metric_weights;
  std::vector<int> gripper;  // robot.gripper_links
  // Per link: 1 for a gripper link (hand_mask), 1 for every other (arm_mask),
  // for RobotQuery::links.
  std::vector<char> hand_mask, arm_mask;
  // The held object is checked raised by this much (padding + kLiftMargin):
  // clear of everything by the padding sideways and above, and by nothing
  // below, so that it may leave (and reach) a support it rests on.
  double held_lift = 0.0;
  // Whether the end effector can move vertically at all (not a planar arm):
  // such an arm lifts what it carries, it never slides it.
  bool hand_lifts = false;
  static constexpr double kLiftMargin = 5e-4;
  // What the padding keeps clear between two checked states at least
  // (checkSpacing).
  static constexpr double kMarginSlack = 1e-4;
  // How deep an object may rest in its support at lift-off and set-down.
  static constexpr float kRestingDepth = 0.002f;
  // The end effector may stray this far (metres) from a straight line.
  static constexpr double kLineTolerance = 1e-3;
  // Waypoints of a straight line at most this far apart before the
  // interpolation check subdivides (metres).
  static constexpr double kLineStep = 0.03;
  // How far (weighted joint distance) from the run's start configuration a
  // start inside the padding is relaxed.
  static constexpr double kStartRelaxRadius = 0.03;
  // Height of the straight lift off a support (and of the set-down).
  double liftHeight() const { return options.padding + kLiftMargin + 0.004; }
};

// The spacing (weighted L1 joint displacement, which bounds how far any
// robot or held-object point moves) of the states checked along a path whose
// bodies are kept `margin` clear of obstacles: 2 (margin - kMarginSlack),
// at least the margin and 1e-4, at most check_step. Every point between two
// checked states is within half the spacing of one of them, so no body comes
// within kMarginSlack of an obstacle anywhere on the path (with margin >=
// 2 kMarginSlack): the planner is at least as strict as rsc-validate, which
// checks exact geometry. A margin of 0 (exact checks) gives check_step.
double checkSpacing(double margin, double check_step);

// Where things are between two steps of a plan.
struct WorldState {
  std::vector<Pose> X_WO;  // per movable, world frame
  std::vector<int> moves;  // per movable: Manipulate steps so far
  Config q;                // the robot
  // The object the gripper has just released at q (its straight retreat has
  // not been made yet), -1 when none.
  int released = -1;
  int released_grasp = -1;

  // The scene's start: every object at its initial pose, the robot at
  // robot.start (or `start` when given).
  static WorldState initial(const Scene& scene, const Config* start = nullptr);
  bool unmoved(int object) const { return moves[static_cast<std::size_t>(object)] == 0; }
};

// Failure counts of a run, for the message of a failed search.
struct SearchCounters {
  int grasp_fail = 0, place_fail = 0, manip_fail = 0, nav_fail = 0, stack_fail = 0;
  int node_limit = 0, fixed_blocker = 0;
  // Per step ("grasp", "placement", "manipulate", "navigate", ...), failures
  // per object.
  std::map<std::string, std::map<int, int>> by_object;
  void fail(int& counter, const char* step, int object) {
    ++counter;
    ++by_object[step][object];
  }
};

class Workspace {
 public:
  explicit Workspace(const SearchContext& context);
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const SearchContext& context() const { return ctx_; }
  // The world state; setState moves the collision world's objects there.
  const WorldState& state() const { return state_; }
  void setState(WorldState state);

  // The deadline from now (limits beyond kMaxDuration are kMaxDuration, NaN
  // or negative none at all), and whether it has passed or the caller's
  // cancel hook said stop (remembered: once cancelled, always).
  void startClock(double time_limit);
  // The deadline moved to this many seconds after startClock (same bounds).
  void setDeadline(double seconds_after_start);
  bool timeUp() const;
  bool cancelled() const { return cancelled_; }
  double elapsed() const;
  double remaining() const;
  // A new sampling round (or removal order) begins: counted in the
  // statistics and reported to options.progress.
  void beginRound();

  CollisionWorld world;  // padded, objects at state().X_WO
  // The same at the grasp clearance (gripper links near their neighbours).
  CollisionWorld near_world;
  // Both worlds (and the exact one) get the object there.
  void setObjectPose(int object, const Pose& X_WO);
  const Pose& objectPose(int object) const { return world.objectPose(object); }
  // setObjectPose for the guard's life: then the object is back where the
  // padded world had it, also when an exception leaves the scope.
  using ScopedObjectPose = BasicScopedObjectPose<Workspace>;
  std::unique_ptr<IkSolver> ik;
  DlsIkSolver retraction;
  std::mt19937_64 rng;
  SweepBuilder sweeper;
  SweptVolumeSet cv;            // C_V
  std::vector<int> query_mesh;  // per movable: its hull in cv
  // What may touch what now: the scene's entries, changed while a carry or a
  // grasp approach is checked.
  AllowedCollisions acm;
  PlanStats stats;
  SearchCounters counters;
  std::vector<std::string> blockers_seen;
  // Per object, per placement candidate: how often it took part in a failure
  // (least used first next time).
  std::vector<std::vector<int>> penalty;
  // PlanGrasp failures of this sampling round, as (object, obstacles): more
  // obstacles only shrink the free space.
  std::vector<std::pair<int, std::vector<int>>> grasp_failures;
  int nodes_this_round = 0;

  // Scratch (keeps its vectors' capacity across checks).
  std::vector<Pose> X_WL;
  RobotQuery query;
  // The exact world (padding 0, objects at state().X_WO), made when first
  // needed: for a start inside the padding, and proofs about goal poses.
  CollisionWorld& exactWorld();

 private:
  const SearchContext& ctx_;
  WorldState state_;
  std::unique_ptr<CollisionWorld> exact_world_;
  std::chrono::steady_clock::time_point t0_, deadline_;
  mutable bool cancelled_ = false;
};

// A grasp of an object where it stands, reached from the world state's robot
// configuration: the candidate Navigate that precedes its Manipulate.
struct GraspPlan {
  Config q;  // at the grasp
  int grasp = -1;
  // From the workspace's robot configuration (its retreat first, when it
  // has just released an object): the RRT path to the pre-grasp, then the
  // straight approach from approach_from on. The retreat (up to
  // retreat_to) is valid among every movable, the gripper touching the
  // released object.
  std::vector<Config> path;
  int retreat_to = -1;
  int approach_from = 0;
  std::vector<Config> approach;  // pre-grasp -> q
};

struct PlacementGoal {
  Config q;  // at the grasp, object placed
  Pose X_WO;
  int candidate = -1;           // index into the object's placements, -1 for a given pose
  std::vector<Config> retreat;  // q -> post-release (with_retreat only)
};

struct PlacementRequest {
  // Movables at their current poses that the placement must avoid and the
  // retreat must be valid among (O_FUT and what never moves).
  std::vector<int> obstacles;
  // Also avoid every other movable where it stands (a free placement must
  // not need another object moved).
  bool avoid_all = true;
  // The straight retreat from the release must be valid (a Navigate follows).
  bool with_retreat = false;
  // Poses to try first (a goal pose); with free = false the only ones.
  std::vector<Pose> poses;
  bool free = true;
  // IK solutions kept per given pose (0: ik_solutions, the first valid one).
  int pose_ik_solutions = 0;
};

struct TransferPlan {  // Manipulate
  std::vector<Config> path;
  int placement = -1;  // index into the placements given
  // The straight lift is path[0..lift_to], the set-down path[down_from..]
  // (-1 when sliding or on a constraint).
  int lift_to = -1, down_from = -1;
};

// Waypoint index ranges [first, last] of a path that are straight moves near
// a grasp (approach, retreat, lift, set-down): there the gripper links and
// the held object are checked at the grasp clearance.
using NearRanges = std::vector<std::pair<int, int>>;

// One way to take an object where it stands, found without an RRT (the
// blocking graph, blocking_graph.h): a grasp with an IK solution valid among
// the statics, its straight approach and lift, and the movables in the way.
struct Access {
  int grasp = -1;
  Config q;                      // at the grasp
  std::vector<Config> approach;  // pre-grasp -> q
  std::vector<Config> lift;      // q -> lifted (empty: a planar arm slides)
  // The target's goal side: at its grasp there, and its set-down (from above).
  Config q_goal;
  std::vector<Config> goal_down;
  std::vector<int> blockers;  // movables in the way where they stand
};

class Primitives {
 public:
  // The ways to take `object` where it stands (at most ik_solutions per
  // grasp), each with the movables in its way: the arm at the grasp, on its
  // straight approach (the pre-grasp padded, the rest near the grasp) and
  // its lift carrying the object, and what rests on the object; with `goal`
  // also the arm and the object at the goal pose. Only ways valid among the
  // statics are kept. A later `attempt` (after one found no way) tries
  // attempt * ik_solutions more IK solutions per grasp: the first descends
  // from the robot's configuration, the same every time, the others from
  // random restarts.
  std::vector<Access> accessOptions(int object, const Pose* goal, int attempt = 0);
  // Whether movable `other` (where it stands now) is in the way of `a`, a
  // way to take `object` (goal: as for accessOptions).
  bool accessBlockedBy(const Access& a, int object, int other, const Pose* goal);
  // C_V gets the volumes of a future access: its approach, lift and goal side.
  void addAccessVolumes(int object, const Access& a);

  explicit Primitives(Workspace& ws);

  // PlanGrasp: the object `object` grasped where it stands, from the world
  // state's configuration, with `obstacles` (movables at their current poses)
  // in the way; tried first around every movable (free path) when
  // prefer_free_paths. nullopt when no grasp has a valid IK goal and straight
  // approach, or no path was found within the bounded effort.
  // `preferred` (grasp, configuration at the grasp) are tried as goals
  // before any IK solution (the blocking graph's ways); with only_preferred,
  // they are the only goals.
  std::optional<GraspPlan> planGrasp(int object, const std::vector<int>& obstacles,
                                     const std::vector<std::pair<int, Config>>& preferred = {},
                                     bool only_preferred = false);

  // FindPlacements: poses where `object`, held by `grasp`, can be put down,
  // each with an IK solution near r_t: kept the padding away from C_V and
  // from the request's obstacles, the approach prefilter and penalties
  // ordering the candidates.
  std::vector<PlacementGoal> findPlacements(int object, int grasp, const Config& r_t,
                                            const PlacementRequest& request);

  // Whether a lifting transfer planned earlier (the same object, grasp and
  // start) is still valid among `fut` where they stand now: its straight lift
  // and set-down as liftFrom checks them, the path between as the RRT's
  // validity at its spacing. False for a slide or a constrained object.
  bool transferStillValid(int object, int grasp, const TransferPlan& transfer,
                          const std::vector<int>& fut);

  // PlanManipulation: from the grasp at r_t to one of the placements, carrying
  // the object (lifted straight off its support and set down straight when
  // the arm can; slid on a planar arm; on its constraint when it has one),
  // among `obstacles`.
  // With `raise`, an RRT that fails among every obstacle is tried again
  // from the next higher lift (a crowd of tall neighbours).
  std::optional<TransferPlan> planTransfer(int object, int grasp, const Config& r_t,
                                           const std::vector<PlacementGoal>& placements,
                                           const std::vector<int>& obstacles, bool raise = false);

  // PlanNavigation: an RRT path from `from` to `to` with nothing held among
  // `obstacles`, tried around every movable first (prefer_free_paths).
  std::optional<std::vector<Config>> planTransit(const Config& from, const Config& to,
                                                 const std::vector<int>& obstacles);

  // IdentifyBlocking: the movables (not in `exclude`) that the path collides
  // with where they stand (exact geometry; the held object too when held >= 0,
  // carried at X_EO), in the order first met.
  // `near_step` (> 0): the resolution near a grasp instead of twice the
  // grasp clearance (a coarser screen for the blocking graph).
  std::vector<int> identifyBlockers(const std::vector<Config>& path, int held, const Pose& X_EO,
                                    const std::vector<int>& exclude, const NearRanges& near = {},
                                    double near_step = 0.0);

  // The straight retreat after releasing `object` held by `grasp` at q (the
  // approach backwards), valid among `obstacles`; empty when IK along it
  // fails or it collides.
  std::vector<Config> retreatFrom(int object, int grasp, const Config& q,
                                  const std::vector<int>& obstacles);

  // C_V gets the swept volumes of a Manipulate (carrying `object` by `grasp`)
  // and, when not empty, of the Navigate after it.
  void addSweptVolumes(int object, int grasp, const std::vector<Config>& manipulate,
                       const std::vector<Config>& navigate);

  // The movable sets a path is planned against, in turn until one plan
  // succeeds: with prefer_free_paths first every movable but `except` where it
  // stands (with a tenth of the RRT effort), then `obstacles` alone.
  struct Obstacles {
    std::vector<int> movables;
    bool free = false;
    int max_iterations = 0;  // 0: the default effort
  };
  std::vector<Obstacles> obstacleSets(const std::vector<int>& obstacles, int except) const;

  // Validity of a robot state with nothing held, among statics, itself and
  // `obstacles` at their current poses (padded; what acm allows aside).
  bool navValid(const Config& q, const std::vector<int>& obstacles);
  // The same near a grasp: the gripper links at the grasp clearance (what
  // acm allows aside), every other link padded.
  bool nearValid(const Config& q, const std::vector<int>& obstacles);

  // Waypoints so close that no robot (or held-object) point moves more than
  // check_step between consecutive ones.
  std::vector<Config> densify(const std::vector<Config>& path, bool held) const;

 private:
  RobotQuery& freshQuery(const std::vector<int>& obstacles);
  bool manipValid(const Config& q, int held, const Pose& X_EO, const std::vector<int>& obstacles,
                  bool dragged = true);
  Pose liftedGrasp(const Pose& X_WE, const Pose& X_EO) const;
  bool startRelaxedValid(const Config& q, const std::vector<int>& obstacles);
  std::vector<Config> straightApproach(const Config& q_g, const Pose& X_WG) const;
  std::vector<Config> straightLine(const Config& q0, const Pose& X0, const Eigen::Vector3d& dir_W,
                                   double length) const;
  std::vector<Config> verticalLift(const Config& q, double height) const;
  // The straight lift from q (grasped) of the first height in liftHeights()
  // whose top is valid for the RRT (padded) and whose line is valid near
  // the grasp; empty when none.
  // Heights below liftHeights()[min_level] are not tried; *used (when
  // given) is the index of the height taken.
  std::vector<Config> liftFrom(const Config& q, int held, const Pose& X_EO,
                               const std::vector<int>& obstacles, int min_level = 0,
                               int* used = nullptr);
  std::vector<double> liftHeights() const;
  // The spacing of checked states on padded paths (the RRTs, the arm near a
  // grasp) and on the gripper's near a grasp: checkSpacing of the padding,
  // of the grasp clearance.
  double transitStep() const;
  double nearStep() const;
  bool liftValid(const std::vector<Config>& line, int held, const Pose& X_EO,
                 const std::vector<int>& obstacles);
  bool graspEndsValid(const Config& q, const Pose& X_WG, const std::vector<int>& obstacles,
                      int object);
  bool approachValid(const std::vector<Config>& line, const std::vector<int>& obstacles, int object,
                     bool pre_grasp_first);
  bool graspKnownToFail(int object, const std::vector<int>& obstacles) const;
  void graspFailed(int object, const std::vector<int>& obstacles);
  MotionResult plan(const Config& start, const std::vector<Config>& goals,
                    const std::function<bool(const Config&)>& valid, bool held, double& t_acc,
                    std::function<bool(Eigen::VectorXd&)> project = {}, int max_iterations = 0);
  std::function<bool(Eigen::VectorXd&)> constraintRetraction(int object, const Pose& X_EO) const;

  Workspace& ws_;
  const SearchContext& ctx_;
  const Scene& scene_;
  const PlannerOptions& opt_;
  const RobotModel& robot_;
};

// The lazy planner of dense clutter (issue 25): from the workspace's world
// state, the order of removals searched on the blocking graph
// (blocking_graph.h), then motion-planned forwards one object at a time
// among every movable where it stands (each removed object put off the
// corridors of the objects still to come), the graph searched again after
// each move. A motion that fails names what is in its way (a path planned
// around the moved objects only) and the graph learns it. Every object is
// moved at most once. True with the steps (Navigate, Manipulate per object,
// the target last, at `goal`); false when the graph has no order or the
// effort is spent (the caller falls back to the RSC rounds). With
// sample_transits, the corridors also hold one sampled Navigate path to each
// object still to come (an RRT around what stands then), so that a removed
// object does not land where the arm must pass later.
bool planByRemovals(Workspace& ws, int target, const Pose& goal, std::vector<PlanStep>& steps,
                    bool sample_transits = true);

}  // namespace rsc
