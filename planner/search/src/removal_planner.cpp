// The lazy planner of dense clutter (search.h: planByRemovals): the order of
// removals from the blocking graph, motion planning only along it.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "rsc/cache/artifacts.h"
#include "rsc/model/scene.h"
#include "rsc/search/blocking_graph.h"
#include "rsc/search/search.h"

namespace rsc {
namespace {

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// Repairs of the graph (blockers learnt from failed motions) per object
// before the planner gives up on it.
constexpr int kMaxRepairs = 3;
// IK solutions kept at the target's goal pose: which one can be set down
// from above is the transfer's to find.
constexpr int kGoalIkSolutions = 4;
// Moves taken back per run when an object cannot be moved after them (the
// last placement walled it in), before the planner gives up.
constexpr int kMaxBacktracks = 4;

class RemovalPlanner {
 public:
  RemovalPlanner(Workspace& ws, int target, const Pose& goal, bool sample_transits,
                 bool every_transit)
      : sample_transits_(sample_transits),
        every_transit_(every_transit),
        ws_(ws),
        prim_(ws),
        scene_(ws.context().scene),
        target_(target),
        goal_(goal),
        n_(static_cast<int>(scene_.movables.size())),
        access_(static_cast<std::size_t>(n_)),
        computed_(static_cast<std::size_t>(n_), 0),
        learnt_(static_cast<std::size_t>(n_)),
        repairs_(static_cast<std::size_t>(n_), 0),
        transit_(static_cast<std::size_t>(n_)),
        forbidden_(static_cast<std::size_t>(n_)) {}

  bool run(std::vector<PlanStep>& steps) {
    for (int iter = 0; iter < (4 + kMaxBacktracks) * n_ + 8; ++iter) {
      if (ws_.timeUp()) return false;
      ws_.beginRound();  // each order tried counts as a round
      BlockingGraph graph = buildGraph();
      const auto plan = planRemovals(graph, target_, ws_.rng);
      // RSC_DEBUG_GRAPH=1: the order and each outcome on stderr (for developers).
      static const bool debug = std::getenv("RSC_DEBUG_GRAPH") != nullptr;
      if (debug) {
        std::fprintf(stderr, "graph %.3fs:", ws_.elapsed());
        if (plan)
          for (int o : plan->order)
            std::fprintf(stderr, " %s", scene_.movables[static_cast<std::size_t>(o)].name.c_str());
        else
          std::fprintf(stderr, " no order");
        std::fprintf(stderr, "\n");
        if (!plan)
          for (int o = 0; o < n_; ++o) {
            if (!computed_[static_cast<std::size_t>(o)]) continue;
            std::fprintf(stderr,
                         "  %s:", scene_.movables[static_cast<std::size_t>(o)].name.c_str());
            for (const AccessOption& a : graph.options[static_cast<std::size_t>(o)]) {
              std::fprintf(stderr, " [g%d", a.grasp);
              for (int b : a.blockers)
                std::fprintf(stderr, " %s",
                             scene_.movables[static_cast<std::size_t>(b)].name.c_str());
              std::fprintf(stderr, "]");
            }
            std::fprintf(stderr, "\n");
          }
      }
      if (!plan) return false;
      ++ws_.stats.nodes;
      const int o = plan->order.front();
      // The corridors of the objects still to come, for the placement.
      ws_.cv.truncate(0);
      // The target's Manipulate to its goal, sampled once (C_V still empty).
      if (sample_transits_ && plan->order.size() > 1 && !carry_) {
        const Access& way = access_[static_cast<std::size_t>(target_)][static_cast<std::size_t>(
            graph
                .options[static_cast<std::size_t>(target_)]
                        [static_cast<std::size_t>(plan->option.back())]
                .tag)];
        carry_ = std::vector<Config>();
        carry_grasp_ = way.grasp;
        PlacementRequest at_goal;
        at_goal.obstacles = movedObjects();
        at_goal.poses.push_back(goal_);
        at_goal.free = false;
        at_goal.pose_ik_solutions = kGoalIkSolutions;
        const std::vector<PlacementGoal> goals =
            prim_.findPlacements(target_, way.grasp, way.q, at_goal);
        if (!goals.empty()) {
          const auto probe =
              prim_.planTransfer(target_, way.grasp, way.q, goals, at_goal.obstacles);
          if (probe) {
            carry_ = probe->path;
            // Kept for the target's own Manipulate at the end: the objects
            // put down meanwhile stay off its swept volume, so it is
            // often still valid then.
            carry_plan_ = *probe;
            carry_goal_ = goals[static_cast<std::size_t>(probe->placement)];
            carry_plan_->placement = 0;
            carry_q_ = way.q;
          }
        }
      }
      later_.clear();
      for (std::size_t k = 1; k < plan->order.size(); ++k) {
        const int p = plan->order[k];
        const Access& way = access_[static_cast<std::size_t>(p)][static_cast<std::size_t>(
            graph.options[static_cast<std::size_t>(p)][static_cast<std::size_t>(plan->option[k])]
                .tag)];
        later_.emplace_back(p, way);
        prim_.addAccessVolumes(p, way);
        // And the arm's way to the target: a path sampled once around what
        // stood then (the paper's C_V of a future Navigate).
        auto& transit = transit_[static_cast<std::size_t>(p)];
        // (The target's only, the others' ways being short and local, unless
        // every_transit: a first attempt found an object walled in by the
        // objects moved before it.)
        if (!sample_transits_ || (p != target_ && !every_transit_)) continue;
        if (!transit) {
          ws_.grasp_failures.clear();
          const auto probe = prim_.planGrasp(p, movedObjects(), {{way.grasp, way.q}});
          ws_.grasp_failures.clear();
          transit = probe
                        ? std::vector<Config>(probe->path.begin() + std::max(0, probe->retreat_to),
                                              probe->path.end())
                        : std::vector<Config>();
        }
        if (!transit->empty()) prim_.addSweptVolumes(p, way.grasp, {}, *transit);
        if (p == target_ && carry_ && !carry_->empty())
          prim_.addSweptVolumes(p, carry_grasp_, *carry_, {});
      }
      const int before = static_cast<int>(steps.size());
      // The chosen way first, then the others with nothing left in their way.
      std::vector<std::pair<int, Config>> preferred;
      const auto& ways = access_[static_cast<std::size_t>(o)];
      const int chosen =
          graph.options[static_cast<std::size_t>(o)][static_cast<std::size_t>(plan->option.front())]
              .tag;
      preferred.emplace_back(ways[static_cast<std::size_t>(chosen)].grasp,
                             ways[static_cast<std::size_t>(chosen)].q);
      for (std::size_t i = 0; i < ways.size(); ++i)
        if (static_cast<int>(i) != chosen && ways[i].blockers.empty())
          preferred.emplace_back(ways[i].grasp, ways[i].q);
      Checkpoint undo{
          o, static_cast<std::size_t>(before), ws_.state(), access_, computed_, learnt_, repairs_};
      const Outcome r = move(o, preferred, steps);
      if (debug)
        std::fprintf(stderr, "  %s: %s\n",
                     scene_.movables[static_cast<std::size_t>(o)].name.c_str(),
                     r == Outcome::Done     ? "done"
                     : r == Outcome::Moved  ? "moved"
                     : r == Outcome::Learnt ? "learnt"
                                            : "failed");
      if (r == Outcome::Done) return true;
      if (r == Outcome::Moved) {
        done_.push_back(std::move(undo));
        moved(o);
        continue;
      }
      steps.resize(static_cast<std::size_t>(before));
      if (r == Outcome::Failed) {
        if (done_.empty() || backtracks_ >= kMaxBacktracks || ws_.timeUp()) return false;
        takeBack(steps);
      }
      // Learnt: the graph is searched again.
    }
    return false;
  }

  // An object could not be reached even around the moved objects alone.
  bool walledIn() const { return walled_in_; }

 private:
  enum class Outcome { Moved, Done, Learnt, Failed };

  // What the planner knew before a move, to take the move back.
  struct Checkpoint {
    int object;
    std::size_t steps;
    WorldState state;
    std::vector<std::vector<Access>> access;
    std::vector<char> computed;
    std::vector<std::vector<int>> learnt;
    std::vector<int> repairs;
  };

  // The last move is taken back (its object back where it stood, what was
  // learnt since forgotten) and the place it was put is not used again for
  // that object: an object after it could not be moved, and a placement that
  // walls the arm in is the likeliest cause the graph cannot see.
  void takeBack(std::vector<PlanStep>& steps) {
    Checkpoint c = std::move(done_.back());
    done_.pop_back();
    ++backtracks_;
    forbidden_[static_cast<std::size_t>(c.object)].push_back(
        ws_.state().X_WO[static_cast<std::size_t>(c.object)].translation());
    steps.resize(c.steps);
    access_ = std::move(c.access);
    computed_ = std::move(c.computed);
    learnt_ = std::move(c.learnt);
    repairs_ = std::move(c.repairs);
    ws_.setState(std::move(c.state));
    walled_in_ = false;
    static const bool debug = std::getenv("RSC_DEBUG_GRAPH") != nullptr;
    if (debug)
      std::fprintf(stderr, "  took back %s\n",
                   scene_.movables[static_cast<std::size_t>(c.object)].name.c_str());
  }

  // Placements of o not near a place it was taken back from (within the
  // object's size), when any is left.
  void dropForbidden(int o, std::vector<PlacementGoal>& placements) const {
    const auto& bad = forbidden_[static_cast<std::size_t>(o)];
    if (bad.empty()) return;
    double size = 0.0;
    for (const Eigen::Vector3d& v : scene_.movables[static_cast<std::size_t>(o)].mesh.vertices)
      size = std::max(size, v.norm());
    std::vector<PlacementGoal> keep;
    for (const PlacementGoal& pg : placements) {
      bool near = false;
      for (const Eigen::Vector3d& p : bad)
        near = near || (pg.X_WO.translation() - p).norm() < 2.0 * size;
      if (!near) keep.push_back(pg);
    }
    if (!keep.empty()) placements = std::move(keep);
  }

  const Pose* goalOf(int o) const { return o == target_ ? &goal_ : nullptr; }

  const std::vector<Access>& access(int o) {
    if (!computed_[static_cast<std::size_t>(o)]) {
      // IK is sampled: no way at all is tried twice more, with more IK
      // solutions each time (the first one is the same every time), before
      // it counts.
      for (int k = 0; k < 3 && access_[static_cast<std::size_t>(o)].empty() && !ws_.timeUp(); ++k)
        access_[static_cast<std::size_t>(o)] = prim_.accessOptions(o, goalOf(o), k);
      computed_[static_cast<std::size_t>(o)] = 1;
    }
    return access_[static_cast<std::size_t>(o)];
  }

  // The options of every object the target may need, from the target out.
  BlockingGraph buildGraph() {
    BlockingGraph g;
    g.options.resize(static_cast<std::size_t>(n_));
    g.fixed.assign(static_cast<std::size_t>(n_), 0);
    const WorldState& state = ws_.state();
    for (int i = 0; i < n_; ++i) g.fixed[static_cast<std::size_t>(i)] = state.unmoved(i) ? 0 : 1;
    std::vector<char> seen(static_cast<std::size_t>(n_), 0);
    std::vector<int> queue{target_};
    seen[static_cast<std::size_t>(target_)] = 1;
    for (std::size_t k = 0; k < queue.size(); ++k) {
      const int o = queue[k];
      if (g.fixed[static_cast<std::size_t>(o)]) continue;
      const std::vector<Access>& opts = access(o);
      for (std::size_t i = 0; i < opts.size(); ++i) {
        AccessOption a;
        a.grasp = opts[i].grasp;
        a.tag = static_cast<int>(i);
        a.blockers = opts[i].blockers;
        for (int b : learnt_[static_cast<std::size_t>(o)])
          if (!contains(a.blockers, b)) a.blockers.push_back(b);
        for (int b : a.blockers)
          if (!seen[static_cast<std::size_t>(b)]) {
            seen[static_cast<std::size_t>(b)] = 1;
            queue.push_back(b);
          }
        g.options[static_cast<std::size_t>(o)].push_back(std::move(a));
      }
    }
    return g;
  }

  std::vector<int> movedObjects() const {
    std::vector<int> m;
    for (int i = 0; i < n_; ++i)
      if (!ws_.state().unmoved(i)) m.push_back(i);
    return m;
  }

  // The first new blocker of o (unmoved, not o, not the target: it moves
  // last) met on a path that ignored it: one at a time, since a path
  // planned through the objects meets more of them than are in the way.
  // The blocker learn() would take from `found`, -1 for none.
  int newBlocker(int o, const std::vector<int>& found) const {
    for (int b : found)
      if (b != o && b != target_ && ws_.state().unmoved(b) &&
          !contains(learnt_[static_cast<std::size_t>(o)], b))
        return b;
    return -1;
  }

  // Whether the graph still has an order once o waits for b.
  bool orderWith(int o, int b) {
    auto& l = learnt_[static_cast<std::size_t>(o)];
    l.push_back(b);
    const BlockingGraph graph = buildGraph();
    l.pop_back();
    std::mt19937_64 rng(static_cast<std::uint64_t>(o) * 1000003u + static_cast<std::uint64_t>(b));
    return planRemovals(graph, target_, rng).has_value();
  }

  Outcome learn(int o, const std::vector<int>& found) {
    for (int b : found)
      if (b != o && b != target_ && ws_.state().unmoved(b) &&
          !contains(learnt_[static_cast<std::size_t>(o)], b)) {
        learnt_[static_cast<std::size_t>(o)].push_back(b);
        ws_.blockers_seen.push_back(scene_.movables[static_cast<std::size_t>(b)].name);
        break;
      }
    // Nothing new: the RRT may find the way next time (a bounded number).
    if (++repairs_[static_cast<std::size_t>(o)] > kMaxRepairs) return Outcome::Failed;
    return Outcome::Learnt;
  }

  Outcome move(int o, const std::vector<std::pair<int, Config>>& preferred,
               std::vector<PlanStep>& steps) {
    static const bool debug = std::getenv("RSC_DEBUG_GRAPH") != nullptr;
    SearchCounters& counters = ws_.counters;
    std::vector<int> others;
    for (int i = 0; i < n_; ++i)
      if (i != o) others.push_back(i);
    const std::vector<int> fixed = movedObjects();
    // Each RRT among the world as it is now: an earlier failure with other
    // poses proves nothing.
    ws_.grasp_failures.clear();
    std::optional<GraspPlan> grasped;
    // The target by the way its Manipulate was sampled, while that is valid.
    const bool reuse = o == target_ && carry_plan_ &&
                       prim_.transferStillValid(o, carry_grasp_, *carry_plan_, others);
    if (reuse) grasped = prim_.planGrasp(o, others, {{carry_grasp_, carry_q_}}, true);
    if (!grasped) grasped = prim_.planGrasp(o, others, preferred);
    if (!grasped && debug) std::fprintf(stderr, "  grasp failed\n");
    if (!grasped) {
      // What stands in the way of a path around the moved objects alone,
      // from the grasp backwards (what stands nearest the object first).
      ws_.grasp_failures.clear();
      const auto probe = prim_.planGrasp(o, fixed);
      ws_.grasp_failures.clear();
      std::vector<int> found;
      if (probe) {
        const int skipped = std::max(0, probe->retreat_to);
        std::vector<Config> path(probe->path.begin() + skipped, probe->path.end());
        std::reverse(path.begin(), path.end());
        std::vector<int> exclude = fixed;
        exclude.push_back(o);
        found = prim_.identifyBlockers(
            path, -1, Pose::Identity(), exclude,
            {{0, static_cast<int>(path.size()) - 1 - (probe->approach_from - skipped)}});
      }
      // Two more RRTs before blaming the objects around it (a way into a
      // cleared corridor is a narrow passage), none for an object on the
      // way to the target when the probe's path meets an object the graph
      // did not know of and can still move first (in the way where an RRT
      // passes: the likelier cause, and cheap to learn). The target keeps
      // them: its way is the narrow one, and its time comes last.
      const int b = newBlocker(o, found);
      const bool learnable = b >= 0 && orderWith(o, b);
      const int retries = learnable && o != target_ ? 0 : 2;
      for (int retry = 0; retry < retries && !grasped && !ws_.timeUp(); ++retry) {
        ws_.grasp_failures.clear();
        grasped = prim_.planGrasp(o, others, preferred);
      }
      if (!grasped) {
        counters.fail(counters.grasp_fail, "grasp", o);
        ws_.grasp_failures.clear();
        // Not even around the moved objects alone: they stand in its way
        // (placed there before every way was known) or the RRT may still
        // find it. The first attempt gives up at once (the caller starts
        // again, every way sampled before anything is placed); the second
        // tries again within the repair bound.
        if (!probe && !every_transit_) {
          walled_in_ = true;
          return Outcome::Failed;
        }
        // A blocker that would leave the graph no order is not learnt (the
        // probe's path met it, the way need not): the RRTs try again.
        return learn(o, learnable ? found : std::vector<int>());
      }
    }
    const int grasp = grasped->grasp;
    const MovableObject& obj = scene_.movables[static_cast<std::size_t>(o)];
    const Pose X_EO = obj.grasps[static_cast<std::size_t>(grasp)].inverse();
    const bool target = o == target_;
    PlacementRequest request;
    request.obstacles = others;
    request.with_retreat = !target;
    if (target) {
      request.poses.push_back(goal_);
      request.free = false;
      request.pose_ik_solutions = kGoalIkSolutions;
    }
    std::vector<PlacementGoal> placements;
    std::optional<TransferPlan> transfer;
    if (reuse && grasp == carry_grasp_ && grasped->q == carry_q_) {
      placements.push_back(carry_goal_);
      transfer = carry_plan_;
      if (debug) std::fprintf(stderr, "  the sampled Manipulate still valid\n");
    } else {
      placements = prim_.findPlacements(o, grasp, grasped->q, request);
    }
    if (placements.empty() && !target && ws_.cv.size() > 0) {
      // Nothing off the corridors: anywhere (the later motions are planned
      // with it where it lands).
      ws_.cv.truncate(0);
      placements = prim_.findPlacements(o, grasp, grasped->q, request);
    }
    if (placements.empty()) {
      counters.fail(counters.place_fail, "placement", o);
      return Outcome::Failed;
    }
    if (!target) dropForbidden(o, placements);
    if (!target) {
      // Not where it would stand in the chosen way of an object still to
      // come (the exact test of the graph; the corridors are hulls of the
      // paths only), unless every placement would.
      std::vector<PlacementGoal> keep;
      for (const PlacementGoal& pg : placements) {
        const Workspace::ScopedObjectPose at(ws_, o, pg.X_WO);
        bool blocks = false;
        for (const auto& [p, way] : later_)
          if (p != o && prim_.accessBlockedBy(way, p, o, goalOf(p))) {
            blocks = true;
            break;
          }
        if (!blocks) keep.push_back(pg);
      }
      if (!keep.empty()) placements = std::move(keep);
    }
    if (debug) std::fprintf(stderr, "  %zu placement(s)\n", placements.size());
    if (!transfer) transfer = prim_.planTransfer(o, grasp, grasped->q, placements, others, true);
    if (!transfer && !ws_.timeUp())
      transfer = prim_.planTransfer(o, grasp, grasped->q, placements, others, true);
    if (!transfer) {
      if (debug) std::fprintf(stderr, "  manipulate failed\n");
      counters.fail(counters.manip_fail, "manipulate", o);
      const auto probe = prim_.planTransfer(o, grasp, grasped->q, placements, fixed);
      if (!probe && !every_transit_) {
        walled_in_ = true;
        return Outcome::Failed;
      }
      if (!probe) return learn(o, {});
      NearRanges near;
      if (probe->lift_to >= 0) near.push_back({0, probe->lift_to});
      if (probe->down_from >= 0)
        near.push_back({probe->down_from, static_cast<int>(probe->path.size()) - 1});
      std::vector<int> exclude = fixed;
      exclude.push_back(o);
      const std::vector<int> found = prim_.identifyBlockers(probe->path, o, X_EO, exclude, near);
      // Not a blocker that would leave the graph no order (as for a grasp).
      const int b = newBlocker(o, found);
      return learn(o, b >= 0 && !orderWith(o, b) ? std::vector<int>() : found);
    }
    const PlacementGoal& placed = placements[static_cast<std::size_t>(transfer->placement)];
    steps.push_back(PlanStep::navigate(grasped->path, grasped->retreat_to, grasped->approach_from));
    steps.push_back(PlanStep::manipulate(obj.name, grasp, transfer->path, placed.X_WO));
    WorldState s = ws_.state();
    s.X_WO[static_cast<std::size_t>(o)] = placed.X_WO;
    ++s.moves[static_cast<std::size_t>(o)];
    s.q = transfer->path.back();
    s.released = o;
    s.released_grasp = grasp;
    ws_.setState(std::move(s));
    return target ? Outcome::Done : Outcome::Moved;
  }

  // o left its place for a new one: out of every way it was in, and into
  // the ways of those it now stands in.
  void moved(int o) {
    for (int p = 0; p < n_; ++p) {
      if (!computed_[static_cast<std::size_t>(p)] || p == o) continue;
      for (Access& a : access_[static_cast<std::size_t>(p)]) {
        a.blockers.erase(std::remove(a.blockers.begin(), a.blockers.end(), o), a.blockers.end());
        if (prim_.accessBlockedBy(a, p, o, goalOf(p))) a.blockers.push_back(o);
      }
      auto& l = learnt_[static_cast<std::size_t>(p)];
      l.erase(std::remove(l.begin(), l.end(), o), l.end());
    }
  }

  const bool sample_transits_;
  const bool every_transit_;
  bool walled_in_ = false;
  Workspace& ws_;
  Primitives prim_;
  const Scene& scene_;
  const int target_;
  const Pose goal_;
  const int n_;
  // Per object: its ways (computed when first needed, kept while it has not
  // moved: what moves elsewhere is re-tested against them).
  std::vector<std::vector<Access>> access_;
  std::vector<char> computed_;
  std::vector<std::vector<int>> learnt_;
  std::vector<int> repairs_;
  std::vector<std::optional<std::vector<Config>>> transit_;  // per object, once sampled
  std::optional<std::vector<Config>> carry_;  // the target's Manipulate, once sampled
  // The moves of this run, for takeBack; per object, the places it was
  // taken back from.
  std::vector<Checkpoint> done_;
  std::vector<std::vector<Eigen::Vector3d>> forbidden_;
  int backtracks_ = 0;
  // The objects still to come after the one being moved, each with its way.
  std::vector<std::pair<int, Access>> later_;
  int carry_grasp_ = -1;
  // The target's Manipulate as sampled, from carry_q_ to carry_goal_.
  std::optional<TransferPlan> carry_plan_;
  PlacementGoal carry_goal_;
  Config carry_q_;
};

}  // namespace

bool planByRemovals(Workspace& ws, int target, const Pose& goal, std::vector<PlanStep>& steps,
                    bool sample_transits) {
  steps.clear();
  const WorldState start = ws.state();
  RemovalPlanner planner(ws, target, goal, sample_transits, false);
  bool ok = planner.run(steps);
  ws.cv.truncate(0);
  if (!ok && sample_transits && planner.walledIn() && !ws.timeUp()) {
    // Again from the start, a way to every object sampled before anything
    // is placed (the corridors then keep them reachable).
    steps.clear();
    ws.setState(start);
    RemovalPlanner again(ws, target, goal, true, true);
    ok = again.run(steps);
    ws.cv.truncate(0);
  }
  if (!ok) steps.clear();
  return ok;
}

}  // namespace rsc
