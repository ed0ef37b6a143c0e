#include "rsc/proximity/surface_cover.h"

#include <utility>

#include "rsc/proximity/fast_hull.h"

namespace rsc {
namespace {

using Polygon = std::vector<Eigen::Vector3d>;

// Clipped triangles and the hull of their points.
struct Piece {
  std::vector<Polygon> polygons;
  TriangleMesh hull;
  double volume = 0.0;
};

Piece makePiece(std::vector<Polygon> polygons) {
  Piece p;
  std::vector<Eigen::Vector3d> points;
  for (const Polygon& poly : polygons) points.insert(points.end(), poly.begin(), poly.end());
  p.hull = fastConvexHull(points);
  p.volume = p.hull.empty() ? 0.0 : p.hull.signedVolume();
  p.polygons = std::move(polygons);
  return p;
}

// The polygons' parts on either side of x[axis] = at (a polygon on the plane
// goes to both).
std::pair<std::vector<Polygon>, std::vector<Polygon>> bisect(const std::vector<Polygon>& polygons,
                                                             int axis, double at) {
  std::pair<std::vector<Polygon>, std::vector<Polygon>> out;
  for (const Polygon& poly : polygons) {
    Polygon below = clipPolygonToAxisPlane(poly, axis, at, true);
    Polygon above = clipPolygonToAxisPlane(poly, axis, at, false);
    if (!below.empty()) out.first.push_back(std::move(below));
    if (!above.empty()) out.second.push_back(std::move(above));
  }
  return out;
}

// Appends the pieces covering `piece` to `out`; returns their volume. The
// piece is bisected across the longest side of its box down to
// options.max_depth; then, bottom up, two halves whose hulls are not
// min_gain smaller than their parent's hull give way to that one hull (a
// bent link needs two levels before a split pays: its halves each hold a
// bend).
double cover(Piece piece, int depth, const SurfaceCoverOptions& options,
             std::vector<TriangleMesh>& out) {
  if (piece.hull.empty()) return 0.0;
  if (depth < options.max_depth && piece.polygons.size() >= options.min_triangles &&
      piece.volume > 0.0) {
    const Eigen::AlignedBox3d box = piece.hull.bounds();
    int axis = 0;
    box.sizes().maxCoeff(&axis);
    auto [below, above] = bisect(piece.polygons, axis, box.center()[axis]);
    if (!below.empty() && !above.empty()) {
      const std::size_t mark = out.size();
      const double v = cover(makePiece(std::move(below)), depth + 1, options, out) +
                       cover(makePiece(std::move(above)), depth + 1, options, out);
      if (v <= (1.0 - options.min_gain) * piece.volume) return v;
      out.resize(mark);
    }
  }
  out.push_back(std::move(piece.hull));
  return piece.volume;
}

}  // namespace

std::vector<TriangleMesh> convexSurfaceCover(const TriangleMesh& mesh,
                                             const SurfaceCoverOptions& options) {
  std::vector<TriangleMesh> out;
  if (mesh.empty()) return out;
  std::vector<Polygon> polygons;
  polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    polygons.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  Piece whole = makePiece(std::move(polygons));
  const double v = mesh.isClosed() ? mesh.signedVolume() : 0.0;
  if (v > 0.0 && whole.volume <= (1.0 + options.convex_slack) * v) {
    if (!whole.hull.empty()) out.push_back(std::move(whole.hull));
    return out;
  }
  cover(std::move(whole), 0, options, out);
  return out;
}

}  // namespace rsc
