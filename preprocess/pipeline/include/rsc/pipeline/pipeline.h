#pragma once
// The pipeline as a library (rsc::pipeline): load a scene's cached artefacts
// or build them in this process, then plan with cancel and progress hooks
// (PlannerOptions). For programs and bindings that run many plans in one process;
// rsc-plan itself keeps running rsc-preprocess as a separate process, as the
// design requires.
#include <filesystem>
#include <string>

#include "rsc/cache/artifacts.h"
#include "rsc/preprocess/preprocess.h"

namespace rsc {

struct Scene;

enum class CachePolicy {
  kLoadOnly,       // load the cache; a missing, broken or stale one is a CacheError
  kBuildIfNeeded,  // load it when current for these parameters, else build and save it
  kRebuild,        // always build and save
};

struct ArtifactsLoad {
  SceneArtifacts artifacts;
  std::filesystem::path path;  // the cache file read or written
  bool built = false;          // built in this call (and saved to `path`)
  std::string reason;          // why it was built: "missing", "stale: ...", "rebuild requested"
  double seconds = 0;          // wall time of this call
};

// `cache_path` empty: defaultCachePath(scene). A cache counts as current for
// kBuildIfNeeded when it loads (magic, version, checksums, fingerprint of the
// inputs) and was built with `params`. Building first checks the start state
// (requireCollisionFreeStart: InputError) and writes the cache atomically.
// Throws CacheError (kLoadOnly), InputError (bad scene), std::system_error
// (the cache cannot be written).
ArtifactsLoad loadOrBuildArtifacts(const Scene& scene, const PreprocessParams& params = {},
                                   const std::filesystem::path& cache_path = {},
                                   CachePolicy policy = CachePolicy::kBuildIfNeeded,
                                   const ProgressFn& progress = {});

}  // namespace rsc
