// Procedural meshes for the shipped 3D scenes (shapes.h). CGAL (constrained
// Delaunay triangulation for extrusion caps, exact simplicity tests) stays in
// this file.
#include "rsc/scenegen/shapes.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <list>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "rsc/common/error.h"

namespace rsc::shapes {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Shortest edge a generator accepts: well above the float rounding that
// assimp applies when the written OBJ is loaded again (~1e-8 m at 1 m).
constexpr double kMinEdge = 1e-6;
// Longest arc step (radians) when a generator samples a circular arc.
constexpr double kArcStep = 0.1;

[[noreturn]] void bad(const std::string& element, const std::string& reason) {
  throw InputError("shape parameters", reason, -1, element);
}

void requirePositive(double v, const std::string& element) {
  if (!(v > 0.0 && std::isfinite(v))) bad(element, "must be finite and > 0");
}

void requireNonNegative(double v, const std::string& element) {
  if (!(v >= 0.0 && std::isfinite(v))) bad(element, "must be finite and >= 0");
}

// `what` must hold; otherwise `element` is wrong because of `reason`.
void require(bool what, const std::string& element, const std::string& reason) {
  if (!what) bad(element, reason);
}

Pose translation(const Vector3d& t) {
  Pose X = Pose::Identity();
  X.translation() = t;
  return X;
}

Pose rotation(const Eigen::Matrix3d& R, const Vector3d& t = Vector3d::Zero()) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = t;
  return X;
}

// Maps the z axis of a lathe part onto +x (Ry(+90 deg)).
Eigen::Matrix3d zToX() {
  return Eigen::AngleAxisd(M_PI / 2.0, Vector3d::UnitY()).toRotationMatrix();
}

Eigen::AlignedBox3d box(const Vector3d& lo, const Vector3d& hi) {
  return Eigen::AlignedBox3d(lo, hi);
}

// Empty when `m` is a closed, consistently oriented 2-manifold (every directed
// edge once with its reverse present; the triangles around every vertex form
// one fan); otherwise what is wrong.
std::string manifoldProblem(const TriangleMesh& m) {
  if (m.triangles.empty()) return "no triangles";
  auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
           static_cast<std::uint32_t>(b);
  };
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) return "a triangle repeats vertex " + std::to_string(a);
      if (!directed.emplace(key(a, b), 1).second) {
        return "edge " + std::to_string(a) + "-" + std::to_string(b) +
               " is used twice in one direction";
      }
    }
  }
  for (const auto& [k, n] : directed) {
    const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
    if (directed.count(key(b, a)) == 0) {
      return "edge " + std::to_string(a) + "-" + std::to_string(b) + " is a border";
    }
  }
  // The link of vertex v: for each triangle (v, b, c) the step b -> c. A
  // manifold vertex's steps form one cycle.
  std::vector<std::vector<std::pair<int, int>>> link(m.vertices.size());
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) link[t[k]].emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
  }
  for (std::size_t v = 0; v < link.size(); ++v) {
    const auto& steps = link[v];
    if (steps.empty()) continue;
    std::unordered_map<int, int> next;
    for (const auto& [b, c] : steps) next[b] = c;
    int at = steps.front().first;
    std::size_t walked = 0;
    do {
      at = next.at(at);
      ++walked;
    } while (at != steps.front().first && walked <= steps.size());
    if (walked != steps.size()) {
      return "vertex " + std::to_string(v) + " is not a manifold vertex";
    }
  }
  return {};
}

// What every object generator returns before its frame is fixed.
struct Built {
  TriangleMesh mesh;
  std::vector<GraspSite> sites;
};

enum class Origin {
  kKeepXy,     // x and y as built (on an axis, or a documented reference)
  kBoxCentre,  // bounding-box centre in x and y
};

// Puts the lowest point on z = 0 (and the origin where `origin` says), moving
// the grasp sites along, and checks the invariant every generator promises.
Built finish(Built b, Origin origin, const char* what) {
  const Eigen::AlignedBox3d bounds = b.mesh.bounds();
  Vector3d shift(0.0, 0.0, -bounds.min().z());
  if (origin == Origin::kBoxCentre) {
    shift.x() = -0.5 * (bounds.min().x() + bounds.max().x());
    shift.y() = -0.5 * (bounds.min().y() + bounds.max().y());
  }
  for (auto& v : b.mesh.vertices) v += shift;
  for (auto& s : b.sites) s.p_OC += shift;
  const std::string problem = manifoldProblem(b.mesh);
  if (!problem.empty()) {
    throw std::logic_error(std::string("shapes: generated ") + what +
                           " is not a closed 2-manifold: " + problem);
  }
  return b;
}

// ---------------------------------------------------------------------------
// CGAL: exact predicates suffice, since the triangulation only connects input
// points (no constraint may cross another, so nothing is constructed).

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_2;
using CgalPolygon = CGAL::Polygon_2<K>;

struct FaceInfo {
  int nesting_level = -1;
  bool inDomain() const { return nesting_level % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

bool isSimple(const std::vector<Vector2d>& ring) {
  CgalPolygon poly;
  for (const auto& p : ring) poly.push_back(Point(p.x(), p.y()));
  return poly.is_simple();
}

// Ring checks shared by extrude and revolve.
void checkRing(const std::vector<Vector2d>& ring, const std::string& element) {
  if (ring.size() < 3) bad(element, "needs at least 3 vertices");
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (!ring[i].allFinite()) bad(element, "vertex " + std::to_string(i) + " is not finite");
  }
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const std::size_t j = (i + 1) % ring.size();
    if ((ring[j] - ring[i]).norm() < kMinEdge) {
      bad(element,
          "edge " + std::to_string(i) + "-" + std::to_string(j) + " is shorter than 1e-6 m");
    }
  }
  if (!isSimple(ring)) bad(element, "is not a simple polygon (it self-intersects)");
  if (signedArea(ring) == 0.0) bad(element, "has no area");
}

// Nesting levels by flood fill from the infinite face; crossing a constrained
// edge raises the level by one (CGAL's polygon_triangulation example).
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

// Samples the arc of radius r from angle a0 to a1 (either direction) with
// steps of at most kArcStep; `pieces` forces at least that many steps.
void appendArc(std::vector<Vector2d>& out, double r, double a0, double a1, bool first, bool last,
               int pieces = 1) {
  const int n = std::max(pieces, static_cast<int>(std::ceil(std::abs(a1 - a0) / kArcStep)));
  for (int i = first ? 0 : 1; i <= (last ? n : n - 1); ++i) {
    const double a = a0 + (a1 - a0) * i / n;
    out.emplace_back(r * std::cos(a), r * std::sin(a));
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// Building blocks

std::vector<Vector2d> circle(double radius, int segments, const Vector2d& centre, double phase) {
  std::vector<Vector2d> out;
  out.reserve(std::max(segments, 0));
  for (int k = 0; k < segments; ++k) {
    const double a = phase + 2.0 * M_PI * k / segments;
    out.emplace_back(centre + radius * Vector2d(std::cos(a), std::sin(a)));
  }
  return out;
}

double signedArea(const std::vector<Vector2d>& ring) {
  double twice = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vector2d& a = ring[i];
    const Vector2d& b = ring[(i + 1) % ring.size()];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

TriangleMesh extrude(const Polygon2& section, double height) {
  if (!(height >= kMinEdge && std::isfinite(height))) bad("extrude.height", "must be >= 1e-6 m");
  // Rings with the domain on their left: outer counter-clockwise, holes clockwise.
  std::vector<std::vector<Vector2d>> rings;
  checkRing(section.outer, "extrude.outer");
  rings.push_back(section.outer);
  if (signedArea(rings.back()) < 0.0) std::reverse(rings.back().begin(), rings.back().end());
  double expected_area = signedArea(rings.back());
  for (std::size_t h = 0; h < section.holes.size(); ++h) {
    checkRing(section.holes[h], "extrude.holes[" + std::to_string(h) + "]");
    rings.push_back(section.holes[h]);
    if (signedArea(rings.back()) > 0.0) std::reverse(rings.back().begin(), rings.back().end());
    expected_area += signedArea(rings.back());
  }

  Cdt cdt;
  std::vector<Vector2d> points;
  std::vector<std::vector<Cdt::Vertex_handle>> handles(rings.size());
  for (std::size_t r = 0; r < rings.size(); ++r) {
    for (const auto& p : rings[r]) {
      const std::size_t before = cdt.number_of_vertices();
      Cdt::Vertex_handle v = cdt.insert(Point(p.x(), p.y()));
      if (cdt.number_of_vertices() == before) {
        bad("extrude", "two rings share the vertex (" + std::to_string(p.x()) + ", " +
                           std::to_string(p.y()) + ")");
      }
      v->info() = static_cast<int>(points.size());
      points.push_back(p);
      handles[r].push_back(v);
    }
  }
  try {
    for (auto& ring : handles) {
      for (std::size_t i = 0; i < ring.size(); ++i) {
        cdt.insert_constraint(ring[i], ring[(i + 1) % ring.size()]);
      }
    }
  } catch (const Cdt::Intersection_of_constraints_exception&) {
    bad("extrude", "rings cross or touch each other");
  }
  // A ring vertex on another ring's edge splits that edge instead of throwing.
  for (auto& ring : handles) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      if (!cdt.is_edge(ring[i], ring[(i + 1) % ring.size()])) {
        bad("extrude", "rings touch each other (a vertex lies on another ring's edge)");
      }
    }
  }
  for (Cdt::Face_handle f : cdt.all_face_handles()) f->info().nesting_level = -1;
  std::list<Cdt::Edge> border;
  markDomain(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    Cdt::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting_level == -1)
      markDomain(cdt, n, e.first->info().nesting_level + 1, border);
  }
  std::vector<std::array<int, 3>> cap;
  double area = 0.0;
  for (Cdt::Face_handle f : cdt.finite_face_handles()) {
    if (!f->info().inDomain()) continue;
    const std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    const Vector2d a = points[t[0]], b = points[t[1]], c = points[t[2]];
    area += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    cap.push_back(t);
  }
  // A hole outside the outer boundary or inside another hole changes the
  // nesting, so the triangulated area differs from outer minus holes.
  if (std::abs(area - expected_area) > 1e-9 * std::abs(expected_area)) {
    bad("extrude", "a hole lies outside the outer boundary or inside another hole");
  }

  const int n = static_cast<int>(points.size());
  TriangleMesh m;
  m.vertices.reserve(2 * n);
  for (const auto& p : points) m.vertices.emplace_back(p.x(), p.y(), 0.0);
  for (const auto& p : points) m.vertices.emplace_back(p.x(), p.y(), height);
  for (const auto& t : cap) {
    m.triangles.push_back({t[0], t[2], t[1]});              // bottom, facing -z
    m.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // top, facing +z
  }
  // Walls: the domain is left of each ring edge i -> j, so outward is right.
  for (const auto& ring : handles) {
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const int i = ring[k]->info(), j = ring[(k + 1) % ring.size()]->info();
      m.triangles.push_back({i, j, n + j});
      m.triangles.push_back({i, n + j, n + i});
    }
  }
  return m;
}

TriangleMesh revolve(const std::vector<Vector2d>& profile_rz, int segments) {
  if (segments < 3) bad("revolve.segments", "must be at least 3");
  std::vector<Vector2d> prof = profile_rz;
  for (std::size_t i = 0; i < prof.size(); ++i) {
    if (!prof[i].allFinite()) continue;  // checkRing reports it
    if (prof[i].x() < 0.0) bad("revolve.profile", "vertex " + std::to_string(i) + " has r < 0");
    if (prof[i].x() > 0.0 && prof[i].x() < kMinEdge) {
      bad("revolve.profile", "vertex " + std::to_string(i) +
                                 " is closer than 1e-6 m to the axis; put it on the axis (r = 0)");
    }
  }
  checkRing(prof, "revolve.profile");
  if (signedArea(prof) < 0.0) std::reverse(prof.begin(), prof.end());
  // Axis vertices between two axis edges sweep nothing.
  for (bool dropped = true; dropped && prof.size() > 3;) {
    dropped = false;
    const std::size_t n = prof.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (prof[i].x() == 0.0 && prof[(i + n - 1) % n].x() == 0.0 && prof[(i + 1) % n].x() == 0.0) {
        prof.erase(prof.begin() + static_cast<std::ptrdiff_t>(i));
        dropped = true;
        break;
      }
    }
  }
  const std::size_t n = prof.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (prof[i].x() == 0.0 && prof[(i + n - 1) % n].x() != 0.0 && prof[(i + 1) % n].x() != 0.0) {
      bad("revolve.profile", "touches the axis at a single vertex (" + std::to_string(prof[i].y()) +
                                 "); a cone tip is not a 2-manifold");
    }
  }

  TriangleMesh m;
  std::vector<int> base(n);
  for (std::size_t i = 0; i < n; ++i) {
    base[i] = static_cast<int>(m.vertices.size());
    const double r = prof[i].x(), z = prof[i].y();
    if (r == 0.0) {
      m.vertices.emplace_back(0.0, 0.0, z);
      continue;
    }
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * M_PI * k / segments;
      m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  auto idx = [&](std::size_t i, int k) {
    return prof[i].x() == 0.0 ? base[i] : base[i] + k % segments;
  };
  // Counter-clockwise in (r, z): the region is left of P -> Q, and the quads
  // (P_k, P_k+1, Q_k+1, Q_k) face away from it.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const bool pa = prof[i].x() == 0.0, qa = prof[j].x() == 0.0;
    if (pa && qa) continue;
    for (int k = 0; k < segments; ++k) {
      if (pa) {
        m.triangles.push_back({idx(i, 0), idx(j, k + 1), idx(j, k)});
      } else if (qa) {
        m.triangles.push_back({idx(i, k), idx(i, k + 1), idx(j, 0)});
      } else {
        m.triangles.push_back({idx(i, k), idx(i, k + 1), idx(j, k + 1)});
        m.triangles.push_back({idx(i, k), idx(j, k + 1), idx(j, k)});
      }
    }
  }
  return m;
}

TriangleMesh boxFromCorners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m = makeBox(hi - lo);
  Pose X = Pose::Identity();
  X.translation() = 0.5 * (lo + hi);
  return m.transformed(X);
}

TriangleMesh tessellatedBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                            std::size_t triangles) {
  const Eigen::Vector3d size = hi - lo;
  const double area = 2.0 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
  const double h =
      std::sqrt(2.0 * area / static_cast<double>(std::max<std::size_t>(triangles, 12)));
  Eigen::Array3i n;
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::lround(size[a] / h)));
  TriangleMesh m;
  // Lattice points on the surface, welded by their integer coordinates.
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](std::array<int, 3> ijk) {
    auto [it, fresh] = index.try_emplace(ijk, static_cast<int>(m.vertices.size()));
    if (fresh) {
      Eigen::Vector3d p;
      for (int a = 0; a < 3; ++a) p[a] = lo[a] + size[a] * ijk[a] / n[a];
      m.vertices.push_back(p);
    }
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n[u]; ++i) {
        for (int j = 0; j < n[v]; ++j) {
          std::array<int, 4> q;
          const int du[4] = {0, 1, 1, 0}, dv[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            std::array<int, 3> ijk{};
            ijk[axis] = side * n[axis];
            ijk[u] = i + du[c];
            ijk[v] = j + dv[c];
            q[c] = vertex(ijk);
          }
          // (u, v, axis) is right-handed: counter-clockwise about +axis.
          if (side == 1) {
            m.triangles.push_back({q[0], q[1], q[2]});
            m.triangles.push_back({q[0], q[2], q[3]});
          } else {
            m.triangles.push_back({q[0], q[2], q[1]});
            m.triangles.push_back({q[0], q[3], q[2]});
          }
        }
      }
    }
  }
  return m;
}

TriangleMesh unionOfBoxes(const std::vector<Eigen::AlignedBox3d>& boxes) {
  if (boxes.empty()) bad("unionOfBoxes", "no boxes");
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const std::string element = "unionOfBoxes.boxes[" + std::to_string(b) + "]";
    if (!boxes[b].min().allFinite() || !boxes[b].max().allFinite()) bad(element, "is not finite");
    for (int a = 0; a < 3; ++a) {
      if (!(boxes[b].max()[a] - boxes[b].min()[a] >= kMinEdge)) {
        bad(element, "is thinner than 1e-6 m along axis " + std::to_string(a));
      }
    }
  }
  // Grid planes per axis: box faces, snapped to the first of any run closer
  // than kMinEdge so that no cell is a sliver.
  std::array<std::vector<double>, 3> planes;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> all;
    for (const auto& b : boxes) {
      all.push_back(b.min()[a]);
      all.push_back(b.max()[a]);
    }
    std::sort(all.begin(), all.end());
    for (double v : all) {
      if (planes[a].empty() || v - planes[a].back() >= kMinEdge) planes[a].push_back(v);
    }
  }
  auto planeIndex = [&planes](int a, double v) {
    const auto& p = planes[a];
    return static_cast<int>(std::upper_bound(p.begin(), p.end(), v) - p.begin()) - 1;
  };
  const std::array<int, 3> cells{static_cast<int>(planes[0].size()) - 1,
                                 static_cast<int>(planes[1].size()) - 1,
                                 static_cast<int>(planes[2].size()) - 1};
  std::vector<char> occupied(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2], 0);
  auto cellId = [&cells](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * cells[1] + j) * cells[0] + i;
  };
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    std::array<int, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      lo[a] = planeIndex(a, boxes[b].min()[a]);
      hi[a] = planeIndex(a, boxes[b].max()[a]);
      if (hi[a] <= lo[a]) {
        bad("unionOfBoxes.boxes[" + std::to_string(b) + "]", "vanishes when snapped to the grid");
      }
    }
    for (int k = lo[2]; k < hi[2]; ++k)
      for (int j = lo[1]; j < hi[1]; ++j)
        for (int i = lo[0]; i < hi[0]; ++i) occupied[cellId(i, j, k)] = 1;
  }
  auto isOccupied = [&](std::array<int, 3> c) {
    for (int a = 0; a < 3; ++a) {
      if (c[a] < 0 || c[a] >= cells[a]) return false;
    }
    return occupied[cellId(c[0], c[1], c[2])] != 0;
  };

  TriangleMesh m;
  std::unordered_map<std::uint64_t, int> vertex_of;
  auto vertex = [&](const std::array<int, 3>& g) {
    const std::uint64_t key = (static_cast<std::uint64_t>(g[2]) << 42) |
                              (static_cast<std::uint64_t>(g[1]) << 21) |
                              static_cast<std::uint64_t>(g[0]);
    auto [it, inserted] = vertex_of.emplace(key, static_cast<int>(m.vertices.size()));
    if (inserted) m.vertices.emplace_back(planes[0][g[0]], planes[1][g[1]], planes[2][g[2]]);
    return it->second;
  };
  for (int k = 0; k < cells[2]; ++k) {
    for (int j = 0; j < cells[1]; ++j) {
      for (int i = 0; i < cells[0]; ++i) {
        if (!occupied[cellId(i, j, k)]) continue;
        const std::array<int, 3> c{i, j, k};
        for (int a = 0; a < 3; ++a) {
          for (int side = 0; side < 2; ++side) {
            std::array<int, 3> nb = c;
            nb[a] += side ? 1 : -1;
            if (isOccupied(nb)) continue;
            // Face corners in the (b, c) plane with b x c = a: counter-clockwise
            // seen from +a, so the +a face keeps the order and -a reverses it.
            const int ab = (a + 1) % 3, ac = (a + 2) % 3;
            std::array<int, 4> q{};
            const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int corner = 0; corner < 4; ++corner) {
              std::array<int, 3> g = c;
              g[a] += side;
              g[ab] += uv[corner][0];
              g[ac] += uv[corner][1];
              q[corner] = vertex(g);
            }
            if (side) {
              m.triangles.push_back({q[0], q[1], q[2]});
              m.triangles.push_back({q[0], q[2], q[3]});
            } else {
              m.triangles.push_back({q[0], q[2], q[1]});
              m.triangles.push_back({q[0], q[3], q[2]});
            }
          }
        }
      }
    }
  }
  const std::string problem = manifoldProblem(m);
  if (!problem.empty()) {
    bad("unionOfBoxes",
        "the union is not a 2-manifold (boxes touch only along an edge or at a corner): " +
            problem);
  }
  return m;
}

// ---------------------------------------------------------------------------
// Gear

namespace {

double involute(double alpha) { return std::tan(alpha) - alpha; }

struct GearRadii {
  double pitch, tip, root, base;
};

GearRadii gearRadii(const GearParams& p) {
  const double rp = 0.5 * p.module * p.teeth;
  return {rp, rp + p.module, rp - 1.25 * p.module, rp * std::cos(p.pressure_angle)};
}

// Half the angular thickness of a tooth at radius r >= base radius.
double toothHalfAngle(const GearParams& p, const GearRadii& g, double r) {
  return M_PI / (2.0 * p.teeth) + involute(p.pressure_angle) - involute(std::acos(g.base / r));
}

// Windows span [r0, r1]; 0 spokes or no room: no windows.
struct WebWindows {
  double r0 = 0.0, r1 = 0.0;
};

WebWindows gearWindows(const GearParams& p, const GearRadii& g) {
  WebWindows w;
  w.r0 = (p.hub_height > 0.0 ? p.hub_radius : p.bore_radius) + 0.01;
  w.r1 = g.root - p.rim_width;
  return w;
}

void checkGear(const GearParams& p) {
  require(p.teeth >= 6 && p.teeth <= 400, "gear.teeth", "must be in [6, 400]");
  requirePositive(p.module, "gear.module");
  require(p.pressure_angle >= 0.17 && p.pressure_angle <= 0.55, "gear.pressure_angle",
          "must be in [0.17, 0.55] rad (10 to 31 degrees)");
  requirePositive(p.thickness, "gear.thickness");
  requirePositive(p.bore_radius, "gear.bore_radius");
  requireNonNegative(p.hub_height, "gear.hub_height");
  require(p.segments >= 8, "gear.segments", "must be at least 8");
  require(p.spokes == 0 || p.spokes >= 2, "gear.spokes", "must be 0 (solid web) or at least 2");
  const GearRadii g = gearRadii(p);
  require(toothHalfAngle(p, g, g.tip) * g.tip > 1e-4, "gear.teeth",
          "teeth are pointed at the tip radius; use more teeth or a smaller pressure angle");
  const double root_half = toothHalfAngle(p, g, std::max(g.root, g.base));
  require((M_PI / p.teeth - root_half) * g.root > 1e-4, "gear.teeth",
          "neighbouring teeth meet at the root; use fewer teeth or a larger pressure angle");
  if (p.hub_height > 0.0) {
    require(p.hub_radius > p.bore_radius + 0.002, "gear.hub_radius",
            "must exceed bore_radius by 2 mm");
    require(p.hub_radius < g.root - 0.005, "gear.hub_radius",
            "must stay 5 mm inside the root circle");
  }
  require(p.bore_radius < g.root - 0.005, "gear.bore_radius",
          "must stay 5 mm inside the root circle");
  if (p.spokes > 0) {
    requirePositive(p.spoke_width, "gear.spoke_width");
    requirePositive(p.rim_width, "gear.rim_width");
    const WebWindows w = gearWindows(p, g);
    require(w.r1 - w.r0 >= 0.005, "gear.rim_width",
            "leaves less than 5 mm between the hub (or bore) margin and the rim for the windows");
    const double inner_span =
        2.0 * M_PI / p.spokes - 2.0 * std::asin(std::min(1.0, p.spoke_width / (2.0 * w.r0)));
    require(p.spoke_width < 2.0 * w.r0 && inner_span * w.r0 >= 0.005, "gear.spoke_width",
            "leaves less than 5 mm of window at the inner radius");
  }
}

}  // namespace

double gearPitchRadius(const GearParams& p) { return gearRadii(p).pitch; }
double gearTipRadius(const GearParams& p) { return gearRadii(p).tip; }
double gearRootRadius(const GearParams& p) { return gearRadii(p).root; }

Polygon2 gearSection(const GearParams& p) {
  checkGear(p);
  const GearRadii g = gearRadii(p);
  // Below the base circle the flank is radial; skip that step when it would
  // be a sliver.
  const bool radial_foot = g.base - g.root > 1e-4;
  const double r_start = radial_foot ? g.base : std::max(g.root, g.base);
  const double half_start = toothHalfAngle(p, g, r_start);
  const double half_tip = toothHalfAngle(p, g, g.tip);
  const double half_gap = M_PI / p.teeth;
  constexpr int kFlankSamples = 6;
  Polygon2 s;
  for (int k = 0; k < p.teeth; ++k) {
    const double phi = 2.0 * M_PI * k / p.teeth;
    // Root arc from the gap centre up to (not including) the flank foot.
    appendArc(s.outer, g.root, phi - half_gap, phi - half_start, true, radial_foot);
    for (int i = 0; i <= kFlankSamples; ++i) {
      const double r = r_start + (g.tip - r_start) * i / kFlankSamples;
      const double a = phi - toothHalfAngle(p, g, r);
      s.outer.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    // Tip arc interior, an even number of steps so that a vertex sits on the
    // tooth's centre line.
    appendArc(s.outer, g.tip, phi - half_tip, phi + half_tip, false, false, 2);
    for (int i = kFlankSamples; i >= 0; --i) {
      const double r = r_start + (g.tip - r_start) * i / kFlankSamples;
      const double a = phi + toothHalfAngle(p, g, r);
      s.outer.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    appendArc(s.outer, g.root, phi + half_start, phi + half_gap, radial_foot, false);
  }
  s.holes.push_back(circle(p.bore_radius, p.segments));
  if (p.spokes > 0) {
    const WebWindows w = gearWindows(p, g);
    const double o1 = std::asin(p.spoke_width / (2.0 * w.r1));
    const double o0 = std::asin(p.spoke_width / (2.0 * w.r0));
    for (int j = 0; j < p.spokes; ++j) {
      const double c = 2.0 * M_PI * j / p.spokes, half = M_PI / p.spokes;
      std::vector<Vector2d> win;
      // Outer arc with an even step count: a vertex on the window's centre line.
      const int n1 = 2 * static_cast<int>(std::ceil((half - o1) / kArcStep));
      appendArc(win, w.r1, c - half + o1, c + half - o1, true, true, n1);
      appendArc(win, w.r0, c + half - o0, c - half + o0, true, true);
      s.holes.push_back(std::move(win));
    }
  }
  return s;
}

namespace {

Built buildGear(const GearParams& p) {
  const Polygon2 section = gearSection(p);  // checks p
  const GearRadii g = gearRadii(p);
  Built b;
  b.mesh = extrude(section, p.thickness);
  if (p.hub_height > 0.0) {
    const TriangleMesh hub = revolve({{p.bore_radius, p.thickness},
                                      {p.hub_radius, p.thickness},
                                      {p.hub_radius, p.thickness + p.hub_height},
                                      {p.bore_radius, p.thickness + p.hub_height}},
                                     p.segments);
    // Half a segment off the plate's bore polygon: touching, no shared vertex.
    b.mesh.append(
        hub, rotation(Eigen::AngleAxisd(M_PI / p.segments, Vector3d::UnitZ()).toRotationMatrix()));
  }
  if (p.spokes > 0) {
    const WebWindows w = gearWindows(p, g);
    GraspSite rim;
    rim.name = "rim";
    rim.p_OC = Vector3d(0.5 * (w.r1 + g.tip), 0.0, 0.5 * p.thickness);
    rim.axis_O = Vector3d::UnitY();
    rim.close_O = Vector3d::UnitX();
    rim.width = g.tip - w.r1;
    // Slide room along the rim's tangent, staying 1 mm inside the root circle.
    const double r_mid = rim.p_OC.x(), r_in = g.root - 0.001;
    rim.length = std::min(0.03, 2.0 * std::sqrt(std::max(0.0, r_in * r_in - r_mid * r_mid)));
    b.sites.push_back(rim);
  }
  if (p.hub_height > 0.0) {
    GraspSite hub;
    hub.name = "hub";
    hub.p_OC = Vector3d(0.0, 0.0, p.thickness + 0.5 * p.hub_height);
    hub.axis_O = Vector3d::UnitZ();
    hub.close_O = Vector3d::UnitX();
    hub.width = 2.0 * p.hub_radius;
    hub.length = p.hub_height;
    b.sites.push_back(hub);
  }
  return finish(std::move(b), Origin::kKeepXy, "gear");
}

}  // namespace

TriangleMesh gear(const GearParams& p) { return buildGear(p).mesh; }
std::vector<GraspSite> gearGraspSites(const GearParams& p) { return buildGear(p).sites; }

// ---------------------------------------------------------------------------
// Pulley

std::vector<Vector2d> pulleyProfile(const PulleyParams& p) {
  for (auto [v, name] : {std::pair{p.radius, "pulley.radius"},
                         {p.width, "pulley.width"},
                         {p.groove_depth, "pulley.groove_depth"},
                         {p.groove_bottom, "pulley.groove_bottom"},
                         {p.land, "pulley.land"},
                         {p.rim_inner_radius, "pulley.rim_inner_radius"},
                         {p.web_top, "pulley.web_top"},
                         {p.hub_radius, "pulley.hub_radius"},
                         {p.hub_top, "pulley.hub_top"},
                         {p.bore_radius, "pulley.bore_radius"}}) {
    requirePositive(v, name);
  }
  require(p.segments >= 8, "pulley.segments", "must be at least 8");
  require(p.bore_radius + 0.002 <= p.hub_radius, "pulley.hub_radius",
          "must exceed bore_radius by 2 mm");
  require(p.hub_radius + 0.005 <= p.rim_inner_radius, "pulley.rim_inner_radius",
          "must exceed hub_radius by 5 mm");
  require(p.rim_inner_radius + 0.003 <= p.radius - p.groove_depth, "pulley.groove_depth",
          "leaves less than 3 mm of rim under the groove");
  require(2.0 * p.land + p.groove_bottom + 0.002 <= p.width, "pulley.width",
          "too narrow for both lands, the groove bottom and its flanks");
  require(p.web_top + 0.003 <= p.width, "pulley.web_top", "must be 3 mm below the rim's top");
  require(p.hub_top >= p.web_top + 0.005, "pulley.hub_top", "must rise 5 mm above the web");
  const double mid = 0.5 * p.width, gb = 0.5 * p.groove_bottom;
  const double groove_r = p.radius - p.groove_depth;
  return {{p.bore_radius, 0.0},
          {p.radius, 0.0},
          {p.radius, p.land},
          {groove_r, mid - gb},
          {groove_r, mid + gb},
          {p.radius, p.width - p.land},
          {p.radius, p.width},
          {p.rim_inner_radius, p.width},
          {p.rim_inner_radius, p.web_top},
          {p.hub_radius, p.web_top},
          {p.hub_radius, p.hub_top},
          {p.bore_radius, p.hub_top}};
}

namespace {

Built buildPulley(const PulleyParams& p) {
  Built b;
  b.mesh = revolve(pulleyProfile(p), p.segments);
  if (p.hub_top > p.width + 0.01) {
    GraspSite hub;
    hub.name = "hub";
    hub.p_OC = Vector3d(0.0, 0.0, 0.5 * (p.width + p.hub_top));
    hub.axis_O = Vector3d::UnitZ();
    hub.close_O = Vector3d::UnitX();
    hub.width = 2.0 * p.hub_radius;
    hub.length = p.hub_top - p.width;
    b.sites.push_back(hub);
  }
  return finish(std::move(b), Origin::kKeepXy, "pulley");
}

}  // namespace

TriangleMesh pulley(const PulleyParams& p) { return buildPulley(p).mesh; }
std::vector<GraspSite> pulleyGraspSites(const PulleyParams& p) { return buildPulley(p).sites; }

// ---------------------------------------------------------------------------
// Hammer

namespace {

Built buildHammer(const HammerParams& p) {
  for (auto [v, name] : {std::pair{p.length, "hammer.length"},
                         {p.handle_width, "hammer.handle_width"},
                         {p.thickness, "hammer.thickness"},
                         {p.head_length, "hammer.head_length"},
                         {p.head_depth, "hammer.head_depth"}}) {
    requirePositive(v, name);
  }
  requireNonNegative(p.claw_length, "hammer.claw_length");
  require(p.length >= p.head_depth + 0.05, "hammer.length",
          "must leave at least 5 cm of handle beside the head");
  const double a = 0.5 * (p.head_length - p.claw_length);  // striking block half length
  require(2.0 * a >= p.handle_width + 0.004, "hammer.head_length",
          "the striking block (head_length - claw_length) must be 4 mm wider than the handle");
  const double L = p.length, hd = p.head_depth, t = p.thickness;
  std::vector<Eigen::AlignedBox3d> boxes = {
      box({0.0, -0.5 * p.handle_width, 0.0}, {L - hd, 0.5 * p.handle_width, t}),  // handle
      box({L - hd, -a, 0.0}, {L, a, t}),                                          // striking block
  };
  if (p.claw_length > 0.0) {
    require(p.claw_slot >= 0.001 && p.claw_slot <= t - 0.004, "hammer.claw_slot",
            "must be in [1 mm, thickness - 4 mm]");
    const double tine = 0.5 * (t - p.claw_slot);
    boxes.push_back(box({L - hd, a, 0.0}, {L, a + p.claw_length, tine}));
    boxes.push_back(box({L - hd, a, t - tine}, {L, a + p.claw_length, t}));
  }
  Built b;
  b.mesh = unionOfBoxes(boxes);
  GraspSite handle;
  handle.name = "handle";
  handle.p_OC = Vector3d(0.5 * (L - hd), 0.0, 0.5 * t);
  handle.axis_O = Vector3d::UnitX();
  handle.close_O = Vector3d::UnitY();
  handle.width = p.handle_width;
  handle.length = L - hd;
  b.sites.push_back(handle);
  return finish(std::move(b), Origin::kBoxCentre, "hammer");
}

}  // namespace

TriangleMesh hammer(const HammerParams& p) { return buildHammer(p).mesh; }
std::vector<GraspSite> hammerGraspSites(const HammerParams& p) { return buildHammer(p).sites; }

// ---------------------------------------------------------------------------
// Drill

namespace {

Built buildDrill(const DrillParams& p) {
  for (auto [v, name] : {std::pair{p.battery_length, "drill.battery_length"},
                         {p.battery_width, "drill.battery_width"},
                         {p.battery_height, "drill.battery_height"},
                         {p.grip_depth, "drill.grip_depth"},
                         {p.grip_width, "drill.grip_width"},
                         {p.grip_height, "drill.grip_height"},
                         {p.body_radius, "drill.body_radius"},
                         {p.body_length, "drill.body_length"},
                         {p.body_back, "drill.body_back"},
                         {p.chuck_radius, "drill.chuck_radius"},
                         {p.chuck_length, "drill.chuck_length"}}) {
    requirePositive(v, name);
  }
  requireNonNegative(p.body_chamfer, "drill.body_chamfer");
  requireNonNegative(p.bit_length, "drill.bit_length");
  require(p.segments >= 8, "drill.segments", "must be at least 8");
  require(p.grip_tilt >= 0.0 && p.grip_tilt <= 0.6, "drill.grip_tilt", "must be in [0, 0.6] rad");
  require(p.grip_width < 2.0 * p.body_radius - 0.004, "drill.grip_width",
          "must be 4 mm narrower than the body so the grip's top lies inside it");
  require(p.grip_depth <= p.battery_length && p.grip_width <= p.battery_width, "drill.grip_depth",
          "the grip must stand within the battery's footprint");
  require(p.body_chamfer <= 0.5 * p.body_radius, "drill.body_chamfer", "must be <= body_radius/2");
  require(p.body_back >= 0.5 * p.grip_depth + p.body_chamfer + 0.002, "drill.body_back",
          "the grip's top must meet the cylindrical part of the body");
  require(p.body_length >= p.body_back + 0.5 * p.grip_depth + 0.002, "drill.body_length",
          "the grip's top must meet the cylindrical part of the body");
  require(p.chuck_radius <= p.body_radius - 0.002, "drill.chuck_radius",
          "must be 2 mm smaller than body_radius");
  if (p.bit_length > 0.0) {
    requirePositive(p.bit_radius, "drill.bit_radius");
    require(p.bit_radius <= p.chuck_radius - 0.002, "drill.bit_radius",
            "must be 2 mm smaller than chuck_radius");
  }
  const double zb = p.battery_height;                    // grip bottom
  const double za = zb + p.grip_height + p.body_radius;  // body axis = grip top
  const double lean = std::tan(p.grip_tilt);
  const double x_top = lean * (za - zb);  // grip top centre
  Built b;
  b.mesh = unionOfBoxes({box({-0.5 * p.battery_length, -0.5 * p.battery_width, 0.0},
                             {0.5 * p.battery_length, 0.5 * p.battery_width, zb})});
  // Grip: a slanted section in (x, z), extruded along y.
  Polygon2 grip;
  grip.outer = {{-0.5 * p.grip_depth, zb},
                {0.5 * p.grip_depth, zb},
                {x_top + 0.5 * p.grip_depth, za},
                {x_top - 0.5 * p.grip_depth, za}};
  Eigen::Matrix3d R_xzy;  // section x -> x, section y -> z, extrusion -> -y
  R_xzy << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  b.mesh.append(extrude(grip, p.grip_width), rotation(R_xzy, {0.0, 0.5 * p.grip_width, 0.0}));
  // Body, chuck and bit: one lathe profile along the body's axis.
  const double R = p.body_radius, L = p.body_length, c = p.body_chamfer;
  std::vector<Vector2d> prof = {{0.0, 0.0}};
  if (c > 0.0) {
    prof.push_back({R - c, 0.0});
    prof.push_back({R, c});
  } else {
    prof.push_back({R, 0.0});
  }
  prof.push_back({R, L});
  prof.push_back({p.chuck_radius, L});
  prof.push_back({p.chuck_radius, L + p.chuck_length});
  double tip = L + p.chuck_length;
  if (p.bit_length > 0.0) {
    prof.push_back({p.bit_radius, tip});
    tip += p.bit_length;
    prof.push_back({p.bit_radius, tip});
  }
  prof.push_back({0.0, tip});
  b.mesh.append(revolve(prof, p.segments), rotation(zToX(), {x_top - p.body_back, 0.0, za}));
  GraspSite g;
  g.name = "grip";
  g.p_OC = Vector3d(lean * 0.5 * p.grip_height, 0.0, zb + 0.5 * p.grip_height);
  g.axis_O = Vector3d(std::sin(p.grip_tilt), 0.0, std::cos(p.grip_tilt));
  g.close_O = Vector3d::UnitY();
  g.width = p.grip_width;
  g.length = p.grip_height;
  b.sites.push_back(g);
  return finish(std::move(b), Origin::kBoxCentre, "drill");
}

}  // namespace

TriangleMesh drill(const DrillParams& p) { return buildDrill(p).mesh; }
std::vector<GraspSite> drillGraspSites(const DrillParams& p) { return buildDrill(p).sites; }

// ---------------------------------------------------------------------------
// Fan

namespace {

Built buildFan(const FanParams& p) {
  for (auto [v, name] : {std::pair{p.base_radius, "fan.base_radius"},
                         {p.base_height, "fan.base_height"},
                         {p.stand_radius, "fan.stand_radius"},
                         {p.axis_height, "fan.axis_height"},
                         {p.motor_radius, "fan.motor_radius"},
                         {p.motor_length, "fan.motor_length"},
                         {p.motor_back, "fan.motor_back"},
                         {p.spinner_radius, "fan.spinner_radius"},
                         {p.spinner_length, "fan.spinner_length"},
                         {p.blade_root, "fan.blade_root"},
                         {p.blade_tip, "fan.blade_tip"},
                         {p.blade_root_width, "fan.blade_root_width"},
                         {p.blade_tip_width, "fan.blade_tip_width"},
                         {p.blade_thickness, "fan.blade_thickness"},
                         {p.guard_radius, "fan.guard_radius"},
                         {p.guard_width, "fan.guard_width"},
                         {p.guard_depth, "fan.guard_depth"},
                         {p.strut_size, "fan.strut_size"}}) {
    requirePositive(v, name);
  }
  require(p.segments >= 8 && p.segments % 4 == 0, "fan.segments",
          "must be a multiple of 4, at least 8");
  require(p.blades >= 1 && p.blades <= 12, "fan.blades", "must be in [1, 12]");
  require(p.struts >= 0 && p.struts <= 12, "fan.struts", "must be in [0, 12]");
  require(std::abs(p.blade_pitch) <= 1.2, "fan.blade_pitch", "must be within +-1.2 rad");
  require(p.stand_radius + 0.005 <= p.base_radius, "fan.stand_radius",
          "must be 5 mm smaller than base_radius");
  require(p.stand_radius + 0.003 <= p.motor_radius, "fan.stand_radius",
          "must be 3 mm smaller than motor_radius");
  require(p.motor_back >= p.stand_radius + 0.003 &&
              p.motor_length - p.motor_back >= p.stand_radius + 0.003,
          "fan.motor_back", "the stand's top must lie inside the motor housing");
  require(p.axis_height - p.motor_radius >= p.base_height + 0.02, "fan.axis_height",
          "leaves less than 2 cm of stand between base and motor");
  require(p.spinner_radius + 0.003 <= p.motor_radius, "fan.spinner_radius",
          "must be 3 mm smaller than motor_radius");
  require(p.blade_root + 0.003 <= p.spinner_radius, "fan.blade_root",
          "blades must start 3 mm inside the spinner");
  require(p.blade_tip + 0.005 <= p.guard_radius - p.guard_width, "fan.blade_tip",
          "blades must clear the guard ring by 5 mm");
  require(p.blade_root_width < 2.0 * p.blade_root, "fan.blade_root_width",
          "must be narrower than the blade root's diameter");
  require(p.guard_width < p.guard_radius - p.motor_radius, "fan.guard_width",
          "the ring must lie outside the motor");
  require(p.axis_height - p.guard_radius >= p.base_height + 0.005, "fan.guard_radius",
          "the ring must clear the base by 5 mm");
  const double x_motor_front = p.motor_length - p.motor_back;
  const double x_blades = x_motor_front + 0.5 * p.spinner_length;
  const double blade_half_depth = 0.5 * p.blade_tip_width * std::abs(std::sin(p.blade_pitch)) +
                                  0.5 * p.blade_thickness * std::cos(p.blade_pitch);
  const double x_ring_back = p.guard_front - p.guard_depth;
  require(x_ring_back <= x_blades - blade_half_depth - 0.002 &&
              p.guard_front >= x_blades + blade_half_depth + 0.002,
          "fan.guard_front", "the guard ring must cover the blades axially (2 mm margin)");
  require(0.5 * p.blade_root_width * std::abs(std::sin(p.blade_pitch)) + 0.5 * p.blade_thickness <=
              0.5 * p.spinner_length - 0.002,
          "fan.blade_root_width", "the blade roots must lie inside the spinner axially");
  const double x_strut = x_ring_back + 0.5 * p.strut_size + 0.001;
  if (p.struts > 0) {
    require(x_strut + 0.5 * p.strut_size <= x_motor_front - 0.0005 &&
                x_strut + 0.5 * p.strut_size <= x_blades - blade_half_depth - 0.002,
            "fan.guard_front",
            "the struts (at the ring's back) must meet the motor housing and clear the blades");
    require(p.strut_size <= p.guard_depth - 0.002, "fan.strut_size",
            "must fit in the ring's depth");
  }

  Built b;
  const int n = p.segments;
  // Base and stand: one lathe part; the stand ends on the motor axis.
  b.mesh = revolve({{0.0, 0.0},
                    {p.base_radius, 0.0},
                    {p.base_radius, p.base_height},
                    {p.stand_radius, p.base_height},
                    {p.stand_radius, p.axis_height},
                    {0.0, p.axis_height}},
                   n);
  // Motor housing and spinner along +x.
  const double Lm = p.motor_length;
  b.mesh.append(revolve({{0.0, 0.0},
                         {p.motor_radius, 0.0},
                         {p.motor_radius, Lm},
                         {p.spinner_radius, Lm},
                         {p.spinner_radius, Lm + p.spinner_length},
                         {0.0, Lm + p.spinner_length}},
                        n),
                rotation(zToX(), {-p.motor_back, 0.0, p.axis_height}));
  // Blades: a trapezoid in (radial, tangential), pitched about its radial axis.
  Polygon2 blade;
  blade.outer = {{p.blade_root, -0.5 * p.blade_root_width},
                 {p.blade_tip, -0.5 * p.blade_tip_width},
                 {p.blade_tip, 0.5 * p.blade_tip_width},
                 {p.blade_root, 0.5 * p.blade_root_width}};
  const TriangleMesh blade_mesh =
      extrude(blade, p.blade_thickness).transformed(translation({0, 0, -0.5 * p.blade_thickness}));
  const Eigen::Matrix3d R_pitch =
      Eigen::AngleAxisd(p.blade_pitch, Vector3d::UnitX()).toRotationMatrix();
  for (int k = 0; k < p.blades; ++k) {
    const double phi = 2.0 * M_PI * (k + 0.5) / p.blades;
    Eigen::Matrix3d R;  // columns: radial, tangential, axial (+x)
    R.col(0) = Vector3d(0.0, std::cos(phi), std::sin(phi));
    R.col(1) = Vector3d(0.0, -std::sin(phi), std::cos(phi));
    R.col(2) = Vector3d::UnitX();
    b.mesh.append(blade_mesh, rotation(R * R_pitch, {x_blades, 0.0, p.axis_height}));
  }
  // Guard ring about the motor axis.
  const double rg = p.guard_radius, rgi = p.guard_radius - p.guard_width;
  b.mesh.append(revolve({{rgi, 0.0}, {rg, 0.0}, {rg, p.guard_depth}, {rgi, p.guard_depth}}, n),
                rotation(zToX(), {x_ring_back, 0.0, p.axis_height}));
  // Struts from inside the housing to the middle of the ring.
  const double r_in = 0.5 * p.motor_radius, r_out = rg - 0.5 * p.guard_width;
  const TriangleMesh strut = makeBox({p.strut_size, r_out - r_in, p.strut_size})
                                 .transformed(translation({0.0, 0.5 * (r_in + r_out), 0.0}));
  for (int j = 0; j < p.struts; ++j) {
    const double phi = M_PI / 2.0 + 2.0 * M_PI * j / p.struts;
    // Rx(phi) turns the strut's +y (radial) direction to angle phi.
    b.mesh.append(strut, rotation(Eigen::AngleAxisd(phi, Vector3d::UnitX()).toRotationMatrix(),
                                  {x_strut, 0.0, p.axis_height}));
  }
  GraspSite stand;
  stand.name = "stand";
  stand.p_OC = Vector3d(0.0, 0.0, 0.5 * (p.base_height + p.axis_height - p.motor_radius));
  stand.axis_O = Vector3d::UnitZ();
  stand.close_O = Vector3d::UnitY();
  stand.width = 2.0 * p.stand_radius;
  stand.length = p.axis_height - p.motor_radius - p.base_height;
  b.sites.push_back(stand);
  return finish(std::move(b), Origin::kKeepXy, "fan");
}

}  // namespace

TriangleMesh fan(const FanParams& p) { return buildFan(p).mesh; }
std::vector<GraspSite> fanGraspSites(const FanParams& p) { return buildFan(p).sites; }

// ---------------------------------------------------------------------------
// Door

namespace {

Built buildDoor(const DoorParams& p) {
  for (auto [v, name] : {std::pair{p.width, "door.width"},
                         {p.height, "door.height"},
                         {p.thickness, "door.thickness"},
                         {p.handle_length, "door.handle_length"},
                         {p.handle_bar, "door.handle_bar"},
                         {p.handle_clearance, "door.handle_clearance"},
                         {p.handle_inset, "door.handle_inset"},
                         {p.handle_height, "door.handle_height"}}) {
    requirePositive(v, name);
  }
  require(p.handle_length >= 3.0 * p.handle_bar, "door.handle_length",
          "must be at least 3 handle_bar (two posts and a gap)");
  require(p.handle_inset >= 0.5 * p.handle_bar + 0.005 &&
              p.handle_inset <= p.width - 0.5 * p.handle_bar - 0.005,
          "door.handle_inset", "the handle must lie on the door, 5 mm from its edges");
  require(p.handle_height - 0.5 * p.handle_length >= 0.005 &&
              p.handle_height + 0.5 * p.handle_length <= p.height - 0.005,
          "door.handle_height", "the handle must lie on the door, 5 mm from its edges");
  const double t2 = 0.5 * p.thickness, bar = p.handle_bar;
  const double yc = -0.5 * p.width + p.handle_inset;
  const double z0 = p.handle_height - 0.5 * p.handle_length;
  const double z1 = p.handle_height + 0.5 * p.handle_length;
  const double xb = t2 + p.handle_clearance;
  Built b;
  b.mesh = unionOfBoxes({
      box({-t2, -0.5 * p.width, 0.0}, {t2, 0.5 * p.width, p.height}),  // panel
      box({xb, yc - 0.5 * bar, z0}, {xb + bar, yc + 0.5 * bar, z1}),   // bar
      box({t2, yc - 0.5 * bar, z0}, {xb, yc + 0.5 * bar, z0 + bar}),   // lower post
      box({t2, yc - 0.5 * bar, z1 - bar}, {xb, yc + 0.5 * bar, z1}),   // upper post
  });
  GraspSite handle;
  handle.name = "handle";
  handle.p_OC = Vector3d(xb + 0.5 * bar, yc, p.handle_height);
  handle.axis_O = Vector3d::UnitZ();
  handle.close_O = Vector3d::UnitY();
  handle.width = bar;
  handle.length = p.handle_length - 2.0 * bar;
  b.sites.push_back(handle);
  return finish(std::move(b), Origin::kKeepXy, "door");
}

}  // namespace

TriangleMesh door(const DoorParams& p) { return buildDoor(p).mesh; }
std::vector<GraspSite> doorGraspSites(const DoorParams& p) { return buildDoor(p).sites; }

Pose doorHingeFrame(const DoorParams& p) {
  return translation({-0.5 * p.thickness, 0.5 * p.width, 0.0});
}

// ---------------------------------------------------------------------------
// Furniture

TriangleMesh workbench(const BenchParams& p) {
  for (auto [v, name] : {std::pair{p.length, "bench.length"},
                         {p.width, "bench.width"},
                         {p.height, "bench.height"},
                         {p.top_thickness, "bench.top_thickness"},
                         {p.leg_size, "bench.leg_size"}}) {
    requirePositive(v, name);
  }
  requireNonNegative(p.leg_inset, "bench.leg_inset");
  require(p.top_thickness <= p.height - 0.05, "bench.top_thickness",
          "leaves less than 5 cm of leg");
  require(2.0 * (p.leg_inset + p.leg_size) + 0.01 <= std::min(p.length, p.width), "bench.leg_size",
          "legs (with their inset) must leave 1 cm between them");
  const double hx = 0.5 * p.length, hy = 0.5 * p.width, zt = p.height - p.top_thickness;
  std::vector<Eigen::AlignedBox3d> boxes = {box({-hx, -hy, zt}, {hx, hy, p.height})};
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      const double x_out = sx * (hx - p.leg_inset), x_in = sx * (hx - p.leg_inset - p.leg_size);
      const double y_out = sy * (hy - p.leg_inset), y_in = sy * (hy - p.leg_inset - p.leg_size);
      boxes.push_back(box({std::min(x_out, x_in), std::min(y_out, y_in), 0.0},
                          {std::max(x_out, x_in), std::max(y_out, y_in), zt}));
    }
  }
  Built b;
  b.mesh = unionOfBoxes(boxes);
  return finish(std::move(b), Origin::kBoxCentre, "workbench").mesh;
}

std::vector<double> shelfBoardHeights(const ShelfParams& p) {
  require(p.boards >= 2 && p.boards <= 20, "shelf.boards", "must be in [2, 20]");
  requirePositive(p.height, "shelf.height");
  requirePositive(p.board_thickness, "shelf.board_thickness");
  requireNonNegative(p.bottom_clearance, "shelf.bottom_clearance");
  const double z0 = p.bottom_clearance + p.board_thickness;
  const double step = (p.height - z0) / (p.boards - 1);
  require(step >= p.board_thickness + 0.02, "shelf.boards",
          "boards closer than 2 cm (too many boards for the height)");
  std::vector<double> z;
  for (int i = 0; i < p.boards; ++i) z.push_back(i + 1 == p.boards ? p.height : z0 + i * step);
  return z;
}

TriangleMesh shelfUnit(const ShelfParams& p) {
  for (auto [v, name] : {std::pair{p.width, "shelf.width"},
                         {p.depth, "shelf.depth"},
                         {p.side_thickness, "shelf.side_thickness"},
                         {p.back_thickness, "shelf.back_thickness"}}) {
    requirePositive(v, name);
  }
  const std::vector<double> heights = shelfBoardHeights(p);  // checks the rest
  require(2.0 * p.side_thickness + 0.05 <= p.width, "shelf.side_thickness",
          "leaves less than 5 cm between the sides");
  require(p.back_thickness + 0.05 <= p.depth, "shelf.back_thickness",
          "leaves less than 5 cm of board depth");
  const double hx = 0.5 * p.depth, hy = 0.5 * p.width, yi = hy - p.side_thickness;
  const double xb = -hx + p.back_thickness;
  std::vector<Eigen::AlignedBox3d> boxes = {
      box({-hx, -hy, 0.0}, {hx, -yi, p.height}),  // side -y
      box({-hx, yi, 0.0}, {hx, hy, p.height}),    // side +y
      box({-hx, -yi, 0.0}, {xb, yi, p.height}),   // back
  };
  for (double z : heights) boxes.push_back(box({xb, -yi, z - p.board_thickness}, {hx, yi, z}));
  Built b;
  b.mesh = unionOfBoxes(boxes);
  return finish(std::move(b), Origin::kBoxCentre, "shelf unit").mesh;
}

TriangleMesh cabinet(const CabinetParams& p) {
  for (auto [v, name] : {std::pair{p.width, "cabinet.width"},
                         {p.depth, "cabinet.depth"},
                         {p.height, "cabinet.height"},
                         {p.panel, "cabinet.panel"}}) {
    requirePositive(v, name);
  }
  requireNonNegative(p.shelf_setback, "cabinet.shelf_setback");
  require(2.0 * p.panel + 0.1 <= std::min(p.width, p.height), "cabinet.panel",
          "leaves less than 10 cm inside");
  require(p.panel + p.shelf_setback + 0.05 <= p.depth, "cabinet.shelf_setback",
          "leaves less than 5 cm of shelf depth");
  double below = p.panel;  // top of the board below the next shelf
  for (std::size_t i = 0; i < p.shelf_heights.size(); ++i) {
    const double z = p.shelf_heights[i];
    require(std::isfinite(z) && z - p.panel >= below + 0.02 && z <= p.height - p.panel - 0.02,
            "cabinet.shelf_heights[" + std::to_string(i) + "]",
            "shelves must be increasing, 2 cm apart and 2 cm from bottom and top");
    below = z;
  }
  const double hx = 0.5 * p.depth, hy = 0.5 * p.width, yi = hy - p.panel, H = p.height;
  const double xb = -hx + p.panel;
  std::vector<Eigen::AlignedBox3d> boxes = {
      box({-hx, -hy, 0.0}, {hx, -yi, H}),        // side -y
      box({-hx, yi, 0.0}, {hx, hy, H}),          // side +y
      box({-hx, -yi, 0.0}, {xb, yi, H}),         // back
      box({xb, -yi, 0.0}, {hx, yi, p.panel}),    // bottom
      box({xb, -yi, H - p.panel}, {hx, yi, H}),  // top
  };
  for (double z : p.shelf_heights) {
    boxes.push_back(box({xb, -yi, z - p.panel}, {hx - p.shelf_setback, yi, z}));
  }
  Built b;
  b.mesh = unionOfBoxes(boxes);
  return finish(std::move(b), Origin::kBoxCentre, "cabinet").mesh;
}

DoorParams cabinetDoor(const CabinetParams& p) {
  requirePositive(p.door_thickness, "cabinet.door_thickness");
  requireNonNegative(p.door_gap, "cabinet.door_gap");
  require(p.door_gap < 0.5 * p.height, "cabinet.door_gap", "must be less than height/2");
  DoorParams d;
  d.width = p.width;
  d.height = p.height - p.door_gap;
  d.thickness = p.door_thickness;
  d.handle_height = 0.5 * d.height;
  return d;
}

Pose cabinetDoorPose(const CabinetParams& p) {
  const DoorParams d = cabinetDoor(p);
  return translation({0.5 * p.depth + p.door_gap + 0.5 * d.thickness, 0.0, p.door_gap});
}

}  // namespace rsc::shapes
