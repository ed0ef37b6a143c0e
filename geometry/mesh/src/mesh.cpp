// TriangleMesh measures, cleaning, validation, primitives and writers.
// Loading (assimp) lives in mesh_io.cpp.
#include "rsc/mesh/mesh.h"

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>
#include <unordered_map>
#include <unordered_set>

#include "rsc/common/error.h"
#include "rsc/common/file_io.h"

namespace rsc {
namespace {

// Undirected edge key: (min, max) vertex index packed into 64 bits.
std::uint64_t edgeKey(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b));
  const auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

Eigen::Vector3d crossOf(const TriangleMesh& m, const std::array<int, 3>& t) {
  const Eigen::Vector3d& a = m.vertices[t[0]];
  return (m.vertices[t[1]] - a).cross(m.vertices[t[2]] - a);
}

// Faces of one edge-connected component must be indexed consistently; this
// is used for the whole mesh and per component in cleanMesh.
double signedVolumeOf(const TriangleMesh& m, const std::vector<int>& faces) {
  // Tetrahedra against a reference vertex instead of the origin keeps the
  // sum well conditioned for meshes far from the origin.
  if (faces.empty()) return 0.0;
  const Eigen::Vector3d o = m.vertices[m.triangles[faces.front()][0]];
  double six_v = 0.0;
  for (int f : faces) {
    const auto& t = m.triangles[f];
    six_v += (m.vertices[t[0]] - o).dot((m.vertices[t[1]] - o).cross(m.vertices[t[2]] - o));
  }
  return six_v / 6.0;
}

std::string plural(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Hash-grid key of a point (cell size h); clamped so huge coordinates
// cannot overflow the integer conversion.
struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellKeyHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ULL;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4FULL + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

std::int64_t cellCoord(double v, double h) {
  const double c = std::floor(v / h);
  constexpr double kLimit = 4.0e18;
  if (!(c > -kLimit)) return static_cast<std::int64_t>(-kLimit);
  if (!(c < kLimit)) return static_cast<std::int64_t>(kLimit);
  return static_cast<std::int64_t>(c);
}

void putU32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void putU16(std::string& s, std::uint16_t v) {
  s.push_back(static_cast<char>(v & 0xFF));
  s.push_back(static_cast<char>((v >> 8) & 0xFF));
}
void putF32(std::string& s, double d) {
  const float f = static_cast<float>(d);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  putU32(s, bits);
}

}  // namespace

// ---------------------------------------------------------------------------
// TriangleMesh

double TriangleMesh::surfaceArea() const {
  double area = 0.0;
  for (const auto& t : triangles) area += 0.5 * crossOf(*this, t).norm();
  return area;
}

double TriangleMesh::signedVolume() const {
  std::vector<int> all(triangles.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return signedVolumeOf(*this, all);
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;  // empty
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Eigen::Vector3d TriangleMesh::faceNormal(int face) const {
  const Eigen::Vector3d n = crossOf(*this, triangles.at(face));
  const double len = n.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return Eigen::Vector3d::Zero();
  return n / len;
}

Eigen::Vector3d TriangleMesh::centroid() const {
  if (triangles.empty()) {
    if (vertices.empty()) return Eigen::Vector3d::Zero();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& v : vertices) sum += v;
    return sum / static_cast<double>(vertices.size());
  }
  const Eigen::Vector3d o = vertices[triangles.front()[0]];
  if (isClosed()) {
    // Sum of tetrahedra (o, a, b, c): centroid at (o+a+b+c)/4 weighted by volume.
    double six_v = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (const auto& t : triangles) {
      const Eigen::Vector3d a = vertices[t[0]] - o, b = vertices[t[1]] - o, c = vertices[t[2]] - o;
      const double w = a.dot(b.cross(c));
      six_v += w;
      moment += w * (a + b + c) / 4.0;
    }
    // Volume tiny relative to the size: fall back to the area centroid.
    const double diag = bounds().diagonal().norm();
    if (std::abs(six_v) > 1e-12 * diag * diag * diag) return o + moment / six_v;
  }
  double area2 = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& t : triangles) {
    const double w = crossOf(*this, t).norm();
    area2 += w;
    moment += w * ((vertices[t[0]] - o) + (vertices[t[1]] - o) + (vertices[t[2]] - o)) / 3.0;
  }
  if (area2 > 0.0) return o + moment / area2;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& v : vertices) sum += v;
  return sum / static_cast<double>(vertices.size());
}

bool TriangleMesh::isClosed() const {
  if (triangles.empty()) return false;
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(triangles.size() * 2);
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) ++count[edgeKey(t[k], t[(k + 1) % 3])];
  }
  for (const auto& [key, n] : count) {
    if (n != 2) return false;
  }
  return true;
}

namespace {

// One clustering pass with `cells` cells along the longest side of the box.
TriangleMesh clusterOnce(const TriangleMesh& mesh, const Eigen::AlignedBox3d& box, int cells) {
  const Eigen::Vector3d size = box.sizes();
  const double h = std::max(size.maxCoeff(), 1e-12) / cells;
  Eigen::Array3i n;
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(size[a] / h)));
  auto cellOf = [&](const Eigen::Vector3d& p) {
    Eigen::Array3i c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::floor((p[a] - box.min()[a]) / h)), 0, n[a] - 1);
    return c;
  };
  // Per vertex: the quadric of its faces' planes (unit normals, unweighted:
  // a thin strip along an edge counts as much as the big face beside it).
  const std::size_t nv = mesh.vertices.size();
  std::vector<Eigen::Matrix3d> A(nv, Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> b(nv, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> normals(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3d nf = mesh.faceNormal(static_cast<int>(f));
    normals[f] = nf;
    if (nf.isZero()) continue;
    const double d = -nf.dot(mesh.vertices[mesh.triangles[f][0]]);
    for (int v : mesh.triangles[f]) {
      A[v] += nf * nf.transpose();
      b[v] += d * nf;
    }
  }
  // Cluster key: cell index and the face's dominant direction (0..5).
  struct Cluster {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    Eigen::Array3i cell;
    int index = -1;
  };
  std::unordered_map<std::uint64_t, int> key_to_cluster;
  std::vector<Cluster> clusters;
  std::vector<std::array<int, 3>> corner_cluster(mesh.triangles.size(), {-1, -1, -1});
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3d& nf = normals[f];
    if (nf.isZero()) continue;
    int axis = 0;
    nf.cwiseAbs().maxCoeff(&axis);
    const int dir = 2 * axis + (nf[axis] < 0 ? 1 : 0);
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[f][k];
      const Eigen::Array3i c = cellOf(mesh.vertices[v]);
      const std::uint64_t key =
          ((static_cast<std::uint64_t>(c[0]) * static_cast<std::uint64_t>(n[1]) +
            static_cast<std::uint64_t>(c[1])) *
               static_cast<std::uint64_t>(n[2]) +
           static_cast<std::uint64_t>(c[2])) *
              6u +
          static_cast<std::uint64_t>(dir);
      auto [it, fresh] = key_to_cluster.try_emplace(key, static_cast<int>(clusters.size()));
      if (fresh) {
        clusters.emplace_back();
        clusters.back().cell = c;
      }
      Cluster& cl = clusters[it->second];
      cl.A += A[v];
      cl.b += b[v];
      cl.sum += mesh.vertices[v];
      ++cl.count;
      corner_cluster[f][k] = it->second;
    }
  }
  TriangleMesh out;
  out.vertices.reserve(clusters.size());
  for (Cluster& cl : clusters) {
    // Minimise x'Ax + 2b'x about the mean, over the well-determined
    // directions only (a plane fixes one, an edge two, a corner three).
    const Eigen::Vector3d mean = cl.sum / cl.count;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cl.A);
    const Eigen::Vector3d lambda = es.eigenvalues();
    const Eigen::Vector3d g = -(cl.A * mean + cl.b);
    Eigen::Vector3d x = mean;
    for (int i = 0; i < 3; ++i)
      if (lambda[i] > 1e-3 * lambda.maxCoeff() && lambda[i] > 0)
        x += es.eigenvectors().col(i) * (es.eigenvectors().col(i).dot(g) / lambda[i]);
    // Within the cell: far-off solutions of nearly parallel planes stay local.
    for (int a = 0; a < 3; ++a) {
      const double lo = box.min()[a] + cl.cell[a] * h;
      x[a] = std::clamp(x[a], lo, std::max(lo, std::min(lo + h, box.max()[a])));
    }
    cl.index = static_cast<int>(out.vertices.size());
    out.vertices.push_back(x);
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& cc = corner_cluster[f];
    if (cc[0] < 0 || cc[0] == cc[1] || cc[1] == cc[2] || cc[0] == cc[2]) continue;
    const std::array<int, 3> t{clusters[cc[0]].index, clusters[cc[1]].index, clusters[cc[2]].index};
    const Eigen::Vector3d nt =
        (out.vertices[t[1]] - out.vertices[t[0]]).cross(out.vertices[t[2]] - out.vertices[t[0]]);
    if (!(nt.dot(normals[f]) > 0)) continue;  // turned over or degenerate
    out.triangles.push_back(t);
  }
  MeshCleanOptions clean;
  clean.fix_orientation = false;
  cleanMesh(out, clean);
  return out;
}

}  // namespace

TriangleMesh simplifyMesh(const TriangleMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles) return mesh;
  const Eigen::AlignedBox3d box = mesh.bounds();
  // About two triangles per occupied cell on each face of the bounding box.
  const Eigen::Vector3d s = box.sizes() / std::max(box.sizes().maxCoeff(), 1e-12);
  const double face_cells = 2.0 * (s.x() * s.y() + s.y() * s.z() + s.x() * s.z());
  int cells = std::max(
      1, static_cast<int>(std::sqrt(static_cast<double>(max_triangles) / (2.0 * face_cells))));
  for (;;) {
    TriangleMesh out = clusterOnce(mesh, box, cells);
    if (out.triangles.size() <= max_triangles || cells == 1) return out;
    cells = std::max(1, static_cast<int>(cells * 0.8));
  }
}

TriangleMesh TriangleMesh::transformed(const Pose& X_AB) const {
  TriangleMesh out;
  out.vertices.reserve(vertices.size());
  for (const auto& p_B : vertices) out.vertices.push_back(X_AB * p_B);
  out.triangles = triangles;
  // An improper transform (reflection) would turn the mesh inside out.
  if (X_AB.linear().determinant() < 0.0) {
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  }
  return out;
}

void TriangleMesh::append(const TriangleMesh& other, const Pose& X_thisOther) {
  const int offset = static_cast<int>(vertices.size());
  vertices.reserve(vertices.size() + other.vertices.size());
  for (const auto& p : other.vertices) vertices.push_back(X_thisOther * p);
  const bool flip = X_thisOther.linear().determinant() < 0.0;
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) {
    std::array<int, 3> u{t[0] + offset, t[1] + offset, t[2] + offset};
    if (flip) std::swap(u[1], u[2]);
    triangles.push_back(u);
  }
}

// ---------------------------------------------------------------------------
// Cleaning

bool MeshCleanReport::anyChange() const {
  return welded_vertices != 0 || degenerate_faces != 0 || duplicate_faces != 0 ||
         unreferenced_vertices != 0 || flipped_faces != 0;
}

std::string MeshCleanReport::summary() const {
  std::vector<std::string> parts;
  if (welded_vertices) parts.push_back("welded " + plural(welded_vertices, "vertex", "vertices"));
  if (degenerate_faces)
    parts.push_back("dropped " + plural(degenerate_faces, "degenerate face", "degenerate faces"));
  if (duplicate_faces)
    parts.push_back("dropped " + plural(duplicate_faces, "duplicate face", "duplicate faces"));
  if (unreferenced_vertices)
    parts.push_back("removed " +
                    plural(unreferenced_vertices, "unreferenced vertex", "unreferenced vertices"));
  if (flipped_faces) parts.push_back("flipped " + plural(flipped_faces, "face", "faces"));
  if (parts.empty()) return "clean";
  std::string s = parts.front();
  for (std::size_t i = 1; i < parts.size(); ++i) s += ", " + parts[i];
  return s;
}

MeshCleanReport cleanMesh(TriangleMesh& mesh, const MeshCleanOptions& options) {
  MeshCleanReport report;
  const int n = static_cast<int>(mesh.vertices.size());

  // 1. Weld through a hash grid with cell size = tolerance: a partner within
  // the tolerance is in one of the 27 neighbouring cells, so this is O(n).
  std::vector<int> rep(n);
  {
    const double tol = options.weld_tolerance;
    if (tol > 0.0 && std::isfinite(tol)) {
      std::unordered_map<CellKey, std::vector<int>, CellKeyHash> grid;
      grid.reserve(static_cast<std::size_t>(n));
      const double tol2 = tol * tol;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& p = mesh.vertices[i];
        rep[i] = i;
        if (!p.allFinite()) continue;  // validateMesh reports these; never weld them
        const CellKey c{cellCoord(p.x(), tol), cellCoord(p.y(), tol), cellCoord(p.z(), tol)};
        int found = -1;
        // Own cell first: an exact duplicate (every corner of an STL file)
        // is found with one lookup instead of up to 27.
        static constexpr int kOrder[3] = {0, -1, 1};
        for (int ix = 0; ix < 3 && found < 0; ++ix) {
          for (int iy = 0; iy < 3 && found < 0; ++iy) {
            for (int iz = 0; iz < 3 && found < 0; ++iz) {
              auto it = grid.find(CellKey{c.x + kOrder[ix], c.y + kOrder[iy], c.z + kOrder[iz]});
              if (it == grid.end()) continue;
              for (int j : it->second) {
                if ((mesh.vertices[j] - p).squaredNorm() <= tol2) {
                  found = j;
                  break;
                }
              }
            }
          }
        }
        if (found >= 0) {
          rep[i] = found;
          ++report.welded_vertices;
        } else {
          grid[c].push_back(i);
        }
      }
    } else {
      // Zero tolerance: weld exactly equal coordinates only.
      std::map<std::array<double, 3>, int> exact;
      for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& p = mesh.vertices[i];
        rep[i] = i;
        if (!p.allFinite()) continue;
        auto [it, inserted] = exact.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, i);
        if (!inserted) {
          rep[i] = it->second;
          ++report.welded_vertices;
        }
      }
    }
  }

  // 2. Remap faces; drop degenerate and duplicate ones. Faces with indices out
  // of range are kept untouched so that validateMesh can report them.
  struct TripleHash {
    std::size_t operator()(const std::array<int, 3>& a) const {
      std::uint64_t h = static_cast<std::uint32_t>(a[0]);
      h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(a[1]);
      h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(a[2]);
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  std::unordered_set<std::array<int, 3>, TripleHash> seen;
  seen.reserve(mesh.triangles.size());
  std::vector<std::array<int, 3>> kept;
  kept.reserve(mesh.triangles.size());
  // Twice the area against the longest edge squared: the height-to-length ratio.
  constexpr double kDegenerateRatio = 1e-12;
  for (const auto& t0 : mesh.triangles) {
    bool in_range = true;
    for (int v : t0) in_range = in_range && v >= 0 && v < n;
    if (!in_range) {
      kept.push_back(t0);
      continue;
    }
    const std::array<int, 3> t{rep[t0[0]], rep[t0[1]], rep[t0[2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++report.degenerate_faces;
      continue;
    }
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double cross = (b - a).cross(c - a).norm();
    const double longest2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (cross <= kDegenerateRatio * longest2) {
      ++report.degenerate_faces;
      continue;
    }
    std::array<int, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) {
      ++report.duplicate_faces;
      continue;
    }
    kept.push_back(t);
  }

  // 3. Compact: keep only referenced representatives, in their original order.
  std::vector<int> new_index(n, -1);
  for (const auto& t : kept) {
    for (int v : t) {
      if (v >= 0 && v < n) new_index[v] = 0;
    }
  }
  std::vector<Eigen::Vector3d> verts;
  verts.reserve(static_cast<std::size_t>(n - report.welded_vertices));
  for (int i = 0; i < n; ++i) {
    if (new_index[i] == 0) {
      new_index[i] = static_cast<int>(verts.size());
      verts.push_back(mesh.vertices[i]);
    } else if (rep[i] == i) {
      ++report.unreferenced_vertices;  // welded ones are counted already
    }
  }
  bool any_out_of_range = false;
  for (auto& t : kept) {
    bool in_range = true;
    for (int v : t) in_range = in_range && v >= 0 && v < n;
    if (!in_range) {
      // Out-of-range indices are pushed past the end so validateMesh still sees them.
      for (int& v : t) {
        if (v >= 0 && v < n)
          v = new_index[v];
        else
          v = v < 0 ? v : static_cast<int>(verts.size()) + (v - n);
      }
      any_out_of_range = true;
      continue;
    }
    for (int& v : t) v = new_index[v];
  }
  mesh.vertices = std::move(verts);
  mesh.triangles = std::move(kept);
  if (!options.fix_orientation || any_out_of_range) return report;

  // 4. Consistent orientation per edge-connected component: BFS over shared
  // edges; a neighbour that runs a shared edge in the same direction as the
  // current face is reversed.
  const int nf = static_cast<int>(mesh.triangles.size());
  std::unordered_map<std::uint64_t, std::vector<int>> edge_faces;
  edge_faces.reserve(static_cast<std::size_t>(nf) * 2);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) edge_faces[edgeKey(t[k], t[(k + 1) % 3])].push_back(f);
  }
  auto hasDirectedEdge = [&](int f, int u, int v) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] == u && t[(k + 1) % 3] == v) return true;
    }
    return false;
  };
  std::vector<char> flipped(nf, 0);
  std::vector<int> component(nf, -1);
  int num_components = 0;
  std::deque<int> queue;
  for (int seed = 0; seed < nf; ++seed) {
    if (component[seed] >= 0) continue;
    const int id = num_components++;
    std::vector<int> faces;
    component[seed] = id;
    queue.push_back(seed);
    bool closed = true;
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      faces.push_back(f);
      const auto t = mesh.triangles[f];
      for (int k = 0; k < 3; ++k) {
        const int u = t[k], v = t[(k + 1) % 3];
        const auto& nbrs = edge_faces[edgeKey(u, v)];
        // A boundary or non-manifold edge (touching parts, e.g. convex pieces
        // sharing an edge) says nothing about relative orientation: do not
        // propagate across it, and the component is not closed there.
        if (nbrs.size() != 2) {
          closed = false;
          continue;
        }
        for (int g : nbrs) {
          if (component[g] >= 0) continue;
          component[g] = id;
          if (hasDirectedEdge(g, u, v)) {
            std::swap(mesh.triangles[g][1], mesh.triangles[g][2]);
            flipped[g] ^= 1;
          }
          queue.push_back(g);
        }
      }
    }
    // Closed: outward (positive volume). Open: keep the majority's orientation.
    int num_flipped = 0;
    for (int f : faces) num_flipped += flipped[f];
    bool reverse_all = false;
    if (closed) {
      reverse_all = signedVolumeOf(mesh, faces) < 0.0;
    } else {
      reverse_all = 2 * num_flipped > static_cast<int>(faces.size());
    }
    if (reverse_all) {
      for (int f : faces) {
        std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
        flipped[f] ^= 1;
      }
    }
    for (int f : faces) report.flipped_faces += flipped[f];
  }
  return report;
}

void validateMesh(const TriangleMesh& mesh, const std::string& source) {
  if (mesh.triangles.empty()) throw InputError(source, "mesh has no triangles");
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int v : mesh.triangles[f]) {
      if (v < 0 || v >= n) {
        throw InputError(source,
                         "vertex index " + std::to_string(v) + " out of range (mesh has " +
                             std::to_string(n) + " vertices)",
                         -1, "face " + std::to_string(f));
      }
    }
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      std::ostringstream os;
      os << "non-finite vertex coordinate (" << mesh.vertices[i].x() << ", " << mesh.vertices[i].y()
         << ", " << mesh.vertices[i].z() << ")";
      throw InputError(source, os.str(), -1, "vertex " + std::to_string(i));
    }
  }
}

// ---------------------------------------------------------------------------
// Writers

void writeObj(const std::filesystem::path& path, const TriangleMesh& mesh) {
  std::string out;
  out.reserve(mesh.vertices.size() * 60 + mesh.triangles.size() * 30);
  out += "# written by rsc\n";
  char buf[128];
  for (const auto& v : mesh.vertices) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    out += buf;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(buf, sizeof buf, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += buf;
  }
  writeFileAtomically(path, out);
}

void writeBinaryStl(const std::filesystem::path& path, const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int v : mesh.triangles[f]) {
      if (v < 0 || v >= n) {
        throw InputError(path.string(), "cannot write mesh: vertex index out of range", -1,
                         "face " + std::to_string(f));
      }
    }
  }
  std::string out;
  out.reserve(84 + 50 * mesh.triangles.size());
  std::string header = "binary STL written by rsc";
  header.resize(80, ' ');
  out += header;
  putU32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3d nrm = mesh.faceNormal(static_cast<int>(f));
    for (int k = 0; k < 3; ++k) putF32(out, nrm[k]);
    for (int v : mesh.triangles[f]) {
      for (int k = 0; k < 3; ++k) putF32(out, mesh.vertices[v][k]);
    }
    putU16(out, 0);
  }
  writeFileAtomically(path, out);
}

// ---------------------------------------------------------------------------
// Primitives

TriangleMesh makeBox(const Eigen::Vector3d& size) {
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * size;
  // Vertex i has x = bit 0, y = bit 1, z = bit 2 (0 -> -h, 1 -> +h).
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
  }
  // Two counter-clockwise triangles per face, seen from outside.
  m.triangles = {
      {0, 2, 3}, {0, 3, 1},  // -z
      {4, 5, 7}, {4, 7, 6},  // +z
      {0, 1, 5}, {0, 5, 4},  // -y
      {2, 6, 7}, {2, 7, 3},  // +y
      {0, 4, 6}, {0, 6, 2},  // -x
      {1, 3, 7}, {1, 7, 5},  // +x
  };
  return m;
}

TriangleMesh makeCylinder(double radius, double length, int segments) {
  segments = std::max(segments, 3);
  TriangleMesh m;
  const double hz = 0.5 * length;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), -hz);
  }
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), hz);
  }
  const int bottom = 2 * segments, top = 2 * segments + 1;
  m.vertices.emplace_back(0.0, 0.0, -hz);
  m.vertices.emplace_back(0.0, 0.0, hz);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int b0 = i, b1 = j, t0 = segments + i, t1 = segments + j;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({bottom, b1, b0});
    m.triangles.push_back({top, t0, t1});
  }
  return m;
}

TriangleMesh makeSphere(double radius, int subdivisions) {
  subdivisions = std::clamp(subdivisions, 0, 7);
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {
      {-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
      {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1},
  };
  for (auto& x : v) x.normalize();
  std::vector<std::array<int, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1},
  };
  for (int s = 0; s < subdivisions; ++s) {
    std::unordered_map<std::uint64_t, int> midpoint;
    auto mid = [&](int a, int b) {
      const std::uint64_t key = edgeKey(a, b);
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      const int id = static_cast<int>(v.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    next.reserve(f.size() * 4);
    for (const auto& t : f) {
      const int a = mid(t[0], t[1]), b = mid(t[1], t[2]), c = mid(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  TriangleMesh m;
  m.vertices.reserve(v.size());
  for (const auto& x : v) m.vertices.push_back(radius * x);
  m.triangles = std::move(f);
  return m;
}

std::vector<Eigen::Vector3d> clipPolygonToAxisPlane(const std::vector<Eigen::Vector3d>& poly,
                                                    int axis, double bound, bool keep_below) {
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % n];
    const double da = keep_below ? bound - a[axis] : a[axis] - bound;
    const double db = keep_below ? bound - b[axis] : b[axis] - bound;
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      Eigen::Vector3d p = a + t * (b - a);
      p[axis] = bound;  // exactly on the plane
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace rsc
