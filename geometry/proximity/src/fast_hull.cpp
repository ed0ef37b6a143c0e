// fastConvexHull (rsc/proximity/fast_hull.h) over Qhull's reentrant library.
#include "rsc/proximity/fast_hull.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace rsc {
namespace {

// Qhull reports precision problems on its error stream; they are answered
// here (a flat set is grown and hulled again), so they go nowhere.
FILE* quietStream() {
  static FILE* sink = std::fopen("/dev/null", "w");
  return sink;
}

// One Qhull run; false when Qhull refuses the set (flat or degenerate).
bool qhullRun(const std::vector<Eigen::Vector3d>& points, TriangleMesh& out) {
  std::vector<coordT> coords(3 * points.size());
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) coords[3 * i + k] = points[i][k];
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, quietStream());
  char flags[] = "qhull Qt";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                     flags, nullptr, quietStream());
  bool ok = exit_code == 0;
  if (ok) {
    double extent = 0;
    for (const auto& p : points) extent = std::max(extent, p.cwiseAbs().maxCoeff());
    const double min_area2 =
        std::pow(1e-12 * std::max(extent, 1e-3), 4);  // |cross|^2 below: degenerate
    std::map<int, int> index;                         // input point -> mesh vertex
    auto vertexOf = [&](vertexT* v) {
      const int id = qh_pointid(qh, v->point);
      const auto [it, fresh] = index.emplace(id, static_cast<int>(out.vertices.size()));
      if (fresh) out.vertices.push_back(points[static_cast<size_t>(id)]);
      return it->second;
    };
    facetT* facet;
    FORALLfacets {
      if (qh_setsize(qh, facet->vertices) != 3) {
        ok = false;
        break;
      }
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k)
        t[static_cast<size_t>(k)] = vertexOf(static_cast<vertexT*>(facet->vertices->e[k].p));
      const Eigen::Vector3d a = out.vertices[t[0]], b = out.vertices[t[1]], c = out.vertices[t[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.squaredNorm() <= min_area2) continue;  // a sliver of the triangulation
      const Eigen::Vector3d outward(facet->normal[0], facet->normal[1], facet->normal[2]);
      if (n.dot(outward) < 0) std::swap(t[1], t[2]);
      out.triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (!ok || out.triangles.size() < 4) {
    out = TriangleMesh();
    return false;
  }
  return true;
}

}  // namespace

TriangleMesh fastConvexHull(const std::vector<Eigen::Vector3d>& points) {
  TriangleMesh hull;
  if (points.empty()) return hull;
  for (const auto& p : points)
    if (!p.allFinite()) return hull;
  if (points.size() >= 4 && qhullRun(points, hull)) return hull;
  // Flat: the set grown by a tiny cube at every point is a proper solid.
  std::vector<Eigen::Vector3d> grown;
  grown.reserve(8 * points.size());
  for (const auto& p : points)
    for (int c = 0; c < 8; ++c)
      grown.push_back(p + kFastHullFlatPadding *
                              Eigen::Vector3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1));
  qhullRun(grown, hull);
  return hull;
}

TriangleMesh fastConvexHull(const TriangleMesh& mesh) {
  std::vector<bool> used(mesh.vertices.size(), false);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& t : mesh.triangles)
    for (int v : t)
      if (v >= 0 && static_cast<size_t>(v) < used.size() && !used[static_cast<size_t>(v)]) {
        used[static_cast<size_t>(v)] = true;
        pts.push_back(mesh.vertices[static_cast<size_t>(v)]);
      }
  return fastConvexHull(pts);
}

}  // namespace rsc
