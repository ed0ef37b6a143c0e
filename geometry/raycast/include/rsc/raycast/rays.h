#pragma once
// Ray queries against static geometry over Embree 3, for the grasp-approach
// clearance test of the offline stage (DESIGN.md, offline stage item 5): a
// grasp whose approach corridor is blocked is dropped before any inverse
// kinematics is tried. Embree stays inside rays.cpp.
#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc {

// Nearest hit of one ray. t is a distance in metres along the ray.
struct RayHit {
  double t = std::numeric_limits<double>::infinity();
  int mesh = -1;      // index into the meshes the scene was built from
  int triangle = -1;  // face index in that mesh
  bool hit() const { return mesh >= 0; }
};

// A grasp-approach corridor: the gripper's rectangular cross-section swept
// along the approach direction over `length`, ending at the grasp pose X_WG.
// In the corridor frame C (approachCorridorFrame) it is the box
//   x in [-width/2, width/2], y in [-height/2, height/2], z in [-length, 0],
// with z_C = a = approach_axis_G normalised (the direction the gripper travels,
// in G), x_C = e1 = width_axis_G projected perpendicular to a and normalised,
// y_C = e2 = a x e1; C's origin is G's origin. If width_axis_G is parallel to
// a, the G axis least aligned with a is used instead. The size defaults are
// placeholders; the scene supplies the gripper's own.
struct ApproachQuery {
  Pose X_WG = Pose::Identity();
  Eigen::Vector3d approach_axis_G = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d width_axis_G = Eigen::Vector3d::UnitX();
  double length = 0.10;  // metres travelled before reaching the grasp pose
  double width = 0.10;   // along e1
  double height = 0.03;  // along e2
  // Rays across the width, corners included (>= 2 unless width is 0).
  int rays_across = 5;
  // Rays across the height, corners included; 0 picks the fewest (>= 2) whose
  // spacing is no larger than the spacing across the width.
  int rays_high = 0;
};

// Pose of the corridor frame C in W (see ApproachQuery). Throws
// std::invalid_argument for a zero or non-finite approach axis.
Pose approachCorridorFrame(const ApproachQuery& query);

// Largest gap between neighbouring rays of the bundle's cross-section grid
// (metres); 0 for a single ray.
double approachRaySpacing(const ApproachQuery& query);

// An immutable Embree scene of triangle meshes given in world coordinates.
// Queries are const and safe to run from several threads at once. Embree works
// in single precision: distances carry ~1e-7 relative error.
class RayScene {
 public:
  // Throws InputError for a mesh with out-of-range indices or non-finite
  // vertices (element "ray scene mesh I face F"), std::runtime_error when
  // Embree fails. Meshes without triangles are allowed and never hit.
  explicit RayScene(const std::vector<TriangleMesh>& meshes_in_world);
  ~RayScene();
  RayScene(RayScene&&) noexcept;
  RayScene& operator=(RayScene&&) noexcept;
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  int meshCount() const;

  // Nearest hit along origin + t * dir/|dir| with t in [t_near, t_far]
  // (metres; dir need not be unit; a negative t_near counts as 0). Both sides
  // of every triangle are hit.
  // Throws std::invalid_argument for a zero or non-finite dir.
  RayHit intersect(const Eigen::Vector3d& p_WO, const Eigen::Vector3d& dir_W, double t_near = 0,
                   double t_far = std::numeric_limits<double>::infinity()) const;
  // Distance of that hit, or +inf.
  double castRay(const Eigen::Vector3d& p_WO, const Eigen::Vector3d& dir_W, double t_near = 0,
                 double t_far = std::numeric_limits<double>::infinity()) const;

  // True when p_W lies inside a closed mesh of the scene: the winding number
  // of that mesh about p_W, counted along one ray from the face orientations,
  // is positive (so a closed mesh must be consistently oriented, as cleanMesh
  // leaves it; inward-facing ones are fine). Open meshes never contain a point. Overlapping closed
  // parts of one mesh are handled; a point within float precision of a surface can go either way.
  bool insideClosedMesh(const Eigen::Vector3d& p_W) const;

  // True when static geometry enters the query's corridor. Rays cast:
  //  - a grid of rays_across x rays_high rays over the cross-section (its
  //    corners and edges included), each from the far end z_C = -length along
  //    +a for `length`, so the corridor's four long side edges are rays;
  //  - on both end faces (z_C = -length and z_C = 0), a ray along every grid
  //    row (x_C direction) and column (y_C direction), perimeter included;
  //  - if none hits, the corridor touches no surface, so it is blocked exactly
  //    when it lies inside a closed mesh (one insideClosedMesh test).
  // What can be missed: geometry that enters the corridor only between rays.
  // An obstacle thinner than approachRaySpacing() can pass between rays, and an
  // edge or corner of a larger one can intrude through a side or end face
  // between neighbouring rays, by less than about half the spacing (for
  // corners of 90 degrees or more). Against the exact corridor box the answer
  // is otherwise correct up to float precision (~1e-6 m at metre scale).
  // Throws std::invalid_argument for a non-positive length, a negative width or
  // height, or too few rays.
  bool approachBlocked(const ApproachQuery& query) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rsc
