#pragma once
// Convex hulls at run time (the collision world's convex parts, bounds and
// padded shapes), by Qhull (Debian's libqhull-r: reentrant, so threads may
// build worlds at once). Floating point, unlike convexHull in hull.h (CGAL's
// exact predicates, for the offline stage): the run-time stage links no CGAL.
#include <Eigen/Core>
#include <vector>

#include "rsc/mesh/mesh.h"

namespace rsc {

// The convex hull of `points`: a closed, outward-oriented, triangulated mesh
// whose vertices are input points. A flat (coplanar, collinear or single
// point) set gets the hull of the set grown by kFastHullFlatPadding along
// every axis instead, a conservative thin solid. Empty for an empty set or a
// non-finite coordinate.
inline constexpr double kFastHullFlatPadding = 1e-6;
TriangleMesh fastConvexHull(const std::vector<Eigen::Vector3d>& points);

// The hull of the vertices the mesh's triangles use.
TriangleMesh fastConvexHull(const TriangleMesh& mesh);

}  // namespace rsc
