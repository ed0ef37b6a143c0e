// One collision check on the MotionBenchMaker Panda problems (issue 26), in
// the planner's world (padding 0, primitives inflated, unreachable statics
// culled): the first problem of each scenario, states as an RRT sees them
// (points along straight lines from the start toward uniform samples, up to
// the first collision, plus the colliding state itself). Argument: what is
// timed (0 the whole check, 1 statics only, 2 self pairs only, 3 forward
// kinematics only, 4 neither statics nor self pairs) and the sphere filter (x10: off). Skipped (an
// error message) without ../shared/fixtures.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench_common.h"
#include "rsc/bench/motion_bench.h"
#include "rsc/model/moveit_scene.h"
#include "rsc/proximity/collision.h"

namespace rsc::bench {
namespace {

namespace fs = std::filesystem;

struct MbmProblems {
  std::vector<std::unique_ptr<MotionProblem>> problems;
  std::string error;
};

const MbmProblems& mbmProblems() {
  static const MbmProblems loaded = [] {
    MbmProblems out;
    const fs::path archive =
        fs::path(RSC_FIXTURES_DIR) / "benchmarks/motion_bench_maker_panda/problems.tar.bz2";
    if (!fs::exists(archive)) {
      out.error = archive.string() + " is absent";
      return out;
    }
    const fs::path dir = fs::temp_directory_path() / "rsc_bench_mbm_unpack";
    fs::remove_all(dir);
    fs::create_directories(dir);
    if (std::system(("tar -xjf '" + archive.string() + "' -C '" + dir.string() + "'").c_str()) !=
        0) {
      out.error = "could not unpack " + archive.string();
      return out;
    }
    const fs::path urdf = scenesDir() / "common/panda_description/urdf/panda.urdf";
    RobotModel robot = RobotModel::loadUrdf(urdf);
    robot.setEndEffector("panda_hand");
    for (const auto& f : findMotionProblems(dir / "problems", {}, 1))
      out.problems.push_back(std::make_unique<MotionProblem>(makeMotionProblem(
          readPlanningScene(f.scene), readMotionPlanRequest(f.request), robot, urdf, f.scenario)));
    fs::remove_all(dir);
    return out;
  }();
  return loaded;
}

void BM_MbmCheck(benchmark::State& state) {
  const MbmProblems& mbm = mbmProblems();
  if (!mbm.error.empty()) {
    state.SkipWithError(mbm.error.c_str());
    return;
  }
  const int what = static_cast<int>(state.range(0) % 10);
  const bool filter = state.range(0) < 10;
  struct Case {
    std::unique_ptr<CollisionWorld> world;
    std::vector<Eigen::VectorXd> qs;
  };
  std::vector<Case> cases;
  std::mt19937_64 rng(5);
  for (const auto& p : mbm.problems) {
    Case c;
    c.world = std::make_unique<CollisionWorld>(p->scene, 0.0, true);
    c.world->cullUnreachableStatics();
    c.world->setSphereFilter(filter);
    const RobotModel& robot = p->scene.robot_model;
    const RobotQuery query;
    while (c.qs.size() < 2000) {
      const Eigen::VectorXd target = randomConfiguration(robot, rng);
      for (int k = 1; k <= 50; ++k) {
        const Eigen::VectorXd q = p->start + (target - p->start) * (k / 50.0);
        c.qs.push_back(q);
        if (c.world->robotInCollision(q, query)) break;
      }
    }
    c.qs.resize(2000);
    cases.push_back(std::move(c));
  }
  RobotQuery query;
  query.statics = what != 2 && what != 4;
  query.self = what != 1 && what != 4;
  std::vector<Pose> X_WL;
  std::size_t k = 0, n = 0;
  long long hits = 0;
  for (auto _ : state) {
    const Case& c = cases[n];
    const Eigen::VectorXd& q = c.qs[k];
    if (what == 3) {
      c.world->scene().robot_model.forwardKinematics(q, X_WL);
      benchmark::DoNotOptimize(X_WL.data());
    } else {
      hits += c.world->robotInCollision(q, query);
    }
    if (++n == cases.size()) {
      n = 0;
      k = (k + 1) % c.qs.size();
    }
  }
  state.SetItemsProcessed(state.iterations());
  long long asked = 0, cleared = 0;
  for (const Case& c : cases) {
    asked += c.world->sphereFilterCounts().first;
    cleared += c.world->sphereFilterCounts().second;
  }
  const double checks = static_cast<double>(state.iterations());
  state.counters["filter_asked"] = static_cast<double>(asked) / checks;
  state.counters["filter_cleared"] = static_cast<double>(cleared) / checks;
  state.counters["colliding_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_MbmCheck)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4)->Arg(10)->Arg(11)->ArgName("what");

}  // namespace
}  // namespace rsc::bench
