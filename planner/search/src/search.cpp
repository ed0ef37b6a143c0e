#include "rsc/search/search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/common/numeric_policy.h"
#include "rsc/common/random.h"
#include "rsc/model/scene.h"

namespace rsc {
namespace {

using Clock = std::chrono::steady_clock;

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

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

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
CollisionWorld makeWorld(const Scene& scene, const PlannerOptions& options, double padding) {
  CollisionWorld world(scene, padding, /*inflate_primitives=*/true);
  if (options.fcl_only) {
    world.setConvexFastPath(false);
  } else {
    world.cullUnreachableStatics();
  }
  return world;
}

// The planning-joint indices of the mobile base's joints (robot.base_joints).
std::vector<Eigen::Index> baseJointIndices(const Scene& scene, const RobotModel& robot) {
  std::vector<Eigen::Index> out;
  const std::vector<std::string> names = robot.planningJointNames();
  for (const std::string& b : scene.robot.base_joints) {
    const auto it = std::find(names.begin(), names.end(), b);
    if (it != names.end()) out.push_back(static_cast<Eigen::Index>(it - names.begin()));
  }
  return out;
}

// A heavy mobile base (robot.base_weight above 1) moves less than the arm
// in the descent from the seed.
IkOptions searchIkOptions(const SearchContext& context) {
  IkOptions o;
  o.restarts = 8;
  const RobotSpec& spec = context.scene.robot;
  if (spec.base_weight != 1.0 && !spec.base_joints.empty()) {
    o.joint_weights = Config::Ones(context.robot.dof());
    for (const Eigen::Index j : baseJointIndices(context.scene, context.robot))
      o.joint_weights[j] = spec.base_weight;
  }
  return o;
}

IkOptions retractionIkOptions() {
  IkOptions o;
  o.max_iterations = 50;
  o.restarts = 0;
  return o;
}

}  // namespace

// --- SearchContext --------------------------------------------------------

SearchContext::SearchContext(const Scene& scene_in, const SceneArtifacts& artifacts_in,
                             const PlannerOptions& options_in)
    : scene(scene_in),
      artifacts(artifacts_in),
      options(options_in),
      robot(scene_in.robot_model),
      gripper(gripperLinks(scene_in)) {
  hand_mask.assign(static_cast<std::size_t>(robot.numLinks()), 0);
  for (int l : gripper) hand_mask[static_cast<std::size_t>(l)] = 1;
  arm_mask.resize(hand_mask.size());
  for (std::size_t l = 0; l < hand_mask.size(); ++l) arm_mask[l] = hand_mask[l] ? 0 : 1;
  if (artifacts.objects.size() != scene.movables.size() ||
      artifacts.links.size() != static_cast<size_t>(robot.numLinks()))
    throw InputError(scene.file.string(), "cache does not match the scene (object or link count)");
  const int n = robot.dof();
  lower = robot.lowerLimits();
  upper = robot.upperLimits();
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(lower[i])) lower[i] = std::min(-M_PI, scene.robot.start[i]);
    if (!std::isfinite(upper[i])) upper[i] = std::max(M_PI, scene.robot.start[i]);
  }
  // Any robot point per unit of each joint (the links' lever arms), and any
  // point of any object in any of its grasps.
  weights = Config::Constant(n, 1e-3);
  for (const auto& link : artifacts.links)
    for (int j = 0; j < n && j < static_cast<int>(link.lever.size()); ++j)
      weights[j] = std::max(weights[j], link.lever[j]);
  held_weights = weights;
  for (size_t i = 0; i < artifacts.objects.size(); ++i)
    for (const auto& g : scene.movables[i].grasps)
      held_weights = held_weights.cwiseMax(
          heldObjectLever(robot, artifacts.objects[i].hull.transformed(g.inverse())));
  metric_weights = weights;
  held_metric_weights = held_weights;
  for (const Eigen::Index j : baseJointIndices(scene, robot)) {
    metric_weights[j] *= scene.robot.base_weight;
    held_metric_weights[j] *= scene.robot.base_weight;
  }
  // Clear of the padded check by kLiftMargin whether the object rests a
  // placement gap above its support or exactly on it (zero gap).
  held_lift = options.padding + kLiftMargin;
  // At the start and mid-range (one of them away from a singularity).
  for (const Config& q : {Config(scene.robot.start), Config(0.5 * (lower + upper))})
    if (q.size() == n && robot.jacobian(q).row(2).norm() > 1e-6) hand_lifts = true;
}

// --- WorldState -----------------------------------------------------------

WorldState WorldState::initial(const Scene& scene, const Config* start) {
  WorldState s;
  for (const auto& m : scene.movables) s.X_WO.push_back(m.X_WO);
  s.moves.assign(scene.movables.size(), 0);
  s.q = start ? *start : scene.robot.start;
  return s;
}

// --- Workspace ------------------------------------------------------------

Workspace::Workspace(const SearchContext& context)
    : world(makeWorld(context.scene, context.options, context.options.padding)),
      near_world(makeWorld(context.scene, context.options,
                           std::min(context.options.padding, context.options.grasp_clearance))),
      ik(makeIkSolver(context.robot, searchIkOptions(context))),
      retraction(context.robot, retractionIkOptions()),
      rng(context.options.seed),
      sweeper(context.robot, context.artifacts.links,
              SweepOptions{context.options.sweep_inflation, 64}),
      acm(world.allowed()),
      ctx_(context),
      state_(WorldState::initial(context.scene)) {
  for (const auto& obj : context.artifacts.objects) query_mesh.push_back(cv.addQueryMesh(obj.hull));
  penalty.resize(context.scene.movables.size());
  for (size_t i = 0; i < context.scene.movables.size(); ++i)
    penalty[i].assign(context.artifacts.objects[i].placements.size(), 0);
  stats.seed = context.options.seed;
  startClock(context.options.time_limit);
}

void Workspace::setState(WorldState state) {
  if (state.X_WO.size() != ctx_.scene.movables.size() || state.moves.size() != state.X_WO.size() ||
      state.q.size() != ctx_.robot.dof())
    throw std::invalid_argument("Workspace::setState: a state of another scene");
  for (int i = 0; i < static_cast<int>(state.X_WO.size()); ++i) {
    world.setObjectPose(i, state.X_WO[i]);
    near_world.setObjectPose(i, state.X_WO[i]);
    if (exact_world_) exact_world_->setObjectPose(i, state.X_WO[i]);
  }
  state_ = std::move(state);
}

void Workspace::setObjectPose(int object, const Pose& X_WO) {
  world.setObjectPose(object, X_WO);
  near_world.setObjectPose(object, X_WO);
  if (exact_world_) exact_world_->setObjectPose(object, X_WO);
}

CollisionWorld& Workspace::exactWorld() {
  if (!exact_world_) {
    exact_world_ = std::make_unique<CollisionWorld>(ctx_.scene, 0.0);
    for (int i = 0; i < static_cast<int>(state_.X_WO.size()); ++i)
      exact_world_->setObjectPose(i, state_.X_WO[i]);
  }
  return *exact_world_;
}

void Workspace::startClock(double time_limit) {
  t0_ = Clock::now();
  setDeadline(time_limit);
}

void Workspace::setDeadline(double time_limit) {
  // Limits beyond a year are a year (the deadline must not overflow the
  // clock's integer ticks); NaN or negative is no time at all.
  const double limit = time_limit > 0.0 ? std::min(time_limit, kMaxDuration) : 0.0;
  deadline_ =
      t0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit));
}

bool Workspace::timeUp() const {
  if (cancelled_ || Clock::now() >= deadline_) return true;
  if (ctx_.options.cancel && ctx_.options.cancel()) cancelled_ = true;
  return cancelled_;
}

double Workspace::elapsed() const { return secondsSince(t0_); }

double Workspace::remaining() const {
  return std::chrono::duration<double>(deadline_ - Clock::now()).count();
}

void Workspace::beginRound() {
  ++stats.rounds;
  if (const auto& progress = ctx_.options.progress)
    progress(PlannerProgress{stats.rounds, stats.nodes, stats.rrt_calls, elapsed(),
                             ctx_.options.time_limit});
}

// --- Primitives -------------------------------------------------------------

Primitives::Primitives(Workspace& ws)
    : ws_(ws),
      ctx_(ws.context()),
      scene_(ws.context().scene),
      opt_(ws.context().options),
      robot_(ws.context().robot) {}

RobotQuery& Primitives::freshQuery(const std::vector<int>& obstacles) {
  // Every field back to its default, the movables' buffer kept.
  RobotQuery& query = ws_.query;
  std::vector<int> movables = std::move(query.movables);
  query = RobotQuery();
  movables.assign(obstacles.begin(), obstacles.end());
  query.movables = std::move(movables);
  query.allowed = &ws_.acm;
  return query;
}

bool Primitives::navValid(const Config& q, const std::vector<int>& obstacles) {
  ++ws_.stats.collision_checks;
  robot_.forwardKinematics(q, ws_.X_WL);
  return !ws_.world.robotInCollision(ws_.X_WL, freshQuery(obstacles));
}

bool Primitives::nearValid(const Config& q, const std::vector<int>& obstacles) {
  ++ws_.stats.collision_checks;
  robot_.forwardKinematics(q, ws_.X_WL);
  RobotQuery& rq = freshQuery(obstacles);
  rq.links = &ctx_.arm_mask;
  if (ws_.world.robotInCollision(ws_.X_WL, rq)) return false;
  rq.links = &ctx_.hand_mask;
  rq.self = false;
  return !ws_.near_world.robotInCollision(ws_.X_WL, rq);
}

// The spacing (weighted L1 displacement, so no robot or held-object point
// moves farther) of the states checked on a path whose bodies are kept
// `margin` clear: twice the margin less 2 kMarginSlack, so that no point
// between two checked states comes within kMarginSlack of an obstacle (each
// is within half the spacing of a checked one, where it is `margin` clear).
// At most check_step; a margin of 0 (exact checks) cannot be bounded so and
// keeps check_step.
double checkSpacing(double margin, double check_step) {
  if (!(margin > 0.0)) return check_step;
  return std::min(check_step,
                  std::max({1e-4, margin, 2.0 * (margin - SearchContext::kMarginSlack)}));
}

double Primitives::transitStep() const { return checkSpacing(opt_.padding, opt_.check_step); }

double Primitives::nearStep() const {
  return checkSpacing(std::min(opt_.padding, opt_.grasp_clearance), opt_.check_step);
}

namespace {

// Whether `valid` holds between the waypoints of `path` (not tested here),
// states spaced `step` apart in the weighted L1 metric of `w` (the lever
// arms: no point bounded by them moves farther between two of them).
bool between(const std::vector<Config>& path, const Config& w, double step,
             const std::function<bool(const Config&)>& valid) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Config d = path[i] - path[i - 1];
    const double disp = (w.array() * d.array().abs()).sum();
    if (!std::isfinite(disp)) return false;
    const double n = std::ceil(disp / step);
    if (n > 1e7) return false;  // no sane straight move is that long
    for (int k = 1; k < static_cast<int>(n); ++k)
      if (!valid(path[i - 1] + d * (k / n))) return false;
  }
  return true;
}

}  // namespace

// A start inside the padding (valid at padding 0, as a robot resting against
// something is): near the start, states count as valid when they are valid
// without padding, so the first motion can leave the contact.
bool Primitives::startRelaxedValid(const Config& q, const std::vector<int>& obstacles) {
  const Config& start = ws_.state().q;
  if ((ctx_.weights.array() * (q - start).array().abs()).sum() > SearchContext::kStartRelaxRadius)
    return false;
  ++ws_.stats.collision_checks;
  RobotQuery rq;
  rq.movables = obstacles;
  rq.allowed = &ws_.acm;
  return !ws_.exactWorld().robotInCollision(q, rq);
}

std::vector<Config> Primitives::straightLine(const Config& q0, const Pose& X0,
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
    return (d - along * dir_W).norm() <= 0.5 * SearchContext::kLineTolerance &&
           rotationDistance(X.linear(), X0.linear()) <= 1e-3 &&
           along >= -0.5 * SearchContext::kLineTolerance &&
           along <= length + 0.5 * SearchContext::kLineTolerance;
  };
  // Each step a short descent from the last one.
  const int n = std::max(1, static_cast<int>(std::ceil(length / SearchContext::kLineStep)));
  std::vector<Config> line{q0};
  std::vector<double> ts{0.0};
  for (int k = 1; k <= n; ++k) {
    const double t = length * k / n;
    auto q = ws_.retraction.descend(target(t), line.back());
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
      for (double f : {0.25, 0.5, 0.75})
        ok = ok && onLine(line[i - 1] + f * (line[i] - line[i - 1]));
      if (!ok) {
        all_ok = false;
        const double tm = 0.5 * (ts[i - 1] + ts[i]);
        auto q = ws_.retraction.descend(target(tm), line[i - 1]);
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

std::vector<Config> Primitives::straightApproach(const Config& q_g, const Pose& X_WG) const {
  // From the grasp backwards along the approach axis, then reversed.
  std::vector<Config> line = straightLine(q_g, X_WG, -(X_WG.linear() * scene_.robot.approach_axis),
                                          scene_.robot.approach_length);
  std::reverse(line.begin(), line.end());
  return line;
}

std::vector<Config> Primitives::verticalLift(const Config& q, double height) const {
  return straightLine(q, robot_.endEffectorPose(q), Eigen::Vector3d::UnitZ(), height);
}

std::vector<double> Primitives::liftHeights() const {
  // Just clear of the support, else out of a crowd of neighbours: the hand
  // lifted by its approach length, then twice that.
  std::vector<double> h{ctx_.liftHeight()};
  for (double f : {1.0, 2.0, 3.0}) {
    const double x = f * scene_.robot.approach_length + ctx_.liftHeight();
    if (x > h.back() + 1e-6) h.push_back(x);
  }
  return h;
}

std::vector<Config> Primitives::liftFrom(const Config& q, int held, const Pose& X_EO,
                                         const std::vector<int>& obstacles, int min_level,
                                         int* used) {
  const std::vector<double> heights = liftHeights();
  for (int i = std::max(0, min_level); i < static_cast<int>(heights.size()); ++i) {
    std::vector<Config> line = verticalLift(q, heights[static_cast<std::size_t>(i)]);
    if (liftValid(line, held, X_EO, obstacles)) {
      if (used) *used = i;
      return line;
    }
    if (ws_.timeUp()) break;
  }
  return {};
}

bool Primitives::liftValid(const std::vector<Config>& line, int held, const Pose& X_EO,
                           const std::vector<int>& obstacles) {
  if (line.empty()) return false;
  // Resting contact with what the object stands on (lift-off, set-down):
  // exact, at most SearchContext::kRestingDepth deep. The far end is the RRT's: padded.
  if (!manipValid(line.back(), held, X_EO, obstacles, false)) return false;
  ScopedEntries carry(ws_.acm, ctx_.gripper, held, AllowedCollisions::kIgnored);
  AllowedCollisions::Scope resting(ws_.acm);
  const BodyRef h{BodyRef::Kind::Movable, held};
  for (int st = 0; st < static_cast<int>(scene_.statics.size()); ++st)
    resting.set(h, {BodyRef::Kind::Static, st}, SearchContext::kRestingDepth);
  for (int m : obstacles)
    if (m != held) resting.set(h, {BodyRef::Kind::Movable, m}, SearchContext::kRestingDepth);
  // Along the line: the held object (exact, as the entries say) and the
  // arm padded, the gripper at the grasp clearance.
  auto valid = [&](const Config& q) {
    ++ws_.stats.collision_checks;
    robot_.forwardKinematics(q, ws_.X_WL);
    RobotQuery& rq = freshQuery(obstacles);
    rq.held = held;
    rq.X_EO = X_EO;
    rq.links = &ctx_.arm_mask;
    if (ws_.world.robotInCollision(ws_.X_WL, rq)) return false;
    rq.held = -1;
    rq.links = &ctx_.hand_mask;
    rq.self = false;
    return !ws_.near_world.robotInCollision(ws_.X_WL, rq);
  };
  for (const Config& q : line)
    if (!valid(q)) return false;
  // Between the waypoints each body at the spacing of its own margin: the
  // arm (and the held object against it) padded at the transit step, the
  // gripper and the held object against the world at the near step.
  auto arm_valid = [&](const Config& q) {
    ++ws_.stats.collision_checks;
    robot_.forwardKinematics(q, ws_.X_WL);
    RobotQuery& rq = freshQuery(obstacles);
    rq.held = held;
    rq.X_EO = X_EO;
    rq.links = &ctx_.arm_mask;
    return !ws_.world.robotInCollision(ws_.X_WL, rq);
  };
  const std::vector<char> no_links(ctx_.hand_mask.size(), 0);
  auto near_valid = [&](const Config& q) {
    ++ws_.stats.collision_checks;
    robot_.forwardKinematics(q, ws_.X_WL);
    RobotQuery& rq = freshQuery(obstacles);
    rq.self = false;
    rq.held = held;
    rq.X_EO = X_EO;
    rq.links = &no_links;
    if (ws_.world.robotInCollision(ws_.X_WL, rq)) return false;
    rq.held = -1;
    rq.links = &ctx_.hand_mask;
    return !ws_.near_world.robotInCollision(ws_.X_WL, rq);
  };
  return between(line, ctx_.held_weights, transitStep(), arm_valid) &&
         between(line, ctx_.held_weights, nearStep(), near_valid);
}

bool Primitives::graspEndsValid(const Config& q, const Pose& X_WG,
                                const std::vector<int>& obstacles, int object) {
  const std::vector<int> with = withObject(obstacles, object);
  {
    ScopedEntries touch(ws_.acm, ctx_.gripper, object, 0.0f);
    if (!nearValid(q, with)) return false;
  }
  Pose X_pre = X_WG;
  X_pre.translation() -=
      scene_.robot.approach_length * (X_WG.linear() * scene_.robot.approach_axis);
  const auto q_pre = ws_.retraction.descend(X_pre, q);
  // No descent straight there proves nothing (the line may still be found
  // step by step); a colliding pre-grasp near q rules the grasp out.
  return !q_pre || navValid(*q_pre, with);
}

bool Primitives::approachValid(const std::vector<Config>& line, const std::vector<int>& obstacles,
                               int object, bool pre_grasp_first) {
  if (line.empty()) return false;
  const std::vector<int> with = withObject(obstacles, object);
  // The pre-grasp end: where the RRT arrives, nothing allowed.
  const Config& free_end = pre_grasp_first ? line.front() : line.back();
  if (!navValid(free_end, with)) return false;
  ScopedEntries touch(ws_.acm, ctx_.gripper, object, 0.0f);
  for (const Config& q : line)
    if (!nearValid(q, with)) return false;
  // Between the waypoints: the arm padded at the transit step, the gripper
  // at the near step (nearValid's two halves apart).
  auto arm_valid = [&](const Config& q) {
    ++ws_.stats.collision_checks;
    robot_.forwardKinematics(q, ws_.X_WL);
    RobotQuery& rq = freshQuery(with);
    rq.links = &ctx_.arm_mask;
    return !ws_.world.robotInCollision(ws_.X_WL, rq);
  };
  auto hand_valid = [&](const Config& q) {
    ++ws_.stats.collision_checks;
    robot_.forwardKinematics(q, ws_.X_WL);
    RobotQuery& rq = freshQuery(with);
    rq.links = &ctx_.hand_mask;
    rq.self = false;
    return !ws_.near_world.robotInCollision(ws_.X_WL, rq);
  };
  return between(line, ctx_.weights, transitStep(), arm_valid) &&
         between(line, ctx_.weights, nearStep(), hand_valid);
}

Pose Primitives::liftedGrasp(const Pose& X_WE, const Pose& X_EO) const {
  if (ctx_.held_lift <= 0.0) return X_EO;
  Pose lift = Pose::Identity();
  lift.translation().z() = ctx_.held_lift;
  return X_WE.inverse() * lift * X_WE * X_EO;
}

bool Primitives::manipValid(const Config& q, int held, const Pose& X_EO,
                            const std::vector<int>& obstacles, bool dragged) {
  ++ws_.stats.collision_checks;
  robot_.forwardKinematics(q, ws_.X_WL);
  RobotQuery& rq = freshQuery(obstacles);
  rq.held = held;  // the caller allows the carry (ws_.acm)
  // A constrained object does not rest on a support: checked where it is.
  rq.X_EO = scene_.movables[held].motion || !dragged
                ? X_EO
                : liftedGrasp(ws_.X_WL[robot_.endEffector()], X_EO);
  return !ws_.world.robotInCollision(ws_.X_WL, rq);
}

std::function<bool(Eigen::VectorXd&)> Primitives::constraintRetraction(int object,
                                                                       const Pose& X_EO) const {
  const MovableObject& obj = scene_.movables[object];
  const Pose X_OE = X_EO.inverse();
  return [this, &obj, X_EO, X_OE](Eigen::VectorXd& q) {
    const Pose X_WO = robot_.endEffectorPose(q) * X_EO;
    const auto v = clampToConstraint(*obj.motion, constraintCoordinates(obj, X_WO));
    const auto r = ws_.retraction.descend(constrainedPose(obj, v) * X_OE, q);
    if (!r) return false;
    q = *r;
    return true;
  };
}

MotionResult Primitives::plan(const Config& start, const std::vector<Config>& goals,
                              const std::function<bool(const Config&)>& valid, bool held,
                              double& t_acc, std::function<bool(Eigen::VectorXd&)> project,
                              int max_iterations) {
  MotionRequest req;
  req.project = std::move(project);
  req.start = start;
  req.goals = goals;
  req.is_valid = valid;
  // Edges several states per call, coarse to fine (MotionRequest::batch_valid).
  req.batch_valid = [&valid](const Eigen::VectorXd* states, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i)
      if (!valid(states[i])) return i;
    return count;
  };
  req.lower = ctx_.lower;
  req.upper = ctx_.upper;
  // The path metric (a heavy base costs more) for distances and shortcuts;
  // the lever-arm weights for the spacing of checks: the weighted L1 length
  // of a segment bounds how far any robot (or held-object) point moves along
  // it, whatever the base weight.
  req.joint_weights = held ? ctx_.held_metric_weights : ctx_.metric_weights;
  req.spacing_weights = held ? ctx_.held_weights : ctx_.weights;
  req.resolution = transitStep();
  req.l1_spacing = true;
  req.max_iterations = max_iterations > 0 ? max_iterations : opt_.rrt_iterations;
  req.simplify = opt_.simplify;
  req.range = opt_.rrt_range;
  req.time_limit = std::max(0.05, ws_.remaining());
  const auto t0 = Clock::now();
  MotionResult r = planMotion(req, ws_.rng);
  const double dt = secondsSince(t0);
  t_acc += dt;
  ws_.stats.t_rrt += dt;
  ++ws_.stats.rrt_calls;
  ws_.stats.rrt_iterations += r.iterations;
  // RSC_DEBUG_RRT=1: one line per RRT call on stderr (for developers).
  static const bool debug = std::getenv("RSC_DEBUG_RRT") != nullptr;
  if (debug)
    std::fprintf(stderr, "rrt held=%d proj=%d goals=%zu solved=%d it=%d checks=%lld len=%zu %s\n",
                 held, req.project ? 1 : 0, goals.size(), r.solved, r.iterations, r.validity_checks,
                 r.path.size(), r.failure.c_str());
  return r;
}

// Waypoints so close that no robot (or held-object) point moves more than
// check_step between consecutive ones: for exact blocking checks.
std::vector<Config> Primitives::densify(const std::vector<Config>& path, bool held) const {
  const Config& w = held ? ctx_.held_weights : ctx_.weights;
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

std::vector<Primitives::Obstacles> Primitives::obstacleSets(const std::vector<int>& fut,
                                                            int except) const {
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

std::vector<Config> Primitives::retreatFrom(int object, int grasp, const Config& q,
                                            const std::vector<int>& obstacles) {
  const Pose X_WG = ws_.state().X_WO[object] * scene_.movables[object].grasps[grasp];
  std::vector<Config> retreat = straightApproach(q, X_WG);
  std::reverse(retreat.begin(), retreat.end());
  if (!approachValid(retreat, obstacles, object, false)) return {};
  return retreat;
}

std::optional<GraspPlan> Primitives::planGrasp(int oc, const std::vector<int>& fut,
                                               const std::vector<std::pair<int, Config>>& preferred,
                                               bool only_preferred) {
  ScopedTimer timer(ws_.stats.t_grasp);
  if (graspKnownToFail(oc, fut)) return std::nullopt;
  const MovableObject& obj = scene_.movables[oc];
  const ObjectArtifacts& oa = ctx_.artifacts.objects[oc];
  const WorldState& state = ws_.state();
  const Pose& X_WO = state.X_WO[oc];
  // After a release the path starts with the straight retreat from that
  // object (the gripper touches it at state.q), valid among everything
  // where it stands (nothing has moved yet when it is made).
  std::vector<Config> retreat;
  if (state.released >= 0) {
    std::vector<int> all;
    for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i) all.push_back(i);
    retreat = retreatFrom(state.released, state.released_grasp, state.q, all);
    if (retreat.empty()) {
      graspFailed(oc, fut);
      return std::nullopt;
    }
  }
  const Config& from = retreat.empty() ? state.q : retreat.back();
  // Grasps in a random order so that rounds differ; blocked approaches
  // skipped (the preprocessing's flags hold for the initial pose only).
  std::vector<int> clear;
  for (int g = 0; g < static_cast<int>(obj.grasps.size()); ++g)
    if (!opt_.approach_prefilter || !state.unmoved(oc) ||
        g >= static_cast<int>(oa.initial_grasp_clear.size()) || oa.initial_grasp_clear[g])
      clear.push_back(g);
  shuffleSeeded(clear, ws_.rng);
  // Goals are pre-grasp configurations whose straight approach is valid.
  struct Candidate {
    int grasp;
    std::vector<Config> approach;  // pre-grasp -> grasp
  };
  std::vector<Candidate> candidates;
  for (const auto& [g, q] : preferred) {
    if (static_cast<int>(candidates.size()) >= opt_.max_grasp_goals) break;
    const Pose X_WG = X_WO * obj.grasps[g];
    if (!graspEndsValid(q, X_WG, fut, oc)) continue;
    std::vector<Config> line = straightApproach(q, X_WG);
    if (!approachValid(line, fut, oc, true)) continue;
    candidates.push_back({g, std::move(line)});
  }
  if (only_preferred) clear.clear();
  for (int g : clear) {
    if (static_cast<int>(candidates.size()) >= opt_.max_grasp_goals) break;
    const Pose X_WG = X_WO * obj.grasps[g];
    for (const Config& q : ws_.ik->solveAll(X_WG, from, ws_.rng, opt_.ik_solutions)) {
      if (!graspEndsValid(q, X_WG, fut, oc)) continue;
      std::vector<Config> line = straightApproach(q, X_WG);
      if (!approachValid(line, fut, oc, true)) continue;
      candidates.push_back({g, std::move(line)});
      if (static_cast<int>(candidates.size()) >= opt_.max_grasp_goals) break;
    }
    if (static_cast<int>(candidates.size()) >= opt_.max_grasp_goals) break;
  }
  if (candidates.empty()) {
    graspFailed(oc, fut);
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
    const bool relax = !navValid(from, obstacles);
    auto valid = [&](const Config& q) {
      return navValid(q, obstacles) || (relax && startRelaxedValid(q, obstacles));
    };
    MotionResult r = plan(from, goals_k, valid, false, t_rrt_grasp, {}, set.max_iterations);
    if (!r.solved) {
      if (!set.free) break;
      continue;
    }
    const Candidate& c = *cand_k[r.goal_index];
    GraspPlan out;
    out.q = c.approach.back();
    out.grasp = c.grasp;
    out.path = retreat;
    out.retreat_to = retreat.empty() ? -1 : static_cast<int>(retreat.size()) - 1;
    if (!out.path.empty()) out.path.pop_back();  // the RRT path starts there
    out.path.insert(out.path.end(), r.path.begin(), r.path.end());
    out.approach_from = static_cast<int>(out.path.size()) - 1;
    out.path.insert(out.path.end(), c.approach.begin() + 1, c.approach.end());
    out.approach = c.approach;
    return out;
  }
  graspFailed(oc, fut);
  return std::nullopt;
}

bool Primitives::graspKnownToFail(int oc, const std::vector<int>& fut) const {
  for (const auto& [object, obstacles] : ws_.grasp_failures)
    if (object == oc &&
        std::all_of(obstacles.begin(), obstacles.end(), [&](int x) { return contains(fut, x); }))
      return true;
  return false;
}

void Primitives::graspFailed(int oc, const std::vector<int>& fut) {
  ws_.grasp_failures.emplace_back(oc, fut);
}

std::vector<PlacementGoal> Primitives::findPlacements(int oc, int grasp, const Config& r_t,
                                                      const PlacementRequest& request) {
  ScopedTimer timer(ws_.stats.t_place);
  const MovableObject& obj = scene_.movables[oc];
  const ObjectArtifacts& oa = ctx_.artifacts.objects[oc];
  const std::vector<int>& fut = request.obstacles;
  std::vector<PlacementGoal> out;
  // Free placements avoid every other movable where it stands; a given pose
  // (a goal) only the request's obstacles (O_FUT, there when O_c is put
  // down): one that stands in the goal pose is a blocker of the Manipulate
  // path (identifyBlockers), moved before, like one in a swept volume.
  ObjectQuery given, free;
  given.statics = free.statics = false;
  given.movables = fut;
  for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i)
    if (i != oc) free.movables.push_back(i);

  auto tryPose = [&](const Pose& X_WO, int candidate, const ObjectQuery& oq) {
    // Kept the padding away from C_V, as the robot was from obstacles when
    // those paths were planned.
    if (ws_.cv.intersects(ws_.query_mesh[oc], X_WO, opt_.padding)) return;
    // Put down among its neighbours with the grasp clearance.
    if (ws_.near_world.objectInCollision(oc, X_WO, oq)) return;
    const Pose X_WG = X_WO * obj.grasps[grasp];
    const Workspace::ScopedObjectPose placed(ws_, oc, X_WO);
    // A given pose (a goal) may keep several IK solutions (pose_ik_solutions):
    // which one can be set down from above is then the transfer's to find.
    const bool keep_all = candidate < 0 && request.pose_ik_solutions > 0;
    const int n_ik = keep_all ? request.pose_ik_solutions : opt_.ik_solutions;
    const auto take = [&](const Config& q) {
      std::vector<Config> retreat;
      if (request.with_retreat) {
        // The release ends with the straight retreat (the approach backwards).
        if (!graspEndsValid(q, X_WG, fut, oc)) return false;
        retreat = straightApproach(q, X_WG);
        std::reverse(retreat.begin(), retreat.end());
        if (!approachValid(retreat, fut, oc, false)) return false;
      } else {
        ScopedEntries touch(ws_.acm, ctx_.gripper, oc, 0.0f);
        if (!nearValid(q, withObject(fut, oc))) return false;
      }
      out.push_back({q, X_WO, candidate, std::move(retreat)});
      return true;
    };
    if (keep_all) {
      for (const Config& q : ws_.ik->solveAll(X_WG, r_t, ws_.rng, n_ik)) take(q);
    } else {
      // One placement configuration: IK solutions are found (and checked)
      // one at a time until one passes.
      ws_.ik->firstAccepted(X_WG, r_t, ws_.rng, n_ik, take);
    }
  };

  for (const Pose& X_WO : request.poses) tryPose(X_WO, -1, given);
  if (!request.free) return out;
  // Candidates with a clear approach for this grasp, least used first, then random.
  std::vector<std::pair<std::pair<int, std::uint64_t>, int>> order;
  for (size_t c = 0; c < oa.placements.size(); ++c) {
    const auto& pc = oa.placements[c];
    if (opt_.approach_prefilter && grasp < static_cast<int>(pc.grasp_clear.size()) &&
        !pc.grasp_clear[grasp])
      continue;
    order.push_back({{ws_.penalty[oc][c], ws_.rng()}, static_cast<int>(c)});
  }
  std::sort(order.begin(), order.end());
  for (const auto& [key, c] : order) {
    tryPose(oa.placements[c].X_WO, c, free);
    if (static_cast<int>(out.size()) >= opt_.max_placement_goals || ws_.timeUp()) break;
  }
  return out;
}

std::optional<TransferPlan> Primitives::planTransfer(int oc, int grasp, const Config& r_t,
                                                     const std::vector<PlacementGoal>& placements,
                                                     const std::vector<int>& fut, bool raise) {
  // An arm that can move its hand vertically lifts the object straight off
  // its support and sets it down straight (the RRT plans between the two,
  // the object checked where it is); one that cannot (a planar arm) slides
  // it, checked raised clear of the support; a constrained object moves on
  // its constraint from where it is.
  const MovableObject& obj = scene_.movables[oc];
  const Pose X_EO = obj.grasps[grasp].inverse();
  ScopedEntries carry(ws_.acm, ctx_.gripper, oc, AllowedCollisions::kIgnored);
  // Whether the arm can lift at all (a planar arm cannot).
  const bool lifting = !obj.motion && !verticalLift(r_t, ctx_.liftHeight()).empty();
  // An arm that can lift but not from here (IK along the line, a joint
  // limit) does not slide it instead: sliding is checked with the object
  // raised, which only a planar arm keeps at its height.
  if (!obj.motion && !lifting && ctx_.hand_lifts) return std::nullopt;
  const int levels = static_cast<int>(liftHeights().size());
  for (const Obstacles& set : obstacleSets(fut, oc)) {
    // With every obstacle, an RRT that fails is tried again from a higher
    // lift (a crowd of tall neighbours: above them the way is open).
    for (int level = 0; level < levels;) {
      std::vector<Config> goals;
      std::vector<int> goal_placement;
      // The lift and, per placement, its set-down from above: as high as it
      // takes for the RRT's ends to clear the neighbours by the padding.
      std::vector<Config> lift;
      std::vector<std::vector<Config>> downs(placements.size());
      int used = level;
      if (lifting) {
        lift = liftFrom(r_t, oc, X_EO, set.movables, level, &used);
        if (lift.empty()) {
          if (std::getenv("RSC_DEBUG_GRAPH"))
            std::fprintf(stderr, "  transfer: no lift from level %d\n", level);
          break;
        }
        for (std::size_t i = 0; i < placements.size(); ++i) {
          downs[i] = liftFrom(placements[i].q, oc, X_EO, set.movables, level);
          if (downs[i].empty()) continue;
          goals.push_back(downs[i].back());
          goal_placement.push_back(static_cast<int>(i));
        }
      } else {
        for (std::size_t i = 0; i < placements.size(); ++i) {
          goals.push_back(placements[i].q);
          goal_placement.push_back(static_cast<int>(i));
        }
      }
      static const bool debug = std::getenv("RSC_DEBUG_GRAPH") != nullptr;
      if (debug)
        std::fprintf(stderr, "  transfer level %d: lift %zu, %zu goal(s)\n", used, lift.size(),
                     goals.size());
      if (goals.empty()) break;
      auto manip_valid = [&](const Config& q) {
        return manipValid(q, oc, X_EO, set.movables, !lifting);
      };
      double t_unused = 0;
      MotionResult m = plan(
          lifting ? lift.back() : r_t, goals, manip_valid, true, t_unused,
          obj.motion ? constraintRetraction(oc, X_EO) : std::function<bool(Eigen::VectorXd&)>(),
          set.max_iterations);
      ws_.stats.t_M += t_unused;
      if (!m.solved) {
        if (!raise || !lifting || set.free || ws_.timeUp()) break;
        level = used + 1;
        continue;
      }
      TransferPlan out;
      out.placement = goal_placement[m.goal_index];
      if (lifting) {
        // lift, the RRT path, the set-down.
        out.path = lift;
        out.lift_to = static_cast<int>(lift.size()) - 1;
        out.path.insert(out.path.end(), m.path.begin() + 1, m.path.end());
        const std::vector<Config>& down = downs[out.placement];
        out.down_from = static_cast<int>(out.path.size()) - 1;
        out.path.insert(out.path.end(), down.rbegin() + 1, down.rend());
      } else {
        out.path = std::move(m.path);
      }
      return out;
    }
  }
  return std::nullopt;
}

bool Primitives::transferStillValid(int oc, int grasp, const TransferPlan& t,
                                    const std::vector<int>& fut) {
  const MovableObject& obj = scene_.movables[oc];
  const int n = static_cast<int>(t.path.size());
  if (obj.motion || t.lift_to < 0 || t.down_from < t.lift_to || t.down_from >= n) return false;
  const Pose X_EO = obj.grasps[grasp].inverse();
  ScopedEntries carry(ws_.acm, ctx_.gripper, oc, AllowedCollisions::kIgnored);
  const std::vector<Config> lift(t.path.begin(), t.path.begin() + t.lift_to + 1);
  std::vector<Config> down(t.path.begin() + t.down_from, t.path.end());
  std::reverse(down.begin(), down.end());
  if (!liftValid(lift, oc, X_EO, fut) || !liftValid(down, oc, X_EO, fut)) return false;
  const std::vector<Config> middle(t.path.begin() + t.lift_to, t.path.begin() + t.down_from + 1);
  auto valid = [&](const Config& q) { return manipValid(q, oc, X_EO, fut, false); };
  for (const Config& q : middle)
    if (!valid(q)) return false;
  return between(middle, ctx_.held_weights, transitStep(), valid);
}

std::optional<std::vector<Config>> Primitives::planTransit(const Config& from, const Config& to,
                                                           const std::vector<int>& fut) {
  for (const Obstacles& set : obstacleSets(fut, -1)) {
    auto nav_valid = [&](const Config& q) { return navValid(q, set.movables); };
    double t_unused = 0;
    MotionResult n = plan(from, {to}, nav_valid, false, t_unused, {}, set.max_iterations);
    ws_.stats.t_N += t_unused;
    if (n.solved) return std::move(n.path);
  }
  return std::nullopt;
}

std::vector<int> Primitives::identifyBlockers(const std::vector<Config>& path, int held,
                                              const Pose& X_EO, const std::vector<int>& exclude,
                                              const NearRanges& near, double near_step_in) {
  std::vector<int> candidates;
  for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i)
    if (!contains(exclude, i) && i != held) candidates.push_back(i);
  std::vector<int> found;
  if (candidates.empty() || path.empty()) return found;
  // Carrying: the gripper overlaps the held object by design.
  ScopedEntries carry(ws_.acm, ctx_.gripper, held, AllowedCollisions::kIgnored);
  CollisionReport report;
  const auto collect = [&](const CollisionWorld& world, const RobotQuery& rq) {
    if (!world.robotInCollision(ws_.X_WL, rq, &report)) return;
    for (const auto& [a, b] : report.pairs)
      for (const BodyRef& body : {a, b})
        if (body.kind == BodyRef::Kind::Movable && body.index != held &&
            !contains(found, body.index) && contains(candidates, body.index))
          found.push_back(body.index);
  };
  const auto isNear = [&](int i) {
    for (const auto& [a, b] : near)
      if (i >= a && i <= b) return true;
    return false;
  };
  // Each segment at its resolution: near a grasp at the clearance's.
  const Config& w = held >= 0 ? ctx_.held_weights : ctx_.weights;
  const double near_step = near_step_in > 0.0
                               ? near_step_in
                               : std::max(1e-4, 2.0 * std::min(opt_.padding, opt_.grasp_clearance));
  for (std::size_t i = 0; i < path.size(); ++i) {
    const bool seg_near = i > 0 && isNear(static_cast<int>(i - 1)) && isNear(static_cast<int>(i));
    const bool here_near = isNear(static_cast<int>(i));
    int n = 1;
    Config d;
    if (i > 0) {
      d = path[i] - path[i - 1];
      const double disp = (w.array() * d.array().abs()).sum();
      n = std::max(1, static_cast<int>(std::ceil(disp / (seg_near ? near_step : opt_.check_step))));
    }
    for (int k = i > 0 ? 1 : 0; k <= (i > 0 ? n : 0); ++k) {
      const Config q = i > 0 ? Config(path[i - 1] + d * (static_cast<double>(k) / n)) : path[0];
      const bool at_near = (k == n || i == 0) ? here_near : seg_near;
      RobotQuery rq;
      rq.statics = false;
      rq.self = false;
      rq.all_contacts = true;
      rq.allowed = &ws_.acm;
      for (int c : candidates)
        if (!contains(found, c)) rq.movables.push_back(c);
      if (rq.movables.empty()) return found;
      ++ws_.stats.collision_checks;
      robot_.forwardKinematics(q, ws_.X_WL);
      if (at_near) {
        rq.links = &ctx_.arm_mask;
        collect(ws_.world, rq);
        rq.links = &ctx_.hand_mask;
        if (held >= 0) {
          rq.held = held;
          rq.X_EO = X_EO;
        }
        collect(ws_.near_world, rq);
        continue;
      }
      collect(ws_.world, rq);
      if (held >= 0) {
        rq.held = held;
        rq.X_EO =
            scene_.movables[held].motion ? X_EO : liftedGrasp(ws_.X_WL[robot_.endEffector()], X_EO);
        collect(ws_.world, rq);
      }
    }
  }
  return found;
}

void Primitives::addSweptVolumes(int object, int grasp, const std::vector<Config>& manipulate,
                                 const std::vector<Config>& navigate) {
  ScopedTimer timer(ws_.stats.t_sv);
  std::vector<SweptHull> hulls;
  const Pose X_EO = scene_.movables[object].grasps[grasp].inverse();
  const TriangleMesh held_hull_E = ctx_.artifacts.objects[object].hull.transformed(X_EO);
  if (opt_.discrete_swept_volume) {
    // The paper's C_V: the models at poses along the path (one pose each).
    for (const Config& q : densify(manipulate, true))
      ws_.sweeper.sweepPath({q}, &held_hull_E, hulls);
    for (const Config& q : densify(navigate, false)) ws_.sweeper.sweepPath({q}, nullptr, hulls);
  } else {
    if (!manipulate.empty()) ws_.sweeper.sweepPath(manipulate, &held_hull_E, hulls);
    if (!navigate.empty()) ws_.sweeper.sweepPath(navigate, nullptr, hulls);
  }
  ws_.cv.add(std::move(hulls));
}

// --- The blocking graph's geometry ---------------------------------------

std::vector<Access> Primitives::accessOptions(int oc, const Pose* goal, int attempt) {
  ScopedTimer timer(ws_.stats.t_grasp);
  const MovableObject& obj = scene_.movables[oc];
  const ObjectArtifacts& oa = ctx_.artifacts.objects[oc];
  const WorldState& state = ws_.state();
  const Pose& X_WO = state.X_WO[oc];
  const Pose I = Pose::Identity();
  const std::vector<int> self{oc};
  // The graph screens the straight moves at half the check step: what it
  // misses a motion finds later (and the graph learns).
  const double screen = 0.5 * opt_.check_step;
  std::vector<int> resting;
  if (state.unmoved(oc))
    for (int s : oa.supports)
      if (state.unmoved(s)) resting.push_back(s);
  std::vector<Access> out;
  for (int g = 0; g < static_cast<int>(obj.grasps.size()); ++g) {
    if (opt_.approach_prefilter && state.unmoved(oc) &&
        g < static_cast<int>(oa.initial_grasp_clear.size()) && !oa.initial_grasp_clear[g])
      continue;
    const Pose X_WG = X_WO * obj.grasps[g];
    const Pose X_EO = obj.grasps[g].inverse();
    static const bool debug = std::getenv("RSC_DEBUG_GRAPH") != nullptr;
    // One IK solution per grasp for a blocker (its way is rarely the only
    // one), all of them for the target; more on a later attempt.
    const int n_ik = (goal ? opt_.ik_solutions : 1) + std::max(0, attempt) * opt_.ik_solutions;
    const auto sols = ws_.ik->solveAll(X_WG, state.q, ws_.rng, n_ik);
    if (debug) std::fprintf(stderr, "access %s g%d: %zu IK\n", obj.name.c_str(), g, sols.size());
    for (const Config& q : sols) {
      if (ws_.timeUp()) return out;
      {
        ScopedEntries touch(ws_.acm, ctx_.gripper, oc, 0.0f);
        if (!nearValid(q, self)) {
          if (debug) std::fprintf(stderr, "  grasp invalid\n");
          continue;
        }
      }
      std::vector<Config> line = straightApproach(q, X_WG);
      if (!approachValid(line, {}, oc, true)) {
        if (debug) std::fprintf(stderr, "  approach invalid (%zu)\n", line.size());
        continue;
      }
      Access a;
      a.grasp = g;
      a.q = q;
      const int last = static_cast<int>(line.size()) - 1;
      a.blockers = identifyBlockers(line, -1, I, self, {{1, last}}, screen);
      a.approach = std::move(line);
      if (!obj.motion) {
        const std::vector<double> heights = liftHeights();
        a.lift = verticalLift(q, heights[0]);
        if (!a.lift.empty()) {
          for (int b : identifyBlockers(a.lift, oc, X_EO, {},
                                        {{0, static_cast<int>(a.lift.size()) - 1}}, screen))
            if (!contains(a.blockers, b)) a.blockers.push_back(b);
        }
      }
      for (int b : resting)
        if (!contains(a.blockers, b)) a.blockers.push_back(b);
      if (goal) {
        // The goal side: a grasp there with a valid set-down, and what stands
        // in the goal pose or in the arm's way there.
        const Pose X_WGg = *goal * obj.grasps[g];
        // The first IK solution there that passes (found one at a time).
        const bool found =
            ws_.ik
                ->firstAccepted(
                    X_WGg, q, ws_.rng, opt_.ik_solutions,
                    [&](const Config& qg) {
                      {
                        ScopedEntries touch(ws_.acm, ctx_.gripper, oc, 0.0f);
                        if (!nearValid(qg, self)) return false;
                      }
                      std::vector<Config> down;
                      if (!obj.motion) {
                        const std::vector<double> heights = liftHeights();
                        down = verticalLift(qg, heights[0]);
                      }
                      a.q_goal = qg;
                      const std::vector<Config> at{qg};
                      for (int b : identifyBlockers(
                               down.empty() ? at : down, oc, X_EO, {},
                               {{0, static_cast<int>(std::max<std::size_t>(1, down.size())) - 1}},
                               screen))
                        if (!contains(a.blockers, b)) a.blockers.push_back(b);
                      a.goal_down = std::move(down);
                      return true;
                    })
                .has_value();
        if (!found) continue;
        ObjectQuery oq;
        oq.statics = false;
        oq.all_contacts = true;
        for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i)
          if (i != oc) oq.movables.push_back(i);
        CollisionReport report;
        if (ws_.near_world.objectInCollision(oc, *goal, oq, &report))
          for (const auto& [x, y] : report.pairs)
            for (const BodyRef& body : {x, y})
              if (body.kind == BodyRef::Kind::Movable && body.index != oc &&
                  !contains(a.blockers, body.index))
                a.blockers.push_back(body.index);
      }
      std::sort(a.blockers.begin(), a.blockers.end());
      // One option per grasp and blocker set.
      bool same = false;
      for (const Access& b : out) same = same || (b.grasp == a.grasp && b.blockers == a.blockers);
      if (same) continue;
      // Nothing in the way: no other way can be better.
      const bool free = a.blockers.empty();
      out.push_back(std::move(a));
      if (free) return out;
    }
  }
  return out;
}

bool Primitives::accessBlockedBy(const Access& a, int oc, int other, const Pose* goal) {
  std::vector<int> exclude;
  for (int i = 0; i < static_cast<int>(scene_.movables.size()); ++i)
    if (i != other) exclude.push_back(i);
  const Pose I = Pose::Identity();
  const Pose X_EO = scene_.movables[oc].grasps[a.grasp].inverse();
  if (!identifyBlockers(a.approach, -1, I, exclude, {{1, static_cast<int>(a.approach.size()) - 1}})
           .empty())
    return true;
  if (!a.lift.empty() &&
      !identifyBlockers(a.lift, oc, X_EO, exclude, {{0, static_cast<int>(a.lift.size()) - 1}})
           .empty())
    return true;
  if (goal) {
    const std::vector<Config> at{a.q_goal};
    const std::vector<Config>& down = a.goal_down.empty() ? at : a.goal_down;
    if (!identifyBlockers(down, oc, X_EO, exclude, {{0, static_cast<int>(down.size()) - 1}})
             .empty())
      return true;
    ObjectQuery oq;
    oq.statics = false;
    oq.movables = {other};
    if (ws_.near_world.objectInCollision(oc, *goal, oq)) return true;
  }
  return false;
}

void Primitives::addAccessVolumes(int object, const Access& a) {
  ScopedTimer timer(ws_.stats.t_sv);
  std::vector<SweptHull> hulls;
  const Pose X_EO = scene_.movables[object].grasps[a.grasp].inverse();
  const TriangleMesh held_hull_E = ctx_.artifacts.objects[object].hull.transformed(X_EO);
  if (!a.approach.empty()) ws_.sweeper.sweepPath(a.approach, nullptr, hulls);
  if (!a.lift.empty()) ws_.sweeper.sweepPath(a.lift, &held_hull_E, hulls);
  if (!a.goal_down.empty())
    ws_.sweeper.sweepPath(a.goal_down, &held_hull_E, hulls);
  else if (a.q_goal.size() > 0)
    ws_.sweeper.sweepPath({a.q_goal}, &held_hull_E, hulls);
  ws_.cv.add(std::move(hulls));
}

}  // namespace rsc
