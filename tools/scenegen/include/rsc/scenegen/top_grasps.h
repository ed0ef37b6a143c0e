#pragma once
// Top-down grasps of a parallel-jaw gripper computed from an object's mesh, so
// that the open gripper straddles the object: the fingers come down on either
// side of it with clearance, the palm stays above it and the fingertips above
// the surface it rests on. Used by rsc-make-scene-meshes and the tests that
// build scenes from third-party meshes.
//
// Frames: O the object (z up, resting on z = support_z), T the tool frame the
// grasps are given in: +z the approach (out of the palm, here straight down),
// +x the direction the jaws close along, the grasp centre between the finger
// pads. A grasp is X_OT = {xyz: [x, y, h], rpy: [pi, 0, yaw]}.
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc::shapes {

// An open parallel-jaw gripper as boxes in T: two fingers with their inner
// faces at x = +-opening/2, finger_width across (y), reaching from the palm's
// face (z = -palm_offset) to the fingertips (z = finger_reach); behind the
// palm's face everything (palm, wrist) lies within |x| <= palm_half.x(),
// |y| <= palm_half.y().
struct JawGripper {
  double opening = 0.08;
  double finger_width = 0.025;
  double finger_reach = 0.035;
  double palm_offset = 0.035;
  Eigen::Vector2d palm_half{0.065, 0.025};
};

// scenes/common/puma_mobile/urdf/puma_mobile.urdf, tool frame tool0: fingers
// fixed, boxes 0.015 x 0.025 x 0.07 at x = +-0.0475 from the gripper link,
// z 0.04..0.11 (tool0 at 0.075): inner faces at +-0.04, tips 3.5 cm past
// tool0; the palm box 0.13 x 0.05, its face 3.5 cm behind tool0.
JawGripper pumaMobileGripper();

// The Panda hand (scenes/common/panda_description) with panda_finger_joint1 =
// `finger` (the mimic joint follows) and the tool frame {xyz: [0, 0, 0.1034],
// rpy: [0, 0, pi/2]} in panda_hand (tool x = hand y, the jaw direction).
// finger.stl: pads at y = 0 of the finger frame (so inner faces at
// +-finger), x in [-0.0105, 0.0105], z up to 0.0538 from the finger joint at
// hand z = 0.0584: tips at 0.1122, 8.8 mm past the tool frame. hand.stl
// reaches down to hand z = 0.0660 (3.74 cm behind the tool frame) within
// |x| <= 0.0316, |y| <= 0.104.
JawGripper pandaGripper(double finger = 0.04);

struct TopGraspParams {
  double support_z = 0.0;                // object frame height of the surface it rests on
  double side_clearance = 0.005;         // object to each finger's inner face
  double palm_clearance = 0.005;         // object's top to the palm (within its footprint)
  double tip_clearance = 0.015;          // fingertips above the support
  double min_material = 0.01;            // at least this much object between the jaws (along x)
  double grid_step = 0.01;               // candidate grasp centres over the footprint
  double yaw_step = 0.7853981633974483;  // 45 degrees; yaws from 0 up to 2 pi
  int max_grasps = 8;
  double min_separation = 0.02;  // kept grasps of one yaw at least this far apart
  // Grasps are ranked by their horizontal distance from this point (the
  // centre of gravity, so that the carried object hangs level); NaN: the
  // mesh's centroid.
  Eigen::Vector3d p_Ocog = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// Why a candidate grasp fails, or nothing when it is good.
enum class TopGraspCheck { Ok, NoMaterial, TooWide, TooLittle };

// The grasp X_OT (tool frame in O) at centre (x, y) and yaw, at the lowest
// height that keeps the palm above the object and the fingertips above the
// support; `check` says whether it straddles the object.
Pose topGraspAt(const TriangleMesh& mesh_O, const JawGripper& g, const TopGraspParams& p, double x,
                double y, double yaw, TopGraspCheck* check);

// Every good top-down grasp over a grid of centres and yaws (each candidate
// first re-centred between the jaws), best (nearest the centre of gravity)
// first, taken round-robin over the yaws, at most max_grasps. Empty when the
// object is too wide for the jaws everywhere.
std::vector<Pose> topDownGrasps(const TriangleMesh& mesh_O, const JawGripper& g,
                                const TopGraspParams& p = {});

}  // namespace rsc::shapes
