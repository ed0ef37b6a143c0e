#pragma once
// Seeing a plan: a self-contained HTML replay (three.js, inlined) and PNG key
// frames rendered on the CPU (geometry/render.h) with the same colours.
// The app is rsc-view (tools/src/rsc_view.cpp).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rsc/geometry/file_io.h"
#include "rsc/geometry/pose.h"

namespace rsc {

struct Scene;
struct Plan;

// Where the viewer script (three.js and the page's code, bundled by esbuild
// from tools/viewer at build time) is read from: $RSC_VIEWER_JS when set, else
// the build tree's copy.
std::filesystem::path defaultViewerScript();

// Throws InputError naming `plan_file` when the plan does not fit the scene:
// joint names or waypoint sizes that differ from the robot's planning joints,
// non-finite values, an empty path, an unknown object, a grasp out of range.
void checkPlanFitsScene(const Scene& scene, const Plan& plan, const std::string& plan_file);

// The world at the start (at_end = false) or end of step `step`: robot joint
// values and every movable object's pose (initial poses, then each Manipulate
// step's final_pose once it is over).
struct PlanState {
  Eigen::VectorXd q;
  std::vector<Pose> X_WO;  // one per Scene::movables
};
PlanState planStateAt(const Scene& scene, const Plan& plan, int step, bool at_end);

// "navigate to box2", "manipulate box2 (grasp 1) to (0.41, 0.72)", ...
std::string stepLabel(const Scene& scene, const Plan& plan, int step);

struct ReplayOptions {
  std::filesystem::path viewer_script;  // empty: defaultViewerScript()
  // Time line: a segment between waypoints lasts as long as its fastest link
  // (origin) takes at linear_speed (m/s), or its largest link rotation at
  // angular_speed (rad/s), and at least 0.02 s.
  double linear_speed = 0.3;
  double angular_speed = 1.2;
};

struct ReplayStats {
  std::size_t html_bytes = 0;
  int meshes = 0;        // distinct meshes embedded (after de-duplication)
  int bodies = 0;        // statics + movables + robot links drawn
  int waypoints = 0;     // joint-space waypoints on the time line
  double duration = 0;   // seconds of motion
};

// The HTML page. Throws InputError for a plan that does not fit the scene (see
// checkPlanFitsScene, with `plan_file` named) or a viewer_script given but
// missing, std::runtime_error when the default viewer script is missing.
std::string replayHtml(const Scene& scene, const Plan& plan, const std::string& plan_file,
                       const ReplayOptions& options = {}, ReplayStats* stats = nullptr);

struct FrameOptions {
  int width = 960;
  int height = 720;
  int supersample = 2;
};

// PNGs at the start and end of every step (step_01_start.png,
// step_01_end.png, ...) in `dir` (created), each written atomically. Returns
// the files in order. The files and the folders it created are registered
// with `outputs` when given (the caller commits them); without it, a failure
// removes what was written before the InputError leaves.
std::vector<std::filesystem::path> writePlanFrames(const Scene& scene, const Plan& plan,
                                                   const std::string& plan_file,
                                                   const std::filesystem::path& dir,
                                                   const FrameOptions& options = {},
                                                   OutputFiles* outputs = nullptr);

}  // namespace rsc
