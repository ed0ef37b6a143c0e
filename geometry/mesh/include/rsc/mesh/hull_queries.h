#pragma once
// Queries on a convex hull already built (rsc/surfaces/hull.h builds them
// with CGAL offline): containment, distance and lever arms, in double, for the
// run-time stages that must not link CGAL.
#include <Eigen/Core>
#include <cstddef>

#include "rsc/mesh/mesh.h"

namespace rsc {

// True when p lies inside the closed, outward-oriented convex mesh `hull` or
// within `tol` (metres) outside every face plane. Floating point; exact
// predicates are for tests that need them.
bool hullContains(const TriangleMesh& hull, const Eigen::Vector3d& p, double tol = 0);

// The plane of face `face` of a convex mesh: a vertex a, the outward normal n
// (unnormalised: the cross product of the two shorter edges, the most
// accurate) and its length; false for a sliver face, whose neighbours bound
// the hull there. hullDistance is the largest n.dot(p - a) / len.
struct HullFacePlane {
  Eigen::Vector3d a, n;
  double len = 0;
};
bool hullFacePlane(const TriangleMesh& hull, std::size_t face, HullFacePlane& out);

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
