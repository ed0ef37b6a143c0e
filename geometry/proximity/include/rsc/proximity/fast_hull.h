#pragma once
// Convex hulls at run time (the collision world's convex parts, bounds and
// padded shapes), by Qhull (Debian's libqhull-r: reentrant, so threads may
// build worlds at once). Floating point, unlike convexHull in hull.h (CGAL's
// exact predicates, for the offline stage): the run-time stage links no CGAL.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "rsc/mesh/mesh.h"

namespace rsc {

// The convex hull of `points`: a closed, outward-oriented, triangulated mesh
// whose vertices are input points. A flat (coplanar, collinear or single
// point) set gets the hull of the set grown by kFastHullFlatPadding along
// every axis instead, a conservative thin solid. Empty for an empty set or a
// non-finite coordinate.
inline constexpr double kFastHullFlatPadding = 1e-6;
TriangleMesh fastConvexHull(const std::vector<Eigen::Vector3d>& points);

// The hull of the vertices the mesh's triangles use.
TriangleMesh fastConvexHull(const TriangleMesh& mesh);

// Every hull fastConvexHull returns is kept for the rest of the process
// under the key of its input (the point count and an XXH3-128 hash of the
// coordinates' bytes), and the same input gets it again without Qhull: the
// many worlds of one scene (exact, padded, near a grasp; one after another)
// hull each shape once. A cache can hand in the hulls of a previous process
// (preloadConvexHulls), so that a fresh start runs no Qhull at all.
struct ConvexHullKey {
  std::uint64_t points = 0;
  std::array<std::uint8_t, 16> hash{};
  friend bool operator<(const ConvexHullKey& a, const ConvexHullKey& b) {
    return a.points != b.points ? a.points < b.points : a.hash < b.hash;
  }
  friend bool operator==(const ConvexHullKey& a, const ConvexHullKey& b) {
    return a.points == b.points && a.hash == b.hash;
  }
};
struct ConvexHullEntry {
  ConvexHullKey key;
  TriangleMesh hull;
};
ConvexHullKey convexHullKey(const std::vector<Eigen::Vector3d>& points);

// Puts hulls into the memo (an entry whose key is there already is skipped).
void preloadConvexHulls(const std::vector<ConvexHullEntry>& entries);

// While alive, every hull fastConvexHull returns (from the memo or from
// Qhull) is also recorded here, each key once, in first-use order: what a
// cache stores for the processes after (rsc-preprocess records the hulls of
// the worlds rsc-plan will build). One recorder at a time per process.
class ConvexHullRecorder {
 public:
  ConvexHullRecorder();
  ~ConvexHullRecorder();
  ConvexHullRecorder(const ConvexHullRecorder&) = delete;
  ConvexHullRecorder& operator=(const ConvexHullRecorder&) = delete;
  std::vector<ConvexHullEntry> entries() const;
};
// Whether a recorder is alive (then what keeps hull-derived data across
// worlds builds it afresh, so that its hulls are recorded).
bool convexHullRecording();

// How many hulls Qhull computed in this process so far (memo misses), for
// tests that show a start served from the cache.
std::uint64_t convexHullsComputed();

}  // namespace rsc
