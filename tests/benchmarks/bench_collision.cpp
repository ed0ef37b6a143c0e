// Robot state check and motion check on the paper's Fig. 7 scene.
#include <benchmark/benchmark.h>

#include <random>

#include "bench_common.h"
#include "rsc/motion/motion_planner.h"
#include "rsc/proximity/collision.h"

namespace rsc::bench {
namespace {

constexpr const char* kScene = "planar_cubicle";

RobotQuery everything(const Scene& s) {
  RobotQuery q;
  for (int i = 0; i < static_cast<int>(s.movables.size()); ++i) q.movables.push_back(i);
  return q;
}

// CollisionWorld::robotInCollision (forward kinematics included) at
// collision-free configurations: the common case in RRT, and the costly one
// (no early exit). Argument: padding in millimetres.
void BM_RobotStateCheck(benchmark::State& state) {
  const Scene& s = scene(kScene);
  const double padding = state.range(0) * 1e-3;
  const CollisionWorld world(s, padding);
  const auto qs = validConfigurations(s, padding, 512, 7);
  const RobotQuery query = everything(s);
  size_t k = 0;
  int collisions = 0;
  for (auto _ : state) {
    const bool hit = world.robotInCollision(qs[k], query);
    collisions += hit;
    benchmark::DoNotOptimize(hit);
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["colliding"] = static_cast<double>(collisions);  // must be 0
}
BENCHMARK(BM_RobotStateCheck)->Arg(0)->Arg(10)->ArgName("padding_mm");

// The same at uniformly random configurations (collisions included), as an
// RRT sampler sees them.
void BM_RobotStateCheckRandom(benchmark::State& state) {
  const Scene& s = scene(kScene);
  const double padding = state.range(0) * 1e-3;
  const CollisionWorld world(s, padding);
  std::mt19937_64 rng(11);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 512; ++i) qs.push_back(randomConfiguration(s.robot_model, rng));
  const RobotQuery query = everything(s);
  size_t k = 0;
  long long collisions = 0;
  for (auto _ : state) {
    const bool hit = world.robotInCollision(qs[k], query);
    collisions += hit;
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["colliding_fraction"] =
      static_cast<double>(collisions) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RobotStateCheckRandom)->Arg(0)->Arg(10)->ArgName("padding_mm");

// rsc::checkMotion between consecutive valid configurations, at the
// planner's defaults (padding 0.01 m, resolution 0.02). Counters: states
// checked per motion and the fraction of motions found valid.
void BM_MotionCheck(benchmark::State& state) {
  const Scene& s = scene(kScene);
  const double padding = 0.01, resolution = 0.02;
  const CollisionWorld world(s, padding);
  const auto qs = validConfigurations(s, padding, 257, 13);
  const RobotQuery query = everything(s);
  long long checks = 0;
  const StateValidityFn valid = [&](const Eigen::VectorXd& q) {
    ++checks;
    return !world.robotInCollision(q, query);
  };
  // Short hops (an RRT extension) or whole random pairs; argument: max joint
  // step in centiradians (0: unrestricted).
  const double hop = state.range(0) * 1e-2;
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> motions;
  for (size_t i = 0; i + 1 < qs.size(); ++i) {
    Eigen::VectorXd b = qs[i + 1];
    if (hop > 0) {
      const Eigen::VectorXd d = b - qs[i];
      b = qs[i] + d * std::min(1.0, hop / d.norm());
    }
    motions.emplace_back(qs[i], b);
  }
  size_t k = 0;
  long long valid_motions = 0;
  for (auto _ : state) {
    valid_motions += checkMotion(motions[k].first, motions[k].second, valid, resolution);
    k = (k + 1) % motions.size();
  }
  state.SetItemsProcessed(state.iterations());
  const double n = static_cast<double>(state.iterations());
  state.counters["states_per_motion"] = static_cast<double>(checks) / n;
  state.counters["valid_fraction"] = static_cast<double>(valid_motions) / n;
}
BENCHMARK(BM_MotionCheck)->Arg(20)->Arg(0)->ArgName("hop_crad")->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rsc::bench
