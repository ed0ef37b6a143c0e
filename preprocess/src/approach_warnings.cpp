// Warnings from the grasp-approach flags (DESIGN.md, offline stage item 5): a
// scene written by someone else often gets robot.approach wrong (an axis
// that points the corridor into the table), and then every pair is dropped
// before any IK is tried and the planner can only say "no plan".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>

#include "rsc/model/scene.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/raycast/rays.h"

namespace rsc {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string corridor(const Scene& scene) {
  const RobotSpec& r = scene.robot;
  return "robot.approach axis [" + num(r.approach_axis.x()) + " " + num(r.approach_axis.y()) + " " +
         num(r.approach_axis.z()) + "], length " + num(r.approach_length) + ", width " +
         num(r.approach_width) + " x " + num(r.approach_height);
}

// The corridor of grasp X_OG with the object at X_WO runs from the grasp
// back along -axis (world frame), towards where the gripper comes from.
Eigen::Vector3d corridorDirection(const Scene& scene, const Pose& X_WO, const Pose& X_OG) {
  return -((X_WO * X_OG).linear() * scene.robot.approach_axis.normalized());
}

// Why the corridors with the object at X_WO (`where`) are blocked, as far as the
// centre ray of each tells: the statics it runs into, and whether the
// corridors mostly run downwards (the gripper coming up through the support).
std::string likelyCause(const Scene& scene, const RayScene& rays, const MovableObject& obj,
                        const Pose& X_WO, const std::string& where) {
  std::set<int> hit;
  int down = 0;
  for (const Pose& X_OG : obj.grasps) {
    const Eigen::Vector3d d = corridorDirection(scene, X_WO, X_OG);
    if (d.z() < -0.7) ++down;
    const RayHit h =
        rays.intersect((X_WO * X_OG).translation(), d, 0.0, scene.robot.approach_length);
    if (h.hit()) hit.insert(h.mesh);
  }
  std::string out;
  if (!hit.empty()) {
    out += "the corridors run into ";
    bool first = true;
    for (int s : hit) {
      out += (first ? "static '" : ", static '") + scene.statics[s].name + "'";
      first = false;
    }
  }
  if (2 * down > static_cast<int>(obj.grasps.size())) {
    out += std::string(out.empty() ? "" : "; ") + "at " + where +
           " the corridors run downwards from the grasp (the gripper would come up "
           "through what the object stands on)";
  }
  return out;
}

}  // namespace

std::vector<std::string> approachWarnings(const Scene& scene, const SceneArtifacts& artifacts) {
  std::vector<std::string> out;
  std::unique_ptr<RayScene> rays;  // built only when a warning needs a cause
  const auto rayScene = [&]() -> const RayScene& {
    if (!rays) {
      std::vector<TriangleMesh> statics_W;
      for (const auto& s : scene.statics) statics_W.push_back(s.mesh.transformed(s.X_WO));
      rays = std::make_unique<RayScene>(statics_W);
    }
    return *rays;
  };
  const std::size_t n = std::min(scene.movables.size(), artifacts.objects.size());
  for (std::size_t i = 0; i < n; ++i) {
    const MovableObject& obj = scene.movables[i];
    const ObjectArtifacts& oa = artifacts.objects[i];
    int start_kept = 0, start_total = 0, place_kept = 0, place_total = 0;
    for (auto f : oa.initial_grasp_clear) ++start_total, start_kept += f ? 1 : 0;
    for (const auto& pc : oa.placements)
      for (auto f : pc.grasp_clear) ++place_total, place_kept += f ? 1 : 0;
    // A goal object is put down at its goal pose, not on a placement.
    const bool goal = scene.goalOf(static_cast<int>(i)) >= 0;
    std::string subject, detail, where = "its start pose";
    Pose X_WO = obj.X_WO;
    if (start_total + place_total > 0 && start_kept + place_kept == 0) {
      subject = "all " + std::to_string(start_total + place_total) +
                " grasp/placement pairs (start pose included) are";
    } else if (start_total > 0 && start_kept == 0) {
      subject = "every grasp at its start pose is";
      detail = ": " + std::to_string(start_total) + " of " + std::to_string(start_total) +
               " (and " + std::to_string(place_total - place_kept) + " of " +
               std::to_string(place_total) + " at its placements), so it cannot be picked up";
    } else if (!goal && place_total > 0 && place_kept == 0) {
      subject = "every grasp at every placement is";
      detail = ": " + std::to_string(place_total) + " of " + std::to_string(place_total) +
               " pairs, so it cannot be put down anywhere";
      where = "its first placement";
      X_WO = oa.placements.front().X_WO;
    } else {
      continue;
    }
    std::string line = "object '" + obj.name + "': " + subject +
                       " blocked by static geometry along the approach corridor (" +
                       corridor(scene) + ")" + detail;
    const std::string cause = likelyCause(scene, rayScene(), obj, X_WO, where);
    if (!cause.empty()) line += "; " + cause;
    line += "; check robot.approach";
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace rsc
