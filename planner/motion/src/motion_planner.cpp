// Deterministic multi-goal RRT-Connect over OMPL 1.5 (paper Sec. VI-A).
//
// Where OMPL draws random numbers and how each is made deterministic here:
// - RRTConnect samples through si->allocStateSampler(): the state space gets a
//   sampler allocator whose samplers draw from a std::mt19937_64 seeded from
//   the caller's rng (RRTConnect's own rng_ member is never used by solve()).
// - The default nearest-neighbour structure (GNAT) picks pivots with an
//   ompl::RNG seeded from a process-global generator; exact queries make that
//   irrelevant except for ties, so a linear scan (first minimum wins) is used
//   instead: no randomness at all.
// - ompl::geometric::PathSimplifier draws from an RNG it owns; it is replaced
//   by the shortcutting below, driven by a second seed from the caller's rng.
// Termination counts RRT iterations (= uniform samples), never seconds.
#include "rsc/motion/motion_planner.h"

#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <mutex>
#include <queue>
#include <stdexcept>
#include <utility>

namespace rsc {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// ---------------------------------------------------------------------------
// Shared arithmetic: the planner, its motion validator and the independent
// re-check must interpolate and count segments bit-identically.

double weightedDistance(const double* a, const double* b, const double* w, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = (a[i] - b[i]) * (w ? w[i] : 1.0);
    s += d * d;
  }
  return std::sqrt(s);
}

// Number of sub-segments so that consecutive checked states are at most
// `resolution` apart; 1 for a zero-length or non-finite motion (whose end
// state then decides).
unsigned int segmentCount(double distance, double resolution) {
  if (!std::isfinite(distance) || distance <= 0.0) return 1;
  // Guards the conversion below; no sane request comes near it.
  constexpr double kMaxSegments = 1e8;
  const double n = std::ceil(distance / resolution);
  return static_cast<unsigned int>(std::clamp(n, 1.0, kMaxSegments));
}

void lerp(const double* a, const double* b, double t, double* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = a[i] + (b[i] - a[i]) * t;
}

// Visits k = 1..n-1 midpoint-first (as OMPL's DiscreteMotionValidator does);
// stops at the first k for which visit(k) is false.
template <typename Visit>
bool bisectionOrder(unsigned int n, Visit&& visit) {
  if (n < 2) return true;
  std::queue<std::pair<unsigned int, unsigned int>> pos;
  pos.emplace(1u, n - 1);
  while (!pos.empty()) {
    const auto [lo, hi] = pos.front();
    pos.pop();
    const unsigned int mid = lo + (hi - lo) / 2;
    if (!visit(mid)) return false;
    if (lo < mid) pos.emplace(lo, mid - 1);
    if (mid < hi) pos.emplace(mid + 1, hi);
  }
  return true;
}

// Uniform in [0, 1) from the top 53 bits (identical on every standard library).
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// splitmix64: decorrelates the per-sampler seeds derived from one seed.
std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string formatSeconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

// ---------------------------------------------------------------------------
// One planning problem: bounds, metric, validity, projection, counters.

class Problem {
 public:
  Problem(const MotionRequest& r)
      : dim_(static_cast<int>(r.start.size())),
        lower_(r.lower),
        upper_(r.upper),
        weights_(r.joint_weights ? *r.joint_weights : Eigen::VectorXd::Ones(dim_)),
        spacing_(r.spacing_weights ? *r.spacing_weights : weights_),
        resolution_(r.resolution),
        l1_spacing_(r.l1_spacing),
        user_valid_(r.is_valid),
        batch_valid_(r.batch_valid),
        project_(r.project),
        scratch_(dim_) {}

  int dim() const { return dim_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& weights() const { return weights_; }
  double resolution() const { return resolution_; }
  bool constrained() const { return static_cast<bool>(project_); }

  double distance(const double* a, const double* b) const {
    return weightedDistance(a, b, weights_.data(), dim_);
  }
  double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return distance(a.data(), b.data());
  }

  // Finite, within bounds, and valid for the caller.
  bool valid(const double* x) const {
    for (int i = 0; i < dim_; ++i) {
      // Written so that NaN fails.
      if (!(x[i] >= lower_[i] && x[i] <= upper_[i])) return false;
    }
    scratch_ = Eigen::Map<const Eigen::VectorXd>(x, dim_);
    ++validity_checks_;
    return user_valid_(scratch_);
  }
  bool valid(const Eigen::VectorXd& x) const { return valid(x.data()); }

  // In place; a failed projection leaves NaN, which no validity check accepts.
  void retract(double* x) const {
    if (!project_) return;
    scratch_ = Eigen::Map<const Eigen::VectorXd>(x, dim_);
    if (project_(scratch_) && scratch_.size() == dim_ && scratch_.allFinite()) {
      Eigen::Map<Eigen::VectorXd>(x, dim_) = scratch_;
    } else {
      std::fill(x, x + dim_, std::numeric_limits<double>::quiet_NaN());
    }
  }

  // Linear interpolation, then retraction when constrained (paper Eq. 4).
  void interpolate(const double* a, const double* b, double t, double* out) const {
    lerp(a, b, t, out, dim_);
    retract(out);
  }
  Eigen::VectorXd interpolate(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double t) const {
    Eigen::VectorXd out(dim_);
    interpolate(a.data(), b.data(), t, out.data());
    return out;
  }

  // In the spacing metric (spacing_weights, else the distance's weights).
  unsigned int segments(const double* a, const double* b) const {
    return segmentCount(l1_spacing_ ? l1Distance(a, b) : spacingDistance(a, b), resolution_);
  }
  double l1Distance(const double* a, const double* b) const {
    double s = 0.0;
    for (int i = 0; i < dim_; ++i) s += std::abs(a[i] - b[i]) * spacing_[i];
    return s;
  }
  double spacingDistance(const double* a, const double* b) const {
    return weightedDistance(a, b, spacing_.data(), dim_);
  }

  // States of an edge per batch_valid call: b and the coarsest states
  // first, so that most colliding edges fail in their first call.
  static constexpr std::size_t kEdgeBatch = 8;

  // The first `count` states of batch_ through batch_valid, as valid() would
  // check them one by one (bounds first, then the caller; counted alike).
  bool validBatch(std::size_t count) const {
    std::size_t in_bounds = 0;
    for (; in_bounds < count; ++in_bounds) {
      const double* x = batch_[in_bounds].data();
      bool ok = true;
      for (int i = 0; i < dim_ && ok; ++i) ok = x[i] >= lower_[i] && x[i] <= upper_[i];
      if (!ok) break;
    }
    if (in_bounds == 0) return count == 0;
    const std::size_t first_invalid = std::min(batch_valid_(batch_.data(), in_bounds), in_bounds);
    validity_checks_ += static_cast<long long>(std::min(first_invalid + 1, in_bounds));
    return first_invalid == in_bounds && in_bounds == count;
  }

  // motionValid's unconstrained check through batch_valid: the same states
  // in the same order (b, then bisection order), kEdgeBatch per call.
  bool batchedMotionValid(const double* a, const double* b) const {
    const unsigned int n = segments(a, b);
    if (batch_.size() < kEdgeBatch) batch_.resize(kEdgeBatch, Eigen::VectorXd(dim_));
    std::size_t count = 0;
    batch_[count++] = Eigen::Map<const Eigen::VectorXd>(b, dim_);
    bool ok = true;
    bisectionOrder(n, [&](unsigned int k) {
      if (count == kEdgeBatch) {
        ok = validBatch(count);
        count = 0;
        if (!ok) return false;
      }
      batch_[count].resize(dim_);
      interpolate(a, b, static_cast<double>(k) / static_cast<double>(n), batch_[count].data());
      ++count;
      return true;
    });
    return ok && validBatch(count);
  }

  // Motion a -> b with `a` assumed valid: b and every interpolated state.
  bool motionValid(const double* a, const double* b) const {
    if (!constrained() && batch_valid_) return batchedMotionValid(a, b);
    if (!valid(b)) return false;
    const unsigned int n = segments(a, b);
    Eigen::VectorXd x(dim_);
    if (!constrained()) {
      return bisectionOrder(n, [&](unsigned int k) {
        interpolate(a, b, static_cast<double>(k) / static_cast<double>(n), x.data());
        return valid(x);
      });
    }
    // Retracted states in order: a retraction can jump (to the other side of
    // a circle, say) while every state on its own is valid; a gap between
    // consecutive states far above the resolution gives that away.
    Eigen::VectorXd prev = Eigen::Map<const Eigen::VectorXd>(a, dim_);
    for (unsigned int k = 1; k <= n; ++k) {
      if (k < n) {
        interpolate(a, b, static_cast<double>(k) / static_cast<double>(n), x.data());
        if (!valid(x)) return false;
      } else {
        x = Eigen::Map<const Eigen::VectorXd>(b, dim_);
      }
      if (!(spacingDistance(prev.data(), x.data()) <= kMaxRetractionGap * resolution_))
        return false;
      prev = x;
    }
    return true;
  }
  bool motionValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return motionValid(a.data(), b.data());
  }

  // Largest gap between consecutive retracted states of a valid motion, in
  // resolutions (the retraction stretches the spacing of a chord).
  static constexpr double kMaxRetractionGap = 2.0;

  long long validityChecks() const { return validity_checks_; }

  // RRT iterations: RRTConnect draws exactly one uniform sample per iteration.
  long long samples = 0;

 private:
  int dim_;
  Eigen::VectorXd lower_, upper_, weights_, spacing_;
  double resolution_;
  bool l1_spacing_ = false;
  const StateValidityFn& user_valid_;
  const std::function<std::size_t(const Eigen::VectorXd*, std::size_t)>& batch_valid_;
  const std::function<bool(Eigen::VectorXd&)>& project_;
  // The states of the batch being gathered (batchedMotionValid).
  mutable std::vector<Eigen::VectorXd> batch_;
  mutable Eigen::VectorXd scratch_;
  mutable long long validity_checks_ = 0;
};

// ---------------------------------------------------------------------------
// OMPL adapters

const double* values(const ob::State* s) {
  return s->as<ob::RealVectorStateSpace::StateType>()->values;
}
double* values(ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

// The weighted metric, the exact segment count and the retraction, seen by
// RRTConnect (range, extension) and DiscreteMotionValidator alike.
class PlanningSpace : public ob::RealVectorStateSpace {
 public:
  explicit PlanningSpace(const Problem& p) : ob::RealVectorStateSpace(p.dim()), p_(p) {
    setName("rsc_joint_space");
  }

  double distance(const ob::State* a, const ob::State* b) const override {
    return p_.distance(values(a), values(b));
  }
  double getMaximumExtent() const override {
    const Eigen::VectorXd span = (p_.upper() - p_.lower()).cwiseProduct(p_.weights());
    return span.norm();
  }
  unsigned int validSegmentCount(const ob::State* a, const ob::State* b) const override {
    return p_.segments(values(a), values(b));
  }
  void interpolate(const ob::State* from, const ob::State* to, double t,
                   ob::State* state) const override {
    p_.interpolate(values(from), values(to), t, values(state));
    if (!p_.constrained()) return;
    // RRTConnect's connect loop extends while it "advances", without its
    // termination condition: a retraction that pulls every step back would
    // keep it there forever. An extension must close at least half the
    // intended distance, or it makes none (the planner then sees TRAPPED).
    const double d = p_.distance(values(from), values(to));
    const double left = p_.distance(values(state), values(to));
    if (!(left <= (1.0 - 0.5 * t) * d)) copyState(state, from);
  }

 private:
  const Problem& p_;
};

class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, Problem& p, std::uint64_t seed)
      : ob::StateSampler(space), p_(p), gen_(seed) {}

  void sampleUniform(ob::State* state) override {
    ++p_.samples;
    double* x = values(state);
    // A few draws for a retraction that fails; then NaN (rejected downstream).
    constexpr int kProjectionAttempts = 10;
    for (int attempt = 0; attempt < kProjectionAttempts; ++attempt) {
      for (int i = 0; i < p_.dim(); ++i) {
        x[i] = p_.lower()[i] + (p_.upper()[i] - p_.lower()[i]) * uniform01(gen_);
      }
      if (!p_.constrained()) return;
      p_.retract(x);
      if (std::isfinite(x[0])) return;
    }
  }

  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const double* c = values(near);
    double* x = values(state);
    for (int i = 0; i < p_.dim(); ++i) {
      const double r = distance / p_.weights()[i];
      const double lo = std::max(p_.lower()[i], c[i] - r);
      const double hi = std::min(p_.upper()[i], c[i] + r);
      x[i] = lo + (hi - lo) * uniform01(gen_);
    }
    p_.retract(x);
  }

  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    const double* c = values(mean);
    double* x = values(state);
    for (int i = 0; i < p_.dim(); ++i) {
      // Box-Muller from our own uniforms.
      const double u1 = 1.0 - uniform01(gen_), u2 = uniform01(gen_);
      const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
      x[i] = std::clamp(c[i] + g * std_dev / p_.weights()[i], p_.lower()[i], p_.upper()[i]);
    }
    p_.retract(x);
  }

 private:
  Problem& p_;
  std::mt19937_64 gen_;
};

// For constrained problems: the retracted states in order, with the gap test
// of Problem::motionValid (OMPL's DiscreteMotionValidator cannot see jumps).
class RetractionMotionValidator : public ob::MotionValidator {
 public:
  RetractionMotionValidator(const ob::SpaceInformationPtr& si, const Problem& p)
      : ob::MotionValidator(si), p_(p) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = p_.motionValid(values(s1), values(s2));
    if (ok)
      ++valid_;
    else
      ++invalid_;
    return ok;
  }
  // Not used by RRTConnect; conservative: the last valid state is s1.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (last_valid.first) si_->copyState(last_valid.first, s1);
      last_valid.second = 0.0;
    }
    return ok;
  }

 private:
  const Problem& p_;
};

class ValidityChecker : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, const Problem& p)
      : ob::StateValidityChecker(si), p_(p) {}
  bool isValid(const ob::State* s) const override { return p_.valid(values(s)); }

 private:
  const Problem& p_;
};

// RRTConnect whose goal tree starts from every goal at once, as multi-goal
// RRT-Connect grows trees from each of the goals [17]. Stock RRTConnect adds
// goals one by one as its goal tree grows, so a goal in a small pocket would
// keep the others out.
class MultiGoalRRTConnect : public og::RRTConnect {
 public:
  using og::RRTConnect::RRTConnect;

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    checkValidity();
    // Invalid goals were dropped before, so this yields every goal in order.
    while (const ob::State* st = pis_.nextGoal()) {
      auto* motion = new Motion(si_);
      si_->copyState(motion->state, st);
      motion->root = motion->state;
      tGoal_->add(motion);
    }
    return og::RRTConnect::solve(ptc);
  }
};

// ---------------------------------------------------------------------------
// Path post-processing

using Path = std::vector<Eigen::VectorXd>;

// Drops consecutive exact duplicates, keeping the two ends.
void removeDuplicates(Path& path) {
  if (path.size() <= 2) return;
  Path out;
  out.reserve(path.size());
  out.push_back(path.front());
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    if (!(path[i].array() == out.back().array()).all()) out.push_back(path[i]);
  }
  if (out.size() >= 2 && (path.back().array() == out.back().array()).all()) out.pop_back();
  out.push_back(path.back());
  path = std::move(out);
}

// Random shortcuts between points anywhere on the path (as OMPL's
// PathSimplifier::shortcutPath), then a pass removing vertices; every new
// segment passes the same motion check as the planner's.
void shortcut(const Problem& p, Path& path, std::mt19937_64& gen) {
  if (path.size() < 3) return;
  // Effort: most of the gain comes in the first few successful cuts (paths
  // here have a handful of vertices), and each successful cut checks every
  // state of its new segment: 0.6 n + 3 attempts (at most 12), at most
  // 0.3 n + 1.5 in a row without improvement (at most 4). That is a third of
  // the 2n + 10 / n + 5 before, which cost more checks than the RRT search
  // itself on a 6-DOF arm (ur5_shelf, seeds 1-8: a fifth fewer collision
  // checks in all).
  const int n = static_cast<int>(path.size());
  const int max_steps = std::min(12, (3 * n + 15) / 5);
  const int max_empty = std::min(4, (3 * n + 15) / 10);
  const double snap = p.resolution();
  int empty = 0;
  for (int step = 0; step < max_steps && empty < max_empty && path.size() >= 3; ++step) {
    ++empty;
    // Cumulative lengths for arc-length positions.
    std::vector<double> cum(path.size(), 0.0);
    for (size_t i = 1; i < path.size(); ++i) cum[i] = cum[i - 1] + p.distance(path[i - 1], path[i]);
    const double L = cum.back();
    if (!(L > 0.0)) break;
    double s1 = L * uniform01(gen), s2 = L * uniform01(gen);
    if (s1 > s2) std::swap(s1, s2);
    auto locate = [&](double s) {
      const size_t i = std::min<size_t>(
          path.size() - 2,
          static_cast<size_t>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin()) - 1);
      const double len = cum[i + 1] - cum[i];
      return std::make_pair(i, len > 0.0 ? (s - cum[i]) / len : 0.0);
    };
    auto [i1, t1] = locate(s1);
    auto [i2, t2] = locate(s2);
    // A point within `snap` of a vertex becomes that vertex: no sliver segments.
    auto point = [&](size_t i, double t, bool& is_vertex, size_t& vertex) {
      Eigen::VectorXd x = p.interpolate(path[i], path[i + 1], t);
      is_vertex = false;
      if (p.distance(x, path[i]) < snap) {
        is_vertex = true;
        vertex = i;
      } else if (p.distance(x, path[i + 1]) < snap) {
        is_vertex = true;
        vertex = i + 1;
      }
      return is_vertex ? path[vertex] : x;
    };
    bool v1 = false, v2 = false;
    size_t k1 = 0, k2 = 0;
    const Eigen::VectorXd a = point(i1, t1, v1, k1);
    const Eigen::VectorXd b = point(i2, t2, v2, k2);
    // Index of the last kept vertex before a, first kept vertex after b.
    const size_t keep_before = v1 ? k1 : i1;
    const size_t keep_after = v2 ? k2 : i2 + 1;
    // Adjacent vertices, or both points on one segment: nothing to cut.
    if (keep_after <= keep_before + 1) continue;
    // Length of the part replaced versus the shortcut.
    double old_len = 0.0;
    {
      const Eigen::VectorXd& first = v1 ? path[k1] : path[i1 + 1];
      old_len += v1 ? 0.0 : p.distance(a, first);
      const size_t from = v1 ? k1 : i1 + 1;
      const size_t to = v2 ? k2 : i2;
      for (size_t i = from; i < to; ++i) old_len += p.distance(path[i], path[i + 1]);
      old_len += v2 ? 0.0 : p.distance(path[i2], b);
    }
    const double new_len = p.distance(a, b);
    if (!(new_len < old_len - 1e-9)) continue;
    // a and b lie on checked segments but not necessarily on checked states.
    if (!v1 && !p.motionValid(path[i1], a)) continue;
    if (!p.motionValid(a, b)) continue;
    if (!v2 && !p.motionValid(b, path[i2 + 1])) continue;
    Path out;
    out.reserve(path.size());
    for (size_t i = 0; i <= keep_before; ++i) out.push_back(path[i]);
    if (!v1) out.push_back(a);
    if (!v2) out.push_back(b);
    for (size_t i = keep_after; i < path.size(); ++i) out.push_back(path[i]);
    path = std::move(out);
    empty = 0;
  }
  // Vertex removal: path[i] -> path[i + 2] directly where possible.
  for (size_t i = 0; i + 2 < path.size();) {
    if (p.motionValid(path[i], path[i + 2])) {
      path.erase(path.begin() + static_cast<long>(i) + 1);
    } else {
      ++i;
    }
  }
}

// For a constrained problem: the projected states of every segment, so that
// the linear segments of the result stay close to the manifold.
Path densify(const Problem& p, const Path& path) {
  Path out;
  out.push_back(path.front());
  for (size_t s = 0; s + 1 < path.size(); ++s) {
    const unsigned int n = p.segments(path[s].data(), path[s + 1].data());
    for (unsigned int k = 1; k < n; ++k) {
      out.push_back(p.interpolate(path[s], path[s + 1], static_cast<double>(k) / n));
    }
    out.push_back(path[s + 1]);
  }
  return out;
}

// ---------------------------------------------------------------------------

std::once_flag g_log_once;
std::mutex g_log_mutex;
bool g_log_debug = false;

void initLogging() {
  std::call_once(g_log_once, [] {
    std::lock_guard<std::mutex> lock(g_log_mutex);
    if (std::getenv("RSC_OMPL_DEBUG")) g_log_debug = true;
    ompl::msg::setLogLevel(g_log_debug ? ompl::msg::LOG_DEBUG : ompl::msg::LOG_NONE);
  });
}

void validateRequest(const MotionRequest& r) {
  auto fail = [](const std::string& why) { throw std::invalid_argument("planMotion: " + why); };
  const long n = r.start.size();
  if (n <= 0) fail("empty start configuration");
  if (!r.is_valid) fail("no is_valid function");
  if (r.lower.size() != n || r.upper.size() != n) {
    fail("bounds have " + std::to_string(r.lower.size()) + "/" + std::to_string(r.upper.size()) +
         " values, start has " + std::to_string(n));
  }
  for (long i = 0; i < n; ++i) {
    if (!std::isfinite(r.lower[i]) || !std::isfinite(r.upper[i]) || r.lower[i] > r.upper[i]) {
      fail("bounds of joint " + std::to_string(i) + " are not finite and ordered");
    }
  }
  for (size_t g = 0; g < r.goals.size(); ++g) {
    if (r.goals[g].size() != n) {
      fail("goal " + std::to_string(g) + " has " + std::to_string(r.goals[g].size()) +
           " values, start has " + std::to_string(n));
    }
  }
  if (!(r.resolution > 0.0) || !std::isfinite(r.resolution)) fail("resolution must be > 0");
  if (r.max_iterations < 0) fail("max_iterations must be >= 0");
  for (const auto* weights : {&r.joint_weights, &r.spacing_weights}) {
    if (!*weights) continue;
    const char* what = weights == &r.joint_weights ? "joint_weights" : "spacing_weights";
    if ((*weights)->size() != n) fail(std::string(what) + " has the wrong size");
    for (long i = 0; i < n; ++i) {
      const double w = (**weights)[i];
      if (!(w > 0.0) || !std::isfinite(w)) fail(std::string(what) + " must be finite and > 0");
    }
  }
}

}  // namespace

void setOmplDebugOutput(bool on) {
  initLogging();
  std::lock_guard<std::mutex> lock(g_log_mutex);
  g_log_debug = on;
  ompl::msg::setLogLevel(on ? ompl::msg::LOG_DEBUG : ompl::msg::LOG_NONE);
}

bool checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                 const StateValidityFn& is_valid, double resolution,
                 const Eigen::VectorXd* joint_weights) {
  if (a.size() != b.size()) throw std::invalid_argument("checkMotion: states differ in size");
  if (!(resolution > 0.0)) throw std::invalid_argument("checkMotion: resolution must be > 0");
  if (joint_weights && joint_weights->size() != a.size()) {
    throw std::invalid_argument("checkMotion: joint_weights has the wrong size");
  }
  const int n = static_cast<int>(a.size());
  if (!is_valid(a) || !is_valid(b)) return false;
  const double* w = joint_weights ? joint_weights->data() : nullptr;
  const unsigned int segs = segmentCount(weightedDistance(a.data(), b.data(), w, n), resolution);
  Eigen::VectorXd x(n);
  return bisectionOrder(segs, [&](unsigned int k) {
    lerp(a.data(), b.data(), static_cast<double>(k) / static_cast<double>(segs), x.data(), n);
    return is_valid(x);
  });
}

bool checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                 const StateValidityFn& is_valid, double resolution) {
  return checkMotion(a, b, is_valid, resolution, nullptr);
}

int firstInvalidSegment(const std::vector<Eigen::VectorXd>& path, const StateValidityFn& is_valid,
                        double resolution, const Eigen::VectorXd* joint_weights) {
  if (path.size() == 1) return is_valid(path.front()) ? -1 : 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if (!checkMotion(path[i], path[i + 1], is_valid, resolution, joint_weights)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

MotionResult planMotion(const MotionRequest& request, std::mt19937_64& rng) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  initLogging();
  validateRequest(request);
  // Both seeds are drawn up front: the caller's rng advances by the same
  // amount whatever happens below.
  const std::uint64_t sampler_seed = rng();
  const std::uint64_t shortcut_seed = rng();

  MotionResult result;
  Problem problem(request);
  auto finish = [&](MotionResult& r) -> MotionResult {
    r.seconds = elapsed();
    r.validity_checks = problem.validityChecks();
    return std::move(r);
  };

  if (!problem.valid(request.start)) {
    result.failure = "start invalid";
    return finish(result);
  }
  std::vector<int> goal_ids;  // indices of the valid goals, in request order
  for (size_t g = 0; g < request.goals.size(); ++g) {
    if (problem.valid(request.goals[g])) {
      goal_ids.push_back(static_cast<int>(g));
    } else {
      result.invalid_goals.push_back(static_cast<int>(g));
    }
  }
  if (request.goals.empty()) {
    result.failure = "no goals";
    return finish(result);
  }
  if (goal_ids.empty()) {
    result.failure = "all goals invalid";
    return finish(result);
  }

  auto complete = [&](Path path, int goal) -> MotionResult {
    // The ends exactly as given (they are copies already; this makes it a
    // guarantee rather than an observation).
    path.front() = request.start;
    path.back() = request.goals[goal];
    removeDuplicates(path);
    if (problem.constrained()) path = densify(problem, path);
    // Densified states are new: re-checked with the spacing of the planner's
    // own motion checks. Unconstrained, every segment has passed exactly this
    // check already (RRT-Connect's edges through DiscreteMotionValidator with
    // the same segment count and interpolation, shortcuts and the direct
    // line through motionValid), and it is not repeated.
    int bad = problem.valid(path.front()) ? -1 : 0;
    if (problem.constrained())
      for (size_t i = 0; bad < 0 && i + 1 < path.size(); ++i)
        if (!problem.motionValid(path[i], path[i + 1])) bad = static_cast<int>(i);
    if (bad >= 0) {
      result.failure = "path re-check failed at segment " + std::to_string(bad);
      return finish(result);
    }
    result.solved = true;
    result.goal_index = goal;
    result.path = std::move(path);
    return finish(result);
  };

  // The straight line to the nearest goal that allows it.
  if (request.try_direct) {
    std::vector<int> order = goal_ids;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return problem.distance(request.start, request.goals[a]) <
             problem.distance(request.start, request.goals[b]);
    });
    for (int g : order) {
      if (problem.motionValid(request.start, request.goals[g])) {
        return complete({request.start, request.goals[g]}, g);
      }
    }
  }

  auto space = std::make_shared<PlanningSpace>(problem);
  ob::RealVectorBounds bounds(problem.dim());
  for (int i = 0; i < problem.dim(); ++i) {
    bounds.setLow(i, problem.lower()[i]);
    bounds.setHigh(i, problem.upper()[i]);
  }
  space->setBounds(bounds);
  auto alloc_count = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([&problem, sampler_seed, alloc_count](const ob::StateSpace* s) {
    return std::make_shared<SeededSampler>(s, problem, mixSeed(sampler_seed + (*alloc_count)++));
  });
  const double extent = space->getMaximumExtent();
  space->setLongestValidSegmentFraction(extent > 0.0 ? std::min(1.0, problem.resolution() / extent)
                                                     : 1.0);

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, problem));
  // With batch_valid, RRT-Connect's edges go through Problem::motionValid
  // too (the states and order of OMPL's DiscreteMotionValidator).
  if (problem.constrained() || request.batch_valid) {
    si->setMotionValidator(std::make_shared<RetractionMotionValidator>(si, problem));
  } else {
    si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(si));
  }
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::State* s = si->allocState();
    std::copy(request.start.data(), request.start.data() + problem.dim(), values(s));
    pdef->addStartState(s);
    auto goals = std::make_shared<ob::GoalStates>(si);
    for (int g : goal_ids) {
      std::copy(request.goals[g].data(), request.goals[g].data() + problem.dim(), values(s));
      goals->addState(s);
    }
    pdef->setGoal(goals);
    si->freeState(s);
  }

  auto planner = std::make_shared<MultiGoalRRTConnect>(si);
  planner->setProblemDefinition(pdef);
  if (request.range > 0.0) planner->setRange(request.range);
  // Calls setup(); see the top of this file for why not GNAT.
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();

  bool timed_out = false;
  const long long max_iterations = request.max_iterations;
  const ob::PlannerTerminationCondition ptc([&] {
    if (problem.samples >= max_iterations) return true;
    if (request.time_limit > 0.0 && elapsed() > request.time_limit) {
      timed_out = true;
      return true;
    }
    return false;
  });
  // si->setup() drew 100 states through our sampler (from 3 dimensions on,
  // OMPL sizes its default projection by sampling): the budget counts
  // RRT iterations from here.
  problem.samples = 0;
  const ob::PlannerStatus status = planner->solve(ptc);
  result.iterations = static_cast<int>(problem.samples);

  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    if (timed_out) {
      result.failure = "time limit " + formatSeconds(request.time_limit) + " s reached after " +
                       std::to_string(result.iterations) + " iterations";
    } else if (status == ob::PlannerStatus::TIMEOUT ||
               status == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
      result.failure = "iteration limit " + std::to_string(request.max_iterations) + " reached";
    } else {
      result.failure = std::string("OMPL: ") + status.asString();
    }
    return finish(result);
  }

  auto* ompl_path = pdef->getSolutionPath()->as<og::PathGeometric>();
  Path path;
  path.reserve(ompl_path->getStateCount());
  for (const ob::State* s : ompl_path->getStates()) {
    path.emplace_back(Eigen::Map<const Eigen::VectorXd>(values(s), problem.dim()));
  }
  // The path ends on a goal root, a bit-exact copy of one of the goals.
  int goal = -1;
  for (int g : goal_ids) {
    if ((request.goals[g].array() == path.back().array()).all()) {
      goal = g;
      break;
    }
  }
  if (goal < 0) {
    result.failure = "internal: RRTConnect path does not end on a goal";
    return finish(result);
  }
  // Release OMPL's trees before post-processing.
  planner.reset();
  pdef.reset();

  if (request.simplify) {
    std::mt19937_64 gen(mixSeed(shortcut_seed));
    removeDuplicates(path);
    shortcut(problem, path, gen);
  }
  return complete(std::move(path), goal);
}

}  // namespace rsc
