// Swept-hull construction, placement filtering against C_V and the Embree
// grasp-approach ray bundle, on the paper's Fig. 7 scene.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "bench_common.h"
#include "rsc/motion/swept_volume.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/raycast/rays.h"

namespace rsc::bench {
namespace {

constexpr const char* kScene = "planar_cubicle";

// The held object's hull in the end-effector frame for grasp 0 of movable 0.
TriangleMesh heldHull(const Scene& s, const SceneArtifacts& a) {
  return a.objects[0].hull.transformed(s.movables[0].grasps[0].inverse());
}

// SweepBuilder::sweepPath of one random joint-space segment between valid
// configurations (every link, optionally the held object). Counter: hulls
// per segment (subdivision included).
void BM_SweepSegment(benchmark::State& state) {
  const Scene& s = scene(kScene);
  const SceneArtifacts& a = artifacts(kScene);
  const bool held = state.range(0) != 0;
  const TriangleMesh held_E = heldHull(s, a);
  const SweepBuilder builder(s.robot_model, a.links);
  const auto qs = validConfigurations(s, 0.0, 129, 21);
  std::vector<SweptHull> out;
  size_t k = 0;
  long long hulls = 0;
  for (auto _ : state) {
    out.clear();
    builder.sweepPath({qs[k], qs[k + 1]}, held ? &held_E : nullptr, out);
    hulls += static_cast<long long>(out.size());
    benchmark::DoNotOptimize(out.data());
    k = (k + 1) % (qs.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["hulls_per_segment"] =
      static_cast<double>(hulls) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SweepSegment)->Arg(0)->Arg(1)->ArgName("held")->Unit(benchmark::kMicrosecond);

// SweptVolumeSet::intersects: an object's placement candidates against the
// C_V of a random path (argument: number of segments). Counters: volumes in
// C_V and the fraction of placements rejected.
void BM_PlacementFilter(benchmark::State& state) {
  const Scene& s = scene(kScene);
  const SceneArtifacts& a = artifacts(kScene);
  const int segments = static_cast<int>(state.range(0));
  const SweepBuilder builder(s.robot_model, a.links);
  const auto path = validConfigurations(s, 0.0, segments + 1, 31);
  std::vector<SweptHull> hulls;
  const TriangleMesh held_E = heldHull(s, a);
  builder.sweepPath(path, &held_E, hulls);
  SweptVolumeSet cv;
  const size_t volumes = hulls.size();
  cv.add(std::move(hulls));
  // Every object's candidates, each queried with that object's hull.
  std::vector<std::pair<int, Pose>> queries;
  for (const auto& o : a.objects) {
    const int id = cv.addQueryMesh(o.hull);
    for (const auto& pc : o.placements) queries.emplace_back(id, pc.X_WO);
  }
  if (queries.empty()) {
    state.SkipWithError("no placement candidates");
    return;
  }
  size_t k = 0;
  long long hits = 0;
  for (auto _ : state) {
    hits += cv.intersects(queries[k].first, queries[k].second);
    k = (k + 1) % queries.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["volumes"] = static_cast<double>(volumes);
  state.counters["rejected_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PlacementFilter)->Arg(1)->Arg(8)->ArgName("segments");

// The query rsc-preprocess makes for a grasp (preprocess.cpp, approachQuery).
ApproachQuery approachQuery(const Scene& scene, const Pose& X_WG, int rays) {
  ApproachQuery q;
  q.X_WG = X_WG;
  q.approach_axis_G = scene.robot.approach_axis.normalized();
  const Eigen::Vector3d ax = q.approach_axis_G;
  Eigen::Vector3d w = std::abs(ax.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  q.width_axis_G = (w - ax * ax.dot(w)).normalized();
  q.length = scene.robot.approach_length;
  q.width = scene.robot.approach_width;
  q.height = scene.robot.approach_height;
  q.rays_across = rays;
  return q;
}

// RayScene::approachBlocked for every grasp at every placement candidate of
// every object (argument: rays across). Counter: fraction blocked.
void BM_ApproachRayBundle(benchmark::State& state) {
  const Scene& s = scene(kScene);
  const SceneArtifacts& a = artifacts(kScene);
  std::vector<TriangleMesh> statics_W;
  for (const auto& st : s.statics) statics_W.push_back(st.mesh.transformed(st.X_WO));
  const RayScene rays(statics_W);
  const int n = static_cast<int>(state.range(0));
  std::vector<ApproachQuery> queries;
  for (size_t i = 0; i < a.objects.size(); ++i)
    for (const auto& pc : a.objects[i].placements)
      for (const Pose& X_OG : s.movables[i].grasps)
        queries.push_back(approachQuery(s, pc.X_WO * X_OG, n));
  if (queries.empty()) {
    state.SkipWithError("no placement candidates");
    return;
  }
  size_t k = 0;
  long long blocked = 0;
  for (auto _ : state) {
    blocked += rays.approachBlocked(queries[k]);
    k = (k + 1) % queries.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["blocked_fraction"] =
      static_cast<double>(blocked) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ApproachRayBundle)->Arg(5)->Arg(9)->ArgName("rays_across");

}  // namespace
}  // namespace rsc::bench
