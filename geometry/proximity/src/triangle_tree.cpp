#include "rsc/proximity/triangle_tree.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace rsc {
namespace {

using V3 = Eigen::Vector3d;

// 2D orientation of c against the directed line a -> b (twice the signed
// area of abc).
double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Is c, collinear with segment ab, on it?
bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

// Do the closed segments ab and cd share a point?
bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double d1 = orient(c, d, a), d2 = orient(c, d, b), d3 = orient(a, b, c),
               d4 = orient(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  return (d1 == 0 && onSegment(c, d, a)) || (d2 == 0 && onSegment(c, d, b)) ||
         (d3 == 0 && onSegment(a, b, c)) || (d4 == 0 && onSegment(a, b, d));
}

// Is p in the closed triangle t (2D, either orientation)?
bool insideTriangle(const Eigen::Vector2d* t, const Eigen::Vector2d& p) {
  const double o0 = orient(t[0], t[1], p), o1 = orient(t[1], t[2], p), o2 = orient(t[2], t[0], p);
  return (o0 >= 0 && o1 >= 0 && o2 >= 0) || (o0 <= 0 && o1 <= 0 && o2 <= 0);
}

// Two triangles in one plane (normal n) share a point: projected onto the
// coordinate plane n is least parallel to, an edge of one crosses an edge of
// the other, or one lies inside the other.
bool coplanarTrianglesIntersect(const V3* p, const V3* q, const V3& n) {
  int drop = 0;
  n.cwiseAbs().maxCoeff(&drop);
  const int i0 = drop == 0 ? 1 : 0, i1 = drop == 2 ? 1 : 2;
  Eigen::Vector2d a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = {p[k][i0], p[k][i1]};
    b[k] = {q[k][i0], q[k][i1]};
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segmentsIntersect(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3])) return true;
  return insideTriangle(b, a[0]) || insideTriangle(a, b[0]);
}

// Signed distances (times |n|) of the corners of t to the plane (n, o);
// those within `tol` of it count as on it.
void planeDistances(const V3* t, const V3& n, const V3& o, double tol, double d[3]) {
  for (int k = 0; k < 3; ++k) {
    d[k] = n.dot(t[k] - o);
    if (std::fabs(d[k]) <= tol) d[k] = 0.0;
  }
}

bool allOneSide(const double d[3]) {
  return (d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0);
}

// The interval that the triangle (coordinates x along the planes' line of
// intersection, signed distances d to the other plane) cuts from that line:
// from the corner alone on its side along its two edges (Moeller 1997).
void lineInterval(const double x[3], const double d[3], double& lo, double& hi) {
  int k;
  if (d[0] * d[1] > 0)
    k = 2;
  else if (d[0] * d[2] > 0)
    k = 1;
  else if (d[1] * d[2] > 0 || d[0] != 0)
    k = 0;
  else if (d[1] != 0)
    k = 1;
  else
    k = 2;
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double t1 = x[k] + (x[i] - x[k]) * d[k] / (d[k] - d[i]);
  const double t2 = x[k] + (x[j] - x[k]) * d[k] / (d[k] - d[j]);
  lo = std::min(t1, t2);
  hi = std::max(t1, t2);
}

// b's box (centre c_B, half-sizes h_B; b's frame) and a's box (c_A, h_A)
// separated on one of the six face axes; R, absR, t carry b's frame into
// a's (absR with a little slack for rounding).
struct BoxPair {
  Eigen::Matrix3d R, absR;
  V3 t;
  bool separated(const V3& c_A, const V3& h_A, const V3& c_B, const V3& h_B) const {
    const V3 d = R * c_B + t - c_A;
    if ((d.cwiseAbs() - h_A - absR * h_B).maxCoeff() > 0.0) return true;
    return ((R.transpose() * d).cwiseAbs() - h_B - absR.transpose() * h_A).maxCoeff() > 0.0;
  }
};

}  // namespace

bool TriangleTree::wellFormed() const {
  const std::size_t n = box_c.size();
  if (box_h.size() != n || corners.size() != 3 * n) return false;
  if (nodes.empty()) return n == 0;
  // Depth-first from the root: every child after its parent (so no cycle),
  // ranges in bounds, depth bounded (the walks' fixed stacks).
  struct Item {
    int node, depth;
  };
  std::vector<Item> todo{{0, 0}};
  while (!todo.empty()) {
    const Item it = todo.back();
    todo.pop_back();
    const Node& node = nodes[static_cast<std::size_t>(it.node)];
    if (it.depth > 48 || !node.c.allFinite() || !node.h.allFinite()) return false;
    if (node.count > 0) {
      if (node.first < 0 || static_cast<std::size_t>(node.first) + node.count > n) return false;
      continue;
    }
    if (node.count < 0 || node.first <= it.node ||
        static_cast<std::size_t>(node.first) + 1 >= nodes.size())
      return false;
    todo.push_back({node.first, it.depth + 1});
    todo.push_back({node.first + 1, it.depth + 1});
  }
  return true;
}

TriangleTree buildTriangleTree(const TriangleMesh& mesh) {
  TriangleTree tree;
  const int n = static_cast<int>(mesh.triangles.size());
  if (n == 0) return tree;
  std::vector<V3> lo(n), hi(n), centroids(n);
  for (int i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const V3 &p = mesh.vertices[t[0]], &q = mesh.vertices[t[1]], &r = mesh.vertices[t[2]];
    lo[i] = p.cwiseMin(q).cwiseMin(r);
    hi[i] = p.cwiseMax(q).cwiseMax(r);
    centroids[i] = (p + q + r) / 3.0;
  }
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  struct Task {
    int node, begin, end;
  };
  // Leaves hold 2 to 4 triangles: at most n / 2 leaves, n nodes.
  tree.nodes.reserve(static_cast<std::size_t>(n) + 1);
  tree.nodes.emplace_back();
  std::vector<Task> tasks{{0, 0, n}};
  while (!tasks.empty()) {
    const Task task = tasks.back();
    tasks.pop_back();
    Eigen::AlignedBox3d box, spread;
    for (int i = task.begin; i < task.end; ++i) {
      box.extend(lo[order[i]]);
      box.extend(hi[order[i]]);
      spread.extend(centroids[order[i]]);
    }
    tree.nodes[task.node].c = box.center();
    tree.nodes[task.node].h = 0.5 * box.sizes();
    const int count = task.end - task.begin;
    int axis = 0;
    spread.sizes().maxCoeff(&axis);
    if (count <= kTreeLeafTriangles || spread.sizes()[axis] <= 0.0) {
      tree.nodes[task.node].first = task.begin;
      tree.nodes[task.node].count = count;
      continue;
    }
    const int mid = task.begin + count / 2;
    std::nth_element(order.begin() + task.begin, order.begin() + mid, order.begin() + task.end,
                     [&](int x, int y) { return centroids[x][axis] < centroids[y][axis]; });
    const int child = static_cast<int>(tree.nodes.size());
    tree.nodes[task.node].first = child;
    tree.nodes.emplace_back();
    tree.nodes.emplace_back();
    tasks.push_back({child + 1, mid, task.end});
    tasks.push_back({child, task.begin, mid});
  }
  tree.corners.reserve(3 * static_cast<std::size_t>(n));
  tree.box_c.reserve(n);
  tree.box_h.reserve(n);
  for (int i : order) {
    for (int k = 0; k < 3; ++k) tree.corners.push_back(mesh.vertices[mesh.triangles[i][k]]);
    tree.box_c.push_back(0.5 * (lo[i] + hi[i]));
    tree.box_h.push_back(0.5 * (hi[i] - lo[i]));
  }
  tree.source = std::move(order);
  return tree;
}

TriangleTreeLayout layoutOf(const TriangleTree& tree) {
  TriangleTreeLayout layout;
  layout.order.assign(tree.source.begin(), tree.source.end());
  layout.topology.reserve(2 * tree.nodes.size());
  for (const TriangleTree::Node& node : tree.nodes) {
    layout.topology.push_back(node.first);
    layout.topology.push_back(node.count);
  }
  return layout;
}

bool treeFromLayout(const TriangleMesh& mesh, const TriangleTreeLayout& layout, TriangleTree& out) {
  const std::size_t n = mesh.triangles.size();
  if (layout.order.size() != n || layout.topology.size() % 2 != 0) return false;
  if ((n == 0) != layout.topology.empty()) return false;
  TriangleTree tree;
  // A permutation of the mesh's triangles.
  std::vector<char> seen(n, 0);
  tree.source.reserve(n);
  for (const std::int32_t t : layout.order) {
    if (t < 0 || static_cast<std::size_t>(t) >= n || seen[t]) return false;
    seen[t] = 1;
    tree.source.push_back(t);
  }
  // Exact corner boxes (min and max round nothing), so that every box below
  // is bit for bit buildTriangleTree's.
  std::vector<V3> lo(n), hi(n);
  tree.corners.reserve(3 * n);
  tree.box_c.reserve(n);
  tree.box_h.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& tri = mesh.triangles[tree.source[i]];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || static_cast<std::size_t>(tri[k]) >= mesh.vertices.size()) return false;
      tree.corners.push_back(mesh.vertices[tri[k]]);
    }
    const V3 &p = mesh.vertices[tri[0]], &q = mesh.vertices[tri[1]], &r = mesh.vertices[tri[2]];
    lo[i] = p.cwiseMin(q).cwiseMin(r);
    hi[i] = p.cwiseMax(q).cwiseMax(r);
    tree.box_c.push_back(0.5 * (lo[i] + hi[i]));
    tree.box_h.push_back(0.5 * (hi[i] - lo[i]));
  }
  const std::size_t m = layout.topology.size() / 2;
  tree.nodes.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    tree.nodes[k].first = layout.topology[2 * k];
    tree.nodes[k].count = layout.topology[2 * k + 1];
  }
  // Structure first (children after parents, ranges in bounds, depth), with
  // zero boxes; then every position in exactly one leaf reached from the root.
  if (!tree.wellFormed()) return false;
  std::vector<int> held(n, 0);
  std::vector<int> todo{0};
  while (!todo.empty()) {
    const TriangleTree::Node& node = tree.nodes[static_cast<std::size_t>(todo.back())];
    todo.pop_back();
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i)
        if (held[i]++) return false;
      continue;
    }
    todo.push_back(node.first);
    todo.push_back(node.first + 1);
  }
  if (std::find(held.begin(), held.end(), 0) != held.end()) return false;
  // Boxes bottom-up (children come after their parent), as exact unions.
  std::vector<Eigen::AlignedBox3d> boxes(m);
  for (std::size_t k = m; k-- > 0;) {
    TriangleTree::Node& node = tree.nodes[k];
    Eigen::AlignedBox3d& box = boxes[k];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        box.extend(lo[i]);
        box.extend(hi[i]);
      }
    } else {
      box.extend(boxes[node.first]);
      box.extend(boxes[node.first + 1]);
    }
    node.c = box.center();
    node.h = 0.5 * box.sizes();
  }
  out = std::move(tree);
  return true;
}

bool trianglesIntersect(const V3* p, const V3* q) {
  const V3 n_p = (p[1] - p[0]).cross(p[2] - p[0]);
  const V3 n_q = (q[1] - q[0]).cross(q[2] - q[0]);
  // A zero-area triangle meets nothing here: in a mesh the triangles around
  // it cover the same points.
  if (n_p.squaredNorm() == 0.0 || n_q.squaredNorm() == 0.0) return false;
  // Distances to a plane below a relative tolerance count as zero, so that
  // touching and coplanar cases do not hang on the last bit.
  double scale = 0.0;
  for (int k = 0; k < 3; ++k)
    scale =
        std::max({scale, (p[k] - q[0]).cwiseAbs().maxCoeff(), (q[k] - p[0]).cwiseAbs().maxCoeff()});
  constexpr double kRel = 1e-12;
  double dp[3], dq[3];
  planeDistances(p, n_q, q[0], kRel * n_q.norm() * scale, dp);
  if (allOneSide(dp)) return false;
  planeDistances(q, n_p, p[0], kRel * n_p.norm() * scale, dq);
  if (allOneSide(dq)) return false;
  if (dp[0] == 0 && dp[1] == 0 && dp[2] == 0) return coplanarTrianglesIntersect(p, q, n_q);
  // Both cross the other's plane: their intervals on the planes' common line
  // overlap. Coordinates along the line's largest axis stand for positions
  // on it.
  const V3 line = n_p.cross(n_q);
  int axis = 0;
  line.cwiseAbs().maxCoeff(&axis);
  const double xp[3] = {p[0][axis], p[1][axis], p[2][axis]};
  const double xq[3] = {q[0][axis], q[1][axis], q[2][axis]};
  double p_lo, p_hi, q_lo, q_hi;
  lineInterval(xp, dp, p_lo, p_hi);
  lineInterval(xq, dq, q_lo, q_hi);
  return p_lo <= q_hi && q_lo <= p_hi;
}

bool treesIntersect(const TriangleTree& a, const Pose& X_WA, const TriangleTree& b,
                    const Pose& X_WB) {
  if (a.nodes.empty() || b.nodes.empty()) return false;
  const Pose X_AB = X_WA.inverse() * X_WB;
  BoxPair boxes;
  boxes.R = X_AB.linear();
  boxes.t = X_AB.translation();
  boxes.absR = boxes.R.cwiseAbs().array() + 1e-12;
  // Might triangle i of a meet node box (c_B, h_B) of b? Their boxes, then
  // the triangle's plane against the node's box (a large tilted triangle's
  // box holds much that its plane does not come near).
  const auto aTriangleNearB = [&](int i, const V3& c_B, const V3& h_B) {
    if (boxes.separated(a.box_c[i], a.box_h[i], c_B, h_B)) return false;
    const V3* p = a.triangle(i);
    const V3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    const V3 c = boxes.R * c_B + boxes.t;
    return std::fabs(n.dot(c - p[0])) <= (boxes.absR.transpose() * n.cwiseAbs()).dot(h_B);
  };
  // The same for a triangle of b, its corners q already in a's frame,
  // against node box (c_A, h_A) of a.
  const auto bTriangleNearA = [](const V3* q, const V3& c_A, const V3& h_A) {
    const V3 lo = q[0].cwiseMin(q[1]).cwiseMin(q[2]), hi = q[0].cwiseMax(q[1]).cwiseMax(q[2]);
    if (((lo - c_A).array() > h_A.array()).any() || ((c_A - hi).array() > h_A.array()).any())
      return false;
    const V3 n = (q[1] - q[0]).cross(q[2] - q[0]);
    return std::fabs(n.dot(c_A - q[0])) <= n.cwiseAbs().dot(h_A);
  };
  // b's triangles of a leaf carried into a's frame (a leaf made of
  // coincident centroids may hold more than kTreeLeafTriangles: in chunks).
  constexpr int kChunk = 16;
  V3 corners[3 * kChunk];
  const auto carry = [&](int j0, int nj) {
    for (int j = 0; j < nj; ++j)
      for (int k = 0; k < 3; ++k) corners[3 * j + k] = X_AB * b.triangle(j0 + j)[k];
  };
  // Depth-first over node pairs: each step replaces a pair by at most two,
  // and trees are at most 48 deep (wellFormed), so the stack stays below
  // 2 * 48 + 2 pairs.
  std::array<std::pair<int, int>, 128> stack;
  int top = 0;
  stack[top++] = {0, 0};
  while (top > 0) {
    const auto [ia, ib] = stack[--top];
    const TriangleTree::Node& na = a.nodes[ia];
    const TriangleTree::Node& nb = b.nodes[ib];
    if (boxes.separated(na.c, na.h, nb.c, nb.h)) continue;
    const bool leaf_a = na.count > 0, leaf_b = nb.count > 0;
    if (leaf_a && leaf_b) {
      for (int j0 = nb.first, end_b = nb.first + nb.count; j0 < end_b; j0 += kChunk) {
        const int nj = std::min(kChunk, end_b - j0);
        carry(j0, nj);
        for (int i = na.first, end_a = na.first + na.count; i < end_a; ++i)
          for (int j = 0; j < nj; ++j)
            if (!boxes.separated(a.box_c[i], a.box_h[i], b.box_c[j0 + j], b.box_h[j0 + j]) &&
                trianglesIntersect(a.triangle(i), &corners[3 * j]))
              return true;
      }
      continue;
    }
    // A leaf against an inner node: on only when one of the leaf's
    // triangles comes near the node (a leaf's box can hold far more than
    // its few triangles: two boards of a shelf).
    if (leaf_a) {
      bool near = false;
      for (int i = na.first, end = na.first + na.count; i < end && !near; ++i)
        near = aTriangleNearB(i, nb.c, nb.h);
      if (!near) continue;
    } else if (leaf_b) {
      bool near = false;
      for (int j0 = nb.first, end = nb.first + nb.count; j0 < end && !near; j0 += kChunk) {
        const int nj = std::min(kChunk, end - j0);
        carry(j0, nj);
        for (int j = 0; j < nj && !near; ++j) near = bTriangleNearA(&corners[3 * j], na.c, na.h);
      }
      if (!near) continue;
    }
    // Split the larger box (or the one that is not a leaf).
    const bool split_a = !leaf_a && (leaf_b || na.h.squaredNorm() >= nb.h.squaredNorm());
    if (split_a) {
      stack[top++] = {na.first + 1, ib};
      stack[top++] = {na.first, ib};
    } else {
      stack[top++] = {ia, nb.first + 1};
      stack[top++] = {ia, nb.first};
    }
  }
  return false;
}

}  // namespace rsc
