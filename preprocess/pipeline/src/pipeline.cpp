// loadOrBuildArtifacts (rsc/pipeline/pipeline.h).
#include "rsc/pipeline/pipeline.h"

#include <chrono>

#include "rsc/cache/cache_error.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/proximity/start_check.h"

namespace rsc {

ArtifactsLoad loadOrBuildArtifacts(const Scene& scene, const PreprocessParams& params,
                                   const std::filesystem::path& cache_path, CachePolicy policy,
                                   const ProgressFn& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ArtifactsLoad out;
  out.path = cache_path.empty() ? defaultCachePath(scene) : cache_path;
  auto finish = [&] {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(out);
  };
  if (policy == CachePolicy::kRebuild) {
    out.reason = "rebuild requested";
  } else if (!std::filesystem::exists(out.path)) {
    if (policy == CachePolicy::kLoadOnly)
      throw CacheError(CacheErrorKind::kNotFound, out.path.string(),
                       "no cache: run rsc-preprocess " + scene.dir.string() + " first");
    out.reason = "missing";
  } else {
    try {
      out.artifacts = loadArtifacts(out.path, scene);
      if (policy == CachePolicy::kLoadOnly ||
          computeFingerprint(scene, params) == out.artifacts.fingerprint)
        return finish();
      out.reason = "built with other parameters";
    } catch (const CacheError& e) {
      if (policy == CachePolicy::kLoadOnly) throw;
      out.reason = std::string(cacheErrorKindName(e.kind())) + ": " + e.what();
    }
  }
  // The matrix first: the start check skips the pairs it disables.
  const CollisionWorld world(scene, 0.0, false, SelfCollisionUse::kNone);
  if (progress) progress("cache", "building " + out.path.string() + " (" + out.reason + ")");
  const SelfCollisionMatrix matrix = computeSelfCollision(world, params);
  StartCheckOptions start;
  start.self_collision = &matrix;
  requireCollisionFreeStart(world, start);
  out.artifacts = preprocessScene(world, params, progress, &matrix);
  saveArtifacts(out.path, out.artifacts);
  out.built = true;
  return finish();
}

}  // namespace rsc
