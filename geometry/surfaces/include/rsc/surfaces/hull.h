#pragma once
// Convex hulls of link and object geometry, and the lever-arm bounds that make
// swept volumes conservative (DESIGN.md, offline stage item 2; paper Sec. VII-A:
// an underestimated swept volume lets the planner build invalid paths).
// CGAL stays inside hull.cpp. The queries on a hull already built
// (rsc/mesh/hull_queries.h) need no CGAL and live in rsc::mesh.
#include <Eigen/Core>
#include <vector>

#include "rsc/mesh/hull_queries.h"
#include "rsc/mesh/mesh.h"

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

}  // namespace rsc
