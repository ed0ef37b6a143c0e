// The CGAL-free part of support.h: areas of and point tests on the support
// regions the offline stage found (the run-time stage reads them from the
// cache and links no CGAL).
#include "rsc/mesh/support_region.h"

#include <Eigen/Core>

namespace rsc {

double polygonArea(const Polygon2& polygon) {
  auto ring = [](const std::vector<Eigen::Vector2d>& r) {
    double twice = 0.0;
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
      const Eigen::Vector2d& p = r[i];
      const Eigen::Vector2d& q = r[(i + 1) % n];
      twice += p.x() * q.y() - p.y() * q.x();
    }
    return 0.5 * twice;
  };
  double a = ring(polygon.outer);
  for (const auto& h : polygon.holes) a += ring(h);
  return a;
}

bool regionContains(const SupportRegion& region, const Eigen::Vector2d& p) {
  // Even-odd crossing count over every ring of every polygon.
  bool inside = false;
  auto ring = [&](const std::vector<Eigen::Vector2d>& r) {
    for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++) {
      const Eigen::Vector2d& a = r[i];
      const Eigen::Vector2d& b = r[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
        inside = !inside;
      }
    }
  };
  for (const Polygon2& poly : region.polygons) {
    ring(poly.outer);
    for (const auto& h : poly.holes) ring(h);
  }
  return inside;
}

}  // namespace rsc
