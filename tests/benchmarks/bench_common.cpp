#include "bench_common.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include "rsc/preprocess/preprocess.h"
#include "rsc/proximity/collision.h"

namespace rsc::bench {

std::vector<std::filesystem::path> shippedScenes() {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::is_directory(scenesDir())) return out;
  for (const auto& e : std::filesystem::directory_iterator(scenesDir()))
    if (e.is_directory() && std::filesystem::exists(e.path() / "scene.yaml"))
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const Scene& scene(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Scene>> scenes;
  auto& s = scenes[name];
  if (!s) s = std::make_unique<Scene>(loadScene(scenesDir() / name));
  return *s;
}

const SceneArtifacts& artifacts(const std::string& name) {
  static std::map<std::string, std::unique_ptr<SceneArtifacts>> all;
  auto& a = all[name];
  if (!a) a = std::make_unique<SceneArtifacts>(preprocessScene(scene(name), PreprocessParams{}));
  return *a;
}

Eigen::VectorXd randomConfiguration(const RobotModel& robot, std::mt19937_64& rng) {
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  Eigen::VectorXd q(robot.dof());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < robot.dof(); ++i) {
    const double l = std::isfinite(lo[i]) ? lo[i] : -M_PI;
    const double h = std::isfinite(hi[i]) ? hi[i] : M_PI;
    q[i] = l + u(rng) * (h - l);
  }
  return q;
}

std::vector<Eigen::VectorXd> validConfigurations(const Scene& scene, double padding, int n,
                                                 std::uint64_t seed) {
  const CollisionWorld world(scene, padding);
  RobotQuery query;
  for (int i = 0; i < static_cast<int>(scene.movables.size()); ++i) query.movables.push_back(i);
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int tries = 0; static_cast<int>(out.size()) < n; ++tries) {
    if (tries > 1000 * n)
      throw std::runtime_error("too few collision-free configurations in " + scene.name);
    Eigen::VectorXd q = randomConfiguration(scene.robot_model, rng);
    if (!world.robotInCollision(q, query)) out.push_back(std::move(q));
  }
  return out;
}

}  // namespace rsc::bench
