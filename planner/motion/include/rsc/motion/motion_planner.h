#pragma once
// Deterministic multi-goal RRT-Connect in joint space (paper Sec. VI-A, after
// [16], [17]), built on OMPL's RRTConnect. The start tree grows from the start
// and the goal tree from every valid goal at once; the first connection wins.
//
// Determinism: every random number comes from the caller's rng (one seed drawn
// for the sampler, one for shortcutting), and termination counts iterations,
// not seconds: the same request and rng state give the same path, bit for bit,
// on any machine. Only the wall-clock safety net (time_limit) can break this,
// and the result says when it fired.
//
// Metric: distances, the RRT range and `resolution` use the weighted Euclidean
// joint-space metric d(a, b) = sqrt(sum_i (w_i (a_i - b_i))^2), w = joint_weights
// (all ones by default). A motion a -> b is valid when the states
// a + (b - a) * k / n, k = 0..n, n = max(1, ceil(d(a, b) / resolution)), are all
// valid: consecutive checked states are at most `resolution` apart, so no
// joint moves more than resolution / w_i between checks. With spacing_weights
// the checked states are spaced in their metric instead, while distances, the
// RRT range and shortcutting keep joint_weights: a cost (a heavy mobile base)
// separate from the displacement bound the spacing must keep.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace rsc {

using StateValidityFn = std::function<bool(const Eigen::VectorXd&)>;

struct MotionRequest {
  Eigen::VectorXd start;
  // Multi-goal: reaching any one is success. Invalid goals (out of bounds or
  // !is_valid) are dropped first and reported in MotionResult::invalid_goals.
  std::vector<Eigen::VectorXd> goals;
  // Must be deterministic and thread-compatible with how planMotion is called.
  StateValidityFn is_valid;
  // Optional: the checks of one edge several states per call (issue 26,
  // point 4). Gets states in the order they are to be checked (an edge's
  // end first, then its interpolated states coarse to fine: bisection
  // order, so that a colliding edge fails early) and returns the index of
  // the first invalid one, count when all are valid; it must check
  // them in that order, stop at the first invalid one, and agree with
  // is_valid state by state. Verdicts, check counts and so plans are the
  // same as without it. Null: edges are checked one state per call.
  std::function<std::size_t(const Eigen::VectorXd* states, std::size_t count)> batch_valid;
  // Max step between checked states, in the weighted metric above.
  double resolution = 0.02;
  // Space checked states by the weighted L1 distance sum_i w_i |a_i - b_i|
  // instead (RRT distances stay Euclidean). With lever-arm weights this is
  // the bound on how far any point moves, so `resolution` can be that
  // displacement directly rather than displacement / sqrt(dof).
  bool l1_spacing = false;
  // Bounded effort: the call fails after this many RRT iterations (one random
  // sample and extension each).
  int max_iterations = 5000;
  // Wall-clock safety net only (seconds; <= 0: none). Normal termination is
  // by max_iterations, which does not depend on machine speed.
  double time_limit = 5.0;
  // Joint bounds of the planning space (finite; continuous joints need a
  // chosen finite range).
  Eigen::VectorXd lower, upper;
  // Per-joint metric weights (> 0); all ones when absent.
  std::optional<Eigen::VectorXd> joint_weights;
  // Per-joint weights (> 0) of the metric that spaces checked states (and
  // bounds a retraction's gap); joint_weights when absent.
  std::optional<Eigen::VectorXd> spacing_weights;
  // RRT extension length in the weighted metric; <= 0: OMPL's default (0.2 of
  // the space's diagonal).
  double range = 0.0;
  // Shortcut the raw RRT path (deterministically, with the same checks).
  bool simplify = true;
  // Try the straight line start -> goal (nearest goals first) before growing
  // any tree; counts as zero iterations.
  bool try_direct = true;
  // Optional retraction onto a constraint manifold (first-order retraction,
  // paper Eq. 4): when set, every sampled state and every interpolated state
  // (tree extensions, motion checks, shortcuts) is passed through it and is
  // rejected when it returns false. A constrained motion a -> b is valid when
  // its retracted states (spaced as above before retraction) are valid and
  // consecutive ones are at most 2 * resolution apart (a retraction that
  // jumps fails). The returned path is densified with those states, so that
  // its linear segments stay close to the manifold (consecutive waypoints at
  // most 2 * resolution apart). Start and goals must already be on it.
  std::function<bool(Eigen::VectorXd&)> project;
};

struct MotionResult {
  bool solved = false;
  // Waypoints, start first and the reached goal last (both exactly as given);
  // linear interpolation between consecutive waypoints is valid at resolution.
  std::vector<Eigen::VectorXd> path;
  // Index into MotionRequest::goals of the goal reached, -1 if none.
  int goal_index = -1;
  // Indices of goals dropped as invalid or out of bounds.
  std::vector<int> invalid_goals;
  // RRT iterations used (0 when the direct connection succeeded).
  int iterations = 0;
  double seconds = 0.0;
  // Calls of is_valid (the cost that dominates with real collision checks).
  long long validity_checks = 0;
  // Empty on success, else e.g. "start invalid", "all goals invalid",
  // "iteration limit 5000 reached", "time limit 5 s reached".
  std::string failure;
};

// Throws std::invalid_argument for a malformed request (sizes that disagree,
// non-finite or inverted bounds, non-positive resolution or weights, no
// is_valid). Planning failures are reported in the result.
MotionResult planMotion(const MotionRequest& request, std::mt19937_64& rng);

// True when every state a + (b - a) * k / n, k = 0..n, n = max(1, ceil(|b - a| /
// resolution)) (unweighted Euclidean), satisfies is_valid. Midpoints first, so
// that collisions are found early; the result does not depend on the order.
bool checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                 const StateValidityFn& is_valid, double resolution);

// The same in the weighted metric of MotionRequest::joint_weights (weights may
// be null for all ones).
bool checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                 const StateValidityFn& is_valid, double resolution,
                 const Eigen::VectorXd* joint_weights);

// Checks every segment of a path with checkMotion; returns the index of the
// first invalid segment (i: path[i] -> path[i + 1]), or -1 when all are valid.
int firstInvalidSegment(const std::vector<Eigen::VectorXd>& path, const StateValidityFn& is_valid,
                        double resolution, const Eigen::VectorXd* joint_weights = nullptr);

// OMPL's console output is off unless this is switched on (or the environment
// variable RSC_OMPL_DEBUG is set when the first plan is made).
void setOmplDebugOutput(bool on);

}  // namespace rsc
