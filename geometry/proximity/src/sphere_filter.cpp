// sphere_filter.h: the sound "certainly free" first level of a pair test.
#include "rsc/proximity/sphere_filter.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "rsc/common/kernels.h"
#include "rsc/model/robot.h"
#include "rsc/proximity/fast_hull.h"

namespace rsc {
namespace {

// Slack on "outside a plane" and "outside the ball" (metres).
constexpr double kOutsideSlack = 1e-9;

// The parameters of the covers computed here: cubes of a sixth of the
// hull's bounding radius (1 to 5 cm), spheres reaching at most half a cube
// beyond the hull (coverWithSpheres' margin): a few dozen spheres per hull
// and a few milliseconds to compute, whatever its size.
SphereCoverParams hullCoverParams(const TriangleMesh& hull) {
  Eigen::AlignedBox3d box = hull.bounds();
  const double radius = 0.5 * box.sizes().norm();
  SphereCoverParams p;
  p.voxel = std::clamp(radius / 6.0, 0.01, 0.05);
  p.margin = 0.5 * p.voxel;
  return p;
}

// One cover per distinct hull in the process: the planner builds several
// worlds of one scene, and the covers do not depend on the padding. Covers
// preloaded (preloadHullCovers) are entries from the start.
struct HullCovers {
  struct Entry {
    TriangleMesh hull;
    std::unique_ptr<SphereCover> cover;
  };
  std::mutex mutex;
  std::vector<Entry> entries;
};
HullCovers& hullCovers() {
  static auto& covers = *new HullCovers;  // never destroyed: nothing to do at exit
  return covers;
}

const SphereCover& sharedHullCover(const TriangleMesh& hull) {
  HullCovers& c = hullCovers();
  std::lock_guard<std::mutex> lock(c.mutex);
  for (const auto& e : c.entries)
    if (e.hull == hull) return *e.cover;
  c.entries.push_back({hull, std::make_unique<SphereCover>(hullSurfaceCover(hull))});
  return *c.entries.back().cover;
}

Eigen::Vector4d plane(const TriangleMesh& hull, int f) {
  const Eigen::Vector3d n = hull.faceNormal(f);
  return {n.x(), n.y(), n.z(), n.dot(hull.vertices[hull.triangles[f][0]])};
}

// Squared distance from p to the box (c, h).
double boxDistance2(const Eigen::Vector3d& p, const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
  return ((p - c).cwiseAbs() - h).cwiseMax(0.0).squaredNorm();
}

// Box tree over boxes[order[begin, end)): median split of the centres along
// the longest axis of their spread; leaves of up to 4 boxes.
int buildNode(FilterBoxes& fb,
              const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes,
              std::vector<int>& order, int begin, int end) {
  const int id = static_cast<int>(fb.nodes.size());
  fb.nodes.emplace_back();
  Eigen::AlignedBox3d all, centres;
  for (int i = begin; i < end; ++i) {
    const auto& [c, h] = boxes[order[i]];
    all.extend(c - h);
    all.extend(c + h);
    centres.extend(c);
  }
  fb.nodes[id].c = all.center();
  fb.nodes[id].h = 0.5 * all.sizes();
  if (end - begin <= 4) {
    fb.nodes[id].begin = begin;
    fb.nodes[id].end = end;
    return id;
  }
  int axis = 0;
  centres.sizes().maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](int a, int b) {
                     const double ka = boxes[a].first[axis], kb = boxes[b].first[axis];
                     return ka < kb || (ka == kb && a < b);
                   });
  const int first = buildNode(fb, boxes, order, begin, mid);
  const int second = buildNode(fb, boxes, order, mid, end);
  fb.nodes[id].first = first;
  fb.nodes[id].second = second;
  return id;
}

}  // namespace

SphereCover hullSurfaceCover(const TriangleMesh& hull) {
  return coverWithSpheres(hull, hull, hullCoverParams(hull));
}

std::vector<HullCover> linkHullCovers(const RobotModel& robot) {
  std::vector<HullCover> out;
  for (int i = 0; i < robot.numLinks(); ++i)
    for (const Shape& shape : robot.link(i).collision) {
      const TriangleMesh mesh = shape.toMesh();
      if (mesh.empty()) continue;
      TriangleMesh hull = fastConvexHull(mesh);
      const auto same = [&hull](const HullCover& c) { return c.hull == hull; };
      if (hull.empty() || std::any_of(out.begin(), out.end(), same)) continue;
      SphereCover cover = hullSurfaceCover(hull);
      out.push_back({std::move(hull), std::move(cover)});
    }
  return out;
}

std::size_t preloadHullCovers(std::vector<HullCover> covers) {
  HullCovers& c = hullCovers();
  std::lock_guard<std::mutex> lock(c.mutex);
  std::size_t taken = 0;
  for (HullCover& h : covers) {
    // A cover that visibly is not one (a hull vertex outside every sphere)
    // is left out: that hull's cover is computed at first use.
    const bool covers_vertices = std::all_of(
        h.hull.vertices.begin(), h.hull.vertices.end(),
        [&h](const Eigen::Vector3d& p) { return insideSomeSphere(h.cover.spheres, p); });
    if (h.hull.empty() || !covers_vertices) continue;
    const auto same = [&h](const HullCovers::Entry& e) { return e.hull == h.hull; };
    if (std::any_of(c.entries.begin(), c.entries.end(), same)) continue;
    c.entries.push_back({std::move(h.hull), std::make_unique<SphereCover>(std::move(h.cover))});
    ++taken;
  }
  return taken;
}

LinkSphereModel makeLinkSphereModel(const std::vector<TriangleMesh>& hulls,
                                    const SphereCover* cover) {
  LinkSphereModel m;
  std::vector<Sphere> spheres;
  std::vector<Eigen::Vector3d> points;
  for (const TriangleMesh& hull : hulls) {
    if (hull.empty()) continue;
    std::vector<Eigen::Vector4d> planes;
    for (int f = 0; f < static_cast<int>(hull.triangles.size()); ++f)
      if (!hull.faceNormal(f).isZero()) planes.push_back(plane(hull, f));
    m.hulls.push_back(std::move(planes));
    m.hull_meshes.push_back(hull);
    for (const auto& t : hull.triangles)
      for (int k = 0; k < 3; ++k) points.push_back(hull.vertices[t[k]]);
    if (!cover) {
      const SphereCover& c = sharedHullCover(hull);
      spheres.insert(spheres.end(), c.spheres.begin(), c.spheres.end());
    }
  }
  if (points.empty()) return m;
  if (cover) {
    spheres = cover->spheres;
    for (const auto& p : points)
      if (!insideSomeSphere(spheres, p))
        throw std::invalid_argument(
            "makeLinkSphereModel: the given spheres do not cover the link's hulls (a hull vertex "
            "lies outside every sphere)");
  }
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  m.center = box.center();
  double r2 = 0.0;
  for (const auto& p : points) r2 = std::max(r2, (p - m.center).squaredNorm());
  m.radius = std::sqrt(r2) + kOutsideSlack;
  // Groups: recursive median splits of the centres along their widest
  // spread, down to kGroup spheres.
  constexpr int kGroup = 16;
  {
    std::vector<std::pair<int, int>> todo{{0, static_cast<int>(spheres.size())}};
    std::vector<std::pair<int, int>> groups;
    while (!todo.empty()) {
      const auto [b, e] = todo.back();
      todo.pop_back();
      if (e - b <= kGroup) {
        if (e > b) groups.emplace_back(b, e);
        continue;
      }
      Eigen::AlignedBox3d spread;
      for (int i = b; i < e; ++i) spread.extend(spheres[i].center);
      int axis = 0;
      spread.sizes().maxCoeff(&axis);
      const int mid = b + (e - b) / 2;
      std::nth_element(
          spheres.begin() + b, spheres.begin() + mid, spheres.begin() + e,
          [axis](const Sphere& u, const Sphere& v) { return u.center[axis] < v.center[axis]; });
      todo.emplace_back(mid, e);
      todo.emplace_back(b, mid);
    }
    std::sort(groups.begin(), groups.end());
    for (const auto& [b, e] : groups) {
      Eigen::AlignedBox3d box;
      for (int i = b; i < e; ++i) box.extend(spheres[i].center);
      const Eigen::Vector3d c = box.center();
      double r = 0.0;
      for (int i = b; i < e; ++i)
        r = std::max(r, (spheres[i].center - c).norm() + spheres[i].radius);
      m.first.push_back(b);
      m.group_center.push_back(c);
      m.group_radius.push_back(r + kOutsideSlack);
    }
    m.first.push_back(static_cast<int>(spheres.size()));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(spheres.size());
  m.x.resize(n);
  m.y.resize(n);
  m.z.resize(n);
  m.r.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    m.x[i] = spheres[i].center.x();
    m.y[i] = spheres[i].center.y();
    m.z[i] = spheres[i].center.z();
    m.r[i] = spheres[i].radius;
  }
  return m;
}

std::shared_ptr<const LinkSphereModel> sharedLinkSphereModel(
    const std::vector<TriangleMesh>& shape_meshes, const SphereCover* cover) {
  const auto build = [&] {
    std::vector<TriangleMesh> hulls;
    for (const TriangleMesh& m : shape_meshes)
      if (!m.empty()) hulls.push_back(fastConvexHull(m));
    return std::make_shared<const LinkSphereModel>(makeLinkSphereModel(hulls, cover));
  };
  if (cover) return build();
  struct Entry {
    std::vector<TriangleMesh> meshes;
    std::shared_ptr<const LinkSphereModel> model;
  };
  static std::mutex mutex;
  static std::vector<Entry> entries;
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (const Entry& e : entries)
      if (e.meshes == shape_meshes) return e.model;
  }
  auto model = build();
  std::lock_guard<std::mutex> lock(mutex);
  entries.push_back({shape_meshes, model});
  return model;
}

FilterBoxes filterBoxesOf(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes) {
  FilterBoxes fb;
  if (boxes.empty()) return fb;
  std::vector<int> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  buildNode(fb, boxes, order, 0, static_cast<int>(boxes.size()));
  const Eigen::Index n = static_cast<Eigen::Index>(boxes.size());
  for (Eigen::ArrayXd* a : {&fb.cx, &fb.cy, &fb.cz, &fb.hx, &fb.hy, &fb.hz}) a->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& [c, h] = boxes[order[i]];
    fb.cx[i] = c.x();
    fb.cy[i] = c.y();
    fb.cz[i] = c.z();
    fb.hx[i] = h.x();
    fb.hy[i] = h.y();
    fb.hz[i] = h.z();
  }
  return fb;
}

FilterBoxes filterBoxesOfTriangles(const Eigen::Vector3d* vertices, const int* triangles,
                                   int num_triangles, int per_box) {
  if (num_triangles <= 0) return {};
  per_box = std::max(1, per_box);
  // Triangles sorted into clusters by recursive median splits of their
  // centroids; one box per cluster.
  std::vector<int> order(num_triangles);
  std::iota(order.begin(), order.end(), 0);
  std::vector<Eigen::Vector3d> centroid(num_triangles);
  for (int t = 0; t < num_triangles; ++t)
    centroid[t] = (vertices[triangles[3 * t]] + vertices[triangles[3 * t + 1]] +
                   vertices[triangles[3 * t + 2]]) /
                  3.0;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  std::vector<std::pair<int, int>> todo{{0, num_triangles}};
  while (!todo.empty()) {
    const auto [begin, end] = todo.back();
    todo.pop_back();
    if (end - begin <= per_box) {
      Eigen::AlignedBox3d b;
      for (int i = begin; i < end; ++i)
        for (int k = 0; k < 3; ++k) b.extend(vertices[triangles[3 * order[i] + k]]);
      boxes.emplace_back(b.center(), 0.5 * b.sizes());
      continue;
    }
    Eigen::AlignedBox3d spread;
    for (int i = begin; i < end; ++i) spread.extend(centroid[order[i]]);
    int axis = 0;
    spread.sizes().maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                     [&](int a, int b) {
                       const double ka = centroid[a][axis], kb = centroid[b][axis];
                       return ka < kb || (ka == kb && a < b);
                     });
    todo.emplace_back(mid, end);
    todo.emplace_back(begin, mid);
  }
  return filterBoxesOf(boxes);
}

bool sphereFilterClear(const LinkSphereModel& link, const Pose& X_WL, const FilterBoxes& body,
                       const Pose& X_WB, double reach, SphereFilterScratch& s) {
  if (link.empty() || body.empty()) return false;  // nothing to go by: exact
  reach += kSphereFilterMargin;
  Pose X_BL;
  kernels::inverseCompose(X_WB, X_WL, X_BL);
  const Eigen::Vector3d c = kernels::apply(X_BL, link.center);
  const double R = link.radius + reach, R2 = R * R;

  // Level 1: the boxes within reach of the bounding ball (box tree).
  s.leaves.clear();
  s.stack.clear();
  s.stack.push_back(0);
  while (!s.stack.empty()) {
    const FilterBoxes::Node& node = body.nodes[s.stack.back()];
    s.stack.pop_back();
    if (boxDistance2(c, node.c, node.h) > R2) continue;
    if (node.first >= 0) {
      s.stack.push_back(node.second);
      s.stack.push_back(node.first);
      continue;
    }
    for (int i = node.begin; i < node.end; ++i) {
      const Eigen::Vector3d bc(body.cx[i], body.cy[i], body.cz[i]);
      const Eigen::Vector3d bh(body.hx[i], body.hy[i], body.hz[i]);
      if (boxDistance2(c, bc, bh) <= R2) s.leaves.push_back(i);
    }
  }
  if (s.leaves.empty()) return true;

  // Level 2: per remaining box, the groups whose balls come within reach,
  // then their spheres, placed in the body's frame at first need (array
  // expressions: vectorized, no branch per sphere).
  const double* m = X_BL.data();  // column-major 4x4
  const int groups = static_cast<int>(link.group_center.size());
  s.group_center.resize(groups);
  for (int g = 0; g < groups; ++g) s.group_center[g] = kernels::apply(X_BL, link.group_center[g]);
  s.placed.assign(groups, 0);
  const Eigen::Index n = link.x.size();
  if (s.x.size() != n) {
    s.x.resize(n);
    s.y.resize(n);
    s.z.resize(n);
    s.rr.resize(n);
  }
  const double inner2 = link.radius * link.radius;
  for (int i : s.leaves) {
    const double bx = body.cx[i], by = body.cy[i], bz = body.cz[i];
    const double hx = body.hx[i], hy = body.hy[i], hz = body.hz[i];
    const Eigen::Vector3d bc(bx, by, bz), bh(hx, hy, hz);
    for (int g = 0; g < groups; ++g) {
      const double gr = link.group_radius[g] + reach;
      if (boxDistance2(s.group_center[g], bc, bh) > gr * gr) continue;
      const Eigen::Index b = link.first[g], len = link.first[g + 1] - b;
      if (!s.placed[g]) {
        s.placed[g] = 1;
        const auto lx = link.x.segment(b, len), ly = link.y.segment(b, len),
                   lz = link.z.segment(b, len);
        s.x.segment(b, len) = m[0] * lx + m[4] * ly + m[8] * lz + m[12];
        s.y.segment(b, len) = m[1] * lx + m[5] * ly + m[9] * lz + m[13];
        s.z.segment(b, len) = m[2] * lx + m[6] * ly + m[10] * lz + m[14];
        s.rr.segment(b, len) = (link.r.segment(b, len) + reach).square();
      }
      // The smallest (squared distance - squared reach) over the group.
      const double closest =
          (((s.x.segment(b, len) - bx).abs() - hx).max(0.0).square() +
           ((s.y.segment(b, len) - by).abs() - hy).max(0.0).square() +
           ((s.z.segment(b, len) - bz).abs() - hz).max(0.0).square() - s.rr.segment(b, len))
              .minCoeff();
      if (closest <= 0.0) return false;
    }
    // Containment: the box's corner farthest from the ball's centre lies
    // outside the ball, or outside every hull.
    const Eigen::Vector3d p(c.x() >= bx ? bx - hx : bx + hx, c.y() >= by ? by - hy : by + hy,
                            c.z() >= bz ? bz - hz : bz + hz);
    if ((p - c).squaredNorm() > inner2 + kOutsideSlack) continue;
    // p in the link frame: X_LB p = R^T (p - t).
    const Eigen::Vector3d p_L = kernels::rotateInverse(X_BL, p - X_BL.translation());
    for (const auto& planes : link.hulls) {
      bool outside = false;
      for (const Eigen::Vector4d& pl : planes)
        if (pl.head<3>().dot(p_L) > pl[3] + kOutsideSlack) {
          outside = true;
          break;
        }
      if (!outside) return false;
    }
  }
  return true;
}

}  // namespace rsc
