#include "rsc/mesh/sphere_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <stdexcept>
#include <tuple>

#include "rsc/mesh/hull_queries.h"

namespace rsc {
namespace {

// Absorbs the rounding of clipping and of the distance tests.
constexpr double kRadiusSlack = 1e-9;

// A triangle clipped to one cube: a convex polygon (its vertices), with the
// centroid of those vertices and their largest distance from it.
struct Piece {
  Eigen::Vector3i cell = Eigen::Vector3i::Zero();  // the cube it was cut by
  std::vector<Eigen::Vector3d> vertices;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

Piece makePiece(std::vector<Eigen::Vector3d> vertices) {
  Piece p;
  for (const auto& v : vertices) p.centroid += v;
  p.centroid /= static_cast<double>(vertices.size());
  for (const auto& v : vertices) p.radius = std::max(p.radius, (v - p.centroid).norm());
  p.vertices = std::move(vertices);
  return p;
}

// Every triangle clipped to every closed cube of the grid (side h, corner
// at `origin`) that it meets.
std::vector<Piece> surfacePieces(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                 double h) {
  std::vector<Piece> pieces;
  for (const auto& t : mesh.triangles) {
    const std::vector<Eigen::Vector3d> tri = {mesh.vertices[t[0]], mesh.vertices[t[1]],
                                              mesh.vertices[t[2]]};
    Eigen::Vector3d lo = tri[0], hi = tri[0];
    for (const auto& v : tri) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    Eigen::Vector3i a, b;
    for (int k = 0; k < 3; ++k) {
      a[k] = static_cast<int>(std::floor((lo[k] - origin[k]) / h));
      b[k] = static_cast<int>(std::floor((hi[k] - origin[k]) / h));
    }
    if ((a.array() == b.array()).all()) {  // inside one cube: the triangle itself
      pieces.push_back(makePiece(tri));
      pieces.back().cell = a;
      continue;
    }
    for (int i = a[0]; i <= b[0]; ++i)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int k = a[2]; k <= b[2]; ++k) {
          const Eigen::Vector3d c0 = origin + h * Eigen::Vector3d(i, j, k);
          std::vector<Eigen::Vector3d> poly = tri;
          for (int axis = 0; axis < 3 && !poly.empty(); ++axis) {
            poly = clipPolygonToAxisPlane(poly, axis, c0[axis], false);
            if (!poly.empty()) poly = clipPolygonToAxisPlane(poly, axis, c0[axis] + h, true);
          }
          if (!poly.empty()) {
            pieces.push_back(makePiece(std::move(poly)));
            pieces.back().cell = Eigen::Vector3i(i, j, k);
          }
        }
  }
  return pieces;
}

bool sphereHoldsPiece(const Eigen::Vector3d& c, double r, const Piece& p) {
  const double d = (p.centroid - c).norm();
  if (d + p.radius <= r) return true;
  if (d - p.radius > r) return false;
  const double r2 = r * r;
  for (const auto& v : p.vertices)
    if ((v - c).squaredNorm() > r2) return false;
  return true;
}

double farthest(const Eigen::Vector3d& c, const std::vector<Eigen::Vector3d>& points) {
  double r2 = 0;
  for (const auto& v : points) r2 = std::max(r2, (v - c).squaredNorm());
  return std::sqrt(r2);
}

// A small sphere around every point (Badoiu-Clarkson iterations from the box
// centre, then the exact farthest distance): near the minimum, and containing
// every point by construction.
Sphere boundingSphere(const std::vector<Eigen::Vector3d>& points) {
  Eigen::AlignedBox3d box;
  for (const auto& v : points) box.extend(v);
  Eigen::Vector3d c = box.center();
  for (int k = 1; k <= 400; ++k) {
    std::size_t far = 0;
    double best = -1;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double d = (points[i] - c).squaredNorm();
      if (d > best) {
        best = d;
        far = i;
      }
    }
    c += (points[far] - c) / (k + 1.0);
  }
  Sphere s;
  s.center = c;
  s.radius = farthest(c, points) + kRadiusSlack;
  return s;
}

// hullDistance (hull_queries.h) with each face's plane computed once: the
// same arithmetic on the same values, so bit-identical results, without
// recomputing every normal for each of the grid's points.
class HullPlanes {
 public:
  explicit HullPlanes(const TriangleMesh& hull) {
    HullFacePlane f;
    for (std::size_t i = 0; i < hull.triangles.size(); ++i)
      if (hullFacePlane(hull, i, f)) faces_.push_back(f);
  }
  double distance(const Eigen::Vector3d& p) const {
    double worst = -std::numeric_limits<double>::infinity();
    for (const HullFacePlane& f : faces_) worst = std::max(worst, f.n.dot(p - f.a) / f.len);
    return worst;
  }

 private:
  std::vector<HullFacePlane> faces_;
};

}  // namespace

SphereCover coverWithSpheres(const TriangleMesh& mesh, const TriangleMesh& hull,
                             const SphereCoverParams& params) {
  if (!(params.voxel > 0) || !(params.margin > 0) || !std::isfinite(params.voxel) ||
      !std::isfinite(params.margin))
    throw std::invalid_argument("coverWithSpheres: voxel and margin must be positive and finite");
  SphereCover cover;
  if (mesh.empty()) return cover;
  std::vector<Eigen::Vector3d> used;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) used.push_back(mesh.vertices[t[k]]);
  cover.bounding = boundingSphere(used);

  const double h = params.voxel;
  const Eigen::AlignedBox3d bounds = mesh.bounds();
  const std::vector<Piece> pieces = surfacePieces(mesh, bounds.min(), h);

  // Candidate centres: grid points inside the hull (cube centres), then
  // one per cube the surface meets; radius = depth inside the hull + margin.
  std::vector<Eigen::Vector3d> centers;
  const HullPlanes planes(hull);
  const Eigen::Vector3d lo = bounds.min();
  const Eigen::Vector3i cells = ((bounds.max() - lo) / h).array().ceil().cast<int>().max(1);
  for (int i = 0; i < cells[0]; ++i)
    for (int j = 0; j < cells[1]; ++j)
      for (int k = 0; k < cells[2]; ++k) {
        const Eigen::Vector3d c =
            lo + h * (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5));
        if (hull.empty() || planes.distance(c) <= 0) centers.push_back(c);
      }
  // Per occupied cube, the mean of its pieces' centroids (inside the cube):
  // the candidates grow with the grid, not with the triangle count.
  {
    std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> cells;
    for (const Piece& p : pieces) {
      auto& e = cells[{p.cell.x(), p.cell.y(), p.cell.z()}];
      if (e.second == 0) e.first.setZero();
      e.first += p.centroid;
      ++e.second;
    }
    for (const auto& [key, e] : cells) centers.push_back(e.first / e.second);
  }
  std::vector<double> radii(centers.size());
  for (std::size_t c = 0; c < centers.size(); ++c) {
    const double depth = hull.empty() ? 0.0 : std::max(0.0, -planes.distance(centers[c]));
    radii[c] = depth + params.margin;
  }
  // A piece no candidate holds gets a candidate of its own (its centroid,
  // its radius): every piece is coverable.
  // Pieces by cube, so that a candidate visits only the cubes its box meets
  // (a piece lies in its closed cube).
  Eigen::Vector3i cmin = Eigen::Vector3i::Constant(std::numeric_limits<int>::max()), cmax = -cmin;
  for (const Piece& p : pieces) {
    cmin = cmin.cwiseMin(p.cell);
    cmax = cmax.cwiseMax(p.cell);
  }
  const Eigen::Vector3i dims = (cmax - cmin).array() + 1;
  std::vector<std::vector<int>> by_cell(static_cast<std::size_t>(dims.prod()));
  const auto cellIndex = [&](const Eigen::Vector3i& q) {
    const Eigen::Vector3i r = q - cmin;
    return (static_cast<std::size_t>(r.x()) * dims.y() + r.y()) * dims.z() + r.z();
  };
  for (std::size_t p = 0; p < pieces.size(); ++p)
    by_cell[cellIndex(pieces[p].cell)].push_back(static_cast<int>(p));
  std::vector<std::vector<int>> holds(centers.size());
  std::vector<char> held(pieces.size(), 0);
  for (std::size_t c = 0; c < centers.size(); ++c) {
    Eigen::Vector3i a, b;
    for (int k = 0; k < 3; ++k) {
      a[k] = std::max(cmin[k],
                      static_cast<int>(std::floor((centers[c][k] - radii[c] - lo[k]) / h)) - 1);
      b[k] = std::min(cmax[k],
                      static_cast<int>(std::floor((centers[c][k] + radii[c] - lo[k]) / h)) + 1);
    }
    for (int i = a[0]; i <= b[0]; ++i)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int k = a[2]; k <= b[2]; ++k)
          for (int p : by_cell[cellIndex(Eigen::Vector3i(i, j, k))])
            if (sphereHoldsPiece(centers[c], radii[c], pieces[p])) {
              holds[c].push_back(p);
              held[p] = 1;
            }
    std::sort(holds[c].begin(), holds[c].end());
  }
  for (std::size_t p = 0; p < pieces.size(); ++p)
    if (!held[p]) {
      centers.push_back(pieces[p].centroid);
      radii.push_back(pieces[p].radius);
      holds.push_back({static_cast<int>(p)});
    }

  // Greedy set cover, lazily re-evaluated: most uncovered pieces first,
  // then the smaller sphere, then the lower index.
  std::vector<char> covered(pieces.size(), 0);
  std::size_t left = pieces.size();
  using Entry = std::tuple<int, double, int>;  // count, -radius, -index
  std::priority_queue<Entry> queue;
  for (std::size_t c = 0; c < centers.size(); ++c)
    if (!holds[c].empty())
      queue.emplace(static_cast<int>(holds[c].size()), -radii[c], -static_cast<int>(c));
  std::vector<int> chosen;
  std::vector<std::vector<int>> assigned;
  while (left > 0 && !queue.empty()) {
    const auto [count, neg_r, neg_c] = queue.top();
    queue.pop();
    const int c = -neg_c;
    int now = 0;
    for (int p : holds[c]) now += !covered[p];
    if (now == 0) continue;
    if (now < count) {
      queue.emplace(now, neg_r, neg_c);
      continue;
    }
    chosen.push_back(c);
    assigned.emplace_back();
    for (int p : holds[c])
      if (!covered[p]) {
        covered[p] = 1;
        assigned.back().push_back(p);
        --left;
      }
  }
  // Each sphere shrunk to the vertices of the pieces it was chosen for.
  for (std::size_t s = 0; s < chosen.size(); ++s) {
    Sphere sp;
    sp.center = centers[chosen[s]];
    double r2 = 0;
    for (int p : assigned[s])
      for (const auto& v : pieces[p].vertices) r2 = std::max(r2, (v - sp.center).squaredNorm());
    sp.radius = std::sqrt(r2) + kRadiusSlack;
    cover.spheres.push_back(sp);
  }
  return cover;
}

bool insideSomeSphere(const std::vector<Sphere>& spheres, const Eigen::Vector3d& p) {
  return std::any_of(spheres.begin(), spheres.end(),
                     [&](const Sphere& s) { return s.contains(p); });
}

double sphereVolumeSum(const std::vector<Sphere>& spheres) {
  double v = 0;
  for (const auto& s : spheres) v += 4.0 / 3.0 * M_PI * s.radius * s.radius * s.radius;
  return v;
}

double sphereUnionVolume(const std::vector<Sphere>& spheres, int samples, std::uint64_t seed) {
  if (spheres.empty() || samples <= 0) return 0.0;
  Eigen::AlignedBox3d box;
  for (const auto& s : spheres) {
    box.extend(s.center - Eigen::Vector3d::Constant(s.radius));
    box.extend(s.center + Eigen::Vector3d::Constant(s.radius));
  }
  std::mt19937_64 rng(seed);
  const auto u = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const Eigen::Vector3d size = box.sizes();
  int inside = 0;
  for (int i = 0; i < samples; ++i) {
    const Eigen::Vector3d p =
        box.min() + Eigen::Vector3d(u() * size.x(), u() * size.y(), u() * size.z());
    inside += insideSomeSphere(spheres, p);
  }
  return size.prod() * inside / samples;
}

}  // namespace rsc
