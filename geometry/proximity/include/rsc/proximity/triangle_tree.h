#pragma once
// A compact box tree over a mesh's triangles, and the exact surface tests
// built on it: does any triangle of one mesh cross a triangle of another
// (treesIntersect, what FCL's mesh-mesh collide answers), without the cost of
// building FCL's OBBRSS hierarchy (150 ms for a 40,000-triangle scanned hand,
// at every start). The tree is plain arrays, so that a cache can store it.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"

namespace rsc {

// Every node holds the axis-aligned box (centre c, half-sizes h, mesh frame)
// around its triangles; a leaf (count > 0) holds triangles [first, first +
// count) of the tree's order, an inner node (count == 0) its two children at
// nodes first and first + 1. Triangle i has corners corners[3i .. 3i + 2] and
// box (box_c[i], box_h[i]). Node 0 is the root; an empty mesh has no nodes.
struct TriangleTree {
  struct Node {
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), h = Eigen::Vector3d::Zero();
    int first = 0, count = 0;
  };
  std::vector<Node> nodes;
  std::vector<Eigen::Vector3d> corners, box_c, box_h;
  std::vector<int> source;  // per triangle of the tree: its index in the mesh

  int size() const { return static_cast<int>(box_c.size()); }
  const Eigen::Vector3d* triangle(int i) const { return &corners[3 * static_cast<std::size_t>(i)]; }
  // The structure is well formed: children and triangle ranges in bounds,
  // every inner node's children after it (a tree read from a file is checked
  // before use).
  bool wellFormed() const;
};

// At most this many triangles in a leaf.
constexpr int kTreeLeafTriangles = 4;

// Median splits across the longest side of the centroids' box: depth at
// most 31 for any mesh that fits an int.
TriangleTree buildTriangleTree(const TriangleMesh& mesh);

// A tree's shape without its geometry: per tree position the mesh triangle
// there, and per node (first, count). 4 bytes a triangle and 8 a node, what a
// cache stores so that a start rebuilds the tree from the mesh in one pass
// (treeFromLayout) instead of partitioning it again.
struct TriangleTreeLayout {
  std::vector<std::int32_t> order;     // tree position -> mesh triangle
  std::vector<std::int32_t> topology;  // node k: first at 2k, count at 2k + 1
};
TriangleTreeLayout layoutOf(const TriangleTree& tree);

// The tree of `mesh` with `layout`: false (and `out` untouched) unless the
// layout fits the mesh: a permutation of its triangles, a well-formed node
// structure whose leaves hold every position exactly once. Node boxes are
// recomputed bottom-up, so that the tree is buildTriangleTree's exactly.
bool treeFromLayout(const TriangleMesh& mesh, const TriangleTreeLayout& layout, TriangleTree& out);

// Do the triangles (three corners each, one frame) share a point? Exact up
// to rounding for triangles in general position; coplanar ones are tested in
// their plane. Degenerate triangles (zero area) count by their segment or
// point only where the general test sees them.
bool trianglesIntersect(const Eigen::Vector3d* p, const Eigen::Vector3d* q);

// Does a triangle of `a` (at X_WA) share a point with a triangle of `b` (at
// X_WB)? Both trees are walked together: node boxes of b carried into a's
// frame are separated on the six face axes of the two boxes, triangle pairs
// at the leaves by their boxes, then trianglesIntersect. Surfaces only: a
// mesh wholly inside another crosses none of its triangles.
bool treesIntersect(const TriangleTree& a, const Pose& X_WA, const TriangleTree& b,
                    const Pose& X_WB);

}  // namespace rsc
