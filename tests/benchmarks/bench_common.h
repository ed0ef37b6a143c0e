#pragma once
// Shared set-up of the benchmarks: shipped scenes, loaded once each, with their
// artefacts (built once in memory, never written into the source tree).
#include <Eigen/Core>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"
#include "rsc/model/scene.h"

namespace rsc::bench {

// scenes/ in the source tree.
inline std::filesystem::path scenesDir() { return RSC_SCENES_DIR; }

// Every folder under scenes/ with a scene.yaml, sorted by name.
std::vector<std::filesystem::path> shippedScenes();

// The scene at scenes/<name>, loaded on first use and kept.
const Scene& scene(const std::string& name);

// Its artefacts with default parameters, built on first use and kept.
const SceneArtifacts& artifacts(const std::string& name);

// Uniform configuration within the joint limits (continuous joints in [-pi, pi]).
Eigen::VectorXd randomConfiguration(const RobotModel& robot, std::mt19937_64& rng);

// `n` configurations free of collision with statics, movables at their
// initial poses and the robot itself, at `padding`; seeded, so every run of a
// benchmark sees the same set.
std::vector<Eigen::VectorXd> validConfigurations(const Scene& scene, double padding, int n,
                                                 std::uint64_t seed);

// Registers the benchmarks that exist once per shipped scene (bench_preprocess.cpp).
void registerSceneBenchmarks();

}  // namespace rsc::bench
