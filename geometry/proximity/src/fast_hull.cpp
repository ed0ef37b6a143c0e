// fastConvexHull (rsc/proximity/fast_hull.h) over Qhull's reentrant library.
#include "rsc/proximity/fast_hull.h"

#include <xxhash.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <set>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace rsc {
namespace {

// Qhull reports precision problems on its error stream; they are answered
// here (a flat set is grown and hulled again), so they go nowhere.
FILE* quietStream() {
  static FILE* sink = std::fopen("/dev/null", "w");
  return sink;
}

// One Qhull run; false when Qhull refuses the set (flat or degenerate).
bool qhullRun(const std::vector<Eigen::Vector3d>& points, TriangleMesh& out) {
  std::vector<coordT> coords(3 * points.size());
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) coords[3 * i + k] = points[i][k];
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, quietStream());
  char flags[] = "qhull Qt";
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                     flags, nullptr, quietStream());
  bool ok = exit_code == 0;
  if (ok) {
    double extent = 0;
    for (const auto& p : points) extent = std::max(extent, p.cwiseAbs().maxCoeff());
    const double min_area2 =
        std::pow(1e-12 * std::max(extent, 1e-3), 4);  // |cross|^2 below: degenerate
    std::map<int, int> index;                         // input point -> mesh vertex
    auto vertexOf = [&](vertexT* v) {
      const int id = qh_pointid(qh, v->point);
      const auto [it, fresh] = index.emplace(id, static_cast<int>(out.vertices.size()));
      if (fresh) out.vertices.push_back(points[static_cast<size_t>(id)]);
      return it->second;
    };
    facetT* facet;
    FORALLfacets {
      if (qh_setsize(qh, facet->vertices) != 3) {
        ok = false;
        break;
      }
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k)
        t[static_cast<size_t>(k)] = vertexOf(static_cast<vertexT*>(facet->vertices->e[k].p));
      const Eigen::Vector3d a = out.vertices[t[0]], b = out.vertices[t[1]], c = out.vertices[t[2]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.squaredNorm() <= min_area2) continue;  // a sliver of the triangulation
      const Eigen::Vector3d outward(facet->normal[0], facet->normal[1], facet->normal[2]);
      if (n.dot(outward) < 0) std::swap(t[1], t[2]);
      out.triangles.push_back(t);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (!ok || out.triangles.size() < 4) {
    out = TriangleMesh();
    return false;
  }
  return true;
}

TriangleMesh qhullHull(const std::vector<Eigen::Vector3d>& points) {
  TriangleMesh hull;
  if (points.size() >= 4 && qhullRun(points, hull)) return hull;
  // Flat: the set grown by a tiny cube at every point is a proper solid.
  std::vector<Eigen::Vector3d> grown;
  grown.reserve(8 * points.size());
  for (const auto& p : points)
    for (int c = 0; c < 8; ++c)
      grown.push_back(p + kFastHullFlatPadding *
                              Eigen::Vector3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1));
  qhullRun(grown, hull);
  return hull;
}

// The process's hulls by input, and the recorder's list (see fast_hull.h).
struct HullMemo {
  std::mutex mutex;
  std::map<ConvexHullKey, std::shared_ptr<const TriangleMesh>> hulls;
  bool recording = false;
  std::set<ConvexHullKey> recorded_keys;
  std::vector<ConvexHullEntry> recorded;
  std::atomic<std::uint64_t> computed{0};

  void record(const ConvexHullKey& key, const TriangleMesh& hull) {
    if (recording && recorded_keys.insert(key).second) recorded.push_back({key, hull});
  }
};

HullMemo& memo() {
  static HullMemo& m = *new HullMemo;  // never destroyed: nothing to do at exit
  return m;
}

}  // namespace

ConvexHullKey convexHullKey(const std::vector<Eigen::Vector3d>& points) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
  ConvexHullKey key;
  key.points = points.size();
  const XXH128_hash_t h = XXH3_128bits(points.data(), points.size() * sizeof(Eigen::Vector3d));
  XXH128_canonical_t c;
  XXH128_canonicalFromHash(&c, h);
  std::copy(std::begin(c.digest), std::end(c.digest), key.hash.begin());
  return key;
}

TriangleMesh fastConvexHull(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return {};
  for (const auto& p : points)
    if (!p.allFinite()) return {};
  const ConvexHullKey key = convexHullKey(points);
  HullMemo& m = memo();
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    if (const auto it = m.hulls.find(key); it != m.hulls.end()) {
      m.record(key, *it->second);
      return *it->second;
    }
  }
  // Outside the lock: threads hull different shapes at once (two that hull
  // the same input get the same hull, and the first one is kept).
  m.computed.fetch_add(1);
  auto hull = std::make_shared<const TriangleMesh>(qhullHull(points));
  std::lock_guard<std::mutex> lock(m.mutex);
  const auto it = m.hulls.emplace(key, hull).first;
  m.record(key, *it->second);
  return *it->second;
}

void preloadConvexHulls(const std::vector<ConvexHullEntry>& entries) {
  HullMemo& m = memo();
  std::lock_guard<std::mutex> lock(m.mutex);
  for (const ConvexHullEntry& e : entries)
    m.hulls.emplace(e.key, std::make_shared<const TriangleMesh>(e.hull));
}

ConvexHullRecorder::ConvexHullRecorder() {
  HullMemo& m = memo();
  std::lock_guard<std::mutex> lock(m.mutex);
  m.recording = true;
  m.recorded_keys.clear();
  m.recorded.clear();
}

ConvexHullRecorder::~ConvexHullRecorder() {
  HullMemo& m = memo();
  std::lock_guard<std::mutex> lock(m.mutex);
  m.recording = false;
  m.recorded_keys.clear();
  m.recorded.clear();
}

std::vector<ConvexHullEntry> ConvexHullRecorder::entries() const {
  HullMemo& m = memo();
  std::lock_guard<std::mutex> lock(m.mutex);
  return m.recorded;
}

bool convexHullRecording() {
  HullMemo& m = memo();
  std::lock_guard<std::mutex> lock(m.mutex);
  return m.recording;
}

std::uint64_t convexHullsComputed() { return memo().computed.load(); }

TriangleMesh fastConvexHull(const TriangleMesh& mesh) {
  std::vector<bool> used(mesh.vertices.size(), false);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& t : mesh.triangles)
    for (int v : t)
      if (v >= 0 && static_cast<size_t>(v) < used.size() && !used[static_cast<size_t>(v)]) {
        used[static_cast<size_t>(v)] = true;
        pts.push_back(mesh.vertices[static_cast<size_t>(v)]);
      }
  return fastConvexHull(pts);
}

}  // namespace rsc
