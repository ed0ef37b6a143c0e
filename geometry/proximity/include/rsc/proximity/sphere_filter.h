#pragma once
// The first level of a two-level collision check (issue 26, point 3): sphere
// models of the robot's links against boxes around the other bodies' pieces,
// a sound "certainly free" test run before the exact FCL/MPR pair test of
// CollisionWorld. It never decides "colliding": when it cannot prove a pair
// free the exact test runs, so answers are the exact checker's, padding
// included (test/tool: rsc-bench --spheres, ctest SphereFilterCrossCheck).
//
// The link side. H_1..H_n are the convex hulls of the link's collision
// shapes (Shape::toMesh, link frame). Everything the exact test ever looks at
// for the link lies in the union of H_k grown by `reach`: its surfaces and
// convex parts lie in the H_k; a padded link (hull grown by a cube of
// half-size p) lies in H_k grown by sqrt(3) p; a separation test stops at
// distance p. The model holds spheres S whose union covers the surface of
// every H_k (coverWithSpheres guarantees every point of every triangle), one
// ball B containing every H_k, and the face planes of every H_k.
//
// The other side. The body (a static, a movable at its pose, the held
// object) is replaced by boxes, axis-aligned in its own frame, each a
// connected convex superset of a piece of the body, and whose union contains
// everything the exact test looks at: a convex part's whole volume (so that
// a link inside a padded object or an object inside a link is seen) or, for
// a body the exact test treats as a surface, clusters of its triangles.
//
// The argument, for one box Q and reach r (plus a rounding margin):
// 1. Q farther than radius(B) + r from B's centre: Q misses every H_k grown
//    by r. Free. (Level 1, the bounding sphere.)
// 2. Otherwise every sphere (c, rho) of S with dist(c, Q) > rho + r: every
//    point within r of the surface of some H_k lies within rho + r of some
//    centre, so Q misses the surface of every H_k grown by r. (Level 2.)
//    Spheres cover surfaces only, so this alone does not rule out Q lying
//    inside an H_k (a small object in a hand) or an H_k inside Q (that one
//    is impossible: Q would contain H_k's surface, which meets a sphere).
// 3. Containment: Q is connected and misses the surface of H_k, so Q lies
//    wholly inside H_k or wholly outside it; one point of Q outside H_k (the
//    corner of Q farthest from B's centre outside B, or else outside one of
//    H_k's face planes, tested for every k) decides "outside". For convex
//    H_k, H_k grown by r = H_k plus its surface grown by r, which 2 and 3
//    together miss. Free.
// Any other outcome: the exact test decides. Only pairs the query forbids
// and whose exact test is not the convex fast path (MPR on padded convex
// parts: no cheaper than the filter) are filtered. Allowed contacts (depths
// and nesting measured in the exact solids) and link-link pairs are always
// exact.
//
// SIMD: Eigen arrays (already a dependency, no new package): the spheres are
// stored as structure-of-arrays and the transform into the box's frame and
// the distance tests are array expressions, vectorized by Eigen for the
// target (SSE2 on the default x86-64 build, AVX/AVX-512 with -march flags);
// the scalar path is the same code. The per-pair work is tens of spheres, so
// wider lanes would buy little next to the forward kinematics and the
// exact tests that remain.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/mesh/sphere_cover.h"

namespace rsc {

class RobotModel;

// A link's filter model (link frame).
struct LinkSphereModel {
  Eigen::ArrayXd x, y, z, r;  // the spheres covering the hulls' surfaces
  // The spheres in groups of neighbours (spheres [first[g], first[g + 1])),
  // each group in a ball (centre, radius) holding its spheres: a box far
  // from a group's ball skips its spheres.
  std::vector<int> first;
  std::vector<Eigen::Vector3d> group_center;
  std::vector<double> group_radius;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // the bounding ball B
  double radius = -1.0;                              // negative: no geometry
  // Per hull, its face planes (n, d), n.p <= d inside (n unit), and the
  // hull itself (for an exact test of the hulls where the spheres cannot
  // tell).
  std::vector<std::vector<Eigen::Vector4d>> hulls;
  std::vector<TriangleMesh> hull_meshes;
  bool empty() const { return radius < 0.0; }
};

// The hulls of a link's shapes and a cover of their surfaces (every point of
// every hull triangle in some sphere; `cover` null: computed with
// coverWithSpheres, cubes of a sixth of the hull's radius, shared by every model of the
// same hulls in the process). Throws std::invalid_argument when a given
// cover is visibly not a cover (a hull vertex outside every sphere).
LinkSphereModel makeLinkSphereModel(const std::vector<TriangleMesh>& hulls,
                                    const SphereCover* cover = nullptr);

// The cover of a hull's surface the filter computes when none is given
// (coverWithSpheres, cubes of a sixth of the hull's radius).
SphereCover hullSurfaceCover(const TriangleMesh& hull);

// A hull (closed, outward) and its hullSurfaceCover.
struct HullCover {
  TriangleMesh hull;
  SphereCover cover;
};
// Every distinct hull of a robot's collision shapes (fastConvexHull of
// Shape::toMesh, link frame) with its cover: what rsc-preprocess caches.
std::vector<HullCover> linkHullCovers(const RobotModel& robot);
// Registers covers (e.g. from a cache) for the process, so that models built
// later without a given cover take them instead of computing them. A cover
// that misses one of its hull's vertices is left out. Returns how many were
// taken.
std::size_t preloadHullCovers(std::vector<HullCover> covers);

// The model of a link from its shapes' meshes (link frame): their hulls
// (fastConvexHull) and `cover` or computed covers. Without a cover, shared
// by every model of the same meshes in the process (the planner builds
// several worlds of one scene).
std::shared_ptr<const LinkSphereModel> sharedLinkSphereModel(
    const std::vector<TriangleMesh>& shape_meshes, const SphereCover* cover = nullptr);

// Boxes around a body's pieces (body frame) with a box tree over them.
struct FilterBoxes {
  // The boxes (centre, half-size), structure of arrays.
  Eigen::ArrayXd cx, cy, cz, hx, hy, hz;
  // Tree nodes: box, and either two children (first >= 0) or a range of
  // boxes [begin, end) (first < 0). Node 0 is the root.
  struct Node {
    Eigen::Vector3d c, h;
    int first = -1, second = -1, begin = 0, end = 0;
  };
  std::vector<Node> nodes;
  bool empty() const { return nodes.empty(); }
};

// Boxes (centre, half-size pairs) as given, e.g. around convex parts.
FilterBoxes filterBoxesOf(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes);

// Boxes around clusters of at most `per_box` triangles of a mesh (its
// surface), from the raw arrays of a mesh or BVH.
FilterBoxes filterBoxesOfTriangles(const Eigen::Vector3d* vertices, const int* triangles,
                                   int num_triangles, int per_box = 8);

// Reused buffers of one query (not thread-safe: one per world).
struct SphereFilterScratch {
  Eigen::ArrayXd x, y, z, rr;
  std::vector<int> stack, leaves;
  std::vector<Eigen::Vector3d> group_center;
  std::vector<char> placed;  // per group: its spheres are in x, y, z, rr
};

// Is the link (model at X_WL), grown by `reach`, certainly clear of every
// box of the body at X_WB? False means "unknown": run the exact test.
bool sphereFilterClear(const LinkSphereModel& link, const Pose& X_WL, const FilterBoxes& body,
                       const Pose& X_WB, double reach, SphereFilterScratch& scratch);

// Rounding margin added to every reach (metres): far above the rounding of
// the transforms and of MPR's 1e-10 tolerance, far below any padding.
constexpr double kSphereFilterMargin = 1e-6;

}  // namespace rsc
