#pragma once
// Seeing a plan: a self-contained HTML replay (three.js, inlined) and PNG key
// frames rendered on the CPU (geometry/render.h) with the same colours.
// The app is rsc-view (tools/view/src/rsc_view.cpp).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "rsc/common/file_io.h"
#include "rsc/common/pose.h"
#include "rsc/render/render.h"

namespace rsc {

struct Scene;
struct Plan;

// Where the viewer script (three.js and the page's code, bundled by esbuild
// from tools/view/viewer at build time) is read from: $RSC_VIEWER_JS when set, else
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
  int meshes = 0;       // distinct meshes embedded (after de-duplication)
  int bodies = 0;       // statics + movables + robot links drawn
  int waypoints = 0;    // joint-space waypoints on the time line
  double duration = 0;  // seconds of motion
};

// The HTML page. Throws InputError for a plan that does not fit the scene (see
// checkPlanFitsScene, with `plan_file` named) or a viewer_script given but
// missing, std::runtime_error when the default viewer script is missing.
std::string replayHtml(const Scene& scene, const Plan& plan, const std::string& plan_file,
                       const ReplayOptions& options = {}, ReplayStats* stats = nullptr);

// Where the key frames' camera looks, always from defaultViewDirection() so
// that the frames of one plan compare: at the whole scene (statics, every
// object pose of the plan, the robot at every waypoint), or at each step's
// work area (StepFocus::work_area), the same for the step's start and end.
enum class FrameView { Overview, Step };

struct FrameOptions {
  int width = 960;
  int height = 720;
  int supersample = 2;
  FrameView view = FrameView::Step;
  // Also a contact sheet, sheet.png: every step's end frame in a grid (tiles
  // rendered at their own size, so that labels stay sharp), each captioned
  // with its step number, operation and object. `sheet_width` pixels wide.
  // A plan without steps has no sheet (its one frame is scene.png).
  bool sheet = false;
  int sheet_width = 1200;
};

// What a step's frames are about. The object in focus is the one the step
// manipulates, or for a Navigate step the one the next step grasps (-1 for a
// Navigate step that leads to no grasp). The plan records no blockers, so
// they are inferred as the search of the paper (Sec. III) would have found
// them: objects moved earlier in the plan whose pose before that move lies
// in the way (within 1 cm) of the robot, or of the carried object, along
// the focus object's own moves: its Manipulate step and the Navigate step
// leading to it, path segments subdivided to 0.05 rad / 5 mm.
struct StepFocus {
  int object = -1;                   // index into Scene::movables
  Pose X_start = Pose::Identity();   // the focus object's pose before and after
  Pose X_target = Pose::Identity();  // its Manipulate step (equal when it has none)
  std::vector<int> blockers;         // indices into Scene::movables, in plan order
  std::vector<int> blocker_step;     // per blocker: the (0-based) step that moved it out of the way
  std::vector<int> goals;            // the goal objects (Scene::goals order)
  // The robot over the step's path (with the carried object), the focus
  // object at both poses and the blockers where they are during the step.
  Eigen::AlignedBox3d work_area;
};
// One per plan step. Throws InputError as checkPlanFitsScene.
std::vector<StepFocus> stepFoci(const Scene& scene, const Plan& plan, const std::string& plan_file);

// The camera of step `step`'s frames (`foci` from stepFoci), or of the
// whole plan for FrameView::Overview or a plan without steps.
Camera frameCamera(const Scene& scene, const Plan& plan, const std::vector<StepFocus>& foci,
                   int step, const FrameOptions& options);

// What the frame at the start or end of `step` draws: the scene's items in
// sceneItems order (statics, movables, robot links; the focus object in its
// full colour with a dark outline, the others muted) followed by the focus
// object's ghost at its other pose; labels for the focus object, its
// blockers and the goal objects only, and a legend of those. `link_meshes`
// (robotLinkMeshes) and `scene` must outlive the result. With `panels`
// false there is no caption or legend (the contact sheet's tiles).
RenderScene planFrameScene(const Scene& scene, const Plan& plan, const std::vector<StepFocus>& foci,
                           int step, bool at_end, const std::vector<TriangleMesh>& link_meshes,
                           bool panels = true);

// PNGs at the start and end of every step (step_01_start.png,
// step_01_end.png, ...) in `dir` (created), and sheet.png with
// FrameOptions::sheet, each written atomically. Returns the files in order.
// The files and the folders it created are registered with `outputs` when
// given (the caller commits them); without it, a failure removes what was
// written before the InputError leaves.
std::vector<std::filesystem::path> writePlanFrames(const Scene& scene, const Plan& plan,
                                                   const std::string& plan_file,
                                                   const std::filesystem::path& dir,
                                                   const FrameOptions& options = {},
                                                   OutputFiles* outputs = nullptr);

}  // namespace rsc
