#include "rsc/proximity/collision.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <xxhash.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/kernels.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/fast_hull.h"
#include "rsc/proximity/mpr.h"
#include "rsc/proximity/sphere_filter.h"
#include "rsc/proximity/surface_cover.h"
#include "rsc/proximity/triangle_tree.h"

namespace rsc {
namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

// The box tree of a mesh's triangles, one per distinct mesh (perMesh).
std::shared_ptr<const TriangleTree> sharedTriangleTree(const TriangleMesh& mesh);

// A mesh's BVH, whose tree is built when a query first needs it (with the
// convex fast path most bodies never do): the model holds the mesh's
// vertices and triangles from the start, so that FCL's local box and radius
// (CollisionObject computes them from the vertices) and everything else
// reading the vertices are there at once; ensureBuilt builds the tree, once
// for every world and thread sharing the model (std::call_once). The
// vertex array is allocated to its exact size, so building never moves it.
struct LazyBvh {
  Bvh model;
  std::once_flag built;
  // One vertex of every vertex-connected part of the mesh (nestedInHull).
  std::vector<Eigen::Vector3d> representatives;
  // The mesh, and its box tree (surfacesCross, meshMeetsVolumes) built at
  // first use like the BVH: a padded world's grown hulls of a scanned hand
  // have 13,000 triangles, and most worlds never test them by their surface.
  TriangleMesh mesh;
  std::once_flag tree_built;
  std::shared_ptr<const TriangleTree> tree_;
  void ensureBuilt() {
    std::call_once(built, [this] { model.endModel(); });
  }
  const TriangleTree& tree() {
    std::call_once(tree_built, [this] { tree_ = sharedTriangleTree(mesh); });
    return *tree_;
  }
};

// One vertex of every vertex-connected part of the mesh (union-find over its
// triangles).
std::vector<Eigen::Vector3d> partRepresentatives(const Bvh& bvh) {
  std::vector<int> parent(bvh.num_vertices);
  for (int i = 0; i < bvh.num_vertices; ++i) parent[i] = i;
  const auto root = [&parent](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (int t = 0; t < bvh.num_tris; ++t) {
    const fcl::Triangle& tri = bvh.tri_indices[t];
    for (int k = 1; k < 3; ++k)
      parent[root(static_cast<int>(tri[k]))] = root(static_cast<int>(tri[0]));
  }
  std::vector<char> seen(bvh.num_vertices, 0);
  std::vector<Eigen::Vector3d> out;
  for (int t = 0; t < bvh.num_tris; ++t) {
    const int v = static_cast<int>(bvh.tri_indices[t][0]);
    const int r = root(v);
    if (seen[r]) continue;
    seen[r] = 1;
    out.push_back(bvh.vertices[v]);
  }
  return out;
}

// A convex piece of a body (body frame): its vertices and box.
struct ConvexPart {
  std::vector<Eigen::Vector3d> vertices;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // vertex mean (inside)
  Eigen::Vector3d box_c = Eigen::Vector3d::Zero(), box_h = Eigen::Vector3d::Zero();
  // The hull's edge graph (CSR: the neighbours of vertex i are
  // neighbours[first[i]] .. neighbours[first[i + 1] - 1]), for parts with
  // enough vertices that the support function climbs it instead of scanning.
  std::vector<int> first, neighbours;
  // The part is the hull of `vertices` grown by the cube [-grow, grow]^3
  // (part frame). Its support is a vertex's plus grow * sign(d) per axis:
  // the Minkowski sum of a polytope and a cube, which paddedPoints builds
  // explicitly as the hull of every vertex shifted to every corner, with
  // eight times the vertices for the support to climb.
  double grow = 0.0;
};

// From this many vertices on, the support function climbs the edge graph: on
// a convex polytope a vertex no neighbour of which is further along d is
// furthest along d, and MPR's successive directions are close, so each
// climb starts near its answer.
constexpr std::size_t kClimbFromVertices = 24;

// A convex part from its vertices; with the triangles of their hull (which
// must use every vertex), the edge graph for the support function as well.
ConvexPart makePart(std::vector<Eigen::Vector3d> vertices,
                    const std::vector<std::array<int, 3>>* hull_triangles = nullptr) {
  ConvexPart part;
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) {
    box.extend(v);
    part.center += v;
  }
  part.center /= static_cast<double>(std::max<std::size_t>(1, vertices.size()));
  part.box_c = box.center();
  part.box_h = 0.5 * box.sizes();
  if (hull_triangles && vertices.size() >= kClimbFromVertices) {
    std::vector<std::vector<int>> adj(vertices.size());
    for (const auto& t : *hull_triangles)
      for (int k = 0; k < 3; ++k) {
        adj[t[k]].push_back(t[(k + 1) % 3]);
        adj[t[(k + 1) % 3]].push_back(t[k]);
      }
    // A vertex on no triangle would end every climb that starts there: such
    // a part keeps the scan.
    if (std::none_of(adj.begin(), adj.end(), [](const auto& a) { return a.empty(); })) {
      part.first.push_back(0);
      for (auto& a : adj) {
        std::sort(a.begin(), a.end());
        a.erase(std::unique(a.begin(), a.end()), a.end());
        part.neighbours.insert(part.neighbours.end(), a.begin(), a.end());
        part.first.push_back(static_cast<int>(part.neighbours.size()));
      }
    }
  }
  part.vertices = std::move(vertices);
  return part;
}

ConvexPart makePart(const TriangleMesh& hull) { return makePart(hull.vertices, &hull.triangles); }

// The part grown by the cube of half-size `grow` (ConvexPart::grow): the
// same solid as makePart(paddedPoints(part.vertices, grow)).
ConvexPart grownPart(ConvexPart part, double grow) {
  part.grow += grow;
  part.box_h.array() += grow;
  return part;
}

// A convex part at a pose, for the support-function interface of mpr.h: the
// support point is found in the part frame (direction rotated in). `start`
// carries the last support vertex from one call to the next.
struct PlacedPart {
  const ConvexPart* part;
  const Pose* X;
  mutable int start = 0;
};

// Index of a vertex of `part` furthest along d (part frame).
int supportVertex(const ConvexPart& part, const Eigen::Vector3d& d, int start) {
  const auto& v = part.vertices;
  if (part.first.empty()) {
    std::size_t best = 0;
    double best_dot = v[0].dot(d);
    for (std::size_t i = 1; i < v.size(); ++i) {
      const double x = v[i].dot(d);
      if (x > best_dot) {
        best_dot = x;
        best = i;
      }
    }
    return static_cast<int>(best);
  }
  int best = start;
  double best_dot = v[best].dot(d);
  for (bool moved = true; moved;) {
    moved = false;
    for (int k = part.first[best], end = part.first[best + 1]; k < end; ++k) {
      const int u = part.neighbours[k];
      const double x = v[u].dot(d);
      if (x > best_dot) {
        best_dot = x;
        best = u;
        moved = true;
        break;
      }
    }
  }
  return best;
}

void partSupport(const void* obj, const double dir[3], double out[3]) {
  const auto* p = static_cast<const PlacedPart*>(obj);
  const Eigen::Vector3d d_W(dir[0], dir[1], dir[2]);
  const Eigen::Vector3d d = kernels::rotateInverse(*p->X, d_W);
  p->start = supportVertex(*p->part, d, p->start);
  Eigen::Vector3d v = p->part->vertices[p->start];
  if (const double g = p->part->grow; g > 0.0)
    v += Eigen::Vector3d(d.x() >= 0.0 ? g : -g, d.y() >= 0.0 ? g : -g, d.z() >= 0.0 ? g : -g);
  const Eigen::Vector3d s = kernels::apply(*p->X, v);
  out[0] = s.x();
  out[1] = s.y();
  out[2] = s.z();
}

void partCenter(const void* obj, double out[3]) {
  const auto* p = static_cast<const PlacedPart*>(obj);
  const Eigen::Vector3d c = kernels::apply(*p->X, p->part->center);
  out[0] = c.x();
  out[1] = c.y();
  out[2] = c.z();
}

// Volumes of two convex parts overlap (MPR, mpr.h; touching may count either
// way). No box test: see somePartsMeet.
bool partsMpr(const ConvexPart& a, const Pose& X_A, const ConvexPart& b, const Pose& X_B) {
  const PlacedPart pa{&a, &X_A}, pb{&b, &X_B};
  return mpr::intersect({&pa, partSupport, partCenter}, {&pb, partSupport, partCenter});
}

// Penetration depth of two convex parts (MPR), 0 when they do not overlap.
double partsPenetration(const ConvexPart& a, const Pose& X_A, const ConvexPart& b,
                        const Pose& X_B) {
  const PlacedPart pa{&a, &X_A}, pb{&b, &X_B};
  return mpr::penetration({&pa, partSupport, partCenter}, {&pb, partSupport, partCenter});
}

// Part a's box (its own frame) as a box in another frame, X_BA from a's frame
// to that one: a necessary condition for meeting a part of that frame is
// that the two boxes overlap.
struct BoxIn {
  Eigen::Vector3d c, h;
  BoxIn(const ConvexPart& a, const Pose& X_BA)
      : c(kernels::apply(X_BA, a.box_c)), h(kernels::rotateAbs(X_BA, a.box_h)) {}
  BoxIn(const Eigen::Vector3d& box_c, const Eigen::Vector3d& box_h, const Pose& X_BA)
      : c(kernels::apply(X_BA, box_c)), h(kernels::rotateAbs(X_BA, box_h)) {}
  bool overlaps(const Eigen::Vector3d& box_c, const Eigen::Vector3d& box_h) const {
    return ((c - box_c).cwiseAbs() - h - box_h).maxCoeff() <= 0.0;
  }
  bool overlaps(const ConvexPart& b) const { return overlaps(b.box_c, b.box_h); }
};

// The same box kept oriented: a box of the other frame is tested on the
// other frame's three axes and on the box's own (six of the fifteen
// separating axes), which prunes what lies near the corners of BoxIn's
// axis-aligned box around a rotated part.
struct OrientedBoxIn {
  BoxIn aligned;
  Eigen::Matrix3d R, absR;  // the box's axes in the other frame
  Eigen::Vector3d h;        // its own half-sizes
  OrientedBoxIn(const ConvexPart& a, const Pose& X_BA)
      : aligned(a, X_BA), R(X_BA.linear()), absR(R.cwiseAbs().array() + 1e-12), h(a.box_h) {}
  bool overlaps(const Eigen::Vector3d& box_c, const Eigen::Vector3d& box_h) const {
    if (!aligned.overlaps(box_c, box_h)) return false;
    const Eigen::Vector3d d = R.transpose() * (box_c - aligned.c);
    return (d.cwiseAbs() - h - absR.transpose() * box_h).maxCoeff() <= 0.0;
  }
};

// Does some part of `a` (at X_A) meet one of the `nb` parts at `b` (at X_B)?
// Each part of a has its box carried into b's frame once; box tests, then MPR.
bool somePartsMeet(const std::vector<ConvexPart>& a, const Pose& X_A, const ConvexPart* b,
                   std::size_t nb, const Pose& X_B) {
  Pose X_BA;
  kernels::inverseCompose(X_B, X_A, X_BA);
  for (const ConvexPart& pa : a) {
    const BoxIn box(pa, X_BA);
    for (std::size_t i = 0; i < nb; ++i)
      if (box.overlaps(b[i]) && partsMpr(pa, X_A, b[i], X_B)) return true;
  }
  return false;
}

// The vertex-connected parts of a mesh, if every part is convex (a closed
// mesh with its hull's volume); empty otherwise.
std::vector<ConvexPart> convexParts(const TriangleMesh& mesh);
// The same, one per distinct mesh (perMesh): every world and body of it.
std::shared_ptr<const std::vector<ConvexPart>> sharedConvexParts(const TriangleMesh& mesh);

// Meshes up to this size are tested against convex volumes triangle by
// triangle down their box tree (meshMeetsVolumes); larger ones by their
// surfaces (surfacesCross) and whether a volume holds a part of them whole.
constexpr int kMaxTreeTriangles = 5000;

// A triangle (three corners) at a pose, for mpr.h.
struct PlacedTriangle {
  const Eigen::Vector3d* v;
  const Pose* X;
};

void triangleSupport(const void* obj, const double dir[3], double out[3]) {
  const auto* t = static_cast<const PlacedTriangle*>(obj);
  const Eigen::Vector3d d = kernels::rotateInverse(*t->X, Eigen::Vector3d(dir[0], dir[1], dir[2]));
  const double d0 = t->v[0].dot(d), d1 = t->v[1].dot(d), d2 = t->v[2].dot(d);
  const int k = d0 >= d1 ? (d0 >= d2 ? 0 : 2) : (d1 >= d2 ? 1 : 2);
  const Eigen::Vector3d s = kernels::apply(*t->X, t->v[k]);
  out[0] = s.x();
  out[1] = s.y();
  out[2] = s.z();
}

void triangleCenter(const void* obj, double out[3]) {
  const auto* t = static_cast<const PlacedTriangle*>(obj);
  const Eigen::Vector3d c = kernels::apply(*t->X, (t->v[0] + t->v[1] + t->v[2]) / 3.0);
  out[0] = c.x();
  out[1] = c.y();
  out[2] = c.z();
}

// Calls visit(i) for every triangle i of the tree whose box overlaps `box`
// (the tree's frame) until it returns true; true when it did.
template <class Box, class Visit>
bool visitTriangles(const TriangleTree& tree, const Box& box, Visit&& visit) {
  if (tree.nodes.empty()) return false;
  // Trees are at most 48 deep (TriangleTree::wellFormed; median splits
  // give 31), and a depth-first walk holds at most depth + 1 nodes.
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const TriangleTree::Node& node = tree.nodes[stack[--top]];
    if (!box.overlaps(node.c, node.h)) continue;
    if (node.count > 0) {
      for (int i = node.first, end = node.first + node.count; i < end; ++i)
        if (box.overlaps(tree.box_c[i], tree.box_h[i]) && visit(i)) return true;
      continue;
    }
    stack[top++] = node.first + 1;
    stack[top++] = node.first;
  }
  return false;
}

// Does a triangle of the tree (at X_M) meet the convex volume `part` (at
// X_P)? The part's box is carried into the mesh's frame once; box tests down
// the tree, MPR at the leaves (a triangle inside the volume meets it).
bool treeMeetsPart(const TriangleTree& tree, const Pose& X_M, const ConvexPart& part,
                   const Pose& X_P) {
  Pose X_MP;
  kernels::inverseCompose(X_M, X_P, X_MP);
  const PlacedPart pp{&part, &X_P};
  return visitTriangles(tree, OrientedBoxIn(part, X_MP), [&](int i) {
    const PlacedTriangle pt{tree.triangle(i), &X_M};
    return mpr::intersect({&pt, triangleSupport, triangleCenter}, {&pp, partSupport, partCenter});
  });
}

// Face planes (n, d), n.p <= d inside, of a closed convex mesh.
std::vector<Eigen::Vector4d> hullPlanes(const TriangleMesh& hull) {
  std::vector<Eigen::Vector4d> planes;
  for (int f = 0; f < static_cast<int>(hull.triangles.size()); ++f) {
    const Eigen::Vector3d n = hull.faceNormal(f);
    if (n.isZero()) continue;
    planes.emplace_back(n.x(), n.y(), n.z(), n.dot(hull.vertices[hull.triangles[f][0]]));
  }
  return planes;
}

// An FCL collision object whose world AABB is the rotated local box (tighter
// than FCL's bounding-sphere AABB for rotated objects) and can be inflated, so
// that the broadphase tree itself applies the padding prefilter.
class Body : public fcl::CollisionObjectd {
 public:
  explicit Body(const std::shared_ptr<LazyBvh>& geometry, bool padded = false)
      : fcl::CollisionObjectd(std::shared_ptr<Bvh>(geometry, &geometry->model)),
        padded_(padded),
        lazy_(geometry) {}

  // The BVH of the body's mesh, its tree built (LazyBvh): before any FCL
  // narrowphase call on the body.
  void ensureBvh() const { lazy_->ensureBuilt(); }

  // The geometry already includes the world's padding: a boolean overlap
  // test (plus the nesting test below) is all a pair with this body needs.
  bool padded() const { return padded_; }

  // One vertex (body frame) of every connected part of the mesh.
  const std::vector<Eigen::Vector3d>& representatives() const { return lazy_->representatives; }

  // For a padded body: the face planes of each of its convex parts.
  void setHulls(std::vector<std::vector<Eigen::Vector4d>> hulls) { hulls_ = std::move(hulls); }

  // The body as a union of convex parts (empty when it is not one): then a
  // boolean test against another such body is a few MPR queries.
  // `surface`: the parts are the mesh's triangles (a small non-convex mesh),
  // so they stand for its surface, not its volume, as FCL's mesh test does.
  void setParts(std::vector<ConvexPart> parts, bool surface = false) {
    parts_ = std::move(parts);
    surface_ = surface;
    if (!surface_) addCover({std::make_shared<const std::vector<ConvexPart>>(parts_), 0.0});
  }
  const std::vector<ConvexPart>& parts() const { return parts_; }
  bool surfaceParts() const { return surface_; }

  // Convex pieces (body frame) whose union holds the body's surface, grown
  // by `margin` beyond it (a body made of convex volumes: those, margin 0).
  // Two bodies whose covers do not meet have surfaces that do not cross;
  // with margins adding up to d, they are d apart (coversApart). A body
  // holds at most one cover per margin, the tightest first.
  struct Cover {
    std::shared_ptr<const std::vector<ConvexPart>> pieces;
    double margin = 0.0;
  };
  void addCover(Cover cover) {
    if (!cover.pieces || cover.pieces->empty()) return;
    covers_.push_back(std::move(cover));
    std::stable_sort(covers_.begin(), covers_.end(),
                     [](const Cover& x, const Cover& y) { return x.margin < y.margin; });
  }
  const std::vector<Cover>& covers() const { return covers_; }

  // The box tree over the triangles of its mesh (for a padded body: of its
  // grown hulls), for the tests of surfaces (surfacesCross) and against
  // convex volumes (meshMeetsVolumes).
  const TriangleTree& triangleTree() const { return lazy_->tree(); }
  // The shared model of its mesh (mesh, BVH, tree).
  LazyBvh& model() const { return *lazy_; }
  int triangleCount() const { return lazy_->model.num_tris; }
  // Made of convex volumes (not the triangles of a surface).
  bool volumes() const { return !parts_.empty() && !surface_; }

  // Is p_B (body frame) inside one of the convex parts?
  bool insideHull(const Eigen::Vector3d& p_B) const {
    for (const auto& planes : hulls_) {
      bool inside = true;
      for (const auto& pl : planes) {
        if (pl.head<3>().dot(p_B) > pl[3] + 1e-12) {
          inside = false;
          break;
        }
      }
      if (inside) return true;
    }
    return false;
  }

  // The world box, as getAABB() (an out-of-line call in FCL 0.7); setPose
  // keeps it current.
  const fcl::AABBd& box() const { return aabb; }

  void setPose(const Pose& X_WB, double inflate = 0.0) {
    setTransform(X_WB);
    const fcl::AABBd& local = collisionGeometry()->aabb_local;
    const Eigen::Vector3d c = 0.5 * (local.min_ + local.max_);
    const Eigen::Vector3d h = 0.5 * (local.max_ - local.min_);
    const Eigen::Vector3d c_W = kernels::apply(X_WB, c);
    const Eigen::Vector3d h_W = kernels::rotateAbs(X_WB, h) + Eigen::Vector3d::Constant(inflate);
    aabb.min_ = c_W - h_W;
    aabb.max_ = c_W + h_W;
  }

 private:
  bool padded_ = false;
  std::vector<std::vector<Eigen::Vector4d>> hulls_;
  std::vector<ConvexPart> parts_;
  bool surface_ = false;
  std::vector<Cover> covers_;
  std::shared_ptr<LazyBvh> lazy_;
};

// A superset of the shape grown by `padding` in every direction: the convex
// hull of its vertices each offset by the 8 corners of a cube of half-size
// `padding` (contains the Minkowski sum of the convex shape with a ball).
TriangleMesh paddedPoints(const std::vector<Eigen::Vector3d>& vertices, double padding);
// The convex hull of a mesh, one per distinct mesh (perMesh).
std::shared_ptr<const TriangleMesh> sharedHull(const TriangleMesh& mesh);

// The same for a convex mesh given by its vertices.
TriangleMesh paddedPoints(const std::vector<Eigen::Vector3d>& vertices, double padding) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(8 * vertices.size());
  for (const auto& v : vertices)
    for (int c = 0; c < 8; ++c)
      pts.push_back(v + padding * Eigen::Vector3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1));
  return fastConvexHull(pts);
}

// A primitive, or a closed mesh whose hull adds at most a third to its
// volume: padding its hull instead of the shape stays a tight superset.
bool nearlyConvex(const Shape& shape, bool gripper_link) {
  if (shape.kind != Shape::Kind::Mesh) return true;
  if (!shape.mesh || shape.mesh->empty()) return false;
  const double v = shape.mesh->signedVolume();
  if (!(v > 0.0)) return false;
  const TriangleMesh& hull = *sharedHull(*shape.mesh);
  // A finely tessellated mesh (a scanned part: the Robotiq hand's base and
  // force sensor have 40,000 triangles each, its fingers 1,200 to 2,400)
  // costs far more in padded distance queries than its hull's extra volume
  // costs in clearance: it is padded as its hull up to twice its volume, a
  // gripper link's (small, and checked at the grasp clearance all the time)
  // up to 2.5 times. An arm link keeps its mesh below 10,000 triangles: the
  // hull of a UR5's upper arm would meet its base.
  const std::size_t fine = gripper_link ? 1000 : 10000;
  const double slack = shape.mesh->triangles.size() < fine ? 4.0 / 3.0 : gripper_link ? 2.5 : 2.0;
  return !hull.empty() && hull.signedVolume() <= slack * v;
}

// A closed mesh whose volume equals its hull's (to rounding) is convex.
bool isConvex(const TriangleMesh& mesh, const TriangleMesh& hull) {
  const double v = mesh.signedVolume(), h = hull.signedVolume();
  return v > 0.0 && std::fabs(h - v) <= 1e-9 * h;
}

std::vector<ConvexPart> convexParts(const TriangleMesh& mesh) {
  const int nv = static_cast<int>(mesh.vertices.size());
  std::vector<int> parent(nv);
  for (int i = 0; i < nv; ++i) parent[i] = i;
  const auto root = [&parent](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) parent[root(t[k])] = root(t[0]);
  std::vector<int> component(nv, -1);
  std::vector<TriangleMesh> pieces;
  std::vector<std::vector<int>> remap;
  for (const auto& t : mesh.triangles) {
    const int r = root(t[0]);
    if (component[r] < 0) {
      component[r] = static_cast<int>(pieces.size());
      pieces.emplace_back();
      remap.emplace_back(nv, -1);
    }
    const int c = component[r];
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      int& m = remap[c][t[k]];
      if (m < 0) {
        m = static_cast<int>(pieces[c].vertices.size());
        pieces[c].vertices.push_back(mesh.vertices[t[k]]);
      }
      tri[k] = m;
    }
    pieces[c].triangles.push_back(tri);
  }
  std::vector<ConvexPart> parts;
  for (const TriangleMesh& piece : pieces) {
    const TriangleMesh hull = fastConvexHull(piece);
    if (hull.empty() || !isConvex(piece, hull)) return {};
    parts.push_back(makePart(hull));
  }
  return parts;
}

// Read-only convex pieces, shared by the copies of a solid (every world of
// the process with the same mesh: a 40,000-triangle link is as many pieces).
class SharedParts {
 public:
  SharedParts() = default;
  explicit SharedParts(std::vector<ConvexPart> parts)
      : parts_(std::make_shared<const std::vector<ConvexPart>>(std::move(parts))) {}
  explicit SharedParts(std::shared_ptr<const std::vector<ConvexPart>> parts)
      : parts_(std::move(parts)) {}
  bool empty() const { return size() == 0; }
  std::size_t size() const { return parts_ ? parts_->size() : 0; }
  const ConvexPart* begin() const { return parts_ ? parts_->data() : nullptr; }
  const ConvexPart* end() const { return begin() + size(); }

 private:
  std::shared_ptr<const std::vector<ConvexPart>> parts_;
};

// A body as pieces whose overlap depth can be measured: convex solids, or the
// triangles of a closed non-convex surface (then `mesh`, body frame, decides
// whether a point lies inside it).
struct Solid {
  SharedParts parts;
  bool surface = false;
  const TriangleMesh* mesh = nullptr;
  // For a surface: the mesh's BVH model, whose box tree (built at first use)
  // holds its parts, the triangles.
  std::shared_ptr<LazyBvh> lazy;
  const TriangleTree* tree() const { return lazy ? &lazy->tree() : nullptr; }
  int triangleCount() const { return lazy ? lazy->model.num_tris : 0; }
  ConvexPart box;  // box_c, box_h: around every part (body frame)
};

std::shared_ptr<LazyBvh> bvhOf(const TriangleMesh& mesh);

// `mesh` must outlive the solid (sharedSolid keeps it).
Solid buildSolid(const TriangleMesh& mesh) {
  Solid s;
  std::shared_ptr<const std::vector<ConvexPart>> parts = sharedConvexParts(mesh);
  if (parts->empty()) {
    s.surface = true;
    s.mesh = &mesh;
    s.lazy = bvhOf(mesh);
    Eigen::AlignedBox3d box;
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[t[k]]);
    if (!box.isEmpty()) {
      s.box.box_c = box.center();
      s.box.box_h = 0.5 * box.sizes();
    }
    return s;
  }
  s.parts = SharedParts(std::move(parts));
  Eigen::AlignedBox3d box;
  for (const ConvexPart& p : s.parts) {
    box.extend(p.box_c - p.box_h);
    box.extend(p.box_c + p.box_h);
  }
  if (!box.isEmpty()) {
    s.box.box_c = box.center();
    s.box.box_h = 0.5 * box.sizes();
  }
  return s;
}

// Is p (mesh frame) inside the closed mesh? Parity of the crossings of a ray
// in a direction no axis-aligned mesh edge or face is parallel to.
bool insideMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.0123, 0.0371).normalized();
  int crossings = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Eigen::Vector3d h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d sv = p - a;
    const double u = sv.dot(h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d qv = sv.cross(e1);
    const double v = d.dot(qv) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    if (e2.dot(qv) / det > 0.0) ++crossings;
  }
  return crossings % 2 == 1;
}

// The deepest overlap of two solids (0 when none; infinity when a solid
// lies inside the other's closed surface without crossing it).
double solidsOverlap(const Solid& a, const Pose& X_A, const Solid& b, const Pose& X_B,
                     bool nesting = true) {
  Pose X_BA;
  kernels::inverseCompose(X_B, X_A, X_BA);
  const auto empty = [](const Solid& x) {
    return x.lazy ? x.triangleCount() == 0 : x.parts.empty();
  };
  if (empty(a) || empty(b) || !BoxIn(a.box, X_BA).overlaps(b.box)) return 0.0;
  double depth = 0.0;
  if (!a.lazy && !b.lazy) {
    for (const ConvexPart& pa : a.parts) {
      const BoxIn box(pa, X_BA);
      if (!box.overlaps(b.box)) continue;
      for (const ConvexPart& pb : b.parts)
        if (box.overlaps(pb)) depth = std::max(depth, partsPenetration(pa, X_A, pb, X_B));
    }
  } else {
    // A surface's triangles through its box tree (the larger one's, when
    // both are surfaces), against each piece of the other carried into its
    // frame.
    const auto pieces = [](const Solid& x) {
      return x.lazy ? x.triangleCount() : static_cast<int>(x.parts.size());
    };
    const bool tree_a = a.lazy && (!b.lazy || pieces(a) >= pieces(b));
    const Solid& t = tree_a ? a : b;
    const Solid& o = tree_a ? b : a;
    const Pose& X_T = tree_a ? X_A : X_B;
    const Pose& X_O = tree_a ? X_B : X_A;
    Pose X_TO;
    kernels::inverseCompose(X_T, X_O, X_TO);
    const auto against = [&](const BoxIn& box, const mpr::Shape& other) {
      visitTriangles(*t.tree(), box, [&](int i) {
        const PlacedTriangle pt{t.tree()->triangle(i), &X_T};
        depth = std::max(depth, mpr::penetration({&pt, triangleSupport, triangleCenter}, other));
        return false;
      });
    };
    if (const TriangleTree* o_tree = o.tree()) {
      for (int j = 0; j < o_tree->size(); ++j) {
        const PlacedTriangle po{o_tree->triangle(j), &X_O};
        against(BoxIn(o_tree->box_c[j], o_tree->box_h[j], X_TO),
                {&po, triangleSupport, triangleCenter});
      }
    } else {
      for (const ConvexPart& part : o.parts) {
        const PlacedPart po{&part, &X_O};
        against(BoxIn(part, X_TO), {&po, partSupport, partCenter});
      }
    }
  }
  if (depth > 0.0 || !nesting) return depth;
  // Nesting: a piece of one inside the other's closed surface (and so
  // inside its box).
  const auto nested = [](const Solid& in, const Pose& X_I, const Solid& out, const Pose& X_O) {
    if (!out.surface || !out.mesh) return false;
    const Pose X_OI = X_O.inverse() * X_I;
    const auto inside = [&](const Eigen::Vector3d& p_I) {
      const Eigen::Vector3d c = X_OI * p_I;
      return ((c - out.box.box_c).cwiseAbs() - out.box.box_h).maxCoeff() <= 0.0 &&
             insideMesh(*out.mesh, c);
    };
    if (const TriangleTree* in_tree = in.tree()) {
      for (int i = 0; i < in_tree->size(); ++i) {
        const Eigen::Vector3d* v = in_tree->triangle(i);
        if (inside((v[0] + v[1] + v[2]) / 3.0)) return true;
      }
      return false;
    }
    for (const ConvexPart& p : in.parts)
      if (inside(p.center)) return true;
    return false;
  };
  if (nested(a, X_A, b, X_B) || nested(b, X_B, a, X_A))
    return std::numeric_limits<double>::infinity();
  return 0.0;
}

// Up to this many triangles, a mesh that is not a union of convex parts is
// tested triangle by triangle (box prefilter, MPR); above, down its tree.
constexpr std::size_t kMaxSurfaceParts = 256;

std::shared_ptr<const std::vector<ConvexPart>> sharedCover(const TriangleMesh& mesh);

// A body of a mesh as every world tests it: its convex parts (or, for a
// small mesh that is not made of them, its triangles as parts); a cover of
// its surface (its parts when they are volumes); and, when it is not made
// of convex volumes, the box tree of its triangles.
void setBodyParts(Body& body, const TriangleMesh& mesh) {
  std::vector<ConvexPart> parts = *sharedConvexParts(mesh);
  if (!parts.empty()) {
    body.setParts(std::move(parts));  // its own cover
    return;
  }
  body.addCover({sharedCover(mesh), 0.0});
  if (mesh.triangles.size() > kMaxSurfaceParts) return;
  for (const auto& t : mesh.triangles)
    parts.push_back(makePart({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]}));
  body.setParts(std::move(parts), /*surface=*/true);
}

// AABBs closer than `gap` along every axis (a necessary condition for the
// bodies being closer than `gap`).
bool aabbNear(const fcl::AABBd& a, const fcl::AABBd& b, double gap) {
  return (a.min_.array() <= b.max_.array() + gap).all() &&
         (b.min_.array() <= a.max_.array() + gap).all();
}

std::uint64_t meshHash(const TriangleMesh& mesh) {
  // XXH3 over the counts, raw coordinates and indices: equal meshes hash
  // equal (both arrays are contiguous, without padding).
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  static_assert(sizeof(std::array<int, 3>) == 3 * sizeof(int));
  const std::uint64_t counts[2] = {mesh.vertices.size(), mesh.triangles.size()};
  std::uint64_t h = XXH3_64bits(counts, sizeof counts);
  h = XXH3_64bits_withSeed(mesh.vertices.data(), mesh.vertices.size() * sizeof(Eigen::Vector3d), h);
  return XXH3_64bits_withSeed(mesh.triangles.data(),
                              mesh.triangles.size() * sizeof(std::array<int, 3>), h);
}

// The solid of a mesh (buildSolid), made once per distinct mesh and kept for
// the life of the process like the BVHs; the copy handed out shares its
// pieces and points into the kept mesh. While hulls are recorded
// (ConvexHullRecorder) every solid is built afresh, so that its hulls are.
Solid makeSolid(const TriangleMesh& mesh) {
  struct Entry {
    std::uint64_t hash;
    std::unique_ptr<const TriangleMesh> mesh;
    Solid solid;
  };
  static std::mutex mutex;
  static auto& entries = *new std::vector<Entry>;  // never destroyed: nothing to do at exit
  const std::uint64_t h = meshHash(mesh);
  if (!convexHullRecording()) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& e : entries)
      if (e.hash == h && *e.mesh == mesh) return e.solid;
  }
  auto kept = std::make_unique<const TriangleMesh>(mesh);
  Solid solid = buildSolid(*kept);
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& e : entries)
    if (e.hash == h && *e.mesh == mesh) return e.solid;
  entries.push_back({h, std::move(kept), solid});
  return solid;
}

// The model of a mesh, its tree not built yet (LazyBvh).
std::shared_ptr<LazyBvh> makeLazyBvh(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  auto bvh = std::make_shared<LazyBvh>();
  bvh->model.beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  bvh->model.addSubModel(vertices, triangles);
  bvh->model.computeLocalAABB();
  bvh->representatives = partRepresentatives(bvh->model);
  bvh->mesh = mesh;
  return bvh;
}

// The BVH of a mesh shared by every world of the process (a planner builds
// several of one scene: padded, near a grasp, exact, and one after another):
// made once per distinct mesh and kept for the life of the process, so that
// no tree is ever built twice. BVHs are read-only once built.
std::shared_ptr<LazyBvh> sharedBvh(const TriangleMesh& mesh, std::uint64_t h) {
  struct Entry {
    std::uint64_t hash;
    std::shared_ptr<LazyBvh> bvh;  // holds the mesh
  };
  static std::mutex mutex;
  static auto& entries = *new std::vector<Entry>;  // never destroyed: nothing to do at exit
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& e : entries)
    if (e.hash == h && e.bvh->mesh == mesh) return e.bvh;
  std::shared_ptr<LazyBvh> bvh = makeLazyBvh(mesh);
  entries.push_back({h, bvh});
  return bvh;
}

// The process's BVH of a mesh (sharedBvh): one per distinct mesh (identical
// link meshes, movables loaded from the same file, every world of the
// process), the BVH being the bulk of the memory.
std::shared_ptr<LazyBvh> bvhOf(const TriangleMesh& mesh) { return sharedBvh(mesh, meshHash(mesh)); }

// One T per distinct mesh and maker, make(mesh), kept for the life of the process like
// the BVHs and shared by every world; made afresh while hulls are recorded
// (ConvexHullRecorder) when `uses_hulls`, so that its hulls are.
template <class T, T (*make)(const TriangleMesh&)>
std::shared_ptr<const T> perMesh(const TriangleMesh& mesh, bool uses_hulls) {
  struct Entry {
    std::uint64_t hash;
    TriangleMesh mesh;
    std::shared_ptr<const T> value;
  };
  static std::mutex mutex;
  static auto& entries = *new std::vector<Entry>;  // never destroyed: nothing to do at exit
  const std::uint64_t h = meshHash(mesh);
  const auto find = [&]() -> std::shared_ptr<const T> {
    for (const auto& e : entries)
      if (e.hash == h && e.mesh == mesh) return e.value;
    return nullptr;
  };
  if (!uses_hulls || !convexHullRecording()) {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto found = find()) return found;
  }
  auto value = std::make_shared<const T>(make(mesh));
  std::lock_guard<std::mutex> lock(mutex);
  if (auto found = find()) return found;
  entries.push_back({h, mesh, value});
  return value;
}

// A cover of a mesh's surface (Body::Cover): its convex parts when it is a
// union of them, else convexSurfaceCover's pieces.
// A finely tessellated mesh (a scan: the Robotiq hand's 40,000 triangles)
// gets its one hull: cutting it up would cost more at every start than its
// pieces save (its triangles' box tree is what tests it against volumes).
constexpr std::size_t kMaxCoverTriangles = 5000;

std::vector<ConvexPart> coverOf(const TriangleMesh& mesh) {
  std::vector<ConvexPart> pieces = *sharedConvexParts(mesh);
  if (!pieces.empty()) return pieces;
  if (mesh.triangles.size() > kMaxCoverTriangles) return {makePart(fastConvexHull(mesh))};
  for (const TriangleMesh& hull : convexSurfaceCover(mesh)) pieces.push_back(makePart(hull));
  return pieces;
}

std::shared_ptr<const std::vector<ConvexPart>> sharedCover(const TriangleMesh& mesh) {
  return perMesh<std::vector<ConvexPart>, &coverOf>(mesh, /*uses_hulls=*/true);
}

TriangleMesh hullOf(const TriangleMesh& mesh) { return fastConvexHull(mesh); }

std::shared_ptr<const TriangleMesh> sharedHull(const TriangleMesh& mesh) {
  return perMesh<TriangleMesh, &hullOf>(mesh, /*uses_hulls=*/true);
}

std::shared_ptr<const std::vector<ConvexPart>> sharedConvexParts(const TriangleMesh& mesh) {
  return perMesh<std::vector<ConvexPart>, &convexParts>(mesh, /*uses_hulls=*/true);
}

// Tree layouts registered by preloadTriangleTrees.
struct TreeRegistry {
  std::mutex mutex;
  std::vector<std::shared_ptr<const TriangleTreeEntry>> entries;
  std::atomic<std::uint64_t> built{0};
};
TreeRegistry& treeRegistry() {
  static auto& r = *new TreeRegistry;  // never destroyed: nothing to do at exit
  return r;
}

// A mesh's tree: rebuilt from a registered layout when there is one that
// fits, else partitioned (buildTriangleTree).
TriangleTree treeOf(const TriangleMesh& mesh) {
  if (mesh.triangles.size() < kCachedTreeMinTriangles) return buildTriangleTree(mesh);
  const std::uint64_t h = meshHash(mesh);
  TreeRegistry& r = treeRegistry();
  std::shared_ptr<const TriangleTreeEntry> entry;
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    for (const auto& e : r.entries)
      if (e->mesh_hash == h && e->vertices == mesh.vertices.size() &&
          e->triangles == mesh.triangles.size()) {
        entry = e;
        break;
      }
  }
  TriangleTree tree;
  if (entry && treeFromLayout(mesh, entry->layout, tree)) return tree;
  r.built.fetch_add(1, std::memory_order_relaxed);
  return buildTriangleTree(mesh);
}

std::shared_ptr<const TriangleTree> sharedTriangleTree(const TriangleMesh& mesh) {
  return perMesh<TriangleTree, &treeOf>(mesh, /*uses_hulls=*/false);
}

// The pieces each grown by `margin` (paddedPoints: a superset of the piece
// grown by a ball of that radius).
std::shared_ptr<const std::vector<ConvexPart>> grownCover(const std::vector<ConvexPart>& pieces,
                                                          double margin) {
  std::vector<ConvexPart> grown;
  grown.reserve(pieces.size());
  for (const ConvexPart& p : pieces) grown.push_back(grownPart(p, margin));
  return std::make_shared<const std::vector<ConvexPart>>(std::move(grown));
}

void checkMovable(const Scene& scene, int movable, const char* what) {
  if (movable < 0 || movable >= static_cast<int>(scene.movables.size())) {
    throw std::out_of_range(std::string("CollisionWorld::") + what + ": movable index " +
                            std::to_string(movable) + " out of range (scene has " +
                            std::to_string(scene.movables.size()) + ")");
  }
}

// Per index, a value made at its first use, once even when several queries
// ask for it at the same time (double-checked: a made value costs one
// acquire load). reset() drops them all; not while queries run.
template <class T>
class LazySlots {
 public:
  void reset(std::size_t n) {
    values_.clear();
    values_.resize(n);
    slots_ = std::make_unique<std::atomic<const T*>[]>(n);
    for (std::size_t i = 0; i < n; ++i) slots_[i].store(nullptr, std::memory_order_relaxed);
  }
  // `make()` returns a std::shared_ptr<const T> (or what converts to one).
  template <class Make>
  const T& get(std::size_t i, Make&& make) const {
    const T* p = slots_[i].load(std::memory_order_acquire);
    return p ? *p : made(i, make);
  }

 private:
  template <class Make>
  [[gnu::noinline]] const T& made(std::size_t i, Make& make) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const T* p = slots_[i].load(std::memory_order_relaxed);
    if (!p) {
      values_[i] = make();
      p = values_[i].get();
      slots_[i].store(p, std::memory_order_release);
    }
    return *p;
  }

  mutable std::mutex mutex_;
  mutable std::vector<std::shared_ptr<const T>> values_;  // under mutex_
  std::unique_ptr<std::atomic<const T*>[]> slots_;
};

}  // namespace

// What a query writes, so that the world itself is never written by one:
// copies of the bodies a query places (links, their half-padded copies for
// self pairs, movables at overridden poses, probes), FK poses, the sphere
// filter's buffers and counts. Each query leases one scratch for itself
// (acquire): the primary one when it is free (one atomic exchange), else
// one from a pool that grows to the number of concurrent queries.
struct CollisionWorld::Scratch {
  std::uint64_t generation = 0;  // of the bodies copied (Impl::generation)
  std::vector<std::unique_ptr<Body>> links, self_links, movables, probes;
  std::vector<const Pose*> object_pose;  // per movable: the query's pose, null: stored
  std::vector<Pose> X_WL;
  SphereFilterScratch filter;
  std::vector<unsigned char> near;    // per candidate static of a link: boxes near
  std::vector<Eigen::Vector3d> ball;  // per link: its bounding ball's centre (world)
  // Written by the leaseholder only, read by sphereFilterCounts.
  std::atomic<long long> filter_asked{0}, filter_cleared{0};
};

struct CollisionWorld::Impl {
  const Scene* scene = nullptr;
  double padding = 0.0;
  bool inflate_primitives = false;

  std::vector<std::unique_ptr<Body>> links;  // per link; null without geometry
  std::vector<int> link_bodies;              // links that have geometry
  // Per link padded as hulls, the same hulls padded by half the padding, for
  // link-link pairs (both sides padded: padding in all); null otherwise.
  std::vector<std::unique_ptr<Body>> self_links;
  std::vector<std::unique_ptr<Body>> statics;   // per static; null for an empty mesh
  std::vector<std::unique_ptr<Body>> movables;  // per movable, at its stored pose
  std::vector<std::unique_ptr<Body>> probes;    // per movable, for queried/held poses
  std::vector<Pose> poses;                      // stored movable poses
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> static_tree;
  bool convex_fast_path = true;
  // After cullUnreachableStatics(): per link, the statics it can reach.
  bool culled = false;
  std::vector<std::vector<int>> link_statics;
  // The world boxes of link_statics[i] (padded, as in the static tree), in
  // arrays, so that one pass over them finds the statics whose boxes a
  // link's box comes near (what testPair's box test would find pair by pair).
  // Stored as lo[k] and hi[k] + padding: the very doubles aabbNear compares.
  struct StaticBoxes {
    std::vector<double> lo[3], hi_padded[3];
  };
  std::vector<StaticBoxes> link_static_boxes;

  std::vector<std::pair<int, int>> self_pairs;  // link pairs the scene does not ignore
  AllowedCollisions acm;                        // the scene's standing entries
  // Exact pieces for measuring overlap depths (allowed contacts): per link
  // the hull of each collision shape; per static and movable its solid.
  std::vector<Solid> link_solids, movable_solids;
  std::vector<TriangleMesh> link_meshes;  // what link_solids point into
  // Statics' solids are built when a contact with one is first measured
  // (large meshes; most scenes never allow one).
  LazySlots<Solid> static_solids;
  const Solid& staticSolid(int s) const {
    return static_solids.get(
        s, [&] { return std::make_shared<const Solid>(makeSolid(scene->statics[s].mesh)); });
  }

  fcl::CollisionRequestd collision_request;  // boolean: one contact, no contact data
  fcl::DistanceRequestd distance_request;    // no nearest points, unsigned

  // A collision result cleared before every pair (FCL's CollisionResult
  // accumulates contacts across calls, fcl issue 576; clear() keeps
  // capacity), one per thread so that a query does not allocate.
  static inline thread_local fcl::CollisionResultd collision_result;

  using Scratch = CollisionWorld::Scratch;
  // Bumped whenever bodies are rebuilt (setPadding): older copies are stale.
  std::uint64_t generation = 1;
  std::unique_ptr<Scratch> primary = std::make_unique<Scratch>();
  mutable std::atomic<bool> primary_busy{false};
  mutable std::mutex pool_mutex;
  mutable std::vector<std::unique_ptr<Scratch>> pool;  // under pool_mutex
  mutable std::vector<Scratch*> pool_free;             // under pool_mutex

  static void copyBodies(const std::vector<std::unique_ptr<Body>>& from,
                         std::vector<std::unique_ptr<Body>>& to) {
    to.clear();
    to.reserve(from.size());
    for (const auto& b : from) to.push_back(b ? std::make_unique<Body>(*b) : nullptr);
  }

  // A scratch for one query, its body copies current; give it back with
  // release().
  Scratch& acquire() const {
    Scratch* s =
        !primary_busy.exchange(true, std::memory_order_acquire) ? primary.get() : fromPool();
    if (s->generation != generation) refresh(*s);
    return *s;
  }
  [[gnu::noinline]] Scratch* fromPool() const {
    std::lock_guard<std::mutex> lock(pool_mutex);
    if (pool_free.empty()) {
      pool.push_back(std::make_unique<Scratch>());
      return pool.back().get();
    }
    Scratch* s = pool_free.back();
    pool_free.pop_back();
    return s;
  }
  [[gnu::noinline]] void refresh(Scratch& s) const {
    copyBodies(links, s.links);
    copyBodies(self_links, s.self_links);
    copyBodies(movables, s.movables);
    copyBodies(probes, s.probes);
    s.object_pose.assign(movables.size(), nullptr);
    s.X_WL.reserve(scene->robot_model.numLinks());
    s.generation = generation;
  }
  void release(Scratch& s) const {
    if (&s == primary.get())
      primary_busy.store(false, std::memory_order_release);
    else
      toPool(s);
  }
  [[gnu::noinline]] void toPool(Scratch& s) const {
    std::lock_guard<std::mutex> lock(pool_mutex);
    pool_free.push_back(&s);
  }
  // A leased scratch for the life of the lease (exceptions included), with
  // the query's object poses in place (RobotQuery::object_poses).
  class Lease {
   public:
    Lease(const Impl& w, const ObjectPoses& poses) : w_(w), s_(w.acquire()), poses_(poses) {
      for (const auto& [m, X_WO] : poses_) {
        s_.object_pose[m] = &X_WO;
        if (s_.movables[m]) s_.movables[m]->setPose(X_WO);
      }
    }
    ~Lease() {
      for (const auto& mp : poses_) s_.object_pose[mp.first] = nullptr;
      w_.release(s_);
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Scratch& scratch() const { return s_; }

   private:
    const Impl& w_;
    Scratch& s_;
    const ObjectPoses& poses_;
  };

  // Movable m in a query: its body and pose, stored or the query's.
  const Body* movableBody(const Scratch& s, int m) const {
    return s.object_pose[m] ? s.movables[m].get() : movables[m].get();
  }
  const Pose* movablePose(const Scratch& s, int m) const {
    return s.object_pose[m] ? s.object_pose[m] : &poses[m];
  }

  // State of one query.
  struct Query {
    CollisionReport* report = nullptr;
    bool all_contacts = false;
    bool hit = false;
    Scratch* scratch = nullptr;
    // Records a colliding pair; true when the query can stop.
    bool record(const BodyRef& a, const BodyRef& b,
                double depth = std::numeric_limits<double>::quiet_NaN()) {
      hit = true;
      if (report) {
        report->pairs.emplace_back(a, b);
        report->depths.push_back(depth);
      }
      return !all_contacts;
    }
  };

  // A body of the query with what its pairs need: its exact solid and pose.
  struct Probe {
    const Body* body;
    BodyRef ref;
    const Solid* solid;
    const Pose* X;
  };

  // The sphere filter (sphere_filter.h), built at first use: per link its
  // model (from the covers given by setLinkHullSpheres, else computed), per
  // static, movable and movable probe the boxes around its pieces.
  bool sphere_filter = true;
  std::vector<SphereCover> given_link_spheres;
  // Sized in the constructor (probe_boxes again by setPadding, link_models
  // by setLinkHullSpheres).
  LazySlots<LinkSphereModel> link_models;
  LazySlots<FilterBoxes> static_boxes, movable_boxes, probe_boxes;
  // Per link: the convex hulls of its collision shapes (its sphere model's)
  // as parts, for hullsApart, and a ball around its geometry (link frame),
  // for self pairs; at first use, sized in the constructor.
  LazySlots<std::vector<ConvexPart>> link_hulls;
  const std::vector<ConvexPart>& linkHull(int i) const {
    return link_hulls.get(i, [&] {
      auto parts = std::make_shared<std::vector<ConvexPart>>();
      for (const TriangleMesh& hull : linkModel(i).hull_meshes) parts->push_back(makePart(hull));
      return std::shared_ptr<const std::vector<ConvexPart>>(std::move(parts));
    });
  }
  struct Ball {
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    double radius = -1.0;  // negative: no geometry
  };
  LazySlots<Ball> link_balls;
  const Ball& linkBall(int i) const {
    return link_balls.get(i, [&] {
      auto ball = std::make_shared<Ball>();
      const std::vector<Eigen::Vector3d>& v = link_meshes[i].vertices;
      if (v.empty()) return std::shared_ptr<const Ball>(std::move(ball));
      Eigen::AlignedBox3d box;
      for (const auto& p : v) box.extend(p);
      ball->center = box.center();
      double r2 = 0.0;
      for (const auto& p : v) r2 = std::max(r2, (p - ball->center).squaredNorm());
      ball->radius = std::sqrt(r2) + 1e-9;
      return std::shared_ptr<const Ball>(std::move(ball));
    });
  }
  // In a world without padding: link i's hulls (at X_WL) miss every part of
  // `other` (convex volumes at X_WO; both exact, MPR), so that the link,
  // which lies in their union, neither meets nor touches the other body. One
  // MPR test where the exact pair test makes one per cover piece or per
  // triangle of the link. False when it cannot tell (padding, a padded
  // body, another body not made of convex volumes) or when the exact test
  // is that one test already (a link made of convex volumes).
  bool hullsApart(int i, const Pose& X_WL, const Body& link, const Body& other,
                  const Pose& X_WO) const {
    if (padding > 0.0 || link.padded() || other.padded() || !other.volumes() || link.volumes())
      return false;
    const std::vector<ConvexPart>& hull = linkHull(i);
    return !hull.empty() &&
           !somePartsMeet(hull, X_WL, other.parts().data(), other.parts().size(), X_WO);
  }

  const LinkSphereModel& linkModel(int i) const {
    return link_models.get(i, [&] {
      std::vector<TriangleMesh> shapes;
      for (const Shape& shape : scene->robot_model.link(i).collision)
        shapes.push_back(shape.toMesh());
      const bool given = static_cast<std::size_t>(i) < given_link_spheres.size() &&
                         !given_link_spheres[i].spheres.empty();
      return sharedLinkSphereModel(shapes, given ? &given_link_spheres[i] : nullptr);
    });
  }

  // Boxes around what the exact test looks at: a body made of convex parts
  // (volumes) as one box per part; any other body as clusters of its
  // triangles (the exact test sees its surface: FCL, triangle parts, and
  // nesting tests of its vertices).
  static std::unique_ptr<FilterBoxes> boxesOfBody(const Body& body) {
    if (!body.parts().empty() && !body.surfaceParts()) {
      std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
      for (const ConvexPart& p : body.parts()) boxes.emplace_back(p.box_c, p.box_h);
      return std::make_unique<FilterBoxes>(filterBoxesOf(boxes));
    }
    const Bvh& bvh = static_cast<const Bvh&>(*body.collisionGeometry());
    std::vector<Eigen::Vector3d> vertices(bvh.vertices, bvh.vertices + bvh.num_vertices);
    std::vector<int> triangles;
    triangles.reserve(3 * static_cast<std::size_t>(bvh.num_tris));
    for (int t = 0; t < bvh.num_tris; ++t)
      for (int k = 0; k < 3; ++k) triangles.push_back(static_cast<int>(bvh.tri_indices[t][k]));
    return std::make_unique<FilterBoxes>(
        filterBoxesOfTriangles(vertices.data(), triangles.data(), bvh.num_tris));
  }

  const FilterBoxes& boxesOf(const Probe& b) const {
    const LazySlots<FilterBoxes>* slots = &static_boxes;
    if (b.ref.kind == BodyRef::Kind::Movable) {
      // A probe differs from the movable's own body only when it is
      // padded (buildProbes); movables never are.
      slots = b.body->padded() ? &probe_boxes : &movable_boxes;
    }
    return slots->get(b.ref.index, [&] { return boxesOfBody(*b.body); });
  }

  // Before the exact test of a forbidden pair: true when `a` is a robot link,
  // `b` a static or a movable (stored, queried or held), and the filter
  // proves them apart by more than the pair test looks (a padded link: its
  // hulls grown by a cube of half-size padding, inside the hulls grown by
  // sqrt(3) padding; any other: the separation test at padding).
  bool sphereClear(const Probe& a, const Probe& b, Scratch& s) const {
    if (!sphere_filter || a.ref.kind != BodyRef::Kind::RobotLink ||
        b.ref.kind == BodyRef::Kind::RobotLink)
      return false;
    // Not where the exact test is the convex fast path (MPR on padded convex
    // parts, about as cheap as the filter): measured no gain there.
    if (convex_fast_path && (a.body->padded() || b.body->padded()) && !a.body->parts().empty() &&
        !b.body->parts().empty())
      return false;
    // Only the leaseholder writes these: no read-modify-write needed.
    s.filter_asked.store(s.filter_asked.load(std::memory_order_relaxed) + 1,
                         std::memory_order_relaxed);
    const double reach = a.body->padded() ? std::sqrt(3.0) * padding : padding;
    const bool clear =
        sphereFilterClear(linkModel(a.ref.index), *a.X, boxesOf(b), *b.X, reach, s.filter) ||
        hullsApart(a.ref.index, *a.X, *a.body, *b.body, *b.X);
    s.filter_cleared.store(s.filter_cleared.load(std::memory_order_relaxed) + clear,
                           std::memory_order_relaxed);
    return clear;
  }

  struct TreeQuery {
    const Impl* impl;
    Probe probe;
    const AllowedCollisions* acm;
    Query* query;
    bool stopped = false;
  };

  const Solid& solidOf(const BodyRef& b) const {
    switch (b.kind) {
      case BodyRef::Kind::RobotLink:
        return link_solids[b.index];
      case BodyRef::Kind::Static:
        return staticSolid(b.index);
      case BodyRef::Kind::Movable:
        break;
    }
    return movable_solids[b.index];
  }

  // The pair as the allowed-collision entry v says: ignored; an allowed
  // contact (exact pieces, overlap measured against v); or forbidden (the
  // padded test). Records a violation; true when the query can stop.
  bool testPair(float v, const Probe& a, const Probe& b, Query& q) const {
    if (AllowedCollisions::ignored(v)) return false;
    if (AllowedCollisions::forbidden(v)) {
      // Link-link pairs by their surfaces, as the self-collision matrix was
      // sampled (unless a side is padded).
      const bool self =
          a.ref.kind == BodyRef::Kind::RobotLink && b.ref.kind == BodyRef::Kind::RobotLink;
      return aabbNear(a.body->box(), b.body->box(), padding) && !sphereClear(a, b, *q.scratch) &&
             pairCollides(*a.body, *b.body, !self) && q.record(a.ref, b.ref);
    }
    if (!aabbNear(a.body->box(), b.body->box(), padding)) return false;
    // A padded (planning) world does not look for one body wholly inside
    // another: what it checks moves in steps shorter than any body, from
    // outside (an approach starts the padding away), so a surface is crossed
    // and found first. An exact world (a validator) does.
    const double depth = solidsOverlap(*a.solid, *a.X, *b.solid, *b.X, padding <= 0.0);
    return depth > static_cast<double>(v) + 1e-9 && q.record(a.ref, b.ref, depth);
  }

  // Narrowphase for two bodies whose AABBs are already known to be near.
  // Boolean overlap first; with padding, a separation distance that FCL prunes
  // at `padding` (its result starts there), never a penetration depth.
  // `volumes`: in a test without padding, bodies made of convex parts count
  // by their volume (off: by their surface, as FCL's test; a padded side is
  // a volume either way).
  bool pairCollides(const Body& a, const Body& b, bool volumes = true) const {
    const bool boolean = a.padded() || b.padded() || (volumes && padding <= 0.0);
    // A boolean test of convex parts is a volume test: MPR decides it (a part
    // inside another meets it) without the BVH traversal.
    if (convex_fast_path && boolean && !a.parts().empty() && !b.parts().empty()) {
      if (somePartsMeet(a.parts(), a.getTransform(), b.parts().data(), b.parts().size(),
                        b.getTransform()))
        return true;
      // Triangles stand for a surface: a body inside the other's padded hull
      // crosses none (as in the FCL path below).
      if (a.surfaceParts() || b.surfaceParts()) return nestedInHull(a, b) || nestedInHull(b, a);
      return false;
    }
    // Covers clear of each other: no crossing, and (covers grown by the
    // padding) no distance below it. A padded body's cover is its volume,
    // so a body it swallows meets it.
    if (convex_fast_path && coversApart(a, b, a.padded() || b.padded() ? 0.0 : padding))
      return false;
    // A boolean test of a mesh against convex volumes: its triangles (down
    // their box tree) against them. A mesh that meets a volume without
    // crossing its surface lies inside it: a collision too. Only for meshes
    // of up to kMaxTreeTriangles: a volume's box over a dense mesh (a
    // 40,000-triangle hand beside a can) would hand MPR thousands of
    // triangles; those go by their surfaces and holdsAPart below.
    if (convex_fast_path && boolean) {
      if (smallTree(a) && b.volumes()) return meshMeetsVolumes(a, b);
      if (smallTree(b) && a.volumes()) return meshMeetsVolumes(b, a);
    }
    if (surfacesCross(a, b)) return true;
    // Without a crossing, a body made of convex volumes meets the other only
    // by holding a connected part of it whole (nestedInHull for a padded one).
    if (convex_fast_path && boolean &&
        ((!b.padded() && b.volumes() && holdsAPart(b, a)) ||
         (!a.padded() && a.volumes() && holdsAPart(a, b))))
      return true;
    // An inflated convex part can swallow the other body whole: volumes
    // overlap, surfaces do not cross. With no crossing, every connected part
    // of the other body is entirely inside or outside each hull, so one vertex
    // per part decides.
    if (a.padded() || b.padded()) return nestedInHull(a, b) || nestedInHull(b, a);
    if (padding <= 0.0) return false;
    a.ensureBvh();
    b.ensureBvh();
    fcl::DistanceResultd dist(padding);
    fcl::distance(&a, &b, distance_request, dist);
    return dist.min_distance < padding;
  }

  // Does a triangle of one body cross one of the other? Down both triangle
  // trees (no BVH to build: FCL's for a 40,000-triangle hand takes 150 ms);
  // FCL's BVH test without the convex fast path (--fcl-only).
  bool surfacesCross(const Body& a, const Body& b) const {
    if (convex_fast_path)
      return treesIntersect(a.triangleTree(), a.getTransform(), b.triangleTree(), b.getTransform());
    a.ensureBvh();
    b.ensureBvh();
    collision_result.clear();
    fcl::collide(&a, &b, collision_request, collision_result);
    return collision_result.isCollision();
  }

  static bool smallTree(const Body& b) { return b.triangleCount() <= kMaxTreeTriangles; }

  static bool meshMeetsVolumes(const Body& mesh, const Body& solid) {
    for (const ConvexPart& part : solid.parts())
      if (treeMeetsPart(mesh.triangleTree(), mesh.getTransform(), part, solid.getTransform()))
        return true;
    return false;
  }

  // No piece of a cover of `a` meets one of a cover of `b`, the covers'
  // margins adding up to at least `gap` (the tightest such pair of covers).
  static bool coversApart(const Body& a, const Body& b, double gap) {
    for (const Body::Cover& ca : a.covers())
      for (const Body::Cover& cb : b.covers())
        if (ca.margin + cb.margin >= gap)
          return !somePartsMeet(*ca.pieces, a.getTransform(), cb.pieces->data(), cb.pieces->size(),
                                b.getTransform());
    return false;
  }

  // Does one of the convex volumes of `solid` hold a vertex of one of the
  // connected parts of `other` (MPR of the point against each part)?
  static bool holdsAPart(const Body& solid, const Body& other) {
    for (const Eigen::Vector3d& p_O : other.representatives()) {
      const Eigen::Vector3d p_W = other.getTransform() * p_O;
      const ConvexPart point = makePart({p_W});
      const Pose identity = Pose::Identity();
      for (const ConvexPart& part : solid.parts())
        if (partsMpr(part, solid.getTransform(), point, identity)) return true;
    }
    return false;
  }

  static bool nestedInHull(const Body& hull, const Body& other) {
    if (!hull.padded()) return false;
    const Pose X_HO = hull.getTransform().inverse() * other.getTransform();
    for (const auto& p_O : other.representatives()) {
      if (hull.insideHull(X_HO * p_O)) return true;
    }
    return false;
  }

  static bool treeCallback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto* tq = static_cast<TreeQuery*>(data);
    const Body* other = static_cast<const Body*>((o1 == tq->probe.body) ? o2 : o1);
    const int s = static_cast<int>(reinterpret_cast<std::intptr_t>(other->getUserData()));
    const BodyRef ref{BodyRef::Kind::Static, s};
    const float v = tq->acm->get(tq->probe.ref, ref);
    if (AllowedCollisions::ignored(v)) return false;
    if (AllowedCollisions::forbidden(v)) {
      if (tq->impl->sphereClear(tq->probe, {other, ref, nullptr, &tq->impl->scene->statics[s].X_WO},
                                *tq->query->scratch))
        return false;
      if (!tq->impl->pairCollides(*tq->probe.body, *other)) return false;
      tq->stopped = tq->query->record(tq->probe.ref, ref);
      return tq->stopped;
    }
    const Probe sp{other, ref, &tq->impl->staticSolid(s), &tq->impl->scene->statics[s].X_WO};
    tq->stopped = tq->impl->testPair(v, tq->probe, sp, *tq->query);
    return tq->stopped;
  }

  // `probe` vs every static; true when the query can stop.
  bool againstStatics(const Probe& probe, const AllowedCollisions& acm, Query& q) const {
    if (!static_tree || static_tree->empty()) return false;
    TreeQuery tq{this, probe, &acm, &q};
    static_tree->collide(const_cast<Body*>(probe.body), &tq, &Impl::treeCallback);
    return tq.stopped;
  }

  // Robot links: every shape tessellated and merged into one BVH per link, so
  // all narrowphase work is mesh-mesh (exact triangle tests and distances;
  // FCL 0.7's primitive-mesh paths go through GJK). With padding, links made
  // of primitives only are built padded (see paddedShape).
  void buildLinks() {
    const RobotModel& robot = scene->robot_model;
    links.clear();
    links.resize(robot.numLinks());
    self_links.clear();
    self_links.resize(robot.numLinks());
    link_bodies.clear();
    for (int i = 0; i < robot.numLinks(); ++i) {
      const Link& link = robot.link(i);
      // Primitives, and meshes close to their convex hull (a real arm's
      // collision meshes), are padded as hulls: conservative, and boolean.
      bool primitives = inflate_primitives && padding > 0.0;
      const std::vector<std::string>& gripper = scene->robot.gripper_links;
      const bool gripper_link =
          std::find(gripper.begin(), gripper.end(), link.name) != gripper.end();
      for (const Shape& shape : link.collision) primitives &= nearlyConvex(shape, gripper_link);
      TriangleMesh mesh;
      std::vector<std::vector<Eigen::Vector4d>> hulls;
      std::vector<ConvexPart> parts;
      // Per shape its hull (padded: its vertices grown are the shape's grown,
      // fewer; a scanned mesh of 40,000 vertices has a hull of a few hundred).
      std::vector<std::shared_ptr<const TriangleMesh>> shape_hulls;
      for (const Shape& shape : link.collision) {
        if (primitives) {
          shape_hulls.push_back(sharedHull(shape.toMesh()));
          const TriangleMesh hull = paddedPoints(shape_hulls.back()->vertices, padding);
          hulls.push_back(hullPlanes(hull));
          parts.push_back(grownPart(makePart(*shape_hulls.back()), padding));
          mesh.append(hull);
        } else {
          mesh.append(shape.toMesh());
        }
      }
      if (mesh.empty()) continue;
      links[i] = std::make_unique<Body>(bvhOf(mesh), primitives);
      if (primitives) {
        links[i]->setHulls(std::move(hulls));
        links[i]->setParts(std::move(parts));
      } else {
        setBodyParts(*links[i], mesh);
        // For distance tests at the padding (no side padded): the cover grown.
        if (padding > 0.0 && !links[i]->volumes())
          links[i]->addCover({grownCover(*links[i]->covers().front().pieces, padding), padding});
      }
      links[i]->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
      link_bodies.push_back(i);
      if (primitives) {
        // For link-link pairs, where both sides would be padded: half each.
        TriangleMesh half_mesh;
        std::vector<std::vector<Eigen::Vector4d>> half_hulls;
        std::vector<ConvexPart> half_parts;
        for (const auto& shape_hull : shape_hulls) {
          const TriangleMesh hull = paddedPoints(shape_hull->vertices, 0.5 * padding);
          half_hulls.push_back(hullPlanes(hull));
          half_parts.push_back(grownPart(makePart(*shape_hull), 0.5 * padding));
          half_mesh.append(hull);
        }
        self_links[i] = std::make_unique<Body>(bvhOf(half_mesh), true);
        self_links[i]->setHulls(std::move(half_hulls));
        self_links[i]->setParts(std::move(half_parts));
      }
    }
  }

  // Statics whose (padded) box meets the link's reachable box, per link.
  void cull() {
    const RobotModel& robot = scene->robot_model;
    std::vector<std::vector<Eigen::Vector3d>> points(robot.numLinks());
    for (int i : link_bodies) {
      const Bvh& bvh = static_cast<const Bvh&>(*links[i]->collisionGeometry());
      points[i].assign(bvh.vertices, bvh.vertices + bvh.num_vertices);
    }
    const std::vector<Eigen::AlignedBox3d> reach = reachableBoxes(robot, points);
    link_statics.assign(robot.numLinks(), {});
    for (int i : link_bodies) {
      for (std::size_t s = 0; s < statics.size(); ++s) {
        if (!statics[s]) continue;
        const fcl::AABBd& b = statics[s]->getAABB();
        // The static's box already carries the padding (rebuildStaticTree), and
        // a padded link's hull its own: overlap of the two is necessary for a
        // collision (the margin only absorbs rounding).
        const Eigen::Vector3d lo = reach[i].min().array() - 1e-9;
        const Eigen::Vector3d hi = reach[i].max().array() + 1e-9;
        if ((b.min_.array() <= hi.array()).all() && (lo.array() <= b.max_.array()).all())
          link_statics[i].push_back(static_cast<int>(s));
      }
    }
    link_static_boxes.assign(robot.numLinks(), {});
    for (int i : link_bodies) {
      StaticBoxes& sb = link_static_boxes[i];
      for (int s : link_statics[i]) {
        const fcl::AABBd& b = statics[s]->getAABB();
        for (int k = 0; k < 3; ++k) {
          sb.lo[k].push_back(b.min_[k]);
          sb.hi_padded[k].push_back(b.max_[k] + padding);
        }
      }
    }
    culled = true;
  }

  // Link i vs the statics it can reach; true when the query can stop.
  bool linkAgainstStatics(const Probe& link, const AllowedCollisions& acm, Query& q) const {
    if (!culled) return againstStatics(link, acm, q);
    const int i = link.ref.index;
    const std::vector<int>& candidates = link_statics[i];
    const int n = static_cast<int>(candidates.size());
    if (!sphere_filter) {  // the plain pair loop (the cross-check's reference)
      for (int s : candidates) {
        const BodyRef ref{BodyRef::Kind::Static, s};
        const Probe sp{statics[s].get(), ref, &staticSolid(s), &scene->statics[s].X_WO};
        if (testPair(acm.get(link.ref, ref), link, sp, q)) return true;
      }
      return false;
    }
    // Boxes first, in one pass (aabbNear for every candidate: a pair whose
    // boxes are apart is no collision and no contact, whatever its entry).
    const StaticBoxes& sb = link_static_boxes[i];
    const fcl::AABBd& box = link.body->box();
    std::vector<unsigned char>& near = q.scratch->near;
    near.resize(static_cast<std::size_t>(n));
    {
      // Locals and restrict pointers: a branch-free loop with no reloads.
      unsigned char* __restrict out = near.data();
      const double *__restrict lo0 = sb.lo[0].data(), *__restrict lo1 = sb.lo[1].data(),
                               *__restrict lo2 = sb.lo[2].data();
      const double *__restrict hi0 = sb.hi_padded[0].data(),
                               *__restrict hi1 = sb.hi_padded[1].data(),
                               *__restrict hi2 = sb.hi_padded[2].data();
      const double min0 = box.min_[0], min1 = box.min_[1], min2 = box.min_[2];
      const double max0 = box.max_[0] + padding, max1 = box.max_[1] + padding,
                   max2 = box.max_[2] + padding;
      unsigned char any = 0;
      for (int j = 0; j < n; ++j) {
        const unsigned char v = (min0 <= hi0[j]) & (lo0[j] <= max0) & (min1 <= hi1[j]) &
                                (lo1[j] <= max1) & (min2 <= hi2[j]) & (lo2[j] <= max2);
        out[j] = v;
        any |= v;
      }
      if (!any) return false;
    }
    for (int j = 0; j < n; ++j) {
      if (!near[j]) continue;
      const int s = candidates[j];
      const BodyRef ref{BodyRef::Kind::Static, s};
      const Probe sp{statics[s].get(), ref, &staticSolid(s), &scene->statics[s].X_WO};
      if (testPair(acm.get(link.ref, ref), link, sp, q)) return true;
    }
    return false;
  }

  // Bodies for movables at queried or carried poses. With inflated
  // primitives a convex object is inflated there too (boolean checks, no
  // distances); the copy at its stored pose stays exact.
  void buildProbes() {
    for (std::size_t i = 0; i < movables.size(); ++i) {
      probes[i].reset();
      if (!movables[i]) continue;
      const TriangleMesh& mesh = scene->movables[i].mesh;
      // A body without parts is known to be non-convex (setBodyParts).
      const bool may_be_convex =
          inflate_primitives && padding > 0.0 && !movables[i]->parts().empty();
      const TriangleMesh hull = may_be_convex ? *sharedHull(mesh) : TriangleMesh();
      if (!hull.empty() && isConvex(mesh, hull)) {
        const TriangleMesh padded = paddedPoints(hull.vertices, padding);
        probes[i] = std::make_unique<Body>(bvhOf(padded), /*padded=*/true);
        probes[i]->setHulls({hullPlanes(padded)});
        probes[i]->setParts({grownPart(makePart(hull), padding)});
      } else {
        probes[i] = std::make_unique<Body>(*movables[i]);  // its geometry, posed per query
      }
    }
  }

  void rebuildStaticTree() {
    static_tree = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    std::vector<fcl::CollisionObjectd*> objects;
    for (std::size_t i = 0; i < statics.size(); ++i) {
      if (!statics[i]) continue;
      // The tree's leaf boxes carry the padding, so the broadphase only hands
      // over pairs whose AABBs come within `padding`.
      statics[i]->setPose(scene->statics[i].X_WO, padding);
      objects.push_back(statics[i].get());
    }
    static_tree->registerObjects(objects);
    static_tree->setup();
  }
};

CollisionWorld::CollisionWorld(const Scene& scene, double padding, bool inflate_primitives,
                               SelfCollisionUse use)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.inflate_primitives = inflate_primitives;
  w.scene = &scene;
  if (!(padding >= 0.0) || !std::isfinite(padding)) {
    throw std::invalid_argument("CollisionWorld: padding must be finite and >= 0, got " +
                                std::to_string(padding));
  }
  w.padding = padding;
  w.collision_request = fcl::CollisionRequestd(1, false);
  w.distance_request = fcl::DistanceRequestd(false, false);

  const RobotModel& robot = scene.robot_model;

  w.buildLinks();

  w.statics.resize(scene.statics.size());
  for (std::size_t i = 0; i < scene.statics.size(); ++i) {
    if (scene.statics[i].mesh.empty()) continue;
    w.statics[i] = std::make_unique<Body>(bvhOf(scene.statics[i].mesh));
    setBodyParts(*w.statics[i], scene.statics[i].mesh);
    w.statics[i]->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
  }
  w.rebuildStaticTree();

  w.movables.resize(scene.movables.size());
  w.probes.resize(scene.movables.size());
  w.poses.resize(scene.movables.size());
  for (std::size_t i = 0; i < scene.movables.size(); ++i) {
    w.poses[i] = scene.movables[i].X_WO;
    if (scene.movables[i].mesh.empty()) continue;
    auto bvh = bvhOf(scene.movables[i].mesh);
    w.movables[i] = std::make_unique<Body>(bvh);
    setBodyParts(*w.movables[i], scene.movables[i].mesh);
    w.movables[i]->setPose(w.poses[i]);
  }
  w.buildProbes();

  // The scene's standing entries; self-collision pairs it ignores are never
  // checked (a query's matrix cannot bring them back).
  w.acm = AllowedCollisions::fromScene(scene, use);
  for (std::size_t x = 0; x < w.link_bodies.size(); ++x) {
    for (std::size_t y = x + 1; y < w.link_bodies.size(); ++y) {
      const int a = w.link_bodies[x], b = w.link_bodies[y];
      if (AllowedCollisions::ignored(
              w.acm.get({BodyRef::Kind::RobotLink, a}, {BodyRef::Kind::RobotLink, b})))
        continue;
      w.self_pairs.emplace_back(a, b);
    }
  }
  // Exact pieces for depths: the hull of each link shape, each object's solid.
  // A link's solid: its shapes' convex parts, or its triangles when a shape
  // is not a union of convex parts (then a point can be tested inside it).
  w.link_meshes.resize(robot.numLinks());
  w.link_solids.resize(robot.numLinks());
  for (int i = 0; i < robot.numLinks(); ++i) {
    for (const Shape& shape : robot.link(i).collision) w.link_meshes[i].append(shape.toMesh());
    if (!w.link_meshes[i].empty()) w.link_solids[i] = makeSolid(w.link_meshes[i]);
  }
  w.movable_solids.reserve(scene.movables.size());
  for (const auto& m : scene.movables) w.movable_solids.push_back(makeSolid(m.mesh));
  w.static_solids.reset(scene.statics.size());
  w.link_models.reset(w.links.size());
  w.link_hulls.reset(w.links.size());
  w.link_balls.reset(w.links.size());
  w.static_boxes.reset(w.statics.size());
  w.movable_boxes.reset(w.movables.size());
  w.probe_boxes.reset(w.probes.size());
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

const Scene& CollisionWorld::scene() const { return *impl_->scene; }

void CollisionWorld::setPadding(double padding) {
  if (!(padding >= 0.0) || !std::isfinite(padding)) {
    throw std::invalid_argument(
        "CollisionWorld::setPadding: padding must be finite and >= 0, got " +
        std::to_string(padding));
  }
  if (padding == impl_->padding) return;
  impl_->padding = padding;
  impl_->buildLinks();
  impl_->buildProbes();
  impl_->probe_boxes.reset(impl_->probes.size());  // the probes were rebuilt (sphere filter)
  ++impl_->generation;                             // and the links: scratch copies are stale
  impl_->rebuildStaticTree();
  if (impl_->culled) impl_->cull();
}

void CollisionWorld::cullUnreachableStatics() { impl_->cull(); }

std::vector<TriangleTreeEntry> CollisionWorld::triangleTreeLayouts(
    std::size_t min_triangles) const {
  std::vector<TriangleTreeEntry> out;
  std::vector<const LazyBvh*> done;
  for (const auto* bodies :
       {&impl_->links, &impl_->self_links, &impl_->statics, &impl_->movables, &impl_->probes})
    for (const auto& b : *bodies) {
      if (!b) continue;
      LazyBvh& m = b->model();
      if (m.mesh.triangles.size() < min_triangles ||
          std::find(done.begin(), done.end(), &m) != done.end())
        continue;
      done.push_back(&m);
      out.push_back(
          {meshHash(m.mesh), m.mesh.vertices.size(), m.mesh.triangles.size(), layoutOf(m.tree())});
    }
  return out;
}

void preloadTriangleTrees(std::vector<TriangleTreeEntry> entries) {
  TreeRegistry& r = treeRegistry();
  std::vector<std::shared_ptr<const TriangleTreeEntry>> shared;
  shared.reserve(entries.size());
  for (TriangleTreeEntry& e : entries)
    shared.push_back(std::make_shared<const TriangleTreeEntry>(std::move(e)));
  std::lock_guard<std::mutex> lock(r.mutex);
  r.entries = std::move(shared);
}

std::uint64_t triangleTreesBuilt() { return treeRegistry().built.load(std::memory_order_relaxed); }

void CollisionWorld::setSphereFilter(bool on) { impl_->sphere_filter = on; }

void CollisionWorld::setLinkHullSpheres(const std::vector<SphereCover>& per_link) {
  const int n = impl_->scene->robot_model.numLinks();
  if (!per_link.empty() && static_cast<int>(per_link.size()) != n)
    throw std::invalid_argument(
        "CollisionWorld::setLinkHullSpheres: expected one cover per link (" + std::to_string(n) +
        "), got " + std::to_string(per_link.size()));
  impl_->given_link_spheres = per_link;
  impl_->link_models.reset(impl_->links.size());
}

std::pair<long long, long long> CollisionWorld::sphereFilterCounts() const {
  const Impl& w = *impl_;
  std::pair<long long, long long> n{0, 0};
  const auto add = [&n](const Impl::Scratch& s) {
    n.first += s.filter_asked.load(std::memory_order_relaxed);
    n.second += s.filter_cleared.load(std::memory_order_relaxed);
  };
  add(*w.primary);
  std::lock_guard<std::mutex> lock(w.pool_mutex);
  for (const auto& s : w.pool) add(*s);
  return n;
}

void CollisionWorld::setConvexFastPath(bool on) { impl_->convex_fast_path = on; }

double CollisionWorld::padding() const { return impl_->padding; }

void CollisionWorld::setObjectPose(int movable, const Pose& X_WO) {
  checkMovable(*impl_->scene, movable, "setObjectPose");
  impl_->poses[movable] = X_WO;
  if (impl_->movables[movable]) impl_->movables[movable]->setPose(X_WO);
}

const Pose& CollisionWorld::objectPose(int movable) const {
  checkMovable(*impl_->scene, movable, "objectPose");
  return impl_->poses[movable];
}

void CollisionWorld::resetObjectPoses() {
  for (std::size_t i = 0; i < impl_->poses.size(); ++i) {
    setObjectPose(static_cast<int>(i), impl_->scene->movables[i].X_WO);
  }
}

namespace {

void checkObjectPoses(const Scene& scene, const ObjectPoses& poses, const char* what) {
  for (const auto& mp : poses) checkMovable(scene, mp.first, what);
}

}  // namespace

bool CollisionWorld::robotInCollision(const Eigen::VectorXd& q, const RobotQuery& query,
                                      CollisionReport* report) const {
  checkObjectPoses(*impl_->scene, query.object_poses, "robotInCollision (object_poses)");
  const Impl::Lease lease(*impl_, query.object_poses);
  Impl::Scratch& s = lease.scratch();
  impl_->scene->robot_model.forwardKinematics(q, s.X_WL);
  return robotInCollision(s, s.X_WL, query, report);
}

bool CollisionWorld::robotInCollision(const std::vector<Pose>& X_WL, const RobotQuery& query,
                                      CollisionReport* report) const {
  checkObjectPoses(*impl_->scene, query.object_poses, "robotInCollision (object_poses)");
  const Impl::Lease lease(*impl_, query.object_poses);
  return robotInCollision(lease.scratch(), X_WL, query, report);
}

bool CollisionWorld::robotInCollision(Impl::Scratch& s, const std::vector<Pose>& X_WL,
                                      const RobotQuery& query, CollisionReport* report) const {
  const Impl& w = *impl_;
  if (report) report->clear();
  const int num_movables = static_cast<int>(w.movables.size());
  for (int m : query.movables)
    if (m < 0 || m >= num_movables) checkMovable(*w.scene, m, "robotInCollision");
  if (query.held >= 0) checkMovable(*w.scene, query.held, "robotInCollision (held)");
  if (static_cast<int>(X_WL.size()) != w.scene->robot_model.numLinks())
    throw std::invalid_argument("CollisionWorld::robotInCollision: expected one pose per link");
  const AllowedCollisions& acm = query.allowed ? *query.allowed : w.acm;
  // The links' boxes and their union: a movable far from the union is far
  // from every link.
  if (query.links && query.links->size() != X_WL.size())
    throw std::invalid_argument(
        "CollisionWorld::robotInCollision: the link mask needs one entry per link");
  const auto masked = [&](int i) {
    return query.links && !(*query.links)[static_cast<std::size_t>(i)];
  };
  fcl::AABBd robot_box;  // starts empty (the links tested against movables)
  for (int i : w.link_bodies) {
    Body& link = *s.links[i];
    link.setPose(X_WL[i]);
    if (!masked(i)) robot_box += link.box();
  }

  Impl::Query state{report, query.all_contacts, false, &s};
  const auto linkProbe = [&](int i) {
    return Impl::Probe{
        s.links[i].get(), {BodyRef::Kind::RobotLink, i}, &w.link_solids[i], &X_WL[i]};
  };
  const auto movableProbe = [&](int m) {
    return Impl::Probe{w.movableBody(s, m),
                       {BodyRef::Kind::Movable, m},
                       &w.movable_solids[m],
                       w.movablePose(s, m)};
  };

  if (query.statics) {
    for (int i : w.link_bodies) {
      if (masked(i)) continue;
      if (w.linkAgainstStatics(linkProbe(i), acm, state)) return true;
    }
  }

  for (int m : query.movables) {
    // The held object's stored pose is meaningless while it is carried.
    if (m == query.held || !w.movables[m]) continue;
    if (!aabbNear(robot_box, w.movableBody(s, m)->box(), w.padding)) continue;
    const Impl::Probe obj = movableProbe(m);
    for (int i : w.link_bodies) {
      if (masked(i)) continue;
      if (w.testPair(acm.get({BodyRef::Kind::RobotLink, i}, obj.ref), linkProbe(i), obj, state))
        return true;
    }
  }

  if (query.self) {
    // The links' balls first (Impl::linkBall): two balls apart by more than
    // the pair test looks (the sum of what padding adds to either side, or
    // the separation tested) hold links that neither collide nor touch.
    const bool balls = w.sphere_filter && !w.self_pairs.empty();
    if (balls) {
      s.ball.resize(X_WL.size());
      for (int i : w.link_bodies) s.ball[i] = kernels::apply(X_WL[i], w.linkBall(i).center);
    }
    for (const auto& [a, b] : w.self_pairs) {
      if (balls) {
        const double ra = w.linkBall(a).radius, rb = w.linkBall(b).radius;
        const bool padded = s.links[a]->padded() || s.links[b]->padded();
        const double reach = padded ? std::sqrt(3.0) * w.padding : w.padding;
        const double r = ra + rb + reach + kSphereFilterMargin;
        if (ra >= 0.0 && rb >= 0.0 && (s.ball[a] - s.ball[b]).squaredNorm() > r * r) continue;
      }
      Impl::Probe pa = linkProbe(a), pb = linkProbe(b);
      if (s.self_links[a] && s.self_links[b]) {
        s.self_links[a]->setPose(X_WL[a]);
        s.self_links[b]->setPose(X_WL[b]);
        pa.body = s.self_links[a].get();
        pb.body = s.self_links[b].get();
      }
      if (w.testPair(acm.get(pa.ref, pb.ref), pa, pb, state)) return true;
    }
  }

  if (query.held >= 0 && s.probes[query.held]) {
    const int h = query.held;
    Body& held = *s.probes[h];
    const Pose X_WH = X_WL[w.scene->robot_model.endEffector()] * query.X_EO;
    held.setPose(X_WH);
    const Impl::Probe hp{&held, {BodyRef::Kind::Movable, h}, &w.movable_solids[h], &X_WH};
    if (query.statics && w.againstStatics(hp, acm, state)) return true;
    for (int m : query.movables) {
      if (m == h || !w.movables[m]) continue;
      const Impl::Probe obj = movableProbe(m);
      if (w.testPair(acm.get(hp.ref, obj.ref), hp, obj, state)) return true;
    }
    for (int i : w.link_bodies) {
      if (masked(i)) continue;
      if (w.testPair(acm.get({BodyRef::Kind::RobotLink, i}, hp.ref), linkProbe(i), hp, state))
        return true;
    }
  }
  return state.hit;
}

bool CollisionWorld::objectInCollision(int movable, const Pose& X_WO, const ObjectQuery& query,
                                       CollisionReport* report) const {
  const Impl& w = *impl_;
  if (report) report->clear();
  checkMovable(*w.scene, movable, "objectInCollision");
  for (int m : query.movables) checkMovable(*w.scene, m, "objectInCollision");
  checkObjectPoses(*w.scene, query.object_poses, "objectInCollision (object_poses)");
  if (!w.probes[movable]) return false;
  const AllowedCollisions& acm = query.allowed ? *query.allowed : w.acm;

  const Impl::Lease lease(w, query.object_poses);
  Impl::Scratch& s = lease.scratch();
  Body& probe = *s.probes[movable];
  probe.setPose(X_WO);
  const Impl::Probe self{
      &probe, {BodyRef::Kind::Movable, movable}, &w.movable_solids[movable], &X_WO};
  Impl::Query state{report, query.all_contacts, false, &s};
  if (query.statics && w.againstStatics(self, acm, state)) return true;
  for (int m : query.movables) {
    if (m == movable || !w.movables[m]) continue;
    const Impl::Probe obj{w.movableBody(s, m),
                          {BodyRef::Kind::Movable, m},
                          &w.movable_solids[m],
                          w.movablePose(s, m)};
    if (w.testPair(acm.get(self.ref, obj.ref), self, obj, state)) return true;
  }
  return state.hit;
}

const AllowedCollisions& CollisionWorld::allowed() const { return impl_->acm; }

double CollisionWorld::overlapDepth(const BodyRef& a, const BodyRef& b,
                                    const std::vector<Pose>& X_WL, int held,
                                    const Pose& X_EO) const {
  const Impl& w = *impl_;
  const int ee = w.scene->robot_model.endEffector();
  const auto pose = [&](const BodyRef& r) -> Pose {
    switch (r.kind) {
      case BodyRef::Kind::RobotLink:
        if (r.index < 0 || r.index >= static_cast<int>(X_WL.size()))
          throw std::out_of_range("CollisionWorld::overlapDepth: link index out of range");
        return X_WL[r.index];
      case BodyRef::Kind::Static:
        if (r.index < 0 || r.index >= static_cast<int>(w.scene->statics.size()))
          throw std::out_of_range("CollisionWorld::overlapDepth: static index out of range");
        return w.scene->statics[r.index].X_WO;
      case BodyRef::Kind::Movable:
        checkMovable(*w.scene, r.index, "overlapDepth");
        if (r.index == held) return X_WL.at(ee) * X_EO;
        return w.poses[r.index];
    }
    return Pose::Identity();
  };
  const Pose X_A = pose(a), X_B = pose(b);
  return solidsOverlap(w.solidOf(a), X_A, w.solidOf(b), X_B);
}

std::string CollisionWorld::describe(const BodyRef& body) const {
  const Scene& s = *impl_->scene;
  const int i = body.index;
  switch (body.kind) {
    case BodyRef::Kind::RobotLink:
      if (i >= 0 && i < s.robot_model.numLinks())
        return "link '" + s.robot_model.link(i).name + "'";
      return "link #" + std::to_string(i);
    case BodyRef::Kind::Static:
      if (i >= 0 && i < static_cast<int>(s.statics.size()))
        return "static '" + s.statics[i].name + "'";
      return "static #" + std::to_string(i);
    case BodyRef::Kind::Movable:
      if (i >= 0 && i < static_cast<int>(s.movables.size())) {
        return "movable '" + s.movables[i].name + "'";
      }
      return "movable #" + std::to_string(i);
  }
  return "unknown body";
}

std::string CollisionWorld::describe(const CollisionReport& report) const {
  if (report.pairs.empty()) return "no collision";
  std::string out;
  for (std::size_t i = 0; i < report.pairs.size(); ++i) {
    if (!out.empty()) out += ", ";
    out += describe(report.pairs[i].first) + " vs " + describe(report.pairs[i].second);
    const double d =
        i < report.depths.size() ? report.depths[i] : std::numeric_limits<double>::quiet_NaN();
    if (std::isinf(d)) {
      out += " (one inside the other)";
    } else if (!std::isnan(d)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (overlap %.1f mm)", d * 1000.0);
      out += buf;
    }
  }
  return out;
}

}  // namespace rsc
