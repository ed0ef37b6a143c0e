#pragma once
// Pictures of what the offline stage found (rsc-preprocess --frames), so a
// user can see why an object was or was not placed somewhere: the support
// regions, the sampled placements and the grasp approaches that Embree found
// blocked by static geometry, over the scene, from above and in perspective.
// Drawn with geometry/render.h in the colours of the plan replay.
#include <filesystem>
#include <vector>

#include "rsc/common/file_io.h"

namespace rsc {

struct Scene;
struct SceneArtifacts;

// The picture is width x height; captions and legend go on a band below it.
struct PreviewFrameOptions {
  int width = 960;
  int height = 720;
  int supersample = 2;
};

// Writes into `dir` (created): overview_top.png and overview_perspective.png
// (every region, every object's placements, blocked approaches), and per
// movable object <name>_top.png and <name>_perspective.png (that object's
// placements with their footprints, each grasp approach green when clear and
// red when blocked). Returns the files written. Throws InputError when `dir`
// cannot be created or a file cannot be written. The files and the folders
// it created are registered with `outputs` when given (the caller commits
// them); without it, a failure removes what was written.
std::vector<std::filesystem::path> writePreprocessFrames(const Scene& scene,
                                                         const SceneArtifacts& artifacts,
                                                         const std::filesystem::path& dir,
                                                         const PreviewFrameOptions& options = {},
                                                         OutputFiles* outputs = nullptr);

}  // namespace rsc
