// rsc_rounds.h: the RSC search of one sub-problem (RscSearch), the rounds
// over the goals of a request, the monotone obstruction and the failure
// message.
#include "rsc_rounds.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>

#include "rsc/cache/artifacts.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/planner/planner_support.h"

namespace rsc::rsc_rounds {
namespace {

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

std::vector<int> joined(std::vector<int> a, const std::vector<int>& b) {
  for (int x : b)
    if (!contains(a, x)) a.push_back(x);
  return a;
}

bool atPose(const Pose& a, const Pose& b) { return atGoalPose(a, b); }

// ResolveSpatialConstraints (paper Fig. 4) of one sub-problem: one sampling
// round, a depth-first search over the orderings of the blocking objects,
// each node built from the Primitives.
class RscSearch {
 public:
  RscSearch(Workspace& ws, const SubProblem& sub)
      : ws_(ws), prim_(ws), sub_(sub), scene_(ws.context().scene), opt_(ws.context().options) {
    for (int i = 0; i < static_cast<int>(sub.where.size()); ++i)
      if (sub.where[i] == Destination::Fixed) fixed_.push_back(i);
  }

  bool solve(std::vector<PlanStep>& out) { return node(sub_.target, {}, {}, nullptr, out); }

 private:
  // next_approach: the straight approach of the object moved after O_c
  // (pre-grasp -> grasp), null for the target.
  bool node(int oc, const std::vector<int>& past, const std::vector<int>& fut,
            const std::vector<Config>* next_approach, std::vector<PlanStep>& out);

  Workspace& ws_;
  Primitives prim_;
  const SubProblem& sub_;
  const Scene& scene_;
  const PlannerOptions& opt_;
  std::vector<int> fixed_;
};

bool RscSearch::node(int oc, const std::vector<int>& past, const std::vector<int>& fut,
                     const std::vector<Config>* next_approach, std::vector<PlanStep>& out) {
  if (ws_.timeUp()) return false;
  SearchCounters& counters = ws_.counters;
  if (opt_.max_nodes_per_round > 0 && ws_.nodes_this_round >= opt_.max_nodes_per_round) {
    ++counters.node_limit;
    return false;
  }
  ++ws_.nodes_this_round;
  ++ws_.stats.nodes;
  const MovableObject& obj = scene_.movables[oc];
  const ObjectArtifacts& oa = ws_.context().artifacts.objects[oc];
  const WorldState& state = ws_.state();

  // An object resting on O_c must move before it (Sec. VII): never after,
  // and never when it may not move at all. The stacking is the start's.
  std::vector<int> resting;
  if (state.unmoved(oc))
    for (int s : oa.supports)
      if (state.unmoved(s)) resting.push_back(s);
  for (int s : resting)
    if (contains(fut, s) || contains(fixed_, s)) {
      counters.fail(counters.stack_fail, "support order", oc);
      return false;
    }
  // Paths are planned among O_FUT and what never moves.
  const std::vector<int> obstacles = joined(fut, fixed_);

  // Fig. 4, line 1: PlanGrasp from the robot's start.
  const auto grasped = prim_.planGrasp(oc, obstacles);
  if (!grasped) {
    counters.fail(counters.grasp_fail, "grasp", oc);
    return false;
  }
  const Config& r_t = grasped->q;
  const int grasp = grasped->grasp;
  const Pose X_EO = obj.grasps[grasp].inverse();

  // Line 2: FindPlacements.
  const bool target = oc == sub_.target;
  PlacementRequest request;
  request.obstacles = obstacles;
  request.with_retreat = next_approach != nullptr || (target && sub_.retreat_at_end);
  const Destination where = target ? Destination::GoalOnly : sub_.where[oc];
  if (where == Destination::GoalOnly || where == Destination::GoalFirst)
    request.poses.push_back(sub_.goal[oc]);
  request.free = where != Destination::GoalOnly;
  const std::vector<PlacementGoal> placements = prim_.findPlacements(oc, grasp, r_t, request);
  if (placements.empty()) {
    counters.fail(counters.place_fail, "placement", oc);
    return false;
  }

  // Line 3: PlanManipulation, multi-goal over the placements.
  const auto transfer = prim_.planTransfer(oc, grasp, r_t, placements, obstacles);
  if (!transfer) {
    counters.fail(counters.manip_fail, "manipulate", oc);
    for (const auto& p : placements)
      if (p.candidate >= 0) ++ws_.penalty[oc][p.candidate];
    return false;
  }
  const PlacementGoal& placed = placements[transfer->placement];

  // Line 4-5: O_FUT gets O_c; PlanNavigation to the next object's grasp.
  std::vector<int> fut2 = fut;
  fut2.push_back(oc);
  const std::vector<int> obstacles2 = joined(fut2, fixed_);
  // The Navigate: the straight retreat from the placement, an RRT path from
  // its end to the next object's pre-grasp, and that object's straight
  // approach. The target's retreat, when a sub-problem follows, belongs to
  // that one's first Navigate, but its swept volume is a constraint here.
  std::vector<Config> nav_path;
  int nav_retreat_to = -1, nav_approach_from = -1;
  if (next_approach) {
    const auto transit = [&] {
      const Workspace::ScopedObjectPose at(ws_, oc, placed.X_WO);
      return prim_.planTransit(placed.retreat.back(), next_approach->front(), obstacles2);
    }();
    if (!transit) {
      counters.fail(counters.nav_fail, "navigate", oc);
      if (placed.candidate >= 0) ++ws_.penalty[oc][placed.candidate];
      return false;
    }
    nav_path = placed.retreat;
    nav_retreat_to = static_cast<int>(nav_path.size()) - 1;
    nav_path.insert(nav_path.end(), transit->begin() + 1, transit->end());
    nav_approach_from = static_cast<int>(nav_path.size()) - 1;
    nav_path.insert(nav_path.end(), next_approach->begin() + 1, next_approach->end());
  }
  const std::vector<Config>& after = next_approach ? nav_path : placed.retreat;

  // Line 6: C_V gets the swept volumes of both paths.
  const std::size_t cv_size = ws_.cv.size();
  prim_.addSweptVolumes(oc, grasp, transfer->path, after);

  // Line 7: objects blocking either path where they stand, with exact
  // geometry; the objects resting on O_c too.
  const std::vector<int> exclude = joined(fut2, fixed_);
  std::vector<int> past2 = past;
  auto addBlockers = [&](const std::vector<int>& b) {
    for (int x : b)
      if (!contains(past2, x)) {
        past2.push_back(x);
        ws_.blockers_seen.push_back(scene_.movables[x].name);
      }
  };
  NearRanges lift_near;
  if (transfer->lift_to >= 0) lift_near.push_back({0, transfer->lift_to});
  if (transfer->down_from >= 0)
    lift_near.push_back({transfer->down_from, static_cast<int>(transfer->path.size()) - 1});
  addBlockers(prim_.identifyBlockers(transfer->path, oc, X_EO, exclude, lift_near));
  const NearRanges after_near =
      next_approach
          ? NearRanges{{0, nav_retreat_to}, {nav_approach_from, static_cast<int>(after.size()) - 1}}
          : NearRanges{{0, static_cast<int>(after.size()) - 1}};
  if (!after.empty())
    addBlockers(prim_.identifyBlockers(after, -1, Pose::Identity(), exclude, after_near));
  addBlockers(resting);

  std::vector<PlanStep> mine;
  mine.push_back(PlanStep::manipulate(obj.name, grasp, transfer->path, placed.X_WO));
  if (!nav_path.empty())
    mine.push_back(PlanStep::navigate(nav_path, nav_retreat_to, nav_approach_from));

  // Line 8: nothing left to resolve, but the first Navigate from the start
  // must be clear as well.
  if (past2.empty()) {
    // Its retreat from the object just released is valid among everything
    // already (the gripper touching that object, as it may).
    const auto& path = grasped->path;
    const std::vector<Config> after_retreat(path.begin() + std::max(0, grasped->retreat_to),
                                            path.end());
    const int skipped = std::max(0, grasped->retreat_to);
    const NearRanges first_near{
        {grasped->approach_from - skipped, static_cast<int>(after_retreat.size()) - 1}};
    const std::vector<int> first =
        prim_.identifyBlockers(after_retreat, -1, Pose::Identity(), exclude, first_near);
    if (first.empty()) {
      out.push_back(PlanStep::navigate(grasped->path, grasped->retreat_to, grasped->approach_from));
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
    if (ws_.timeUp()) break;
  }
  ws_.cv.truncate(cv_size);
  if (placed.candidate >= 0) ++ws_.penalty[oc][placed.candidate];
  return false;
}

// The world after `steps` (from `state`): objects where their Manipulate
// steps put them, the robot at the last waypoint, the last carried object
// just released.
WorldState applied(WorldState state, const Scene& scene, const std::vector<PlanStep>& steps) {
  for (const PlanStep& s : steps) {
    if (!s.path.empty()) state.q = s.path.back();
    if (s.op != PlanStep::Op::Manipulate) continue;
    const int i = scene.movableIndex(s.object);
    state.X_WO[i] = s.final_pose;
    ++state.moves[i];
    state.released = i;
    state.released_grasp = s.grasp;
  }
  return state;
}

}  // namespace

// What makes monotone planning (each object moved at most once, so a goal
// object straight to its goal) impossible, from where the objects stand:
// a goal pose that another goal object's goal pose overlaps (impossible
// for every planner: `all`), one where a goal object already at its goal
// stands, or a cycle of goal objects each standing in the next one's goal
// pose. Empty when none.

Obstruction monotoneObstruction(Workspace& ws, const PlanRequest& request) {
  const int k = static_cast<int>(request.goals.size());
  if (k < 2) return {};  // one goal object goes straight to its goal
  const Scene& scene = ws.context().scene;
  const WorldState& state = ws.state();
  CollisionWorld& world = ws.exactWorld();
  AllowedCollisions acm = world.allowed();
  const int n = static_cast<int>(scene.movables.size());
  // Objects resting against each other (zero gap) are not in each other's way.
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      acm.set({BodyRef::Kind::Movable, a}, {BodyRef::Kind::Movable, b},
              static_cast<float>(AllowedCollisions::kContactDepth));
  // `other` at X_WO_other (for this query only).
  const auto overlaps = [&](int object, const Pose& X_WO, int other, const Pose& X_WO_other) {
    ObjectQuery oq;
    oq.statics = false;
    oq.movables = {other};
    oq.object_poses = {{other, X_WO_other}};
    oq.allowed = &acm;
    return world.objectInCollision(object, X_WO, oq);
  };
  const auto name = [&](int i) { return "'" + scene.movables[i].name + "'"; };
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const PlanGoal &ga = request.goals[a], &gb = request.goals[b];
      const bool hit = overlaps(ga.object, ga.X_WO, gb.object, gb.X_WO);
      if (hit)
        return {"the goal poses of " + name(ga.object) + " and " + name(gb.object) + " overlap",
                true};
    }
  // h -> g: goal object h stands in g's goal pose, so h moves before g.
  std::vector<std::vector<int>> before(k);
  for (int g = 0; g < k; ++g) {
    const PlanGoal& goal = request.goals[g];
    if (atPose(state.X_WO[goal.object], goal.X_WO)) continue;
    for (int h = 0; h < k; ++h) {
      const int other = request.goals[h].object;
      if (h == g || !overlaps(goal.object, goal.X_WO, other, world.objectPose(other))) continue;
      if (atPose(state.X_WO[other], request.goals[h].X_WO))
        return {name(other) + ", already at its goal, stands in the goal pose of " +
                name(goal.object) + ": one of them must move twice"};
      before[g].push_back(h);
    }
  }
  // A cycle in `before`, by depth-first search.
  std::vector<int> mark(k, 0), stack;
  std::vector<int> cycle;
  std::function<bool(int)> dfs = [&](int g) {
    mark[g] = 1;
    stack.push_back(g);
    for (int h : before[g]) {
      if (mark[h] == 1) {
        cycle.assign(std::find(stack.begin(), stack.end(), h), stack.end());
        return true;
      }
      if (mark[h] == 0 && dfs(h)) return true;
    }
    stack.pop_back();
    mark[g] = 2;
    return false;
  };
  for (int g = 0; g < k && cycle.empty(); ++g)
    if (mark[g] == 0) dfs(g);
  if (cycle.empty()) return {};
  // cycle[i+1] stands in the goal pose of cycle[i].
  std::string what, names;
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    const int g = request.goals[cycle[i]].object;
    const int h = request.goals[cycle[(i + 1) % cycle.size()]].object;
    what += std::string(i ? ", " : "") + name(h) + " stands in the goal pose of " + name(g);
    names += name(g) + " -> ";
  }
  names += name(request.goals[cycle.front()].object);
  return {what + " (cycle " + names +
          "): each must move before the other, so one of them must be moved twice"};
}

Rounds::Rounds(const PlanRequest& request, Workspace& ws, bool buffers)
    : request_(request),
      ws_(ws),
      scene_(ws.context().scene),
      buffers_(buffers),
      start_(ws.state()) {
  std::vector<int> pending;
  for (int k = 0; k < static_cast<int>(request.goals.size()); ++k)
    if (!reached(start_, k)) pending.push_back(k);
  // Every order of up to 5 goals in turn (lexicographic); more goals
  // rotate through the request's order.
  if (pending.size() <= 5) {
    std::vector<int> p = pending;
    do orders_.push_back(p);
    while (std::next_permutation(p.begin(), p.end()));
  } else {
    for (std::size_t r = 0; r < pending.size(); ++r) {
      std::vector<int> p = pending;
      std::rotate(p.begin(), p.begin() + static_cast<long>(r), p.end());
      orders_.push_back(p);
    }
  }
}

bool Rounds::run(std::vector<PlanStep>& steps) {
  if (orders_.front().empty()) return true;  // every goal reached at the start
  const int max_rounds = ws_.context().options.max_rounds;
  int idle_rounds = 0;
  std::size_t round = 0;
  while (!ws_.timeUp()) {
    if (max_rounds > 0 && round >= static_cast<std::size_t>(max_rounds)) {
      out_of_rounds_ = true;
      break;
    }
    ws_.beginRound();
    const int rrt_before = ws_.stats.rrt_calls;
    steps.clear();
    if (sequence(orders_[round++ % orders_.size()], steps)) return true;
    idle_rounds = ws_.stats.rrt_calls == rrt_before ? idle_rounds + 1 : 0;
    if (idle_rounds >= kMaxIdleRounds) {
      stuck_ = true;
      break;
    }
  }
  return false;
}

bool Rounds::reached(const WorldState& s, int k) const {
  const PlanGoal& g = request_.goals[k];
  return atPose(s.X_WO[g.object], g.X_WO);
}

SubProblem Rounds::subProblem(int k, const std::vector<int>& pending, bool disturb) const {
  const WorldState& s = ws_.state();
  const int n = static_cast<int>(scene_.movables.size());
  SubProblem sub;
  sub.target = request_.goals[k].object;
  sub.where.assign(n, Destination::Free);
  sub.goal.assign(n, Pose::Identity());
  for (int j = 0; j < static_cast<int>(request_.goals.size()); ++j) {
    const int i = request_.goals[j].object;
    sub.goal[i] = request_.goals[j].X_WO;
    if (i == sub.target) continue;
    if (reached(s, j))
      sub.where[i] = disturb ? Destination::Free : Destination::Fixed;
    else
      sub.where[i] = buffers_ ? Destination::GoalFirst : Destination::GoalOnly;
  }
  // Monotone: what has moved once stays.
  if (!buffers_)
    for (int i = 0; i < n; ++i)
      if (i != sub.target && !s.unmoved(i)) sub.where[i] = Destination::Fixed;
  sub.retreat_at_end = pending.size() > 1;
  return sub;
}

bool Rounds::subSearch(const SubProblem& sub, std::vector<PlanStep>& part) {
  ws_.nodes_this_round = 0;
  ws_.grasp_failures.clear();
  ws_.cv.truncate(0);
  part.clear();
  RscSearch search(ws_, sub);
  return search.solve(part);
}

bool Rounds::sequence(const std::vector<int>& order, std::vector<PlanStep>& steps) {
  ws_.setState(start_);
  std::vector<int> pending = order;
  // Each goal once, and again for each time it was disturbed: a bound on
  // the sub-searches of a round.
  const int max_subs = 2 * static_cast<int>(request_.goals.size()) + 2;
  for (int subs = 0; !pending.empty(); ++subs) {
    if (subs >= max_subs || ws_.timeUp()) return false;
    const int k = pending.front();
    std::vector<PlanStep> part;
    bool solved = subSearch(subProblem(k, pending, false), part);
    // Goals reached so far are kept; only when that fails may they move
    // (and then they are reached again later).
    if (!solved && buffers_ && !ws_.timeUp()) {
      bool any_reached = false;
      for (int j = 0; j < static_cast<int>(request_.goals.size()); ++j)
        any_reached = any_reached || (j != k && reached(ws_.state(), j));
      if (any_reached) solved = subSearch(subProblem(k, pending, true), part);
    }
    if (!solved) return false;
    ws_.setState(applied(ws_.state(), scene_, part));
    for (auto& s : part) steps.push_back(std::move(s));
    // Still to do: the pending ones not reached, in order, then any that
    // this sub-search disturbed.
    std::vector<int> next;
    for (int j : pending)
      if (!reached(ws_.state(), j)) next.push_back(j);
    for (int j = 0; j < static_cast<int>(request_.goals.size()); ++j)
      if (!reached(ws_.state(), j) && !contains(next, j)) next.push_back(j);
    pending = std::move(next);
  }
  return true;
}

PlanResult failedResult(const PlanRequest& request, Workspace& ws, const Rounds& rounds,
                        const std::string& prefix) {
  const Scene& scene = ws.context().scene;
  const bool cancelled = ws.cancelled();
  const bool stuck = rounds.stuck();
  const bool out_of_rounds = !cancelled && !stuck && rounds.outOfRounds();
  PlanResult result = resultOf(ws, cancelled       ? PlanStatus::Cancelled
                                   : stuck         ? PlanStatus::Infeasible
                                   : out_of_rounds ? PlanStatus::EffortLimit
                                                   : PlanStatus::TimeLimit);
  const PlanStats& stats = ws.stats;
  const SearchCounters& counters = ws.counters;
  const double time_limit = ws.context().options.time_limit;
  std::ostringstream msg;
  msg << prefix;
  if (cancelled) msg << "cancelled by the caller after " << stats.t_total << " s; ";
  if (stuck)
    msg << "the search cannot progress: " << kMaxIdleRounds
        << " sampling rounds in a row found no valid goal configuration to plan a path to; ";
  if (stuck || cancelled)
    msg << "stopped";
  else if (out_of_rounds)
    msg << "round budget (max_rounds " << ws.context().options.max_rounds << ") used up";
  else
    msg << "time limit " << time_limit << " s reached";
  msg << " after " << stats.rounds << " sampling round(s), " << stats.nodes << " RSC node(s), "
      << stats.rrt_calls << " RRT call(s); failures: grasp " << counters.grasp_fail
      << ", placement " << counters.place_fail << ", manipulate " << counters.manip_fail
      << ", navigate " << counters.nav_fail;
  if (counters.stack_fail) msg << ", support order " << counters.stack_fail;
  if (counters.node_limit) msg << ", node limit " << counters.node_limit;
  std::vector<std::string> uniq = ws.blockers_seen;
  std::sort(uniq.begin(), uniq.end());
  uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
  if (!uniq.empty()) {
    msg << "; blocking objects found:";
    for (const auto& b : uniq) msg << " " << b;
  }
  // The step that failed most, and on which objects.
  const std::pair<const std::string, std::map<int, int>>* worst = nullptr;
  int worst_count = 0;
  for (const auto& entry : counters.by_object) {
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
      msg << (first ? "" : ", ") << "'" << scene.movables[o].name << "' " << c;
      first = false;
    }
    msg << ")";
  }
  if (request.goals.size() == 1 && stats.nodes > 0 && counters.grasp_fail == stats.nodes)
    msg << "; the goal object '" << scene.movables[request.goals.front().object].name
        << "' could never be grasped from the start configuration";
  result.message = msg.str();
  return result;
}

// One goal not reached yet: the lazy planner of the blocking graph first
// (options.blocking_graph); the world back at the request's start when it
// fails.
bool tryRemovals(const PlanRequest& request, Workspace& ws, std::vector<PlanStep>& steps) {
  if (!ws.context().options.blocking_graph || request.goals.size() != 1) return false;
  const PlanGoal& g = request.goals.front();
  if (atPose(ws.state().X_WO[g.object], g.X_WO)) return false;
  // At most half the time: the rounds, which can do what the graph cannot
  // (an object that blocks only where an RRT happens to pass), get the rest.
  const double limit = ws.context().options.time_limit;
  ws.setDeadline(limit / 2);
  const bool solved = planByRemovals(ws, g.object, g.X_WO, steps);
  ws.setDeadline(limit);
  if (solved) return true;
  ws.setState(WorldState::initial(ws.context().scene, &request.start));
  return false;
}

}  // namespace rsc::rsc_rounds
