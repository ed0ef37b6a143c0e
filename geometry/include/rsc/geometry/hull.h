#pragma once
// Convex hulls of link and object geometry, and the lever-arm bounds that make
// swept volumes conservative (DESIGN.md, offline stage item 2; paper Sec. VII-A:
// an underestimated swept volume lets the planner build invalid paths).
// CGAL stays inside hull.cpp.
#include <vector>

#include <Eigen/Core>

#include "rsc/geometry/mesh.h"

namespace rsc {

// Half-thickness (metres) given to a flat hull. A point set that lies within
// this distance of a plane, a line or a point (exactly coplanar input, or a
// flat plate after a rigid transform's rounding) has no usable solid hull: its
// face planes would be rounding noise. Swept-volume code still needs a closed
// mesh, so every point is replaced by copies offset by +-kFlatHullHalfThickness
// in each missing direction: a planar polygon becomes a prism about 2e-6 m
// thick, a segment a thin box, a point a tiny cube. The result contains every
// input point (each is the centre of its copies) and is at most
// 2 * kFlatHullHalfThickness larger across; its vertices are the copies.
inline constexpr double kFlatHullHalfThickness = 1e-6;

// Convex hull of `points` (CGAL convex_hull_3, exact predicates): a closed,
// outward-oriented (positive signed volume), triangulated mesh whose vertices
// are the extreme input points, exactly (no vertex lies inside a face). Flat
// input is thickened as described for kFlatHullHalfThickness. Throws InputError for an empty set or
// a non-finite coordinate.
TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points);

// Convex hull of the vertices the mesh's triangles use (unreferenced vertices
// are ignored). Throws InputError for a mesh without triangles, bad indices or
// non-finite coordinates.
TriangleMesh convexHull(const TriangleMesh& mesh);

// True when p lies inside the closed, outward-oriented convex mesh `hull` or
// within `tol` (metres) outside every face plane. Floating point; exact
// predicates are for tests that need them.
bool hullContains(const TriangleMesh& hull, const Eigen::Vector3d& p, double tol = 0);

// The lever arm about a joint axis: the largest distance of a vertex of `hull`
// from the line through p_axis along axis_dir (any nonzero length; normalised
// here). For a convex hull this bounds every point of the body it encloses.
// Throws std::invalid_argument for a zero axis_dir. 0 for an empty mesh.
double maxDistanceFromAxis(const TriangleMesh& hull, const Eigen::Vector3d& p_axis,
                           const Eigen::Vector3d& axis_dir);

}  // namespace rsc
