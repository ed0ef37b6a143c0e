// Benchmarks that exist once per shipped scene (every folder under scenes/
// with a scene.yaml): the two placement samplers over its support regions,
// a whole placement-candidate draw with each, the offline stage with each
// stage's time as a counter, and loading its cache (build/load ratio).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <random>

#include "bench_common.h"
#include "rsc/mesh/sampler.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"

namespace rsc::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// PlacementSampler::sample (alias table, no rejection). Counters: acceptance
// (1 by construction: every draw is a sample) and the scene's totals.
void BM_PlacementSampler(benchmark::State& state, std::string name) {
  const SceneArtifacts& a = artifacts(name);
  const PlacementSampler sampler(a.regions);
  if (sampler.empty()) {
    state.SkipWithError("no support regions");
    return;
  }
  std::mt19937_64 rng(5);
  for (auto _ : state) benchmark::DoNotOptimize(sampler.sample(rng));
  state.SetItemsProcessed(state.iterations());
  state.counters["acceptance"] = 1.0;
  state.counters["triangles"] = sampler.numTriangles();
  state.counters["area_m2"] = sampler.totalArea();
}

// RejectionSampler::sample (the paper's Eq. 2-3): attempts until one lands in
// its triangle. Counters: measured acceptance (samples / attempts) and the
// expected one, totalArea / boxArea.
void BM_RejectionSampler(benchmark::State& state, std::string name) {
  const SceneArtifacts& a = artifacts(name);
  const RejectionSampler sampler(a.regions);
  if (sampler.empty()) {
    state.SkipWithError("no support regions");
    return;
  }
  std::mt19937_64 rng(5);
  std::int64_t attempts = 0;
  for (auto _ : state) {
    std::int64_t n = 0;
    benchmark::DoNotOptimize(sampler.sample(rng, &n));
    attempts += n;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["acceptance"] =
      static_cast<double>(state.iterations()) / static_cast<double>(attempts);
  state.counters["expected_acceptance"] = sampler.acceptanceRate();
  state.counters["triangles"] = sampler.numTriangles();
  state.counters["area_m2"] = sampler.totalArea();
}

// One placement attempt as preprocessScene makes it for movable 0 (point,
// yaw, resting height, collision check against statics), with either sampler.
// Counter: the fraction of attempts that give a stable collision-free
// placement (the sampler's own rejections count as failed attempts).
void BM_PlacementAttempt(benchmark::State& state, std::string name, bool rejection) {
  const Scene& s = scene(name);
  const SceneArtifacts& a = artifacts(name);
  int obj = -1;
  for (size_t i = 0; i < s.movables.size() && obj < 0; ++i)
    if (!s.movables[i].motion) obj = static_cast<int>(i);
  const PlacementSampler exact(a.regions);
  const RejectionSampler paper(a.regions);
  if (obj < 0 || exact.empty()) {
    state.SkipWithError("no free movable object or no support regions");
    return;
  }
  const MovableObject& m = s.movables[obj];
  const CollisionWorld world(s, 0.0);
  const ObjectQuery statics_only;
  const Eigen::Matrix3d R0 = m.X_WO.linear();
  double z_lo = INFINITY;
  for (const auto& v : m.mesh.vertices) z_lo = std::min(z_lo, (R0 * v).z());
  std::mt19937_64 rng(9);
  long long accepted = 0, tries = 0;
  for (auto _ : state) {
    ++tries;
    std::optional<SupportSample> p;
    if (rejection)
      p = paper.tryOnce(rng);
    else
      p = exact.sample(rng);
    if (!p) continue;
    const double yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Pose X = Pose::Identity();
    X.linear() = Rz * R0;
    const Eigen::Vector3d cog = Rz * R0 * m.p_OCog;
    X.translation() = Eigen::Vector3d(p->p_W.x() - cog.x(), p->p_W.y() - cog.y(),
                                      p->p_W.z() - z_lo + a.params.placement_gap);
    accepted += !world.objectInCollision(obj, X, statics_only);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["acceptance"] = static_cast<double>(accepted) / static_cast<double>(tries);
}

// preprocessScene with default parameters; each stage of
// SceneArtifacts::timings becomes a counter (seconds, mean per run).
void BM_PreprocessScene(benchmark::State& state, std::string name) {
  const Scene& s = scene(name);
  std::map<std::string, double> sums;
  for (auto _ : state) {
    const SceneArtifacts a = preprocessScene(s, PreprocessParams{});
    for (const auto& [k, v] : a.timings) sums[k] += v;
    benchmark::DoNotOptimize(a.objects.data());
  }
  double total = 0;
  for (const auto& [k, v] : sums) {
    state.counters["t_" + k + "_s"] = v / static_cast<double>(state.iterations());
    total += v;
  }
  state.counters["t_stages_s"] = total / static_cast<double>(state.iterations());
}

// loadArtifacts of the scene's cache (written to a temporary file, never into
// scenes/), fingerprint check of every input file included. Counters: the
// build time of that cache, the mean load time and their ratio.
void BM_LoadArtifacts(benchmark::State& state, std::string name) {
  const Scene& s = scene(name);
  const auto t_build0 = Clock::now();
  const SceneArtifacts built = preprocessScene(s, PreprocessParams{});
  const double t_build = seconds(t_build0);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("rsc_bench_" + name + "_" + std::to_string(::getpid()) + ".rsccache");
  saveArtifacts(path, built);
  double t_load = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const SceneArtifacts a = loadArtifacts(path, s);
    t_load += seconds(t0);
    benchmark::DoNotOptimize(a.objects.data());
  }
  const double mean_load = t_load / static_cast<double>(state.iterations());
  state.counters["build_s"] = t_build;
  state.counters["load_s"] = mean_load;
  state.counters["build_over_load"] = t_build / mean_load;
  state.counters["cache_bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}

// computeFingerprint alone (hashes every input file): the part of
// loadArtifacts that does not depend on the cache's size.
void BM_Fingerprint(benchmark::State& state, std::string name) {
  const Scene& s = scene(name);
  for (auto _ : state) benchmark::DoNotOptimize(computeFingerprint(s, PreprocessParams{}));
  state.counters["input_files"] = static_cast<double>(s.inputFiles().size());
}

// loadScene (YAML, meshes, URDF), which rsc-plan pays before the cache load.
void BM_LoadScene(benchmark::State& state, std::string name) {
  for (auto _ : state) {
    const Scene s = loadScene(scenesDir() / name);
    benchmark::DoNotOptimize(s.movables.data());
  }
}

}  // namespace

void registerSceneBenchmarks() {
  for (const auto& dir : shippedScenes()) {
    const std::string name = dir.filename().string();
    benchmark::RegisterBenchmark(("BM_PlacementSampler/" + name).c_str(), BM_PlacementSampler,
                                 name);
    benchmark::RegisterBenchmark(("BM_RejectionSampler/" + name).c_str(), BM_RejectionSampler,
                                 name);
    benchmark::RegisterBenchmark(("BM_PlacementAttempt/exact/" + name).c_str(), BM_PlacementAttempt,
                                 name, false);
    benchmark::RegisterBenchmark(("BM_PlacementAttempt/rejection/" + name).c_str(),
                                 BM_PlacementAttempt, name, true);
    benchmark::RegisterBenchmark(("BM_PreprocessScene/" + name).c_str(), BM_PreprocessScene, name)
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_LoadArtifacts/" + name).c_str(), BM_LoadArtifacts, name)
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_Fingerprint/" + name).c_str(), BM_Fingerprint, name)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_LoadScene/" + name).c_str(), BM_LoadScene, name)
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  }
}

}  // namespace rsc::bench
