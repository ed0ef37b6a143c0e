// The floating-point queries of hull.h on hulls already built (distance to
// and containment in a convex mesh, lever arms): no CGAL, so the run-time
// stage can use them on the cached hulls.
#include "rsc/mesh/hull_queries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rsc {

bool hullFacePlane(const TriangleMesh& hull, std::size_t face, HullFacePlane& out) {
  const auto& t = hull.triangles[face];
  int apex = 0;
  double longest = -1;
  for (int k = 0; k < 3; ++k) {
    const double e = (hull.vertices[t[(k + 1) % 3]] - hull.vertices[t[(k + 2) % 3]]).squaredNorm();
    if (e > longest) longest = e, apex = k;
  }
  out.a = hull.vertices[t[apex]];
  out.n =
      (hull.vertices[t[(apex + 1) % 3]] - out.a).cross(hull.vertices[t[(apex + 2) % 3]] - out.a);
  out.len = out.n.norm();
  return out.len > 0;
}

double hullDistance(const TriangleMesh& hull, const Eigen::Vector3d& p) {
  double worst = -std::numeric_limits<double>::infinity();
  HullFacePlane f;
  for (std::size_t i = 0; i < hull.triangles.size(); ++i)
    if (hullFacePlane(hull, i, f)) worst = std::max(worst, f.n.dot(p - f.a) / f.len);
  return worst;
}

bool hullContains(const TriangleMesh& hull, const Eigen::Vector3d& p, double tol) {
  if (hull.triangles.empty()) return false;
  return hullDistance(hull, p) <= tol;
}

double maxDistanceFromAxis(const TriangleMesh& hull, const Eigen::Vector3d& p_axis,
                           const Eigen::Vector3d& axis_dir) {
  const double len = axis_dir.norm();
  if (!(len > 0) || !std::isfinite(len)) {
    throw std::invalid_argument("maxDistanceFromAxis: axis direction must be finite and nonzero");
  }
  const Eigen::Vector3d d = axis_dir / len;
  double best = 0;
  for (const auto& v : hull.vertices) {
    const Eigen::Vector3d r = v - p_axis;
    best = std::max(best, (r - r.dot(d) * d).norm());
  }
  return best;
}

}  // namespace rsc
