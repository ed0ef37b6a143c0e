// Support-surface extraction (DESIGN.md, offline artefact 3). All polygon work
// is done with CGAL's 2D Boolean operations and constrained Delaunay
// triangulation on the exact kernel; this is the only translation unit that
// includes them.
#include "rsc/surfaces/support.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <list>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "rsc/common/error.h"

namespace rsc {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using Point = K::Point_2;
using CgalPolygon = CGAL::Polygon_2<K>;
using CgalPwh = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

// Triangulation of a polygonal domain: the CGAL "polygon_triangulation"
// recipe, faces carry the nesting level (odd = inside).
struct FaceInfo {
  int nesting_level = -1;
  bool inDomain() const { return nesting_level % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_intersections_tag>;

constexpr double kInf = std::numeric_limits<double>::infinity();
// |n.z| below this: the face is vertical, its projection has no area.
constexpr double kVerticalNz = 1e-12;

// Lazy numbers may round to double from a loose interval; force the exact
// value first so that the result is the correctly rounded one.
double toDouble(const FT& x) { return CGAL::to_double(CGAL::exact(x)); }

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// One non-degenerate triangle of a static obstacle, in world coordinates.
struct Face {
  int owner = -1;
  int component = -1;  // global index into components
  int cluster = -1;    // global index of its plane group (upward faces only)
  std::array<Eigen::Vector3d, 3> v;
  Eigen::Vector3d n;  // unit normal
  double area = 0.0;
  Eigen::AlignedBox2d box;
  bool upward = false;
};

// Edge-connected set of faces of one obstacle. Closed when every edge has an
// even number of faces: then the faces bound a region (mod 2) and the parity
// of a vertical ray's crossings tells inside from outside. Solids welded
// together along an edge (a panel resting on the sides of a shelf) stay
// closed in this sense.
struct Component {
  bool closed = false;
  std::vector<int> faces;
  Eigen::AlignedBox2d box;
};

// z = a x + b y + c.
struct Plane {
  double a = 0.0, b = 0.0, c = 0.0;
  bool level() const { return a == 0.0 && b == 0.0; }
  double offset(const Eigen::Vector3d& p) const { return p.z() - (a * p.x() + b * p.y() + c); }
  FT exactOffset(const Eigen::Vector3d& p) const {
    if (level()) return FT(p.z()) - FT(c);
    return FT(p.z()) - (FT(a) * FT(p.x()) + FT(b) * FT(p.y()) + FT(c));
  }
};

// A connected piece of one plane group, before covers are taken off.
struct Surface {
  int owner = -1;
  int cluster = -1;
  int id = -1;
  Plane plane;
  double height = 0.0;
  CgalPwh pwh;
  Eigen::AlignedBox2d box;
};

bool overlaps(const Eigen::AlignedBox2d& a, const Eigen::AlignedBox2d& b) {
  constexpr double kSlack = 1e-9;
  return a.min().x() <= b.max().x() + kSlack && b.min().x() <= a.max().x() + kSlack &&
         a.min().y() <= b.max().y() + kSlack && b.min().y() <= a.max().y() + kSlack;
}

// The part of face f with plane offset >= level (all of it when level is
// -inf), projected on xy, counter-clockwise. False when that part has no area.
// min_offset receives the smallest offset over the part.
bool clippedProjection(const Face& f, const Plane& plane, double level, CgalPolygon* out,
                       double* min_offset) {
  struct P {
    FT x, y, d;
  };
  std::array<P, 3> tri;
  for (int i = 0; i < 3; ++i) {
    tri[i] = P{FT(f.v[i].x()), FT(f.v[i].y()), plane.exactOffset(f.v[i])};
  }
  std::vector<P> kept;
  kept.reserve(4);
  if (level == -kInf) {
    kept.assign(tri.begin(), tri.end());
  } else {
    // Sutherland-Hodgman against one half-space, in exact arithmetic so that
    // two faces sharing an edge cut it at the same point.
    const FT L(level);
    for (int i = 0; i < 3; ++i) {
      const P& p = tri[i];
      const P& q = tri[(i + 1) % 3];
      const bool p_in = !(p.d < L);
      const bool q_in = !(q.d < L);
      if (p_in) kept.push_back(p);
      if (p_in != q_in) {
        const FT t = (L - p.d) / (q.d - p.d);
        kept.push_back(P{p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), L});
      }
    }
  }
  std::vector<Point> pts;
  pts.reserve(kept.size());
  FT dmin = kept.empty() ? FT(0) : kept.front().d;
  for (const P& p : kept) {
    Point q(p.x, p.y);
    if (pts.empty() || pts.back() != q) pts.push_back(q);
    if (p.d < dmin) dmin = p.d;
  }
  while (pts.size() > 1 && pts.back() == pts.front()) pts.pop_back();
  if (pts.size() < 3) return false;
  CgalPolygon poly(pts.begin(), pts.end());
  const FT area = poly.area();
  if (CGAL::is_zero(area)) return false;
  if (area < 0) poly.reverse_orientation();
  *out = std::move(poly);
  *min_offset = toDouble(dmin);
  return true;
}

FT exactArea(const CgalPwh& pwh) {
  FT a = CGAL::abs(pwh.outer_boundary().area());
  for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) a -= CGAL::abs(h->area());
  return a;
}

std::vector<Eigen::Vector2d> toRing(const CgalPolygon& ring, bool ccw) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(ring.size());
  for (auto v = ring.vertices_begin(); v != ring.vertices_end(); ++v) {
    out.emplace_back(toDouble(v->x()), toDouble(v->y()));
  }
  const bool is_ccw = ring.area() > 0;
  if (is_ccw != ccw) std::reverse(out.begin(), out.end());
  return out;
}

// Nesting levels by flood fill from the infinite face; a constrained edge
// crossed raises the level by one (CGAL's polygon_triangulation example).
void markDomain(Cdt& cdt, Cdt::Face_handle start, int index, std::list<Cdt::Edge>& border) {
  if (start->info().nesting_level != -1) return;
  std::list<Cdt::Face_handle> queue{start};
  while (!queue.empty()) {
    Cdt::Face_handle fh = queue.front();
    queue.pop_front();
    if (fh->info().nesting_level != -1) continue;
    fh->info().nesting_level = index;
    for (int i = 0; i < 3; ++i) {
      Cdt::Edge e(fh, i);
      Cdt::Face_handle n = fh->neighbor(i);
      if (n->info().nesting_level != -1) continue;
      if (cdt.is_constrained(e)) {
        border.push_back(e);
      } else {
        queue.push_back(n);
      }
    }
  }
}

std::vector<std::array<Eigen::Vector2d, 3>> triangulate(const std::vector<CgalPwh>& pieces) {
  Cdt cdt;
  auto insertRing = [&cdt](const CgalPolygon& ring) {
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      cdt.insert_constraint(ring.vertex(static_cast<int>(i)),
                            ring.vertex(static_cast<int>((i + 1) % n)));
    }
  };
  for (const CgalPwh& pwh : pieces) {
    insertRing(pwh.outer_boundary());
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) insertRing(*h);
  }
  for (Cdt::Face_handle f : cdt.all_face_handles()) f->info().nesting_level = -1;
  std::list<Cdt::Edge> border;
  markDomain(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    Cdt::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting_level == -1) {
      markDomain(cdt, n, e.first->info().nesting_level + 1, border);
    }
  }
  std::vector<std::array<Eigen::Vector2d, 3>> out;
  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    if (!f->info().inDomain()) continue;
    std::array<Eigen::Vector2d, 3> t;
    for (int i = 0; i < 3; ++i) {
      const Point& p = f->vertex(i)->point();
      t[i] = Eigen::Vector2d(toDouble(p.x()), toDouble(p.y()));
    }
    // A sliver can collapse when its corners are rounded; it carries no area.
    const double twice_area =
        (t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x();
    if (twice_area > 0.0) out.push_back(t);
  }
  return out;
}

void checkParams(const SupportParams& p) {
  auto bad = [](const char* name, const char* why) {
    throw InputError("support parameters", why, -1, name);
  };
  if (!(p.normal_tolerance_deg >= 0.0 && p.normal_tolerance_deg < 90.0)) {
    bad("normal_tolerance_deg", "must be in [0, 90) degrees");
  }
  if (!(p.height_tolerance >= 0.0 && std::isfinite(p.height_tolerance))) {
    bad("height_tolerance", "must be finite and >= 0");
  }
  if (!(p.min_region_area >= 0.0 && std::isfinite(p.min_region_area))) {
    bad("min_region_area", "must be finite and >= 0");
  }
  if (p.max_triangles < 0) bad("max_triangles", "must be >= 0 (0: no limit)");
  if (!(p.min_headroom >= 0.0 && std::isfinite(p.min_headroom))) {
    bad("min_headroom", "must be finite and >= 0");
  }
  if (!(p.headroom_resolution >= 0.0 && std::isfinite(p.headroom_resolution))) {
    bad("headroom_resolution", "must be finite and >= 0");
  }
  if (!(p.headroom_relative_resolution >= 0.0 && std::isfinite(p.headroom_relative_resolution))) {
    bad("headroom_relative_resolution", "must be finite and >= 0");
  }
  if (p.max_headroom_levels < 1) bad("max_headroom_levels", "must be at least 1");
}

// Faces and edge-connected components of every obstacle.
void collectFaces(const std::vector<TriangleMesh>& statics, const SupportParams& params,
                  std::vector<Face>& faces, std::vector<Component>& components,
                  std::vector<std::unordered_map<std::uint64_t, std::vector<int>>>& edges) {
  const double cos_tol = std::cos(params.normal_tolerance_deg * M_PI / 180.0);
  edges.resize(statics.size());
  for (std::size_t o = 0; o < statics.size(); ++o) {
    const std::string who = "static obstacle " + std::to_string(o);
    const TriangleMesh& in = statics[o];
    const int nv = static_cast<int>(in.vertices.size());
    for (int i = 0; i < nv; ++i) {
      if (!in.vertices[i].allFinite()) {
        throw InputError(who, "non-finite vertex coordinates", -1, "vertex " + std::to_string(i));
      }
    }
    for (std::size_t f = 0; f < in.triangles.size(); ++f) {
      for (int v : in.triangles[f]) {
        if (v < 0 || v >= nv) {
          throw InputError(who, "vertex index " + std::to_string(v) + " out of range", -1,
                           "face " + std::to_string(f));
        }
      }
    }
    // Over the budget: simplified first, so that cleaning works on the
    // small mesh (scene meshes are cleaned at load already).
    TriangleMesh mesh = params.max_triangles > 0 &&
                                in.triangles.size() > static_cast<std::size_t>(params.max_triangles)
                            ? simplifyMesh(in, static_cast<std::size_t>(params.max_triangles))
                            : in;
    if (params.clean_input) cleanMesh(mesh);

    const int first = static_cast<int>(faces.size());
    std::vector<int> local;  // mesh face -> global face, -1 if degenerate
    local.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
      Face face;
      face.owner = static_cast<int>(o);
      for (int k = 0; k < 3; ++k) face.v[k] = mesh.vertices[t[k]];
      const Eigen::Vector3d cross = (face.v[1] - face.v[0]).cross(face.v[2] - face.v[0]);
      const double norm = cross.norm();
      if (!(norm > 0.0) || !std::isfinite(norm)) {
        local.push_back(-1);
        continue;
      }
      face.n = cross / norm;
      face.area = 0.5 * norm;
      for (const auto& p : face.v) face.box.extend(Eigen::Vector2d(p.x(), p.y()));
      face.upward = face.n.z() >= cos_tol;
      local.push_back(static_cast<int>(faces.size()));
      faces.push_back(std::move(face));
    }

    auto& edge_faces = edges[o];
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      if (local[f] < 0) continue;
      const auto& t = mesh.triangles[f];
      for (int k = 0; k < 3; ++k) edge_faces[edgeKey(t[k], t[(k + 1) % 3])].push_back(local[f]);
    }
    const int count = static_cast<int>(faces.size()) - first;
    UnionFind uf(count);
    for (const auto& [key, fs] : edge_faces) {
      for (std::size_t i = 1; i < fs.size(); ++i) uf.unite(fs[0] - first, fs[i] - first);
    }
    std::unordered_map<int, int> root_to_component;
    for (int i = 0; i < count; ++i) {
      const int root = uf.find(i);
      auto [it, inserted] = root_to_component.emplace(root, static_cast<int>(components.size()));
      if (inserted) {
        components.emplace_back();
        components.back().closed = true;
      }
      Component& c = components[it->second];
      c.faces.push_back(first + i);
      c.box.extend(faces[first + i].box);
      faces[first + i].component = it->second;
    }
    for (const auto& [key, fs] : edge_faces) {
      if (fs.size() % 2 != 0) components[faces[fs[0]].component].closed = false;
    }
  }
}

// Groups the upward faces of each obstacle into planes: edge neighbours whose
// far corners lie on each other's plane, and level faces at the same height.
// Returns the clusters' face lists; sets Face::cluster.
std::vector<std::vector<int>> clusterUpwardFaces(
    std::vector<Face>& faces,
    const std::vector<std::unordered_map<std::uint64_t, std::vector<int>>>& edges,
    const SupportParams& params) {
  const double tol = params.height_tolerance;
  std::vector<int> up;
  for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
    if (faces[i].upward) up.push_back(i);
  }
  std::unordered_map<int, int> index_of;
  for (int i = 0; i < static_cast<int>(up.size()); ++i) index_of[up[i]] = i;
  UnionFind uf(static_cast<int>(up.size()));

  auto offsetFrom = [&](const Face& f, const Eigen::Vector3d& p) {
    // Vertical distance of p from f's plane (f is upward, so n.z > 0).
    return (p - f.v[0]).dot(f.n) / f.n.z();
  };
  for (const auto& edge_faces : edges) {
    for (const auto& [key, fs] : edge_faces) {
      if (fs.size() != 2 || !faces[fs[0]].upward || !faces[fs[1]].upward) continue;
      const Face& f = faces[fs[0]];
      const Face& g = faces[fs[1]];
      bool coplanar = true;
      for (const auto& p : g.v) coplanar = coplanar && std::abs(offsetFrom(f, p)) <= tol;
      for (const auto& p : f.v) coplanar = coplanar && std::abs(offsetFrom(g, p)) <= tol;
      if (coplanar) uf.unite(index_of[fs[0]], index_of[fs[1]]);
    }
  }
  // Level faces of one obstacle at the same height, connected or not: the
  // polygon union decides what touches.
  std::vector<std::pair<double, int>> level;  // (z, index in up), grouped by owner below
  for (int i = 0; i < static_cast<int>(up.size()); ++i) {
    const Face& f = faces[up[i]];
    const double zmin = std::min({f.v[0].z(), f.v[1].z(), f.v[2].z()});
    const double zmax = std::max({f.v[0].z(), f.v[1].z(), f.v[2].z()});
    if (zmax - zmin <= tol) level.emplace_back((f.v[0].z() + f.v[1].z() + f.v[2].z()) / 3.0, i);
  }
  std::sort(level.begin(), level.end(), [&](const auto& a, const auto& b) {
    const int oa = faces[up[a.second]].owner, ob = faces[up[b.second]].owner;
    return oa != ob ? oa < ob : a < b;
  });
  for (std::size_t k = 1; k < level.size(); ++k) {
    const auto& a = level[k - 1];
    const auto& b = level[k];
    if (faces[up[a.second]].owner == faces[up[b.second]].owner && b.first - a.first <= tol) {
      uf.unite(a.second, b.second);
    }
  }
  std::vector<std::vector<int>> clusters;
  std::unordered_map<int, int> root_to_cluster;
  for (int i = 0; i < static_cast<int>(up.size()); ++i) {
    auto [it, inserted] = root_to_cluster.emplace(uf.find(i), static_cast<int>(clusters.size()));
    if (inserted) clusters.emplace_back();
    clusters[it->second].push_back(up[i]);
    faces[up[i]].cluster = it->second;
  }
  return clusters;
}

// Area-weighted plane through a cluster. Level faces give a = b = 0 and c
// equal to their common z exactly.
Plane fitPlane(const std::vector<Face>& faces, const std::vector<int>& cluster, double* height) {
  const Eigen::Vector3d ref = faces[cluster.front()].v[0];
  Eigen::Vector3d n_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d c_sum = Eigen::Vector3d::Zero();  // relative to ref, so equal z stays exact
  double w_sum = 0.0;
  for (int i : cluster) {
    const Face& f = faces[i];
    n_sum += f.area * f.n;
    c_sum += f.area * ((f.v[0] - ref) + (f.v[1] - ref) + (f.v[2] - ref)) / 3.0;
    w_sum += f.area;
  }
  const Eigen::Vector3d n = n_sum.normalized();
  const Eigen::Vector3d centroid = ref + c_sum / w_sum;
  Plane plane;
  if (n.x() != 0.0 || n.y() != 0.0) {
    plane.a = -n.x() / n.z();
    plane.b = -n.y() / n.z();
  }
  plane.c = centroid.z() - plane.a * centroid.x() - plane.b * centroid.y();
  if (plane.level()) plane.c = centroid.z();
  *height = centroid.z();
  return plane;
}

// Appends the region made of `piece` (dropping pieces below min_region_area).
void emitRegion(const PolygonSet& piece, const Surface& s, double headroom,
                const SupportParams& params, std::vector<SupportRegion>& out) {
  if (piece.is_empty()) return;
  std::vector<CgalPwh> pwhs;
  piece.polygons_with_holes(std::back_inserter(pwhs));
  std::vector<CgalPwh> kept;
  FT total(0);
  for (CgalPwh& pwh : pwhs) {
    if (pwh.is_unbounded()) continue;  // cannot happen for bounded input; never emit it
    const FT a = exactArea(pwh);
    if (toDouble(a) < params.min_region_area || !(a > 0)) continue;
    total += a;
    kept.push_back(std::move(pwh));
  }
  if (kept.empty()) return;
  SupportRegion r;
  r.owner = s.owner;
  r.surface = s.id;
  r.height = s.height;
  r.plane = Eigen::Vector3d(s.plane.a, s.plane.b, s.plane.c);
  r.headroom = headroom;
  r.area = toDouble(total);
  for (const CgalPwh& pwh : kept) {
    Polygon2 p;
    p.outer = toRing(pwh.outer_boundary(), true);
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h)
      p.holes.push_back(toRing(*h, false));
    r.polygons.push_back(std::move(p));
  }
  r.triangles = triangulate(kept);
  out.push_back(std::move(r));
}

// Takes covers off one surface and splits the rest by headroom (support.h, steps 2-4).
void processSurface(const Surface& s, const std::vector<Face>& faces,
                    const std::vector<Component>& components, const SupportParams& params,
                    std::vector<SupportRegion>& out) {
  const double tol = params.height_tolerance;
  std::vector<CgalPolygon> removal;
  std::vector<std::pair<double, CgalPolygon>> covers;  // (gap, projection)

  for (const Face& f : faces) {
    if (f.owner == s.owner && f.cluster == s.cluster) continue;  // the surface itself
    if (std::abs(f.n.z()) < kVerticalNz || !overlaps(f.box, s.box)) continue;
    double dmin = kInf, dmax = -kInf;
    for (const auto& p : f.v) {
      const double d = s.plane.offset(p);
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    }
    CgalPolygon proj;
    double gap = 0.0;
    if (dmax <= tol) {
      // In the plane or below it. Only the underside of something resting on
      // the surface covers it: in the plane and facing down, i.e. with
      // material above it. (A reversed copy of the surface's own faces would
      // look the same; cleaning drops those as duplicates.)
      if (dmin < -tol || f.n.z() >= 0.0) continue;
      if (!clippedProjection(f, s.plane, -kInf, &proj, &gap)) continue;
      removal.push_back(std::move(proj));
      continue;
    }
    // Rises above the plane: what lies above it covers, at its lowest point.
    // A closed solid is entered from below through a downward face, so its
    // upward faces add nothing.
    if (f.n.z() > 0.0 && components[f.component].closed) continue;
    const double level = dmin < 0.0 ? 0.0 : -kInf;
    if (!clippedProjection(f, s.plane, level, &proj, &gap)) continue;
    gap = std::max(0.0, gap);
    if (gap < params.min_headroom) {
      removal.push_back(std::move(proj));
    } else {
      covers.emplace_back(gap, std::move(proj));
    }
  }

  PolygonSet remaining(s.pwh);
  if (!removal.empty()) {
    PolygonSet u;
    u.join(removal.begin(), removal.end());
    remaining.difference(u);
  }

  // Closed solids reaching through the plane (a post through a board, a box
  // sunk into a table): their cross-section just above the plane is occupied
  // even where their walls are vertical. A point is inside when a vertical ray
  // up from it crosses the boundary an odd number of times, so the
  // cross-section is the symmetric difference of the projections of the faces'
  // parts above that level.
  for (std::size_t ci = 0; ci < components.size() && !remaining.is_empty(); ++ci) {
    const Component& c = components[ci];
    if (!c.closed || !overlaps(c.box, s.box)) continue;
    double dmin = kInf, dmax = -kInf;
    std::vector<double> offsets;
    for (int fi : c.faces) {
      for (const auto& p : faces[fi].v) {
        const double d = s.plane.offset(p);
        dmin = std::min(dmin, d);
        dmax = std::max(dmax, d);
        offsets.push_back(d);
      }
    }
    if (!(dmin < -tol && dmax > tol)) continue;
    // Slice a little above the plane, at a height no vertex has exactly.
    const double base = std::max(tol, 1e-9);
    double level = 1.5 * base;
    for (double frac : {1.5, 1.25, 1.75, 1.125, 1.375, 1.625, 1.875}) {
      level = frac * base;
      if (std::none_of(offsets.begin(), offsets.end(), [&](double d) { return d == level; })) break;
    }
    std::vector<CgalPolygon> parts;
    for (int fi : c.faces) {
      const Face& f = faces[fi];
      if (std::abs(f.n.z()) < kVerticalNz || !overlaps(f.box, s.box)) continue;
      CgalPolygon proj;
      double unused = 0.0;
      if (clippedProjection(f, s.plane, level, &proj, &unused)) parts.push_back(std::move(proj));
    }
    if (parts.empty()) continue;
    PolygonSet inside;
    inside.symmetric_difference(parts.begin(), parts.end());
    remaining.difference(inside);
  }

  // Headroom levels, lowest first; each keeps the part of what is left under it.
  // Stable, so that the output does not depend on the sort's tie-breaking.
  std::stable_sort(covers.begin(), covers.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t i = 0;
  int levels = 0;
  while (i < covers.size() && !remaining.is_empty()) {
    const double g0 = covers[i].first;
    const bool last = ++levels == params.max_headroom_levels;
    const double g1 =
        last ? kInf
             : g0 + std::max(params.headroom_resolution, params.headroom_relative_resolution * g0);
    std::vector<CgalPolygon> level;
    std::size_t j = i;
    for (; j < covers.size() && covers[j].first <= g1; ++j) level.push_back(covers[j].second);
    i = j;
    PolygonSet u;
    u.join(level.begin(), level.end());
    PolygonSet piece(remaining);
    piece.intersection(u);
    remaining.difference(u);
    emitRegion(piece, s, g0, params, out);
  }
  emitRegion(remaining, s, kInf, params, out);
}

}  // namespace

std::vector<SupportRegion> extractSupportRegions(const std::vector<TriangleMesh>& statics_in_world,
                                                 const SupportParams& params) {
  checkParams(params);
  std::vector<Face> faces;
  std::vector<Component> components;
  std::vector<std::unordered_map<std::uint64_t, std::vector<int>>> edges;
  collectFaces(statics_in_world, params, faces, components, edges);
  const std::vector<std::vector<int>> clusters = clusterUpwardFaces(faces, edges, params);

  // Surfaces: connected pieces of each cluster's united projection.
  struct ClusterInfo {
    int owner;
    double height;
    int index;
  };
  std::vector<ClusterInfo> order;
  std::vector<Plane> planes(clusters.size());
  std::vector<double> heights(clusters.size());
  for (int k = 0; k < static_cast<int>(clusters.size()); ++k) {
    planes[k] = fitPlane(faces, clusters[k], &heights[k]);
    order.push_back({faces[clusters[k].front()].owner, heights[k], k});
  }
  std::sort(order.begin(), order.end(), [](const ClusterInfo& a, const ClusterInfo& b) {
    return a.owner != b.owner ? a.owner < b.owner
                              : (a.height != b.height ? a.height < b.height : a.index < b.index);
  });

  std::vector<Surface> surfaces;
  for (const ClusterInfo& info : order) {
    const std::vector<int>& cluster = clusters[info.index];
    std::vector<CgalPolygon> tris;
    tris.reserve(cluster.size());
    for (int fi : cluster) {
      CgalPolygon proj;
      double unused = 0.0;
      if (clippedProjection(faces[fi], planes[info.index], -kInf, &proj, &unused)) {
        tris.push_back(std::move(proj));
      }
    }
    if (tris.empty()) continue;
    PolygonSet united;
    united.join(tris.begin(), tris.end());
    std::vector<CgalPwh> pwhs;
    united.polygons_with_holes(std::back_inserter(pwhs));
    for (CgalPwh& pwh : pwhs) {
      if (pwh.is_unbounded()) continue;
      if (toDouble(exactArea(pwh)) < params.min_region_area) continue;
      Surface s;
      s.owner = info.owner;
      s.cluster = info.index;
      s.id = static_cast<int>(surfaces.size());
      s.plane = planes[info.index];
      s.height = info.height;
      const CGAL::Bbox_2 bb = pwh.outer_boundary().bbox();
      s.box = Eigen::AlignedBox2d(Eigen::Vector2d(bb.xmin(), bb.ymin()),
                                  Eigen::Vector2d(bb.xmax(), bb.ymax()));
      s.pwh = std::move(pwh);
      surfaces.push_back(std::move(s));
    }
  }

  std::vector<SupportRegion> regions;
  for (const Surface& s : surfaces) processSurface(s, faces, components, params, regions);
  std::stable_sort(regions.begin(), regions.end(),
                   [](const SupportRegion& a, const SupportRegion& b) {
                     if (a.owner != b.owner) return a.owner < b.owner;
                     if (a.height != b.height) return a.height < b.height;
                     if (a.surface != b.surface) return a.surface < b.surface;
                     return a.headroom < b.headroom;
                   });
  return regions;
}

}  // namespace rsc
