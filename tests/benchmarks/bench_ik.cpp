// Inverse kinematics of the mobile PUMA 560 (scenes/common/puma_mobile): the
// closed form with base sampling (MobileSphericalWristIkSolver) against damped
// least squares with restarts (DlsIkSolver, default IkOptions), on reachable
// targets FK(q) of random configurations q.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "bench_common.h"
#include "rsc/model/robot.h"
#include "rsc/motion/ik.h"

namespace rsc::bench {
namespace {

const RobotModel& pumaMobile() {
  static const RobotModel robot = [] {
    RobotModel r = RobotModel::loadUrdf(scenesDir() / "common/puma_mobile/urdf/puma_mobile.urdf");
    r.setEndEffector("tool0");
    return r;
  }();
  return robot;
}

struct Query {
  Pose X_WT;
  Eigen::VectorXd seed;
};

// Targets FK(q_true); seeds random, or (same_base) random arm values on the
// target's own base position.
std::vector<Query> queries(const RobotModel& robot, bool same_base, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Query> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd q_true = randomConfiguration(robot, rng);
    Eigen::VectorXd s = randomConfiguration(robot, rng);
    if (same_base) s.head<2>() = q_true.head<2>();
    out.push_back({robot.endEffectorPose(q_true), s});
  }
  return out;
}

// IkSolver::solve per target. Arguments: solver (0 closed form, 1 DLS), seed
// on the target's base (1) or anywhere (0). Counter: fraction solved.
void BM_IkPumaMobileSolve(benchmark::State& state) {
  const RobotModel& robot = pumaMobile();
  const bool dls = state.range(0) != 0;
  const bool same_base = state.range(1) != 0;
  std::unique_ptr<IkSolver> solver;
  if (dls)
    solver = std::make_unique<DlsIkSolver>(robot);
  else
    solver = MobileSphericalWristIkSolver::tryCreate(robot);
  const auto qs = queries(robot, same_base, 512, 17);
  std::mt19937_64 rng(3);
  size_t k = 0;
  long long solved = 0;
  for (auto _ : state) {
    const auto q = solver->solve(qs[k].X_WT, qs[k].seed, rng);
    solved += q.has_value();
    benchmark::DoNotOptimize(q);
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(solver->name());
  state.counters["solved"] = static_cast<double>(solved) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_IkPumaMobileSolve)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->ArgNames({"dls", "same_base"})
    ->Unit(benchmark::kMicrosecond);

// solveAll with 8 solutions (a multi-goal RRT's goal set), closed form only.
void BM_IkPumaMobileSolveAll(benchmark::State& state) {
  const RobotModel& robot = pumaMobile();
  const auto solver = MobileSphericalWristIkSolver::tryCreate(robot);
  const auto qs = queries(robot, false, 512, 23);
  std::mt19937_64 rng(5);
  size_t k = 0;
  long long found = 0;
  for (auto _ : state) {
    const auto all = solver->solveAll(qs[k].X_WT, qs[k].seed, rng, 8);
    found += static_cast<long long>(all.size());
    benchmark::DoNotOptimize(all.data());
    k = (k + 1) % qs.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["solutions"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_IkPumaMobileSolveAll)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rsc::bench
