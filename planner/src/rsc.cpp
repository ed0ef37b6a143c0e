#include "rsc/planner/rsc.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include "rsc/cache/artifacts.h"
#include "rsc/geometry/collision.h"
#include "rsc/geometry/error.h"
#include "rsc/geometry/numeric_policy.h"
#include "rsc/geometry/scene.h"
#include "rsc/planner/ik.h"
#include "rsc/planner/motion_planner.h"
#include "rsc/planner/swept_volume.h"

namespace rsc {
namespace {

using Clock = std::chrono::steady_clock;
using Config = Eigen::VectorXd;

double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Adds the elapsed time to an accumulator when it goes out of scope.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& acc) : acc_(acc), t0_(Clock::now()) {}
  ~ScopedTimer() { acc_ += secondsSince(t0_); }

 private:
  double& acc_;
  Clock::time_point t0_;
};

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// While alive, the gripper links' entries with `movable` in `acm` are
// `value` (nothing changes for movable < 0).
class ScopedEntries {
 public:
  ScopedEntries(AllowedCollisions& acm, const std::vector<int>& links, int movable, float value)
      : scope_(acm) {
    if (movable >= 0) scope_.setLinks(links, {BodyRef::Kind::Movable, movable}, value);
  }

 private:
  AllowedCollisions::Scope scope_;
};

std::vector<int> withObject(std::vector<int> v, int x) {
  if (x >= 0 && std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  return v;
}

// The planner's world: primitives inflated by the padding (boolean checks),
// each link tested only against the statics it can reach.
CollisionWorld makeWorld(const Scene& scene, const RscOptions& options) {
  CollisionWorld world(scene, options.padding, /*inflate_primitives=*/true);
  if (options.fcl_only) {
    world.setConvexFastPath(false);
  } else {
    world.cullUnreachableStatics();
  }
  return world;
}

struct Counters {
  int grasp_fail = 0, place_fail = 0, manip_fail = 0, nav_fail = 0, stack_fail = 0;
  int node_limit = 0;
  // Per step (grasp, placement, manipulate, navigate), failures per object.
  std::map<std::string, std::map<int, int>> by_object;
  void fail(int& counter, const char* step, int object) {
    ++counter;
    ++by_object[step][object];
  }
};

class Search {
 public:
  Search(const Scene& scene, const SceneArtifacts& artifacts, const RscOptions& options)
      : scene_(scene),
        art_(artifacts),
        opt_(options),
        robot_(scene.robot_model),
        world_(makeWorld(scene, options)),
        ik_(makeIkSolver(scene.robot_model, ikOptions(scene.robot_model))),
        retraction_solver_(scene.robot_model, retractionOptions()),
        rng_(options.seed),
        sweeper_(scene.robot_model, artifacts.links, SweepOptions{options.sweep_inflation, 64}),
        acm_(world_.allowed()),
        gripper_(gripperLinks(scene)) {
    if (artifacts.objects.size() != scene.movables.size() ||
        artifacts.links.size() != static_cast<size_t>(robot_.numLinks()))
      throw InputError(scene.file.string(), "cache does not match the scene (object or link count)");
    const int n = robot_.dof();
    lower_ = robot_.lowerLimits();
    upper_ = robot_.upperLimits();
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(lower_[i])) lower_[i] = std::min(-M_PI, scene.robot.start[i]);
      if (!std::isfinite(upper_[i])) upper_[i] = std::max(M_PI, scene.robot.start[i]);
    }
    computeWeights();
    // Clear of the padded check by kLiftMargin whether the object rests a
    // placement gap above its support or exactly on it (zero gap).
    held_lift_ = options.padding + kLiftMargin;
    for (const auto& obj : art_.objects) query_mesh_.push_back(cv_.addQueryMesh(obj.hull));
    penalty_.resize(scene.movables.size());
    for (size_t i = 0; i < scene.movables.size(); ++i)
      penalty_[i].assign(art_.objects[i].placements.size(), 0);
  }

  RscResult run();

 private:
  static IkOptions retractionOptions() {
    IkOptions o;
    o.max_iterations = 50;
    o.restarts = 0;
    return o;
  }
  static IkOptions ikOptions(const RobotModel& robot) {
    IkOptions o;
    o.restarts = 8;
    return o;
  }

  void computeWeights();
  // The deadline has passed or the caller cancelled (remembered: once
  // cancelled, the search unwinds without asking again).
  bool timeUp() const {
    if (cancelled_ || Clock::now() >= deadline_) return true;
    if (opt_.cancel && opt_.cancel()) cancelled_ = true;
    return cancelled_;
  }

  // --- validity -----------------------------------------------------------
  // The robot at q among the statics, itself and `obstacles` (movables at
  // their current poses), everything kept the padding apart except what
  // acm_ allows at the moment (a carry, a grasp approach).
  bool navValid(const Config& q, const std::vector<int>& obstacles);
  // query_ reset for a new check, keeping the capacity of its vectors.
  RobotQuery& freshQuery(const std::vector<int>& obstacles);
  // `dragged`: the object is checked raised by held_lift_ (it slides over
  // its support: a planar arm, a constrained object checks where it is);
  // else where it is.
  bool manipValid(const Config& q, int held, const Pose& X_EO, const std::vector<int>& obstacles,
                  bool dragged = true);
  Pose liftedGrasp(const Pose& X_WE, const Pose& X_EO) const;

  // A start inside the padding (valid at padding 0, as a robot resting
  // against something is): near the start, states count as valid when they
  // are valid without padding, so the first motion can leave the contact.
  bool startRelaxedValid(const Config& q, const std::vector<int>& obstacles);

  // --- straight approach and retreat ------------------------------------------
  // The straight approach to grasp pose X_WG, reached at q_g: waypoints from
  // the pre-grasp (end effector approach_length back along the approach
  // axis, same orientation) to q_g, the end effector within kLineTolerance
  // of the line between them too (interpolation checked). Empty when IK
  // along the line fails.
  std::vector<Config> straightApproach(const Config& q_g, const Pose& X_WG) const;
  // Waypoints from q0 (end effector at X0) to the end effector moved `length`
  // along dir_W (world, unit), orientation fixed, within kLineTolerance of
  // the line (interpolation checked); empty when IK along it fails.
  std::vector<Config> straightLine(const Config& q0, const Pose& X0, const Eigen::Vector3d& dir_W,
                                   double length) const;
  // The straight lift of the end effector from q by liftHeight() (world +z):
  // the start of a Manipulate, and reversed its set-down. Empty where the
  // arm cannot move vertically (a planar arm: it slides what it carries).
  std::vector<Config> verticalLift(const Config& q) const;
  double liftHeight() const { return opt_.padding + kLiftMargin + 0.004; }
  // Every state of a lift (or set-down) line valid carrying `held`, which may
  // rest on what is under it (exact, kRestingDepth); its far end valid
  // padded, as the RRT needs it.
  bool liftValid(const std::vector<Config>& line, int held, const Pose& X_EO,
                 const std::vector<int>& obstacles);
  // The cheap test before a straight approach is computed: the grasp
  // configuration q valid with the gripper touching `object` (exact), and
  // the pre-grasp (one descent from q) valid with nothing allowed.
  bool graspEndsValid(const Config& q, const Pose& X_WG, const std::vector<int>& obstacles,
                      int object);
  // Every state of `line` valid among `obstacles` with the gripper allowed to
  // touch `object` (exact geometry, no overlap) and its pre-grasp end valid
  // with no allowance at all (the RRT's end there).
  bool approachValid(const std::vector<Config>& line, const std::vector<int>& obstacles,
                     int object, bool pre_grasp_first);

  // --- RSC -----------------------------------------------------------------
  struct Grasped {
    Config q;
    int grasp = -1;
    // From the robot's start (the candidate first Navigate): the RRT path to
    // the pre-grasp, then the straight approach from approach_from on.
    std::vector<Config> path;
    int approach_from = 0;
    std::vector<Config> approach;  // pre-grasp -> q
  };
  std::optional<Grasped> planGrasp(int oc, const std::vector<int>& fut);
  // PlanGrasp failures of this sampling round, as (object, FUT). More
  // obstacles only shrink the free space, so a grasp of O_c that failed (no
  // valid IK goal, or no path within the bounded effort) is not tried again
  // in the round with those obstacles or more.
  bool graspKnownToFail(int oc, const std::vector<int>& fut) const;
  void rememberGraspFailure(int oc, const std::vector<int>& fut);
  struct PlacementGoal {
    Config q;
    Pose X_WO;
    int candidate = -1;  // index into the object's placements, -1 for the goal pose
    std::vector<Config> retreat;  // q -> post-release (with_retreat only)
  };
  std::vector<PlacementGoal> findPlacements(int oc, int grasp, const Config& r_t,
                                            const std::vector<int>& fut, bool with_retreat);
  std::vector<int> identifyBlocking(const std::vector<Config>& path, int held, const Pose& X_EO,
                                    const std::vector<int>& exclude);
  // next_approach: the straight approach of the object moved after O_c
  // (pre-grasp -> grasp), null for the goal object.
  bool node(int oc, const std::vector<int>& past, const std::vector<int>& fut,
            const std::vector<Config>* next_approach, std::vector<PlanStep>& out);

  MotionResult plan(const Config& start, const std::vector<Config>& goals,
                    const std::function<bool(const Config&)>& valid, bool held, double& t_acc,
                    std::function<bool(Eigen::VectorXd&)> project = {}, int max_iterations = 0);
  // The movables a path is planned against, in turn until one plan succeeds:
  // with prefer_free_paths first every movable but `except` where it stands
  // (a free path: nothing else needs moving), with a tenth of the RRT effort;
  // then O_FUT alone, as in the paper, with the full effort.
  struct Obstacles {
    std::vector<int> movables;
    bool free = false;
    int max_iterations = 0;  // for plan(): 0 is the default effort
  };
  std::vector<Obstacles> obstacleSets(const std::vector<int>& fut, int except) const;
  // For an object with a motion constraint carried at X_EO: the first-order
  // retraction (paper Eq. 4) of a configuration onto the configurations that
  // keep the object on its constraint: the object's coordinates at q clamped
  // to the constraint, then damped-least-squares steps to that pose.
  std::function<bool(Eigen::VectorXd&)> constraintRetraction(int object, const Pose& X_EO) const;
  std::vector<Config> densify(const std::vector<Config>& path, bool held) const;

  const Scene& scene_;
  const SceneArtifacts& art_;
  RscOptions opt_;
  const RobotModel& robot_;
  CollisionWorld world_;
  // The held object is checked raised by this much: clear of everything by
  // the padding sideways and above, and by nothing below, so that it may
  // leave (and reach) a support it rests on, at zero gap or a placement gap
  // above it.
  static constexpr double kLiftMargin = 5e-4;
  // How deep an object may rest in its support at lift-off and set-down.
  static constexpr float kRestingDepth = 0.002f;
  // Sampling rounds in a row without an RRT call after which the search stops.
  static constexpr int kMaxIdleRounds = 500;
  double held_lift_ = 0.0;
  std::unique_ptr<IkSolver> ik_;
  DlsIkSolver retraction_solver_;
  std::mt19937_64 rng_;
  SweepBuilder sweeper_;
  SweptVolumeSet cv_;
  std::vector<int> query_mesh_;
  std::vector<Pose> X_WL_;  // forward-kinematics scratch
  RobotQuery query_;        // query scratch (keeps its vectors' capacity)
  // What may touch what now: the scene's entries, changed while a carry or a
  // grasp approach is checked (ScopedEntries).
  AllowedCollisions acm_;
  std::vector<int> gripper_;  // robot.gripper_links
  // Exact world (padding 0) for startRelaxedValid, made when first needed.
  std::unique_ptr<CollisionWorld> exact_world_;
  std::vector<std::vector<int>> penalty_;  // per object, per placement candidate
  std::vector<std::pair<int, std::vector<int>>> grasp_failures_;  // this round's
  Config lower_, upper_;
  Config weights_, held_weights_;
  PlanStats stats_;
  Counters counters_;
  std::vector<std::string> blockers_seen_;
  Clock::time_point deadline_;
  mutable bool cancelled_ = false;
  int nodes_this_round_ = 0;
};

// Per-joint bound on how fast any robot point (weights_) or any point of a held
// object (held_weights_) moves per unit of that joint, so the weighted metric
// bounds displacement.
void Search::computeWeights() {
  const int n = robot_.dof();
  weights_ = Config::Constant(n, 1e-3);
  for (const auto& link : art_.links)
    for (int j = 0; j < n && j < static_cast<int>(link.lever.size()); ++j)
      weights_[j] = std::max(weights_[j], link.lever[j]);
  // Any point of any object in any of its grasps.
  held_weights_ = weights_;
  for (size_t i = 0; i < art_.objects.size(); ++i)
    for (const auto& g : scene_.movables[i].grasps)
      held_weights_ = held_weights_.cwiseMax(
          heldObjectLever(robot_, art_.objects[i].hull.transformed(g.inverse())));
}

RobotQuery& Search::freshQuery(const std::vector<int>& obstacles) {
  // Every field back to its default, the movables' buffer kept.
  std::vector<int> movables = std::move(query_.movables);
  query_ = RobotQuery();
  movables.assign(obstacles.begin(), obstacles.end());
  query_.movables = std::move(movables);
  query_.allowed = &acm_;
  return query_;
}

bool Search::navValid(const Config& q, const std::vector<int>& obstacles) {
  ++stats_.collision_checks;
  robot_.forwardKinematics(q, X_WL_);
  return !world_.robotInCollision(X_WL_, freshQuery(obstacles));
}

// How far (weighted joint distance: a bound on any robot point's motion,
// metres) from the start the padding is relaxed.
constexpr double kStartRelaxRadius = 0.03;

bool Search::startRelaxedValid(const Config& q, const std::vector<int>& obstacles) {
  const Config& start = scene_.robot.start;
  if ((weights_.array() * (q - start).array().abs()).sum() > kStartRelaxRadius) return false;
  if (!exact_world_) exact_world_ = std::make_unique<CollisionWorld>(scene_, 0.0);
  ++stats_.collision_checks;
  RobotQuery rq;
  rq.movables = obstacles;
  rq.allowed = &acm_;
  return !exact_world_->robotInCollision(q, rq);
}

// The end effector may stray this far (metres) from the approach line.
constexpr double kLineTolerance = 1e-3;
// Waypoints of a straight line at most this far apart (metres) before the
// interpolation check subdivides.
constexpr double kLineStep = 0.03;

std::vector<Config> Search::straightLine(const Config& q0, const Pose& X0,
                                         const Eigen::Vector3d& dir_W, double length) const {
  const auto target = [&](double t) {
    Pose X = X0;
    X.translation() += t * dir_W;
    return X;
  };
  const auto onLine = [&](const Config& q) {
    const Pose X = robot_.endEffectorPose(q);
    const Eigen::Vector3d d = X.translation() - X0.translation();
    const double along = d.dot(dir_W);
    return (d - along * dir_W).norm() <= 0.5 * kLineTolerance &&
           rotationDistance(X.linear(), X0.linear()) <= 1e-3 &&
           along >= -0.5 * kLineTolerance && along <= length + 0.5 * kLineTolerance;
  };
  // Each step a short descent from the last one.
  const int n = std::max(1, static_cast<int>(std::ceil(length / kLineStep)));
  std::vector<Config> line{q0};
  std::vector<double> ts{0.0};
  for (int k = 1; k <= n; ++k) {
    const double t = length * k / n;
    auto q = retraction_solver_.descend(target(t), line.back());
    if (!q || !robot_.withinLimits(*q, 1e-9)) return {};
    line.push_back(*q);
    ts.push_back(t);
  }
  // Interpolation between waypoints must stay on the line too: subdivide
  // where a midpoint strays (a few times at most), else give up.
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<Config> refined{line.front()};
    std::vector<double> rts{ts.front()};
    bool all_ok = true;
    for (std::size_t i = 1; i < line.size(); ++i) {
      bool ok = true;
      for (double f : {0.25, 0.5, 0.75}) ok = ok && onLine(line[i - 1] + f * (line[i] - line[i - 1]));
      if (!ok) {
        all_ok = false;
        const double tm = 0.5 * (ts[i - 1] + ts[i]);
        auto q = retraction_solver_.descend(target(tm), line[i - 1]);
        if (!q || !robot_.withinLimits(*q, 1e-9)) return {};
        refined.push_back(*q);
        rts.push_back(tm);
      }
      refined.push_back(line[i]);
      rts.push_back(ts[i]);
    }
    line = std::move(refined);
    ts = std::move(rts);
    if (all_ok) return line;
  }
  return {};
}

std::vector<Config> Search::straightApproach(const Config& q_g, const Pose& X_WG) const {
  // From the grasp backwards along the approach axis, then reversed.
  std::vector<Config> line = straightLine(q_g, X_WG, -(X_WG.linear() * scene_.robot.approach_axis),
                                          scene_.robot.approach_length);
  std::reverse(line.begin(), line.end());
  return line;
}

std::vector<Config> Search::verticalLift(const Config& q) const {
  return straightLine(q, robot_.endEffectorPose(q), Eigen::Vector3d::UnitZ(), liftHeight());
}

bool Search::liftValid(const std::vector<Config>& line, int held, const Pose& X_EO,
                       const std::vector<int>& obstacles) {
  if (line.empty()) return false;
  // Resting contact with what the object stands on (lift-off, set-down):
  // exact, at most kRestingDepth deep. The far end is the RRT's: padded.
  if (!manipValid(line.back(), held, X_EO, obstacles, false)) return false;
  AllowedCollisions::Scope resting(acm_);
  const BodyRef h{BodyRef::Kind::Movable, held};
  for (int st = 0; st < static_cast<int>(scene_.statics.size()); ++st)
    resting.set(h, {BodyRef::Kind::Static, st}, kRestingDepth);
  for (int m : obstacles)
    if (m != held) resting.set(h, {BodyRef::Kind::Movable, m}, kRestingDepth);
  auto valid = [&](const Config& q) { return manipValid(q, held, X_EO, obstacles, false); };
  for (const Config& q : line)
    if (!valid(q)) return false;
  return firstInvalidSegment(line, valid,
                             opt_.check_step / std::sqrt(static_cast<double>(robot_.dof())),
                             &held_weights_) < 0;
}

bool Search::graspEndsValid(const Config& q, const Pose& X_WG, const std::vector<int>& obstacles,
                            int object) {
  const std::vector<int> with = withObject(obstacles, object);
  {
    ScopedEntries touch(acm_, gripper_, object, 0.0f);
    if (!navValid(q, with)) return false;
  }
  Pose X_pre = X_WG;
  X_pre.translation() -= scene_.robot.approach_length * (X_WG.linear() * scene_.robot.approach_axis);
  const auto q_pre = retraction_solver_.descend(X_pre, q);
  // No descent straight there proves nothing (the line may still be found
  // step by step); a colliding pre-grasp near q rules the grasp out.
  return !q_pre || navValid(*q_pre, with);
}

bool Search::approachValid(const std::vector<Config>& line, const std::vector<int>& obstacles,
                           int object, bool pre_grasp_first) {
  if (line.empty()) return false;
  const std::vector<int> with = withObject(obstacles, object);
  // The pre-grasp end: where the RRT arrives, nothing allowed.
  const Config& free_end = pre_grasp_first ? line.front() : line.back();
  if (!navValid(free_end, with)) return false;
  ScopedEntries touch(acm_, gripper_, object, 0.0f);
  auto valid = [&](const Config& q) { return navValid(q, with); };
  for (const Config& q : line)
    if (!valid(q)) return false;
  return firstInvalidSegment(line, valid,
                             opt_.check_step / std::sqrt(static_cast<double>(robot_.dof())),
                             &weights_) < 0;
}

Pose Search::liftedGrasp(const Pose& X_WE, const Pose& X_EO) const {
  if (held_lift_ <= 0.0) return X_EO;
  Pose lift = Pose::Identity();
  lift.translation().z() = held_lift_;
  return X_WE.inverse() * lift * X_WE * X_EO;
}

bool Search::manipValid(const Config& q, int held, const Pose& X_EO,
                        const std::vector<int>& obstacles, bool dragged) {
  ++stats_.collision_checks;
  robot_.forwardKinematics(q, X_WL_);
  RobotQuery& rq = freshQuery(obstacles);
  rq.held = held;  // the caller allows the carry (acm_)
  // A constrained object does not rest on a support: checked where it is.
  rq.X_EO = scene_.movables[held].motion || !dragged
                ? X_EO
                : liftedGrasp(X_WL_[robot_.endEffector()], X_EO);
  return !world_.robotInCollision(X_WL_, rq);
}

std::function<bool(Eigen::VectorXd&)> Search::constraintRetraction(int object,
                                                                   const Pose& X_EO) const {
  const MovableObject& obj = scene_.movables[object];
  const Pose X_OE = X_EO.inverse();
  return [this, &obj, X_EO, X_OE](Eigen::VectorXd& q) {
    const Pose X_WO = robot_.endEffectorPose(q) * X_EO;
    const auto v = clampToConstraint(*obj.motion, constraintCoordinates(obj, X_WO));
    const auto r = retraction_solver_.descend(constrainedPose(obj, v) * X_OE, q);
    if (!r) return false;
    q = *r;
    return true;
  };
}

MotionResult Search::plan(const Config& start, const std::vector<Config>& goals,
                          const std::function<bool(const Config&)>& valid, bool held,
                          double& t_acc, std::function<bool(Eigen::VectorXd&)> project,
                          int max_iterations) {
  MotionRequest req;
  req.project = std::move(project);
  req.start = start;
  req.goals = goals;
  req.is_valid = valid;
  req.lower = lower_;
  req.upper = upper_;
  req.joint_weights = held ? held_weights_ : weights_;
  // Lever-arm weights: the weighted L1 length of a segment bounds how far any
  // robot (or held-object) point moves along it.
  req.resolution = opt_.check_step;
  req.l1_spacing = true;
  req.max_iterations = max_iterations > 0 ? max_iterations : opt_.rrt_iterations;
  req.simplify = opt_.simplify;
  req.time_limit = std::max(0.05, std::chrono::duration<double>(deadline_ - Clock::now()).count());
  const auto t0 = Clock::now();
  MotionResult r = planMotion(req, rng_);
  const double dt = secondsSince(t0);
  t_acc += dt;
  stats_.t_rrt += dt;
  ++stats_.rrt_calls;
  stats_.rrt_iterations += r.iterations;
  // RSC_DEBUG_RRT=1: one line per RRT call on stderr (for developers).
  static const bool debug = std::getenv("RSC_DEBUG_RRT") != nullptr;
  if (debug)
    std::fprintf(stderr, "rrt held=%d proj=%d goals=%zu solved=%d it=%d checks=%lld len=%zu %s\n",
                 held, req.project ? 1 : 0, goals.size(), r.solved, r.iterations,
                 r.validity_checks, r.path.size(), r.failure.c_str());
  return r;
}

// Waypoints so close that no robot (or held-object) point moves more than
// check_step between consecutive ones: for exact blocking checks.
std::vector<Config> Search::densify(const std::vector<Config>& path, bool held) const {
  const Config& w = held ? held_weights_ : weights_;
  std::vector<Config> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (size_t i = 1; i < path.size(); ++i) {
    const Config d = path[i] - path[i - 1];
    const double disp = (w.array() * d.array().abs()).sum();
    const int n = std::max(1, static_cast<int>(std::ceil(disp / opt_.check_step)));
    for (int k = 1; k <= n; ++k) out.push_back(path[i - 1] + d * (static_cast<double>(k) / n));
  }
  return out;
}

std::vector<Search::Obstacles> Search::obstacleSets(const std::vector<int>& fut, int except) const {
  std::vector<Obstacles> sets;
  if (opt_.prefer_free_paths) {
    Obstacles all{{}, true, std::max(1, opt_.rrt_iterations / 10)};
    for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i)
      if (i != except) all.movables.push_back(i);
    if (all.movables.size() > fut.size()) sets.push_back(std::move(all));
  }
  sets.push_back({fut, false, 0});
  return sets;
}

std::optional<Search::Grasped> Search::planGrasp(int oc, const std::vector<int>& fut) {
  ScopedTimer timer(stats_.t_grasp);
  if (graspKnownToFail(oc, fut)) return std::nullopt;
  const MovableObject& obj = scene_.movables[oc];
  const ObjectArtifacts& oa = art_.objects[oc];
  // Grasps in a random order so that rounds differ; blocked approaches skipped.
  std::vector<int> clear;
  for (int g = 0; g < static_cast<int>(obj.grasps.size()); ++g)
    if (!opt_.approach_prefilter || g >= static_cast<int>(oa.initial_grasp_clear.size()) ||
        oa.initial_grasp_clear[g])
      clear.push_back(g);
  std::shuffle(clear.begin(), clear.end(), rng_);
  // Goals are pre-grasp configurations whose straight approach is valid.
  struct Candidate {
    int grasp;
    std::vector<Config> approach;  // pre-grasp -> grasp
  };
  std::vector<Candidate> candidates;
  for (int g : clear) {
    const Pose X_WG = obj.X_WO * obj.grasps[g];
    for (const Config& q : ik_->solveAll(X_WG, scene_.robot.start, rng_, opt_.ik_solutions)) {
      if (!graspEndsValid(q, X_WG, fut, oc)) continue;
      std::vector<Config> line = straightApproach(q, X_WG);
      if (!approachValid(line, fut, oc, true)) continue;
      candidates.push_back({g, std::move(line)});
      if (static_cast<int>(candidates.size()) >= opt_.max_grasp_goals) break;
    }
    if (static_cast<int>(candidates.size()) >= opt_.max_grasp_goals) break;
  }
  if (candidates.empty()) {
    rememberGraspFailure(oc, fut);
    return std::nullopt;
  }
  double t_rrt_grasp = 0.0;  // already inside this function's timer
  // The path from the start is the candidate first Navigate: first around
  // every movable (then nothing needs moving for it), then around O_FUT.
  // The RRT ends at the pre-grasp, where the gripper touches nothing.
  for (const Obstacles& set : obstacleSets(fut, oc)) {
    // The approaches are valid among O_FUT already; a free path needs them
    // valid among all the movables.
    std::vector<Config> goals_k;
    std::vector<const Candidate*> cand_k;
    for (const Candidate& c : candidates) {
      if (!set.free || approachValid(c.approach, set.movables, oc, true)) {
        goals_k.push_back(c.approach.front());
        cand_k.push_back(&c);
      }
    }
    if (goals_k.empty()) continue;
    const std::vector<int> obstacles = withObject(set.movables, oc);
    // Only a start inside the padding relaxes it near the start.
    const bool relax = !navValid(scene_.robot.start, obstacles);
    auto valid = [&](const Config& q) {
      return navValid(q, obstacles) || (relax && startRelaxedValid(q, obstacles));
    };
    MotionResult r =
        plan(scene_.robot.start, goals_k, valid, false, t_rrt_grasp, {}, set.max_iterations);
    if (!r.solved) {
      if (!set.free) break;
      continue;
    }
    const Candidate& c = *cand_k[r.goal_index];
    Grasped out;
    out.q = c.approach.back();
    out.grasp = c.grasp;
    out.path = std::move(r.path);
    out.approach_from = static_cast<int>(out.path.size()) - 1;
    out.path.insert(out.path.end(), c.approach.begin() + 1, c.approach.end());
    out.approach = c.approach;
    return out;
  }
  rememberGraspFailure(oc, fut);
  return std::nullopt;
}

bool Search::graspKnownToFail(int oc, const std::vector<int>& fut) const {
  for (const auto& [object, obstacles] : grasp_failures_)
    if (object == oc && std::all_of(obstacles.begin(), obstacles.end(),
                                    [&](int x) { return contains(fut, x); }))
      return true;
  return false;
}

void Search::rememberGraspFailure(int oc, const std::vector<int>& fut) {
  grasp_failures_.emplace_back(oc, fut);
}

std::vector<Search::PlacementGoal> Search::findPlacements(int oc, int grasp, const Config& r_t,
                                                          const std::vector<int>& fut,
                                                          bool with_retreat) {
  ScopedTimer timer(stats_.t_place);
  const MovableObject& obj = scene_.movables[oc];
  const ObjectArtifacts& oa = art_.objects[oc];
  std::vector<PlacementGoal> out;
  // Free placements avoid every other movable at its initial pose; the goal
  // pose only the objects moved later (O_FUT, there when O_c is put down):
  // one that stands in the goal pose is a blocker of the Manipulate path
  // (identifyBlocking), moved before, like one in a swept volume.
  ObjectQuery oq;
  oq.statics = false;
  if (oc == scene_.goals.front().object_index) {
    oq.movables = fut;
  } else {
    for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i)
      if (i != oc) oq.movables.push_back(i);
  }

  auto tryPose = [&](const Pose& X_WO, int candidate) {
    // Kept the padding away from C_V, as the robot was from obstacles when
    // those paths were planned.
    if (cv_.intersects(query_mesh_[oc], X_WO, opt_.padding)) return;
    if (world_.objectInCollision(oc, X_WO, oq)) return;
    const Pose X_WG = X_WO * obj.grasps[grasp];
    world_.setObjectPose(oc, X_WO);
    for (const Config& q : ik_->solveAll(X_WG, r_t, rng_, opt_.ik_solutions)) {
      std::vector<Config> retreat;
      if (with_retreat) {
        // The release ends with the straight retreat (the approach backwards).
        if (!graspEndsValid(q, X_WG, fut, oc)) continue;
        retreat = straightApproach(q, X_WG);
        std::reverse(retreat.begin(), retreat.end());
        if (!approachValid(retreat, fut, oc, false)) continue;
      } else {
        ScopedEntries touch(acm_, gripper_, oc, 0.0f);
        if (!navValid(q, withObject(fut, oc))) continue;
      }
      out.push_back({q, X_WO, candidate, std::move(retreat)});
      break;
    }
    world_.setObjectPose(oc, obj.X_WO);
  };

  if (oc == scene_.goals.front().object_index) {
    tryPose(scene_.goals.front().X_WO, -1);
    return out;
  }
  // Candidates with a clear approach for this grasp, least used first, then random.
  std::vector<std::pair<std::pair<int, std::uint64_t>, int>> order;
  for (size_t c = 0; c < oa.placements.size(); ++c) {
    const auto& pc = oa.placements[c];
    if (opt_.approach_prefilter && grasp < static_cast<int>(pc.grasp_clear.size()) &&
        !pc.grasp_clear[grasp])
      continue;
    order.push_back({{penalty_[oc][c], rng_()}, static_cast<int>(c)});
  }
  std::sort(order.begin(), order.end());
  for (const auto& [key, c] : order) {
    tryPose(oa.placements[c].X_WO, c);
    if (static_cast<int>(out.size()) >= opt_.max_placement_goals || timeUp()) break;
  }
  return out;
}

std::vector<int> Search::identifyBlocking(const std::vector<Config>& path, int held,
                                          const Pose& X_EO, const std::vector<int>& exclude) {
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i)
    if (!contains(exclude, i)) candidates.push_back(i);
  std::vector<int> found;
  if (candidates.empty() || path.empty()) return found;
  CollisionReport report;
  for (const Config& q : densify(path, held >= 0)) {
    RobotQuery rq;
    rq.statics = false;
    rq.self = false;
    rq.all_contacts = true;
    rq.allowed = &acm_;
    for (int c : candidates)
      if (!contains(found, c)) rq.movables.push_back(c);
    if (rq.movables.empty()) break;
    ++stats_.collision_checks;
    robot_.forwardKinematics(q, X_WL_);
    if (world_.robotInCollision(X_WL_, rq, &report)) {
      for (const auto& [a, b] : report.pairs)
        for (const BodyRef& body : {a, b})
          if (body.kind == BodyRef::Kind::Movable && !contains(found, body.index) &&
              contains(rq.movables, body.index))
            found.push_back(body.index);
    }
    if (held >= 0) {
      rq.held = held;
      rq.X_EO = scene_.movables[held].motion ? X_EO : liftedGrasp(X_WL_[robot_.endEffector()], X_EO);
      if (world_.robotInCollision(X_WL_, rq, &report)) {
        for (const auto& [a, b] : report.pairs)
          for (const BodyRef& body : {a, b})
            if (body.kind == BodyRef::Kind::Movable && body.index != held &&
                !contains(found, body.index) && contains(candidates, body.index))
              found.push_back(body.index);
      }
    }
  }
  return found;
}

bool Search::node(int oc, const std::vector<int>& past, const std::vector<int>& fut,
                  const std::vector<Config>* next_approach, std::vector<PlanStep>& out) {
  if (timeUp()) return false;
  if (opt_.max_nodes_per_round > 0 && nodes_this_round_ >= opt_.max_nodes_per_round) {
    ++counters_.node_limit;
    return false;
  }
  ++nodes_this_round_;
  ++stats_.nodes;
  const MovableObject& obj = scene_.movables[oc];
  const ObjectArtifacts& oa = art_.objects[oc];

  // An object resting on O_c must move before it (Sec. VII): never after.
  for (int s : oa.supports)
    if (contains(fut, s)) {
      counters_.fail(counters_.stack_fail, "support order", oc);
      return false;
    }

  // Fig. 4, line 1: PlanGrasp from the robot's start.
  const auto grasped = planGrasp(oc, fut);
  if (!grasped) {
    counters_.fail(counters_.grasp_fail, "grasp", oc);
    return false;
  }
  const Config& r_t = grasped->q;
  const int grasp = grasped->grasp;
  const Pose X_EO = obj.grasps[grasp].inverse();

  // Line 2: FindPlacements.
  const std::vector<PlacementGoal> placements =
      findPlacements(oc, grasp, r_t, fut, next_approach != nullptr);
  if (placements.empty()) {
    counters_.fail(counters_.place_fail, "placement", oc);
    return false;
  }

  // Line 3: PlanManipulation, multi-goal over the placements. An arm that
  // can move its hand vertically lifts the object straight off its support
  // and sets it down straight (the RRT plans between the two, the object
  // checked where it is); one that cannot (a planar arm) slides it, checked
  // raised clear of the support; a constrained object moves on its
  // constraint from where it is.
  MotionResult m;
  int placed_index = -1;
  {
    ScopedEntries carry(acm_, gripper_, oc, AllowedCollisions::kIgnored);
    const std::vector<Config> lift = obj.motion ? std::vector<Config>() : verticalLift(r_t);
    const bool lifting = !lift.empty();
    // Per placement, its set-down from above (lifting), else its grasp.
    std::vector<std::vector<Config>> downs(placements.size());
    for (const Obstacles& set : obstacleSets(fut, oc)) {
      std::vector<Config> goals;
      std::vector<int> goal_placement;
      if (lifting) {
        if (!liftValid(lift, oc, X_EO, set.movables)) continue;
        for (std::size_t i = 0; i < placements.size(); ++i) {
          if (downs[i].empty()) downs[i] = verticalLift(placements[i].q);
          if (!liftValid(downs[i], oc, X_EO, set.movables)) continue;
          goals.push_back(downs[i].back());
          goal_placement.push_back(static_cast<int>(i));
        }
      } else {
        for (std::size_t i = 0; i < placements.size(); ++i) {
          goals.push_back(placements[i].q);
          goal_placement.push_back(static_cast<int>(i));
        }
      }
      if (goals.empty()) continue;
      auto manip_valid = [&](const Config& q) {
        return manipValid(q, oc, X_EO, set.movables, !lifting);
      };
      double t_unused = 0;
      m = plan(lifting ? lift.back() : r_t, goals, manip_valid, true, t_unused,
               obj.motion ? constraintRetraction(oc, X_EO) : std::function<bool(Eigen::VectorXd&)>(),
               set.max_iterations);
      stats_.t_M += t_unused;
      if (!m.solved) continue;
      placed_index = goal_placement[m.goal_index];
      if (lifting) {
        // lift, the RRT path, the set-down.
        std::vector<Config> full = lift;
        full.insert(full.end(), m.path.begin() + 1, m.path.end());
        const std::vector<Config>& down = downs[placed_index];
        full.insert(full.end(), down.rbegin() + 1, down.rend());
        m.path = std::move(full);
      }
      break;
    }
  }
  if (!m.solved) {
    counters_.fail(counters_.manip_fail, "manipulate", oc);
    for (const auto& p : placements)
      if (p.candidate >= 0) ++penalty_[oc][p.candidate];
    return false;
  }
  const PlacementGoal& placed = placements[placed_index];

  // Line 4-5: O_FUT gets O_c; PlanNavigation to the next object's grasp.
  std::vector<int> fut2 = fut;
  fut2.push_back(oc);
  // The Navigate: the straight retreat from the placement, an RRT path from
  // its end to the next object's pre-grasp, and that object's straight
  // approach.
  std::vector<Config> nav_path;
  int nav_retreat_to = -1, nav_approach_from = -1;
  if (next_approach) {
    world_.setObjectPose(oc, placed.X_WO);
    const Config& from = placed.retreat.back();
    MotionResult n;
    for (const Obstacles& set : obstacleSets(fut2, -1)) {
      auto nav_valid = [&](const Config& q) { return navValid(q, set.movables); };
      double t_unused = 0;
      n = plan(from, {next_approach->front()}, nav_valid, false, t_unused, {},
               set.max_iterations);
      stats_.t_N += t_unused;
      if (n.solved) break;
    }
    world_.setObjectPose(oc, obj.X_WO);
    if (!n.solved) {
      counters_.fail(counters_.nav_fail, "navigate", oc);
      if (placed.candidate >= 0) ++penalty_[oc][placed.candidate];
      return false;
    }
    nav_path = placed.retreat;
    nav_retreat_to = static_cast<int>(nav_path.size()) - 1;
    nav_path.insert(nav_path.end(), n.path.begin() + 1, n.path.end());
    nav_approach_from = static_cast<int>(nav_path.size()) - 1;
    nav_path.insert(nav_path.end(), next_approach->begin() + 1, next_approach->end());
  }

  // Line 6: C_V gets the swept volumes of both paths.
  const std::size_t cv_size = cv_.size();
  {
    ScopedTimer timer(stats_.t_sv);
    std::vector<SweptHull> hulls;
    const TriangleMesh held_hull_E = oa.hull.transformed(X_EO);
    if (opt_.discrete_swept_volume) {
      // The paper's C_V: the models at poses along the path (one pose each).
      for (const Config& q : densify(m.path, true)) sweeper_.sweepPath({q}, &held_hull_E, hulls);
      for (const Config& q : densify(nav_path, false)) sweeper_.sweepPath({q}, nullptr, hulls);
    } else {
      sweeper_.sweepPath(m.path, &held_hull_E, hulls);
      if (!nav_path.empty()) sweeper_.sweepPath(nav_path, nullptr, hulls);
    }
    cv_.add(std::move(hulls));
  }

  // Line 7: objects blocking either path, at their initial poses, with exact
  // geometry; the objects resting on O_c too.
  std::vector<int> past2 = past;
  auto addBlockers = [&](const std::vector<int>& b) {
    for (int x : b)
      if (!contains(past2, x)) {
        past2.push_back(x);
        blockers_seen_.push_back(scene_.movables[x].name);
      }
  };
  {
    ScopedEntries carry(acm_, gripper_, oc, AllowedCollisions::kIgnored);
    addBlockers(identifyBlocking(m.path, oc, X_EO, fut2));
  }
  if (!nav_path.empty()) addBlockers(identifyBlocking(nav_path, -1, Pose::Identity(), fut2));
  addBlockers(oa.supports);

  std::vector<PlanStep> mine;
  {
    PlanStep s;
    s.op = PlanStep::Op::Manipulate;
    s.object = obj.name;
    s.grasp = grasp;
    s.path = m.path;
    s.final_pose = placed.X_WO;
    mine.push_back(std::move(s));
    if (!nav_path.empty()) {
      PlanStep n;
      n.op = PlanStep::Op::Navigate;
      n.path = nav_path;
      n.retreat_to = nav_retreat_to;
      n.approach_from = nav_approach_from;
      mine.push_back(std::move(n));
    }
  }

  // Line 8: nothing left to resolve, but the first Navigate from the start
  // must be clear as well.
  if (past2.empty()) {
    const std::vector<int> first = identifyBlocking(grasped->path, -1, Pose::Identity(), fut2);
    if (first.empty()) {
      PlanStep n;
      n.op = PlanStep::Op::Navigate;
      n.path = grasped->path;
      n.approach_from = grasped->approach_from;
      out.push_back(std::move(n));
      for (auto& s : mine) out.push_back(std::move(s));
      return true;
    }
    addBlockers(first);
  }

  // Lines 10-13: try each blocker as the directly preceding displacement.
  for (int op : past2) {
    std::vector<int> rest;
    for (int x : past2)
      if (x != op) rest.push_back(x);
    std::vector<PlanStep> before;
    if (node(op, rest, fut2, &grasped->approach, before)) {
      for (auto& s : before) out.push_back(std::move(s));
      for (auto& s : mine) out.push_back(std::move(s));
      return true;
    }
    if (timeUp()) break;
  }
  cv_.truncate(cv_size);
  if (placed.candidate >= 0) ++penalty_[oc][placed.candidate];
  return false;
}

RscResult Search::run() {
  const auto t0 = Clock::now();
  // Limits beyond a year are a year (the deadline must not overflow the
  // clock's integer ticks); NaN or negative is no time at all.
  const double limit = opt_.time_limit > 0.0 ? std::min(opt_.time_limit, kMaxDuration) : 0.0;
  deadline_ = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit));
  stats_.seed = opt_.seed;
  RscResult result;
  result.plan.scene = scene_.name;
  result.plan.joints = robot_.planningJointNames();
  const int goal = scene_.goals.front().object_index;
  bool solved = false;
  std::vector<PlanStep> steps;
  // Rounds in a row that planned no path: each failed before any RRT call
  // (no grasp, placement or approach had a valid IK goal), so another round
  // only redraws the same kind of samples.
  int idle_rounds = 0;
  bool stuck = false;
  while (!solved && !timeUp()) {
    ++stats_.rounds;
    if (opt_.progress)
      opt_.progress(RscProgress{stats_.rounds, stats_.nodes, stats_.rrt_calls, secondsSince(t0), opt_.time_limit});
    nodes_this_round_ = 0;
    grasp_failures_.clear();
    cv_.truncate(0);
    steps.clear();
    const int rrt_before = stats_.rrt_calls;
    solved = node(goal, {}, {}, nullptr, steps);
    idle_rounds = stats_.rrt_calls == rrt_before ? idle_rounds + 1 : 0;
    if (!solved && idle_rounds >= kMaxIdleRounds) {
      stuck = true;
      break;
    }
  }
  stats_.t_total = secondsSince(t0);
  result.plan.stats = stats_;
  if (solved) {
    result.status = RscStatus::Solved;
    result.plan.status = "solved";
    result.plan.steps = std::move(steps);
    for (const auto& s : result.plan.steps)
      if (s.op == PlanStep::Op::Manipulate) result.plan.objects_moved.push_back(s.object);
    return result;
  }
  result.status = cancelled_ ? RscStatus::Cancelled : stuck ? RscStatus::Infeasible : RscStatus::TimeLimit;
  result.plan.status = "failed";
  std::ostringstream msg;
  if (cancelled_) msg << "cancelled by the caller after " << stats_.t_total << " s; ";
  if (stuck)
    msg << "the search cannot progress: " << kMaxIdleRounds
        << " sampling rounds in a row found no valid goal configuration to plan a path to; ";
  if (stuck || cancelled_)
    msg << "stopped";
  else
    msg << "time limit " << opt_.time_limit << " s reached";
  msg << " after " << stats_.rounds
      << " sampling round(s), " << stats_.nodes << " RSC node(s), " << stats_.rrt_calls
      << " RRT call(s); failures: grasp " << counters_.grasp_fail << ", placement "
      << counters_.place_fail << ", manipulate " << counters_.manip_fail << ", navigate "
      << counters_.nav_fail;
  if (counters_.stack_fail) msg << ", support order " << counters_.stack_fail;
  if (counters_.node_limit) msg << ", node limit " << counters_.node_limit;
  std::vector<std::string> uniq = blockers_seen_;
  std::sort(uniq.begin(), uniq.end());
  uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
  if (!uniq.empty()) {
    msg << "; blocking objects found:";
    for (const auto& b : uniq) msg << " " << b;
  }
  // The step that failed most, and on which objects.
  const std::pair<const std::string, std::map<int, int>>* worst = nullptr;
  int worst_count = 0;
  for (const auto& entry : counters_.by_object) {
    int n = 0;
    for (const auto& [o, c] : entry.second) n += c;
    if (n > worst_count) {
      worst_count = n;
      worst = &entry;
    }
  }
  if (worst) {
    msg << "; most failures at " << worst->first << " (";
    bool first = true;
    for (const auto& [o, c] : worst->second) {
      msg << (first ? "" : ", ") << "'" << scene_.movables[o].name << "' " << c;
      first = false;
    }
    msg << ")";
  }
  if (stats_.nodes > 0 && counters_.grasp_fail == stats_.nodes)
    msg << "; the goal object '" << scene_.movables[goal].name
        << "' could never be grasped from the start configuration";
  result.message = msg.str();
  return result;
}

}  // namespace

const char* toString(RscStatus status) {
  switch (status) {
    case RscStatus::Solved: return "solved";
    case RscStatus::TimeLimit: return "time-limit";
    case RscStatus::Infeasible: return "infeasible";
    case RscStatus::Cancelled: return "cancelled";
  }
  return "unknown";
}

RscResult planRsc(const Scene& scene, const SceneArtifacts& artifacts, const RscOptions& options) {
  Search search(scene, artifacts, options);
  return search.run();
}

}  // namespace rsc
