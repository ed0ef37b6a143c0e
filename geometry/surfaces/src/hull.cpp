#include "rsc/surfaces/hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "rsc/common/error.h"

namespace rsc {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = Kernel::Point_2;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

Point3 toCgal(const Eigen::Vector3d& p) { return Point3(p.x(), p.y(), p.z()); }

// Affine dimension of the set (0..3) by exact predicates: the last guard
// before convex_hull_3, which returns a single open polygon for coplanar input.
int affineDimension(const std::vector<Point3>& pts) {
  const Point3& p0 = pts[0];
  std::size_t i1 = 1;
  while (i1 < pts.size() && pts[i1] == p0) ++i1;
  if (i1 == pts.size()) return 0;
  std::size_t i2 = i1 + 1;
  while (i2 < pts.size() && CGAL::collinear(p0, pts[i1], pts[i2])) ++i2;
  if (i2 == pts.size()) return 1;
  for (std::size_t i3 = i2 + 1; i3 < pts.size(); ++i3) {
    if (!CGAL::coplanar(p0, pts[i1], pts[i2], pts[i3])) return 3;
  }
  return 2;
}

// Any unit vector perpendicular to the unit vector d.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& d) {
  int smallest = 0;
  d.cwiseAbs().minCoeff(&smallest);
  return d.cross(Eigen::Vector3d::Unit(smallest)).normalized();
}

TriangleMesh toTriangleMesh(const SurfaceMesh& sm) {
  TriangleMesh out;
  std::unordered_map<std::size_t, int> index;
  index.reserve(sm.number_of_vertices());
  for (auto v : sm.vertices()) {
    const Point3& p = sm.point(v);
    index.emplace(std::size_t(v), static_cast<int>(out.vertices.size()));
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::vector<int> ring;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      ring.push_back(index.at(std::size_t(v)));
    // Hull faces are convex, so a fan triangulates any that is not a triangle.
    for (std::size_t k = 1; k + 1 < ring.size(); ++k)
      out.triangles.push_back({ring[0], ring[k], ring[k + 1]});
  }
  // CGAL orients hull faces outward; keep the contract even if that ever changes.
  if (out.signedVolume() < 0) {
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  }
  return out;
}

// Hull of a set already known (or made) to span 3D.
TriangleMesh solidHull(const std::vector<Point3>& pts) {
  if (affineDimension(pts) < 3) {
    throw InputError("", "coordinates are too large to thicken a flat convex hull by " +
                             std::to_string(kFlatHullHalfThickness) + " m");
  }
  SurfaceMesh sm;
  CGAL::convex_hull_3(pts.begin(), pts.end(), sm);
  return toTriangleMesh(sm);
}

}  // namespace

TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) throw InputError("", "convex hull of an empty point set");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InputError("", "coordinates are not finite", -1,
                       "convex hull input point " + std::to_string(i));
    }
  }
  const double h = kFlatHullHalfThickness;
  // Extent of the set in three successive directions: along the farthest
  // point, away from that line, away from that plane. A set within h of a
  // point, line or plane would give a sliver hull whose face planes are
  // rounding noise, so it gets a clean thin box or prism instead, padded by
  // h beyond its measured spread so that every point stays inside.
  const Eigen::Vector3d& p0 = points[0];
  std::size_t i1 = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if ((points[i] - p0).squaredNorm() > (points[i1] - p0).squaredNorm()) i1 = i;
  }
  const double extent = (points[i1] - p0).norm();
  if (extent <= h) {
    const double r = h + extent;
    std::vector<Point3> corners;
    for (int k = 0; k < 8; ++k) {
      corners.push_back(
          toCgal(p0 + r * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1)));
    }
    return solidHull(corners);
  }
  const Eigen::Vector3d d = (points[i1] - p0) / extent;
  std::size_t i2 = 0;
  double width = 0;
  double t_lo = 0, t_hi = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double w = d.cross(points[i] - p0).norm();
    if (w > width) width = w, i2 = i;
    t_lo = std::min(t_lo, d.dot(points[i] - p0));
    t_hi = std::max(t_hi, d.dot(points[i] - p0));
  }
  if (width <= h) {
    // A thin box about the line through p0 along d.
    const Eigen::Vector3d n1 = perpendicular(d);
    const Eigen::Vector3d n2 = d.cross(n1);
    const double r = h + width;
    std::vector<Point3> corners;
    for (double t : {t_lo - h, t_hi + h}) {
      for (double s1 : {-r, r}) {
        for (double s2 : {-r, r}) corners.push_back(toCgal(p0 + t * d + s1 * n1 + s2 * n2));
      }
    }
    return solidHull(corners);
  }
  const Eigen::Vector3d n = d.cross(points[i2] - p0).normalized();
  double thickness = 0;
  for (const auto& p : points) thickness = std::max(thickness, std::abs(n.dot(p - p0)));
  if (thickness <= h) {
    // A prism over the 2D hull of the points projected on the plane (p0, n).
    const Eigen::Vector3d e2 = n.cross(d);
    std::vector<Point2> flat, ring;
    flat.reserve(points.size());
    for (const auto& p : points) flat.emplace_back(d.dot(p - p0), e2.dot(p - p0));
    CGAL::convex_hull_2(flat.begin(), flat.end(), std::back_inserter(ring));
    const double r = h + thickness;
    std::vector<Point3> prism;
    for (const auto& q : ring) {
      for (double z : {-r, r}) prism.push_back(toCgal(p0 + q.x() * d + q.y() * e2 + z * n));
    }
    return solidHull(prism);
  }
  std::vector<Point3> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.push_back(toCgal(p));
  return solidHull(pts);
}

TriangleMesh convexHull(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw InputError("", "convex hull of a mesh without triangles");
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<char> used(mesh.vertices.size(), 0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int v : mesh.triangles[f]) {
      if (v < 0 || v >= n) {
        throw InputError("", "vertex index " + std::to_string(v) + " out of range", -1,
                         "convex hull input face " + std::to_string(f));
      }
      used[v] = 1;
    }
  }
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < n; ++v) {
    if (used[v]) points.push_back(mesh.vertices[v]);
  }
  return convexHull(points);
}

}  // namespace rsc
