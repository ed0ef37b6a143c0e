// rsc-sphere-check SCENE_DIR... [--states N] [--seed S]: the sphere filter's
// cross-check (rsc/bench/sphere_check.h) on each scene; a table on stdout.
// Exit 0 when no state disagrees, 1 when some does, 2 for bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "rsc/bench/sphere_check.h"
#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"

int main(int argc, char** argv) {
  CLI::App app{"The sphere filter against the exact collision check, on random states"};
  std::vector<std::string> scenes;
  rsc::bench::SphereCheckConfig config;
  app.add_option("SCENE_DIR", scenes, "scene directories")->required();
  app.add_option("--states", config.states, "states per scene (over every configuration)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", config.seed, "seed of the states")->capture_default_str();
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;
  return rsc::cli::run("rsc-sphere-check", [&]() -> int {
    long long disagreements = 0;
    std::printf(
        "| scene | configuration | states | colliding | disagreements | filter cleared | exact "
        "us/check | two-level us/check | speed-up "
        "|\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const std::string& dir : scenes) {
      const rsc::Scene scene = rsc::loadScene(dir);
      const rsc::bench::SphereCheckResult r = rsc::bench::crossCheckSpheres(scene, config);
      double te = 0, tf = 0;
      long long asked = 0, cleared = 0, colliding = 0;
      for (const auto& row : r.rows) {
        std::printf("| %s | %s | %lld | %.0f%% | %lld | %.0f%% | %.2f | %.2f | %.2fx |\n",
                    dir.c_str(), row.config.c_str(), row.states,
                    100.0 * row.colliding / std::max(1LL, row.states), row.disagreements,
                    100.0 * row.filter_cleared / std::max(1LL, row.filter_asked),
                    1e6 * row.exact_seconds / std::max(1LL, row.states),
                    1e6 * row.filtered_seconds / std::max(1LL, row.states),
                    row.exact_seconds / std::max(1e-12, row.filtered_seconds));
        if (row.disagreements)
          std::fprintf(stderr, "rsc-sphere-check: %s, %s: %s\n", dir.c_str(), row.config.c_str(),
                       row.first_disagreement.c_str());
        te += row.exact_seconds;
        tf += row.filtered_seconds;
        asked += row.filter_asked;
        cleared += row.filter_cleared;
        colliding += row.colliding;
      }
      std::printf("| **%s** | all | %lld | %.0f%% | %lld | %.0f%% | %.2f | %.2f | %.2fx |\n",
                  dir.c_str(), r.states(), 100.0 * colliding / std::max(1LL, r.states()),
                  r.disagreements(), 100.0 * cleared / std::max(1LL, asked),
                  1e6 * te / std::max(1LL, r.states()), 1e6 * tf / std::max(1LL, r.states()),
                  te / std::max(1e-12, tf));
      std::fflush(stdout);
      disagreements += r.disagreements();
    }
    return disagreements ? 1 : 0;
  });
}
