#pragma once
// Convex hulls of link and object geometry, and the lever-arm bounds that make
// swept volumes conservative (DESIGN.md, offline stage item 2; paper Sec. VII-A:
// an underestimated swept volume lets the planner build invalid paths).
// CGAL stays inside hull.cpp.
#include <Eigen/Core>
#include <vector>

#include "rsc/geometry/mesh.h"

namespace rsc {

// Half-thickness (metres) given to a flat hull. A point set that lies within
// this distance of a plane, a line or a point (exactly coplanar input, or a
// flat plate after a rigid transform's rounding) has no usable solid hull: its
// face planes would be rounding noise. Swept-volume code still needs a closed
// mesh, so such a set gets a clean conservative one instead: a prism over the
// 2D hull of its projection on the plane, a box about the line, a cube about
// the point, each padded by kFlatHullHalfThickness beyond the set's measured
// spread in the missing directions (so about 2e-6 m thick). It contains every
// input point (laterally up to rounding, ~1e-16 relative); its vertices are
// constructed, not input points.
inline constexpr double kFlatHullHalfThickness = 1e-6;

// Convex hull of `points` (CGAL convex_hull_3, exact predicates): a closed,
// outward-oriented (positive signed volume), triangulated mesh whose vertices
// are the extreme input points, exactly (no vertex lies inside a face). Flat
// input is thickened as described for kFlatHullHalfThickness. Throws
// InputError for an empty set or a non-finite coordinate.
TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points);

// Convex hull of the vertices the mesh's triangles use (unreferenced vertices
// are ignored). Throws InputError for a mesh without triangles, bad indices or
// non-finite coordinates.
TriangleMesh convexHull(const TriangleMesh& mesh);

// True when p lies inside the closed, outward-oriented convex mesh `hull` or
// within `tol` (metres) outside every face plane. Floating point; exact
// predicates are for tests that need them.
bool hullContains(const TriangleMesh& hull, const Eigen::Vector3d& p, double tol = 0);

// The largest signed distance of p from a face plane of the closed,
// outward-oriented convex mesh `hull`: positive outside (a lower bound of the
// distance to the hull), <= 0 inside; -infinity for a mesh without faces.
double hullDistance(const TriangleMesh& hull, const Eigen::Vector3d& p);

// The lever arm about a joint axis: the largest distance of a vertex of `hull`
// from the line through p_axis along axis_dir (any nonzero length; normalised
// here). For a convex hull this bounds every point of the body it encloses.
// Throws std::invalid_argument for a zero axis_dir. 0 for an empty mesh.
double maxDistanceFromAxis(const TriangleMesh& hull, const Eigen::Vector3d& p_axis,
                           const Eigen::Vector3d& axis_dir);

}  // namespace rsc
