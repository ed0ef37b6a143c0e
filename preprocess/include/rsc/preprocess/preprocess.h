#pragma once
// The offline stage: scene -> SceneArtifacts (DESIGN.md, "The offline stage").
#include <functional>
#include <string>

#include "rsc/cache/artifacts.h"

namespace rsc {

struct Scene;
class RobotModel;

// Called at the start of each stage with its name and a one-line detail.
using ProgressFn = std::function<void(const std::string& stage, const std::string& detail)>;

// Support regions (CGAL), placement candidates per movable object (exact
// area-weighted sampler, or the paper's rejection sampler), convex hulls and
// lever-arm bounds of links and objects, grasp-approach flags (Embree), and
// the input fingerprint. Deterministic for params.seed.
SceneArtifacts preprocessScene(const Scene& scene, const PreprocessParams& params,
                               const ProgressFn& progress = {});

// Per robot link: hull of its collision geometry and lever-arm bounds about
// every planning joint (see LinkArtifacts).
std::vector<LinkArtifacts> computeLinkArtifacts(const RobotModel& robot);

}  // namespace rsc
