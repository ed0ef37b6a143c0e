// sphere_check.h: the two-level check against the plain exact one.
#include "rsc/bench/sphere_check.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include "rsc/model/allowed_collisions.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"

namespace rsc::bench {
namespace {

double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

struct World {
  std::string name;
  std::unique_ptr<CollisionWorld> world;
};

struct Variant {
  std::string name;
  RobotQuery query;
};

std::string describeState(const Eigen::VectorXd& q) {
  std::ostringstream o;
  o.precision(17);
  o << "q = [";
  for (Eigen::Index i = 0; i < q.size(); ++i) o << (i ? ", " : "") << q[i];
  o << "]";
  return o.str();
}

}  // namespace

long long SphereCheckResult::states() const {
  long long n = 0;
  for (const auto& r : rows) n += r.states;
  return n;
}

long long SphereCheckResult::disagreements() const {
  long long n = 0;
  for (const auto& r : rows) n += r.disagreements;
  return n;
}

SphereCheckResult crossCheckSpheres(const Scene& scene, const SphereCheckConfig& config) {
  std::vector<World> worlds;
  for (double p : {0.01, 0.002, 0.0}) {
    auto w = std::make_unique<CollisionWorld>(scene, p, /*inflate_primitives=*/true);
    w->cullUnreachableStatics();
    std::ostringstream name;
    name << "planner world, padding " << p;
    worlds.push_back({name.str(), std::move(w)});
  }
  worlds.push_back(
      {"exact world (validator), padding 0", std::make_unique<CollisionWorld>(scene, 0.0, false)});

  const int num_movables = static_cast<int>(scene.movables.size());
  std::vector<int> all_movables;
  for (int m = 0; m < num_movables; ++m) all_movables.push_back(m);
  // The carry matrix: the gripper ignores the held object.
  AllowedCollisions carry = AllowedCollisions::fromScene(scene);
  if (num_movables > 0) carry.allowCarry(gripperLinks(scene), 0);
  std::vector<Variant> variants;
  {
    Variant v{"statics", {}};
    v.query.self = false;
    variants.push_back(v);
    variants.push_back({"statics+self", {}});
    // Self pairs alone: the bisections then end at the robot's own
    // collisions, where the self pairs' margins matter.
    Variant self{"self", {}};
    self.query.statics = false;
    variants.push_back(self);
  }
  if (num_movables > 0) {
    Variant v{"statics+movables", {}};
    v.query.self = false;
    v.query.movables = all_movables;
    variants.push_back(v);
    Variant h{"statics+movables+held", {}};
    h.query.self = false;
    h.query.movables = all_movables;
    h.query.held = 0;
    const Pose X_OG =
        scene.movables[0].grasps.empty() ? Pose::Identity() : scene.movables[0].grasps[0];
    h.query.X_EO = X_OG.inverse();
    variants.push_back(h);
  }

  const RobotModel& robot = scene.robot_model;
  Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    // Continuous joints: one turn.
    if (!std::isfinite(lo[i]) || !std::isfinite(hi[i])) {
      lo[i] = -M_PI;
      hi[i] = M_PI;
    }
  }
  std::mt19937_64 rng(config.seed);
  const int num_configs = static_cast<int>(worlds.size() * variants.size());
  SphereCheckResult result;
  result.rows.resize(num_configs);
  const long long per_config = (config.states + num_configs - 1) / num_configs;
  for (int c = 0; c < num_configs; ++c) {
    World& w = worlds[c / variants.size()];
    const Variant& v = variants[c % variants.size()];
    SphereCheckRow& row = result.rows[c];
    row.config = w.name + ", " + v.name;
    // Warm-up, untimed and uncompared: the filter builds its models and
    // boxes at first use.
    {
      std::mt19937_64 warm(config.seed + 1000003u * static_cast<std::uint64_t>(c));
      Eigen::VectorXd q(lo.size());
      for (int k = 0; k < 200; ++k) {
        for (Eigen::Index i = 0; i < q.size(); ++i)
          q[i] = lo[i] + (hi[i] - lo[i]) * uniform01(warm);
        w.world->robotInCollision(q, v.query);
      }
    }
    const auto counts0 = w.world->sphereFilterCounts();
    CollisionReport exact_report, filtered_report;
    std::vector<Eigen::VectorXd> states;
    // Both verdicts of one state; true when it collides (exactly).
    const auto check = [&](const Eigen::VectorXd& q) {
      w.world->setSphereFilter(false);
      const bool exact = w.world->robotInCollision(q, v.query, &exact_report);
      w.world->setSphereFilter(true);
      const bool filtered = w.world->robotInCollision(q, v.query, &filtered_report);
      states.push_back(q);
      ++row.states;
      row.colliding += exact;
      if (exact != filtered || exact_report.pairs != filtered_report.pairs) {
        if (row.disagreements++ == 0)
          row.first_disagreement = describeState(q) + ": exact " + w.world->describe(exact_report) +
                                   ", filtered " + w.world->describe(filtered_report);
      }
      return exact;
    };
    Eigen::VectorXd q(lo.size()), free_q, hit_q;
    while (row.states < per_config) {
      for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = lo[i] + (hi[i] - lo[i]) * uniform01(rng);
      (check(q) ? hit_q : free_q) = q;
      if (free_q.size() == 0 || hit_q.size() == 0) continue;
      // Bisection towards the boundary between the two.
      Eigen::VectorXd a = free_q, b = hit_q;
      for (int k = 0; k < config.bisection_steps && row.states < per_config; ++k) {
        const Eigen::VectorXd mid = 0.5 * (a + b);
        (check(mid) ? b : a) = mid;
      }
      free_q.resize(0);
      hit_q.resize(0);
    }
    const auto counts1 = w.world->sphereFilterCounts();
    row.filter_asked = counts1.first - counts0.first;
    row.filter_cleared = counts1.second - counts0.second;
    // The cost of each: the same states again, all exact then all
    // two-level, in thread CPU time (other processes' load does not count).
    for (bool filter : {false, true}) {
      w.world->setSphereFilter(filter);
      const double t0 = threadSeconds();
      for (const Eigen::VectorXd& q : states) w.world->robotInCollision(q, v.query);
      (filter ? row.filtered_seconds : row.exact_seconds) = threadSeconds() - t0;
    }
    w.world->setSphereFilter(true);
  }
  return result;
}

}  // namespace rsc::bench
