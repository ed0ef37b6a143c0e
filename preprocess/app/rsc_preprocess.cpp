// rsc-preprocess SCENE_DIR: the offline stage. Builds the scene's cache of
// support regions, placements, hulls and grasp-approach flags.
// Exit codes: 0 success, 2 bad input or usage, 1 internal error.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rsc/cache/artifacts.h"
#include "rsc/cache/cache_error.h"
#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/common/file_io.h"
#include "rsc/model/scene.h"
#include "rsc/model/self_collision.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/preprocess/preview_frames.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/scene_sanity.h"
#include "rsc/proximity/start_check.h"
#include "rsc/surfaces/hull.h"

namespace fs = std::filesystem;

namespace {

// The matrix: counts per reason, then every pair with its reason.
nlohmann::ordered_json selfCollisionReport(const rsc::Scene& scene,
                                           const rsc::SelfCollisionMatrix& m) {
  nlohmann::ordered_json j;
  j["samples"] = m.samples;
  const auto counts = m.counts();
  nlohmann::ordered_json c = nlohmann::ordered_json::object();
  for (int r = 0; r < rsc::kNumSelfCollisionReasons; ++r)
    c[rsc::selfCollisionReasonName(static_cast<rsc::SelfCollisionReason>(r))] = counts[r];
  j["counts"] = c;
  j["pairs"] = nlohmann::ordered_json::array();
  const rsc::RobotModel& robot = scene.robot_model;
  for (const auto& p : m.pairs)
    j["pairs"].push_back({{"link1", robot.link(p.link_a).name},
                          {"link2", robot.link(p.link_b).name},
                          {"reason", rsc::selfCollisionReasonName(p.reason)},
                          {"fraction", p.fraction}});
  return j;
}

nlohmann::ordered_json report(const rsc::Scene& scene, const rsc::SceneArtifacts& a,
                              const std::vector<std::string>& warnings) {
  nlohmann::ordered_json j;
  j["scene"] = scene.name;
  j["fingerprint"] = a.fingerprint.hex();
  j["regions"] = nlohmann::ordered_json::array();
  for (const auto& r : a.regions) {
    j["regions"].push_back(
        {{"owner", scene.statics.at(r.owner).name},
         {"height", r.height},
         {"area", r.area},
         {"headroom", std::isfinite(r.headroom) ? nlohmann::ordered_json(r.headroom)
                                                : nlohmann::ordered_json(nullptr)}});
  }
  j["objects"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const auto& o = a.objects[i];
    int kept = 0, blocked = 0;
    for (const auto& pc : o.placements)
      for (auto f : pc.grasp_clear) (f ? kept : blocked)++;
    for (auto f : o.initial_grasp_clear) (f ? kept : blocked)++;
    j["objects"].push_back({{"name", o.name},
                            {"placements", o.placements.size()},
                            {"grasp_pairs_kept", kept},
                            {"grasp_pairs_blocked", blocked}});
  }
  // Sphere models of the links (not used by the planner yet): count and
  // volume excess over the hull (sum of volumes; the union's, sampled).
  j["link_spheres"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < a.link_spheres.size() && i < a.links.size(); ++i) {
    if (a.link_spheres[i].spheres.empty()) continue;
    const rsc::SphereCoverStats st = rsc::sphereCoverStats(a.link_spheres[i], a.links[i].hull);
    j["link_spheres"].push_back({{"link", a.links[i].name},
                                 {"spheres", st.spheres},
                                 {"bounding_radius", st.bounding_radius},
                                 {"hull_volume", st.hull_volume},
                                 {"sphere_volume_sum", st.sphere_volume_sum},
                                 {"union_volume", st.union_volume}});
  }
  j["self_collision"] = selfCollisionReport(scene, a.self_collision);
  j["warnings"] = warnings;
  j["timings"] = a.timings;
  return j;
}

// One line per link with spheres: count, bounding radius, volume excess.
void printSpheres(const rsc::SceneArtifacts& a) {
  for (size_t i = 0; i < a.link_spheres.size() && i < a.links.size(); ++i) {
    if (a.link_spheres[i].spheres.empty()) continue;
    const rsc::SphereCoverStats st = rsc::sphereCoverStats(a.link_spheres[i], a.links[i].hull);
    const double hv = st.hull_volume > 0 ? st.hull_volume : 1.0;
    std::printf(
        "  link %-18s %3d spheres, bounding r=%.3f m, union %.2fx / sum %.2fx the hull's volume\n",
        a.links[i].name.c_str(), st.spheres, st.bounding_radius, st.union_volume / hv,
        st.sphere_volume_sum / hv);
  }
}

// --settle: the scene file with every sunk movable lifted to rest on its
// support, beside the original (SCENE.settled.yaml), by a textual edit of
// the heights. Refuses (exit 2, nothing written) a start state that a lift
// does not make collision-free.
int settleScene(const rsc::CollisionWorld& world, const rsc::StartCheckOptions& options,
                bool quiet) {
  const rsc::Scene& scene = world.scene();
  const std::vector<rsc::StartContact> contacts = rsc::checkStartState(world, options);
  const std::vector<rsc::SettleChange> changes = rsc::settleChanges(contacts, world);
  for (const rsc::StartContact& c : contacts) {
    const bool lifted =
        c.a.kind == rsc::BodyRef::Kind::Movable &&
        std::any_of(changes.begin(), changes.end(),
                    [&](const rsc::SettleChange& ch) { return ch.movable == c.a.index; });
    if (!std::isfinite(c.lift) && !lifted) rsc::requireCollisionFreeStart(world, options);
  }
  if (changes.empty()) {
    if (!quiet)
      std::printf("%s: nothing to settle: no object sinks into its support\n", scene.name.c_str());
    return rsc::kExitOk;
  }
  std::vector<std::pair<int, double>> heights;
  for (const rsc::SettleChange& ch : changes) {
    // Up to the next 0.1 mm, so that the written value rests (never sinks).
    const double lift = std::ceil(ch.lift * 1e4 - 1e-3) / 1e4;
    heights.emplace_back(ch.movable, scene.movables[ch.movable].X_WO.translation().z() + lift);
  }
  const fs::path target = scene.file.parent_path() / (scene.file.stem().string() + ".settled.yaml");
  rsc::OutputFiles outputs;
  outputs.write(target, rsc::sceneTextWithHeights(scene.file, heights));
  outputs.commit();
  for (std::size_t i = 0; i < changes.size() && !quiet; ++i) {
    const rsc::SettleChange& ch = changes[i];
    std::printf("  movable '%s': z %g -> %g (lifted %.1f mm to rest on '%s')\n",
                scene.movables[ch.movable].name.c_str(),
                scene.movables[ch.movable].X_WO.translation().z(), heights[i].second,
                ch.lift * 1000.0, scene.statics[ch.support].name.c_str());
  }
  if (!quiet)
    std::printf(
        "%s: settled scene written to %s (the original is unchanged; run rsc-preprocess on it)\n",
        scene.name.c_str(), target.c_str());
  return rsc::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Offline stage of rsc: support surfaces (CGAL), exact area-weighted placements, convex\n"
      "hulls and grasp-approach ray checks (Embree), written to a versioned cache.\n"
      "Exit codes: 0 success, 2 bad input or usage, 1 internal error."};
  std::string scene_dir, out_path, report_path, frames_dir;
  rsc::PreprocessParams params;
  std::string srdf_pairs_path;
  bool force = false, quiet = false, strict = false, settle = false;
  app.add_option("SCENE_DIR", scene_dir, "scene directory (with scene.yaml)")->required();
  app.add_option("--out", out_path, "cache file (default: SCENE_DIR/.rsc-cache/artifacts.rsccache)")
      ->check(rsc::cli::nonEmptyPath());
  // Each sampler attempt gives at most one placement: more cannot be found.
  const int max_attempts = params.max_placement_attempts;
  app.add_option("--placements", params.placements_per_object, "stable placements per object")
      ->capture_default_str()
      ->check(rsc::cli::integer(0, max_attempts,
                                "the sampler makes at most " + std::to_string(max_attempts) +
                                    " attempts per object, each giving at most one placement"));
  app.add_option("--seed", params.seed, "seed of the placement sampler")
      ->capture_default_str()
      ->check(rsc::cli::unsigned64());
  app.add_flag("--rejection-sampler", params.rejection_sampler,
               "sample placements with the paper's bounding-box rejection sampler (Eq. 2-3)");
  app.add_option("--normal-tolerance", params.support.normal_tolerance_deg,
                 "degrees from +z for a supporting face")
      ->capture_default_str()
      ->check(rsc::cli::number({0.0, 90.0, "a tilt from +z is at most 90 degrees"}, "deg"));
  app.add_option(
         "--support-triangle-budget", params.support.max_triangles,
         "static meshes with more triangles are simplified to this many for support extraction "
         "(0: no limit; time and memory grow with it)")
      ->capture_default_str()
      ->check(rsc::cli::integer(0));
  app.add_option(
         "--self-collision-samples", params.self_collision_samples,
         "random configurations for the self-collision matrix (link pairs never or always in "
         "contact are not tested by the planner; seeded by --seed)")
      ->capture_default_str()
      ->check(rsc::cli::integer(0));
  app.add_option("--write-srdf-pairs", srdf_pairs_path,
                 "write the self-collision matrix as SRDF <disable_collisions> lines to this file")
      ->check(rsc::cli::nonEmptyPath());
  app.add_flag(
      "--settle", settle,
      "write the scene with every movable that sinks up to 2 cm into its support lifted to "
      "rest on it, to SCENE.settled.yaml beside the scene file (never over it), and stop");
  app.add_flag("--force", force, "rebuild even when the cache is up to date");
  app.add_option("--report", report_path, "write a JSON report (regions, objects, timings)")
      ->check(rsc::cli::nonEmptyPath());
  app.add_option(
         "--frames", frames_dir,
         "draw the support regions, placements and blocked grasp approaches (PNG, from above "
         "and in perspective) into this folder")
      ->check(rsc::cli::nonEmptyPath());
  app.add_flag(
      "--strict", strict,
      "treat the scene sanity report's warnings (floating objects, open meshes, implausible "
      "sizes) as errors");
  app.add_flag("-q,--quiet", quiet, "no progress output");
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;

  return rsc::cli::run("rsc-preprocess", [&]() -> int {
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    if (!quiet) std::fprintf(stderr, "[%6.3f s] loading scene %s\n", elapsed(), scene_dir.c_str());
    const rsc::Scene scene = rsc::loadScene(scene_dir);
    // One exact world for the checks and the offline stage.
    const rsc::CollisionWorld world(scene, 0.0);
    const fs::path out = out_path.empty() ? rsc::defaultCachePath(scene) : fs::path(out_path);
    // A current cache keeps its matrix; otherwise it is computed first: the
    // start check skips the pairs it disables (but tests its "never" pairs).
    std::optional<rsc::SceneArtifacts> existing;
    if (!force && fs::exists(out)) {
      try {
        rsc::SceneArtifacts a = rsc::loadArtifacts(out, scene);
        if (rsc::computeFingerprint(scene, params) == a.fingerprint) existing = std::move(a);
      } catch (const rsc::CacheError&) {
        // Stale or broken: rebuild below.
      }
    }
    rsc::SelfCollisionMatrix matrix;
    double t_matrix = 0.0;
    if (existing) {
      matrix = existing->self_collision;
    } else {
      const double t = elapsed();
      if (!quiet)
        std::fprintf(stderr, "[%6.3f s] self-collision: %d configurations, %d links\n", t,
                     params.self_collision_samples, scene.robot_model.numLinks());
      matrix = rsc::computeSelfCollision(world, params);
      t_matrix = elapsed() - t;
    }
    rsc::StartCheckOptions start_options;
    start_options.self_collision = &matrix;
    if (settle) return settleScene(world, start_options, quiet);
    rsc::requireCollisionFreeStart(world, start_options);  // InputError: exit 2 below
    std::vector<std::string> sanity;
    {
      std::vector<rsc::TriangleMesh> hulls;
      for (const auto& m : scene.movables) hulls.push_back(rsc::convexHull(m.mesh));
      rsc::SanityOptions so;
      so.start_state = false;
      sanity = rsc::requireSaneScene(world, hulls, strict, so);
    }
    // Warnings go to stderr even with -q: they are not progress.
    auto warn = [&sanity](std::vector<std::string> lines) {
      lines.insert(lines.begin(), sanity.begin(), sanity.end());
      for (const auto& w : lines) std::fprintf(stderr, "rsc-preprocess: warning: %s\n", w.c_str());
      return lines;
    };
    // The report and the frames are written to temporary files first, the
    // cache last, and they are renamed into place together: a failing exit
    // leaves the earlier cache, report and frames as they were.
    rsc::OutputFiles outputs;
    std::string frames_line;
    auto drawFrames = [&](const rsc::SceneArtifacts& a) {
      if (frames_dir.empty()) return;
      const double t = elapsed();
      const auto files = rsc::writePreprocessFrames(scene, a, frames_dir, {}, &outputs);
      char line[64];
      std::snprintf(line, sizeof line, " (%.2f s)", elapsed() - t);
      frames_line =
          "  frames: " + std::to_string(files.size()) + " pictures in " + frames_dir + line + "\n";
    };

    auto writeSrdfPairs = [&] {
      if (!srdf_pairs_path.empty())
        outputs.write(srdf_pairs_path, "<!-- self-collision matrix of '" +
                                           scene.robot_model.name() + "' by rsc-preprocess (" +
                                           rsc::describeSelfCollisionCounts(matrix) + ") -->\n" +
                                           rsc::srdfDisableLines(scene.robot_model, matrix));
    };
    if (existing) {
      if (!quiet)
        std::fprintf(stderr, "[%6.3f s] cache %s is up to date\n", elapsed(), out.c_str());
      if (!quiet)
        std::printf("  self-collision matrix: %s\n",
                    rsc::describeSelfCollisionCounts(matrix).c_str());
      const auto warnings = warn(rsc::approachWarnings(scene, *existing));
      if (!report_path.empty())
        outputs.write(report_path, report(scene, *existing, warnings).dump(2) + "\n");
      writeSrdfPairs();
      drawFrames(*existing);
      outputs.commit();
      if (!quiet) std::printf("%s", frames_line.c_str());
      return rsc::kExitOk;
    }

    rsc::SceneArtifacts a = rsc::preprocessScene(
        world, params,
        [&](const std::string& stage, const std::string& detail) {
          if (!quiet)
            std::fprintf(stderr, "[%6.3f s] %s: %s\n", elapsed(), stage.c_str(), detail.c_str());
        },
        &matrix);
    a.timings["self_collision"] = t_matrix;
    const auto warnings = warn(rsc::approachWarnings(scene, a));
    if (!report_path.empty()) outputs.write(report_path, report(scene, a, warnings).dump(2) + "\n");
    writeSrdfPairs();
    drawFrames(a);
    rsc::saveArtifacts(out, a);
    outputs.commit();
    if (!quiet) {
      std::printf("%s: cache written to %s\n", scene.name.c_str(), out.c_str());
      double area = 0;
      for (const auto& r : a.regions) area += r.area;
      std::printf("  support regions: %zu, total area %.4f m^2\n", a.regions.size(), area);
      for (const auto& r : a.regions)
        std::printf("    %-16s z=%.4f area=%.4f headroom=%s\n", scene.statics[r.owner].name.c_str(),
                    r.height, r.area,
                    std::isfinite(r.headroom) ? std::to_string(r.headroom).c_str() : "open");
      std::printf("  self-collision matrix: %s, %.3f s\n",
                  rsc::describeSelfCollisionCounts(matrix).c_str(), t_matrix);
      for (size_t i = 0; i < a.objects.size(); ++i) {
        int kept = 0, blocked = 0;
        for (const auto& pc : a.objects[i].placements)
          for (auto f : pc.grasp_clear) (f ? kept : blocked)++;
        std::printf("  %-16s %4zu placements, grasp/placement pairs kept %d, blocked %d\n",
                    a.objects[i].name.c_str(), a.objects[i].placements.size(), kept, blocked);
      }
      printSpheres(a);
      std::printf("  time [s]:");
      for (const auto& [k, v] : a.timings) std::printf(" %s %.4f", k.c_str(), v);
      std::printf("  (total %.3f)\n", elapsed());
      std::printf("%s", frames_line.c_str());
    }
    return rsc::kExitOk;
  });
}
