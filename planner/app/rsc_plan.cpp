// rsc-plan SCENE_DIR: loads a scene and its preprocessed cache, runs RSC and
// writes the plan (JSON). Exit codes: 0 solved, 2 bad input, 3 no plan within
// the limits, 1 internal error.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"
#include "rsc/cache/cache_error.h"
#include "rsc/cache/cache_reader.h"
#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/scene.h"
#include "rsc/plan/cli_options.h"
#include "rsc/plan/plan.h"
#include "rsc/planner/feasibility.h"
#include "rsc/planner/options.h"
#include "rsc/planner/rsc.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/fast_hull.h"
#include "rsc/proximity/scene_sanity.h"
#include "rsc/proximity/sphere_filter.h"
#include "rsc/proximity/start_check.h"

namespace fs = std::filesystem;

namespace {

// rsc-preprocess lives beside rsc-plan in the build tree (preprocess/) or in
// the same folder when installed; the planner never links it.
fs::path findPreprocessor(const char* argv0) {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) self = fs::absolute(argv0);
  const fs::path dir = self.parent_path();
  for (const fs::path& p :
       {dir / "rsc-preprocess", dir.parent_path() / "preprocess" / "rsc-preprocess"})
    if (fs::exists(p)) return p;
  return "rsc-preprocess";
}

// Runs rsc-preprocess; returns its exit code, or -1 when it did not exit
// (killed by a signal: `*how` names it, "killed by signal 6 (SIGABRT)").
int runPreprocessor(const fs::path& exe, const fs::path& scene_dir, const fs::path& cache,
                    std::string* how) {
  std::fprintf(stderr, "rsc-plan: rebuilding the cache with %s\n", exe.c_str());
  const pid_t pid = fork();
  if (pid < 0) {
    *how = std::string("cannot start it: ") + std::strerror(errno);
    return -1;
  }
  if (pid == 0) {
    const std::string s = scene_dir.string(), c = cache.string();
    execlp(exe.c_str(), exe.c_str(), s.c_str(), "--out", c.c_str(), "--force",
           static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) {
    *how = "exit " + std::to_string(WEXITSTATUS(status));
    return WEXITSTATUS(status);
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* abbrev = sigabbrev_np(sig);
    *how = "killed by signal " + std::to_string(sig) +
           (abbrev ? " (SIG" + std::string(abbrev) + ")" : std::string());
  } else {
    *how = "stopped with wait status " + std::to_string(status);
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Plans manipulation among movable obstacles with ResolveSpatialConstraints (RSC).\n"
      "Exit codes: 0 solved, 2 bad input or usage, 3 no plan within the limits, 1 internal error."};
  std::string scene_dir, cache_path, out_path;
  rsc::PlannerOptions opt;
  bool rebuild = false, quiet = false, reproducible = false, strict = false;
  app.add_option("SCENE_DIR", scene_dir, "scene directory (with scene.yaml)")->required();
  app.add_option("--cache", cache_path,
                 "cache file (default: SCENE_DIR/.rsc-cache/artifacts.rsccache)")
      ->check(rsc::cli::nonEmptyPath());
  app.add_option("-o,--output", out_path, "plan file to write (JSON)")
      ->check(rsc::cli::nonEmptyPath());
  // Every planning option from the one table (options.h) that the Python
  // module's keywords are built from too.
  rsc::cli::addTableOptions(app, opt, rsc::planOptionTable());
  app.add_flag("--rebuild-cache", rebuild, "rebuild a missing or stale cache with rsc-preprocess");
  app.add_flag(
      "--reproducible", reproducible,
      "write 0 for the wall-clock timings so the plan file depends only on scene and seed");
  app.add_flag(
      "--strict", strict,
      "treat the scene sanity report's warnings (floating objects, open meshes, implausible "
      "sizes) as errors");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;

  return rsc::cli::run("rsc-plan", [&]() -> int {
    const auto t_load0 = std::chrono::steady_clock::now();
    // The cache is opened first: a current one gives the scene its meshes
    // (no mesh file is parsed, only hashed) and is read once.
    const fs::path cache =
        cache_path.empty() ? rsc::defaultCachePathFor(scene_dir) : fs::path(cache_path);
    const rsc::EarlyCache early = rsc::openEarlyCache(cache, rsc::sceneDirOf(scene_dir));
    rsc::SceneLoadOptions load_options;
    load_options.urdf.mesh_source = &early.meshes;
    rsc::Scene scene = rsc::loadScene(scene_dir, load_options);
    // Without a usable cache the start state is checked at once, but for the
    // robot's own link pairs, which the cache's self-collision matrix decides.
    const auto earlyStartCheck = [&] {
      const rsc::CollisionWorld world(scene, 0.0);
      rsc::StartCheckOptions start;
      start.self = false;
      rsc::requireCollisionFreeStart(world, start);  // InputError: exit 2 below
    };
    rsc::SceneArtifacts artifacts;
    try {
      // Through loadArtifacts even when there is no cache: it also removes
      // temp files left by a preprocessor killed mid-write.
      try {
        artifacts = rsc::loadArtifacts(cache, scene, early.reader.get());
      } catch (const rsc::CacheError& e) {
        if (e.kind() != rsc::CacheErrorKind::kNotFound) throw;
        throw rsc::CacheError(
            rsc::CacheErrorKind::kNotFound, cache.string(),
            "no cache: run rsc-preprocess " + scene_dir + " first (or pass --rebuild-cache)");
      }
    } catch (const rsc::CacheError& e) {
      earlyStartCheck();
      if (!rebuild) {
        std::fprintf(stderr, "rsc-plan: %s\n", e.what());
        return rsc::kExitBadInput;
      }
      std::string how;
      const int rc = runPreprocessor(findPreprocessor(argv[0]), scene_dir, cache, &how);
      if (rc != 0) {
        std::fprintf(stderr, "rsc-plan: rsc-preprocess failed (%s)\n", how.c_str());
        return rc == rsc::kExitBadInput ? rsc::kExitBadInput : rsc::kExitInternal;
      }
      artifacts = rsc::loadArtifacts(cache, scene);
    }
    // The run-time hulls of the worlds below, as rsc-preprocess computed
    // them (a padding other than the default computes the missing ones).
    {
      std::vector<rsc::ConvexHullEntry> hulls;
      hulls.reserve(artifacts.hulls.size());
      for (const rsc::CachedHull& h : artifacts.hulls)
        hulls.push_back({rsc::ConvexHullKey{h.points, h.hash}, h.hull});
      rsc::preloadConvexHulls(hulls);
      // And the large meshes' triangle trees, rebuilt from their layouts.
      std::vector<rsc::TriangleTreeEntry> trees;
      trees.reserve(artifacts.trees.size());
      for (rsc::CachedTriangleTree& t : artifacts.trees)
        trees.push_back(
            {t.mesh_hash, t.vertices, t.triangles, {std::move(t.order), std::move(t.topology)}});
      rsc::preloadTriangleTrees(std::move(trees));
      // And the sphere filter's covers of the link hulls.
      std::vector<rsc::HullCover> covers;
      covers.reserve(artifacts.hull_covers.size());
      for (rsc::CachedHullCover& c : artifacts.hull_covers)
        covers.push_back({std::move(c.hull), std::move(c.cover)});
      rsc::preloadHullCovers(std::move(covers));
    }
    // The planner's worlds skip the matrix's pairs from now on.
    rsc::useCachedSelfCollision(scene, artifacts);
    // One exact world for the checks before the search (the search builds
    // its own, padded); it tests the matrix's "never" pairs.
    rsc::CollisionWorld exact(scene, 0.0, false, rsc::SelfCollisionUse::kCheckNever);
    rsc::requireCollisionFreeStart(exact);  // InputError: exit 2 below
    if (!quiet) {
      const auto fixed = rsc::fixedLinkContacts(exact);
      if (!fixed.empty())
        std::fprintf(
            stderr, "rsc-plan: note: links fixed to the world are not tested against statics: %s\n",
            rsc::describeStartContacts(exact, fixed).c_str());
    }
    {
      // The sanity report with the cache's hulls (no CGAL here); the start
      // state was checked above.
      std::vector<rsc::TriangleMesh> hulls;
      for (const auto& o : artifacts.objects) hulls.push_back(o.hull);
      rsc::SanityOptions so;
      so.start_state = false;
      for (const std::string& w : rsc::requireSaneScene(exact, hulls, strict, so))
        if (!quiet) std::fprintf(stderr, "rsc-plan: warning: %s\n", w.c_str());
    }
    const double t_load =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load0).count();

    // The start was checked above; a goal object that no grasp can hold at
    // its start and its goal pose fails at once, saying why (exit 3).
    const rsc::PlanResult result =
        rsc::planWithChecks(exact, artifacts, opt, rsc::PlanRequest::fromScene(scene));
    const rsc::PlanStats& st = result.plan.stats;
    if (result.status == rsc::PlanStatus::Solved) {
      if (!out_path.empty()) rsc::writePlan(out_path, result.plan, {reproducible});
      if (!quiet) {
        std::printf("%s: solved (seed %llu) in %.3f s, %zu steps\n", scene.name.c_str(),
                    static_cast<unsigned long long>(st.seed), st.t_total, result.plan.steps.size());
        std::printf("  objects moved (%zu):", result.plan.objects_moved.size());
        for (const auto& o : result.plan.objects_moved) std::printf(" %s", o.c_str());
        std::printf(
            "\n  time [s]: rrt %.4f  sv %.4f  place %.4f  M %.4f  N %.4f  grasp %.4f"
            "  (load %.4f)\n",
            st.t_rrt, st.t_sv, st.t_place, st.t_M, st.t_N, st.t_grasp, t_load);
        std::printf("  search: %d round(s), %d node(s), %d RRT call(s), %lld collision checks\n",
                    st.rounds, st.nodes, st.rrt_calls, st.collision_checks);
        // A current cache serves every mesh, run-time hull and large
        // triangle tree: 0, 0 and 0.
        std::printf(
            "  start-up: %llu mesh file(s) parsed, %llu run-time hull(s) computed, %llu large "
            "triangle tree(s) built\n",
            static_cast<unsigned long long>(rsc::meshFilesParsed()),
            static_cast<unsigned long long>(rsc::convexHullsComputed()),
            static_cast<unsigned long long>(rsc::triangleTreesBuilt()));
        if (!out_path.empty()) std::printf("  plan written to %s\n", out_path.c_str());
      }
      return rsc::kExitOk;
    }
    std::fprintf(stderr, "rsc-plan: %s: no plan: %s\n", scene.name.c_str(), result.message.c_str());
    return rsc::kExitNoPlan;
  });
}
