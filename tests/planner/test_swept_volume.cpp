// Swept volumes (paper Sec. VII-A, C_V) against an independent brute-force
// reference: random serial chains, random joint-space segments, the true
// motion sampled densely in s and each link's surface sampled densely; every
// sample must lie in the union of the emitted SweptHull volumes. Membership is
// decided without the planner's GJK/MPR code: the exact Euclidean distance
// from the point to convexHull(points) (or, as a cheaper sound certificate,
// to a chord between two of the points), compared with the inflation.
// SweptVolumeSet::intersects is cross-checked the same way (exact distance
// between convex polytopes).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "rsc/cache/artifacts.h"
#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/robot.h"
#include "rsc/motion/swept_volume.h"
#include "rsc/preprocess/preprocess.h"
#include "rsc/surfaces/hull.h"
#include "test_support.h"

namespace rsc {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Independent geometry: closest points and distances (Ericson, "Real-Time
// Collision Detection", 5.1.5 and 5.1.9), convex polytopes from rsc::convexHull.

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double segmentSegmentDistance(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  const double eps = 1e-18;
  if (a <= eps && e <= eps) return r.norm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

// Whether the closed segment pq crosses triangle abc (Moeller-Trumbore; a
// segment in the triangle's plane counts as not crossing: measure zero here).
bool segmentCrossesTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                            const Vec3& c) {
  const Vec3 d = q - p, e1 = b - a, e2 = c - a;
  const Vec3 h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-20) return false;
  const double inv = 1.0 / det;
  const Vec3 s = p - a;
  const double u = inv * s.dot(h);
  if (u < 0 || u > 1) return false;
  const Vec3 qv = s.cross(e1);
  const double v = inv * d.dot(qv);
  if (v < 0 || u + v > 1) return false;
  const double t = inv * e2.dot(qv);
  return t >= 0 && t <= 1;
}

// A convex polytope: the hull of a point set, with unit face normals and
// offsets (outward), its edges and its bounding box.
struct Polytope {
  TriangleMesh mesh;
  std::vector<Vec3> normal;
  std::vector<double> offset;
  Eigen::Matrix<double, Eigen::Dynamic, 3> N;  // face normals as rows, for batches of points
  Eigen::VectorXd d;                           // face offsets
  std::vector<std::pair<int, int>> edges;
  Eigen::AlignedBox3d box;
};

Polytope makePolytope(const std::vector<Vec3>& points) {
  Polytope P;
  P.mesh = convexHull(points);
  for (const auto& t : P.mesh.triangles) {
    const Vec3& a = P.mesh.vertices[t[0]];
    Vec3 n = (P.mesh.vertices[t[1]] - a).cross(P.mesh.vertices[t[2]] - a);
    const double len = n.norm();
    n = len > 0 ? Vec3(n / len) : Vec3::Zero();
    P.normal.push_back(n);
    P.offset.push_back(n.dot(a));
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];
      if (i < j) P.edges.emplace_back(i, j);
    }
  }
  for (const auto& v : P.mesh.vertices) P.box.extend(v);
  P.N.resize(P.normal.size(), 3);
  P.d.resize(P.normal.size());
  for (size_t f = 0; f < P.normal.size(); ++f) {
    P.N.row(f) = P.normal[f].transpose();
    P.d[f] = P.offset[f];
  }
  return P;
}

// Largest signed distance of p to a face plane (<= 0: inside).
double maxPlaneDistance(const Polytope& P, const Vec3& p) {
  double m = -kInf;
  for (size_t f = 0; f < P.normal.size(); ++f) m = std::max(m, P.normal[f].dot(p) - P.offset[f]);
  return m;
}

// Exact Euclidean distance from p to the polytope (0 inside). For a point
// outside, the distance is the minimum over all boundary triangles, and the
// closest one is a face whose plane p is in front of; faces that p is more
// than a rounding margin behind are skipped (a superset of the needed faces
// keeps the minimum exact, and the margin keeps it so when p lies on the
// boundary). When the plane bound alone already exceeds `enough`, that lower
// bound is returned instead (the caller only compares with it).
double pointPolytopeDistance(const Polytope& P, const Vec3& p, double enough = kInf) {
  const double plane = maxPlaneDistance(P, p);
  if (plane <= 0) return 0.0;
  if (plane > enough) return plane;
  double best = kInf;
  for (size_t f = 0; f < P.normal.size(); ++f) {
    if (P.normal[f].dot(p) - P.offset[f] < -1e-9) continue;
    const auto& t = P.mesh.triangles[f];
    const Vec3 c = closestPointOnTriangle(p, P.mesh.vertices[t[0]], P.mesh.vertices[t[1]],
                                          P.mesh.vertices[t[2]]);
    best = std::min(best, (p - c).norm());
  }
  return best;
}

// The same for a point known to be outside, given its signed distances to
// every face plane.
double distanceOutside(const Polytope& P, const Vec3& p,
                       const Eigen::Ref<const Eigen::VectorXd>& plane) {
  double best = kInf;
  for (Eigen::Index f = 0; f < plane.size(); ++f) {
    if (plane[f] < -1e-9) continue;
    const auto& t = P.mesh.triangles[f];
    const Vec3 c = closestPointOnTriangle(p, P.mesh.vertices[t[0]], P.mesh.vertices[t[1]],
                                          P.mesh.vertices[t[2]]);
    best = std::min(best, (p - c).norm());
  }
  return best;
}

// Signed separation of two convex polytopes: the exact distance when they are
// apart; when they intersect, minus a lower bound on how deep they overlap
// (the largest depth of a vertex of one inside the other, 0 when they only
// cross by edges). Two convex polytopes intersect iff a vertex of one lies in
// the other or an edge of one crosses a face of the other (every vertex of the
// intersection is one of these); when disjoint, the closest pair is
// vertex-face or edge-edge.
double polytopeDistance(const Polytope& A, const Polytope& B) {
  double depth = -kInf;
  for (const auto& v : A.mesh.vertices) depth = std::max(depth, -maxPlaneDistance(B, v));
  for (const auto& v : B.mesh.vertices) depth = std::max(depth, -maxPlaneDistance(A, v));
  if (depth >= 0) return -depth;
  auto crosses = [](const Polytope& E, const Polytope& F) {
    for (const auto& [i, j] : E.edges)
      for (const auto& t : F.mesh.triangles)
        if (segmentCrossesTriangle(E.mesh.vertices[i], E.mesh.vertices[j], F.mesh.vertices[t[0]],
                                   F.mesh.vertices[t[1]], F.mesh.vertices[t[2]]))
          return true;
    return false;
  };
  if (crosses(A, B) || crosses(B, A)) return 0.0;
  double best = kInf;
  for (const auto& v : A.mesh.vertices) best = std::min(best, pointPolytopeDistance(B, v));
  for (const auto& v : B.mesh.vertices) best = std::min(best, pointPolytopeDistance(A, v));
  for (const auto& [i, j] : A.edges)
    for (const auto& [k, l] : B.edges)
      best = std::min(best, segmentSegmentDistance(A.mesh.vertices[i], A.mesh.vertices[j],
                                                   B.mesh.vertices[k], B.mesh.vertices[l]));
  return best;
}

double boxDistance(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Vec3 gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

// ---------------------------------------------------------------------------
// Random serial chains as URDF text.

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uniformInt(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}
Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Vec3 v;
  do {
    v = Vec3(n(rng), n(rng), n(rng));
  } while (v.norm() < 1e-3);
  return v.normalized();
}

std::string vec(const Vec3& v) {
  std::ostringstream os;
  os << std::setprecision(17) << v.x() << " " << v.y() << " " << v.z();
  return os.str();
}

std::string randomOrigin(std::mt19937& rng, double reach) {
  const Vec3 xyz(uniform(rng, -reach, reach), uniform(rng, -reach, reach),
                 uniform(rng, -reach, reach));
  const Vec3 rpy(uniform(rng, -M_PI, M_PI), uniform(rng, -M_PI / 2, M_PI / 2),
                 uniform(rng, -M_PI, M_PI));
  return "<origin xyz=\"" + vec(xyz) + "\" rpy=\"" + vec(rpy) + "\"/>";
}

std::string randomCollision(std::mt19937& rng, bool boxes_only) {
  std::ostringstream os;
  os << std::setprecision(17) << "<collision>" << randomOrigin(rng, 0.2) << "<geometry>";
  // Mostly boxes: tessellated spheres and cylinders have many hull vertices.
  switch (boxes_only ? 0 : std::discrete_distribution<int>({7, 2, 1})(rng)) {
    case 0:
      os << "<box size=\"" << uniform(rng, 0.02, 0.3) << " " << uniform(rng, 0.02, 0.3) << " "
         << uniform(rng, 0.02, 0.3) << "\"/>";
      break;
    case 1:
      os << "<cylinder radius=\"" << uniform(rng, 0.01, 0.1) << "\" length=\""
         << uniform(rng, 0.02, 0.4) << "\"/>";
      break;
    default:
      os << "<sphere radius=\"" << uniform(rng, 0.01, 0.12) << "\"/>";
  }
  os << "</geometry></collision>";
  return os.str();
}

// 2-7 moving joints (revolute, prismatic, continuous; sometimes a fixed joint
// in between), random axes and origins, links with 0-2 primitives each.
std::string randomChainUrdf(std::mt19937& rng, bool boxes_only = false) {
  const int moving = uniformInt(rng, 2, 7);
  std::vector<std::string> types;
  for (int i = 0; i < moving; ++i) {
    const int t = uniformInt(rng, 0, 9);
    types.push_back(t < 4 ? "revolute" : t < 7 ? "prismatic" : "continuous");
    if (uniformInt(rng, 0, 9) == 0) types.push_back("fixed");
  }
  std::ostringstream os;
  os << std::setprecision(17) << "<?xml version=\"1.0\"?>\n<robot name=\"random_chain\">\n";
  for (size_t l = 0; l <= types.size(); ++l) {
    os << "<link name=\"l" << l << "\">";
    const int shapes = l == 0 ? 1 : uniformInt(rng, 0, 9) == 0 ? 0 : uniformInt(rng, 1, 2);
    for (int s = 0; s < shapes; ++s) os << randomCollision(rng, boxes_only);
    os << "</link>\n";
  }
  for (size_t j = 0; j < types.size(); ++j) {
    os << "<joint name=\"j" << j + 1 << "\" type=\"" << types[j] << "\"><parent link=\"l" << j
       << "\"/><child link=\"l" << j + 1 << "\"/>" << randomOrigin(rng, 0.3);
    if (types[j] != "fixed") os << "<axis xyz=\"" << vec(randomUnit(rng)) << "\"/>";
    if (types[j] == "revolute")
      os << "<limit lower=\"" << -uniform(rng, 0.2, 3.1) << "\" upper=\"" << uniform(rng, 0.2, 3.1)
         << "\" effort=\"1\" velocity=\"1\"/>";
    if (types[j] == "prismatic")
      os << "<limit lower=\"" << -uniform(rng, 0.0, 0.4) << "\" upper=\"" << uniform(rng, 0.05, 0.4)
         << "\" effort=\"1\" velocity=\"1\"/>";
    os << "</joint>\n";
  }
  os << "</robot>\n";
  return os.str();
}

Eigen::VectorXd randomConfig(const RobotModel& robot, std::mt19937& rng) {
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < q.size(); ++i)
    q[i] = std::isfinite(lo[i]) ? uniform(rng, lo[i], hi[i]) : uniform(rng, -M_PI, M_PI);
  return q;
}

// A random segment end: either anywhere within the limits, or a short step
// (what RRT-Connect and shortcutting produce).
Eigen::VectorXd randomNext(const RobotModel& robot, const Eigen::VectorXd& qa, std::mt19937& rng) {
  if (uniformInt(rng, 0, 1) == 0) {
    Eigen::VectorXd qb = randomConfig(robot, rng);
    // Continuous joints may wind past +-pi.
    const auto& pj = robot.planningJoints();
    for (int i = 0; i < qb.size(); ++i)
      if (robot.joint(pj[i]).type == JointType::Continuous) qb[i] = qa[i] + uniform(rng, -4.0, 4.0);
    return qb;
  }
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  std::normal_distribution<double> n(0.0, 0.25);
  Eigen::VectorXd qb = qa;
  for (int i = 0; i < qb.size(); ++i) qb[i] = std::clamp(qa[i] + n(rng), lo[i], hi[i]);
  return qb;
}

// Points on a mesh surface: every vertex plus `extra` area-weighted random
// points on its triangles.
std::vector<Vec3> surfaceSamples(const TriangleMesh& mesh, int extra, std::mt19937& rng) {
  std::vector<Vec3> pts = mesh.vertices;
  if (mesh.triangles.empty()) return pts;
  std::vector<double> area;
  for (const auto& t : mesh.triangles)
    area.push_back(0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                             .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                             .norm());
  std::discrete_distribution<int> pick(area.begin(), area.end());
  for (int k = 0; k < extra; ++k) {
    const auto& t = mesh.triangles[pick(rng)];
    double u = uniform(rng, 0, 1), v = uniform(rng, 0, 1);
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    pts.push_back(mesh.vertices[t[0]] + u * (mesh.vertices[t[1]] - mesh.vertices[t[0]]) +
                  v * (mesh.vertices[t[2]] - mesh.vertices[t[0]]));
  }
  return pts;
}

std::string fmt(const Eigen::VectorXd& q) {
  std::ostringstream os;
  os << std::setprecision(17) << "[";
  for (int i = 0; i < q.size(); ++i) os << (i ? ", " : "") << q[i];
  return os.str() + "]";
}

// A swept volume as the reference sees it: the planner's points and
// inflation, and its own hull of those points, built on first use.
struct RefVolume {
  const SweptHull* swept = nullptr;
  std::shared_ptr<const Polytope> hull;  // shared by identical point sets
  const Polytope& polytope() {
    if (!hull) hull = std::make_shared<Polytope>(makePolytope(swept->points));
    return *hull;
  }
};

// One body's samples, in the body frame: its extreme points (the vertices of
// its own convex hull, computed here), the dense surface samples (every mesh
// vertex plus random points on its triangles) and, per extreme point, its
// index in the hull the planner was given (-1 if it is not a vertex there).
struct BodySamples {
  std::vector<Vec3> key;
  std::vector<Vec3> all;
  std::vector<int> planner_index;
  int planner_count = 0;
};

// `hull`: convexHull(mesh), when the caller has it already.
BodySamples bodySamples(const TriangleMesh& mesh, const TriangleMesh& planner_hull, int extra,
                        std::mt19937& rng, const TriangleMesh* hull = nullptr) {
  BodySamples b;
  if (mesh.empty()) return b;
  b.key = hull ? hull->vertices : convexHull(mesh).vertices;
  b.all = surfaceSamples(mesh, extra, rng);
  b.planner_count = static_cast<int>(planner_hull.vertices.size());
  for (const Vec3& k : b.key) {
    const auto it = std::find(planner_hull.vertices.begin(), planner_hull.vertices.end(), k);
    b.planner_index.push_back(it == planner_hull.vertices.end()
                                  ? -1
                                  : static_cast<int>(it - planner_hull.vertices.begin()));
  }
  return b;
}

// Decides whether a body at a pose lies in the union of volumes, each the
// convex hull of its points grown by its inflation.
//
// A volume holds the whole body (every surface sample) when it holds the
// body's extreme points, since it is convex. For an extreme point there are
// two sound certificates: the exact distance to convexHull(points), and, much
// cheaper, the distance to a chord between two of the volume's points (a chord
// lies in the hull). The chord tried joins the images of the same body vertex
// at the two ends of the piece, when the points are laid out that way (the
// first half at one end, the second at the other); any other layout just
// makes the certificate fail and the exact test decide. A fraction of the
// poses skip the chord and use the exact test only, so that both are
// exercised. When no single volume holds every extreme point, each surface
// sample is tested on its own against the union.
class UnionCheck {
 public:
  static constexpr double kTol = 1e-9;

  bool contains(std::vector<RefVolume>& vols, const BodySamples& b, const Pose& X, bool exact_only,
                size_t& hint, Vec3& bad, double& excess) {
    K_.resize(3, b.key.size());
    Eigen::AlignedBox3d kbox;
    for (size_t c = 0; c < b.key.size(); ++c) {
      K_.col(c) = X * b.key[c];
      kbox.extend(Vec3(K_.col(c)));
    }
    key_points += b.key.size();
    for (int pass = exact_only ? 1 : 0; pass < 2; ++pass) {
      for (size_t t = 0; t < vols.size(); ++t) {
        const size_t v = (hint + t) % vols.size();
        if (!boxAdmits(vols[v], kbox)) continue;
        if (pass == 0 ? chordsHold(*vols[v].swept, b) : holdsAll(vols[v])) {
          hint = v;
          implied_points += b.all.size();
          (pass == 0 ? by_chord : by_hull) += 1;
          return true;
        }
      }
    }
    ++union_fallbacks;
    for (const Vec3& p_B : b.all) {
      const Vec3 p = X * p_B;
      ++single_points;
      double best = kInf;
      for (RefVolume& rv : vols) {
        const double limit = rv.swept->inflation + kTol;
        if (boxDistance(rv.polytope().box, Eigen::AlignedBox3d(p, p)) > limit) continue;
        best = std::min(best, pointPolytopeDistance(rv.polytope(), p) - rv.swept->inflation);
        if (best <= kTol) break;
      }
      if (best > kTol) {
        bad = p;
        excess = best;
        return false;
      }
    }
    return true;
  }

  long long key_points = 0, implied_points = 0, single_points = 0, union_fallbacks = 0;
  long long by_chord = 0, by_hull = 0;
  double worst_ratio = 0.0;  // largest exact distance / inflation of an accepted extreme point

 private:
  bool boxAdmits(const RefVolume& rv, const Eigen::AlignedBox3d& kbox) const {
    const double limit = rv.swept->inflation + kTol;
    Eigen::AlignedBox3d box;
    for (const auto& p : rv.swept->points) box.extend(p);
    box.min().array() -= limit;
    box.max().array() += limit;
    return box.contains(kbox);
  }

  bool chordsHold(const SweptHull& h, const BodySamples& b) const {
    const int n = b.planner_count;
    if (static_cast<int>(h.points.size()) != 2 * n) return false;
    const double limit = h.inflation + kTol;
    for (size_t c = 0; c < b.key.size(); ++c) {
      const int j = b.planner_index[c];
      if (j < 0) return false;
      if (segmentSegmentDistance(K_.col(c), K_.col(c), h.points[j], h.points[n + j]) > limit)
        return false;
    }
    return true;
  }

  bool holdsAll(RefVolume& rv) {
    const Polytope& P = rv.polytope();
    const double limit = rv.swept->inflation + kTol;
    D_.noalias() = P.N * K_;
    D_.colwise() -= P.d;
    double worst = 0.0;
    for (Eigen::Index c = 0; c < D_.cols(); ++c) {
      const double plane = D_.col(c).maxCoeff();
      if (plane <= 0) continue;
      if (plane > limit) return false;
      // Exact distance only where the plane bound does not decide.
      const double d = distanceOutside(P, K_.col(c), D_.col(c));
      if (d > limit) return false;
      worst = std::max(worst, d);
    }
    if (rv.swept->inflation > 1e-6)
      worst_ratio = std::max(worst_ratio, worst / rv.swept->inflation);
    return true;
  }

  Eigen::Matrix3Xd K_;
  Eigen::MatrixXd D_;
};

TEST(SweptVolume, DenseSamplesOfRandomChainsLieInsideTheInflatedHulls) {
  const std::uint32_t seed = 20070410;
  std::mt19937 rng(seed);
  const auto dir = test::tempDir("swept_volume_chains");
  constexpr int kMinCases = 10000;
  constexpr int kMinSSteps = 20;     // samples of the motion per segment (more when subdivided)
  constexpr int kSurfaceExtra = 32;  // random surface points per body, beyond its vertices
  constexpr int kExactEvery = 16;    // every 16th case is decided by exact hull distances only
  const double kInflations[] = {0.005, 0.01, 0.03, 0.1};
  const int kSubdivisions[] = {1, 2, 4, 8, 16, 64};

  int cases = 0, held_cases = 0, chains = 0, failures = 0;
  UnionCheck check;
  while (cases < kMinCases && failures < 5) {
    const int chain = chains++;
    const std::string urdf = randomChainUrdf(rng);
    const auto urdf_path = dir / ("chain_" + std::to_string(chain) + ".urdf");
    { std::ofstream(urdf_path) << urdf; }
    RobotModel robot = RobotModel::loadUrdf(urdf_path);
    robot.setBasePose(poseFromXyzRpy(
        Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)),
        Vec3(uniform(rng, -M_PI, M_PI), uniform(rng, -1, 1), uniform(rng, -M_PI, M_PI))));
    const std::vector<LinkArtifacts> links = computeLinkArtifacts(robot);
    ASSERT_EQ(static_cast<int>(links.size()), robot.numLinks());
    // Bodies: every link, then the held object (slot numLinks()).
    const int held_slot = robot.numLinks();
    std::vector<BodySamples> samples(robot.numLinks() + 1);
    for (int i = 0; i < robot.numLinks(); ++i) {
      TriangleMesh m;
      for (const Shape& sh : robot.link(i).collision) m.append(sh.toMesh());
      ASSERT_EQ(m.empty(), links[i].hull.vertices.empty()) << "seed " << seed << " chain " << chain;
      samples[i] = bodySamples(m, links[i].hull, kSurfaceExtra, rng);
    }

    for (int sweep = 0; sweep < 4 && failures < 5; ++sweep) {
      SweepOptions sopt;
      sopt.max_inflation = kInflations[uniformInt(rng, 0, 3)];
      sopt.max_subdivisions =
          kSubdivisions[std::discrete_distribution<int>({32, 20, 16, 8, 4, 1})(rng)];
      const SweepBuilder builder(robot, links, sopt);
      // Paths of 1 (a configuration), 2 or 3 waypoints.
      const int r = uniformInt(rng, 0, 19);
      const int waypoints = r == 0 ? 1 : r < 16 ? 2 : 3;
      std::vector<Eigen::VectorXd> path{randomConfig(robot, rng)};
      while (static_cast<int>(path.size()) < waypoints)
        path.push_back(randomNext(robot, path.back(), rng));
      // Often a held object, rigid in the end-effector frame.
      const bool with_held = uniformInt(rng, 0, 9) < 7;
      TriangleMesh held_hull_E;
      samples[held_slot] = {};
      if (with_held) {
        const TriangleMesh held_E =
            (uniformInt(rng, 0, 1)
                 ? makeBox(Vec3(uniform(rng, 0.03, 0.3), uniform(rng, 0.03, 0.3),
                                uniform(rng, 0.03, 0.3)))
                 : makeCylinder(uniform(rng, 0.02, 0.15), uniform(rng, 0.05, 0.3)))
                .transformed(poseFromXyzRpy(
                    Vec3(uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2)),
                    Vec3(uniform(rng, -M_PI, M_PI), uniform(rng, -1, 1),
                         uniform(rng, -M_PI, M_PI))));
        held_hull_E = convexHull(held_E);
        samples[held_slot] = bodySamples(held_E, held_hull_E, kSurfaceExtra, rng, &held_hull_E);
      }
      std::vector<SweptHull> out;
      builder.sweepPath(path, with_held ? &held_hull_E : nullptr, out);

      // Volumes per body, in emission (path) order. A body that does not
      // move (the root) gets the same points in every piece: one hull.
      std::vector<std::vector<RefVolume>> by_body(robot.numLinks() + 1);
      for (const SweptHull& h : out) {
        ASSERT_GE(h.inflation, 0.0);
        ASSERT_LE(h.inflation, 1e3);
        ASSERT_FALSE(h.points.empty());
        ASSERT_TRUE(h.link == -1 || (h.link >= 0 && h.link < robot.numLinks())) << h.link;
        auto& list = by_body[h.link < 0 ? held_slot : h.link];
        RefVolume rv{&h, nullptr};
        if (!list.empty() && list.back().swept->points == h.points) rv.hull = list.back().hull;
        list.push_back(rv);
      }

      std::vector<Pose> X_WL;
      const int n_segments = std::max(1, static_cast<int>(path.size()) - 1);
      for (int ps = 0; ps < n_segments && failures < 5; ++ps) {
        const Eigen::VectorXd& qa = path[ps];
        const Eigen::VectorXd& qb = path.size() > 1 ? path[ps + 1] : path[ps];
        for (int body = 0; body <= robot.numLinks() && failures < 5; ++body) {
          if (samples[body].all.empty()) continue;
          auto& vols = by_body[body];
          ASSERT_FALSE(vols.empty())
              << "seed " << seed << " chain " << chain << ": no volume for body " << body;
          const bool exact_only = cases % kExactEvery == 0;
          ++cases;
          held_cases += body == held_slot;
          // About one sample per subdivision piece or more, wherever the pieces fall.
          const int steps = std::max(kMinSSteps, static_cast<int>(vols.size()) + 2);
          size_t hint = 0;
          for (int k = 0; k < steps; ++k) {
            const double s = static_cast<double>(k) / (steps - 1);
            robot.forwardKinematics(qa + (qb - qa) * s, X_WL);
            const Pose& X = body == held_slot ? X_WL[robot.endEffector()] : X_WL[body];
            Vec3 bad;
            double excess = 0;
            if (check.contains(vols, samples[body], X, exact_only, hint, bad, excess)) continue;
            ++failures;
            ADD_FAILURE() << "seed " << seed << ", chain " << chain << " (" << urdf_path
                          << "), sweep " << sweep << ", path segment " << ps << ": "
                          << (body == held_slot ? std::string("held object")
                                                : "link " + std::to_string(body))
                          << " point " << bad.transpose() << " at s = " << s
                          << " of q_a = " << fmt(qa) << " -> q_b = " << fmt(qb) << " is " << excess
                          << " m outside every inflated hull (" << vols.size()
                          << " volumes; max_inflation " << sopt.max_inflation
                          << ", max_subdivisions " << sopt.max_subdivisions << ")\nURDF:\n"
                          << urdf;
            break;
          }
        }
      }
    }
  }
  EXPECT_GE(cases, kMinCases);
  EXPECT_GT(held_cases, 1000);
  std::cout << "[ info ] seed " << seed << ": " << chains << " chains, " << cases
            << " (segment, body) cases (" << held_cases << " held object); " << check.key_points
            << " extreme points checked (poses held by " << check.by_chord
            << " chord certificates, " << check.by_hull << " exact hull distances), "
            << check.implied_points << " surface samples implied by convexity, "
            << check.single_points << " checked singly (" << check.union_fallbacks
            << " poses needed the union); largest distance / inflation " << check.worst_ratio
            << "\n";
  // Both certificates were used, and the bound is not vacuous: extreme
  // points do leave the plain hull of the end poses and need a good part of
  // the inflation.
  EXPECT_GT(check.by_chord, 0);
  EXPECT_GT(check.by_hull, 5000);
  EXPECT_GT(check.worst_ratio, 0.5);
  if (failures == 0) std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------------------
// SweptVolumeSet against the exact polytope distance.

// Loads a random chain (boxes only, so that hulls stay small) from `dir`.
RobotModel loadRandomChain(std::mt19937& rng, const std::filesystem::path& dir, int index) {
  const auto path = dir / ("set_chain_" + std::to_string(index) + ".urdf");
  std::ofstream(path) << randomChainUrdf(rng, true);
  return RobotModel::loadUrdf(path);
}

Pose randomPose(std::mt19937& rng, const Vec3& p) {
  return poseFromXyzRpy(p, Vec3(uniform(rng, -M_PI, M_PI), uniform(rng, -M_PI / 2, M_PI / 2),
                                uniform(rng, -M_PI, M_PI)));
}

std::vector<Vec3> placed(const TriangleMesh& mesh, const Pose& X) {
  std::vector<Vec3> out;
  for (const auto& v : mesh.vertices) out.push_back(X * v);
  return out;
}

// Smallest (signed separation - inflation) of the placed query over every
// volume (negative: overlapping), and whether every volume's value is farther
// than `band` from 0.
struct Margin {
  double min = kInf;
  bool decided = true;
};

Margin exactMargin(const std::vector<Polytope>& hulls, const std::vector<SweptHull>& vols,
                   const Polytope& query, double band) {
  Margin m;
  for (size_t i = 0; i < vols.size(); ++i) {
    const double infl = vols[i].inflation;
    // Far apart boxes decide without the polytope distance.
    if (boxDistance(query.box, hulls[i].box) > infl + 1e-3) continue;
    const double margin = polytopeDistance(query, hulls[i]) - infl;
    m.min = std::min(m.min, margin);
    if (std::abs(margin) <= band) m.decided = false;
  }
  return m;
}

TEST(SweptVolumeSet, IntersectsAgreesWithTheExactDistanceOnRandomPlacements) {
  const std::uint32_t seed = 4072007;
  std::mt19937 rng(seed);
  const auto dir = test::tempDir("swept_volume_set");
  constexpr double kBand = 1e-6;
  int decided = 0, hits = 0, misses = 0, near = 0, failures = 0, placements = 0;
  for (int chain = 0; chain < 12 && failures < 10; ++chain) {
    RobotModel robot = loadRandomChain(rng, dir, chain);
    const std::vector<LinkArtifacts> links = computeLinkArtifacts(robot);
    SweepOptions sopt;
    sopt.max_inflation = std::uniform_real_distribution<double>(0.005, 0.05)(rng);
    sopt.max_subdivisions = 8;
    const SweepBuilder builder(robot, links, sopt);
    std::vector<Eigen::VectorXd> path{randomConfig(robot, rng)};
    path.push_back(randomNext(robot, path.back(), rng));
    const TriangleMesh held =
        makeBox(Vec3(0.1, 0.06, 0.04)).transformed(randomPose(rng, Vec3(0, 0, 0.1)));
    std::vector<SweptHull> vols;
    builder.sweepPath(path, chain % 2 ? &held : nullptr, vols);
    ASSERT_FALSE(vols.empty());
    std::vector<Polytope> hulls;
    for (const auto& v : vols) hulls.push_back(makePolytope(v.points));

    SweptVolumeSet set;
    set.add(vols);
    ASSERT_EQ(set.size(), vols.size());
    // Convex query meshes; the set uses the convex hull of their vertices.
    const std::vector<TriangleMesh> queries = {makeBox(Vec3(0.02, 0.02, 0.02)),
                                               makeBox(Vec3(0.2, 0.05, 0.1)),
                                               convexHull(makeCylinder(0.04, 0.15, 12))};
    std::vector<int> ids;
    for (const auto& q : queries) ids.push_back(set.addQueryMesh(q));

    for (int k = 0; k < 100 && failures < 10; ++k) {
      const int qi = k % 3;
      // Around a random point of a random volume, at distances from deep
      // inside to clearly outside.
      const SweptHull& target = vols[uniformInt(rng, 0, static_cast<int>(vols.size()) - 1)];
      const Vec3 anchor =
          target.points[uniformInt(rng, 0, static_cast<int>(target.points.size()) - 1)];
      const double spread =
          std::array<double, 5>{0.005, 0.03, 0.1, 0.3, 0.6}[uniformInt(rng, 0, 4)];
      const Pose X = randomPose(rng, anchor + spread * randomUnit(rng) * uniform(rng, 0, 2));
      const Polytope Q = makePolytope(placed(queries[qi], X));
      const Margin m = exactMargin(hulls, vols, Q, kBand);
      ++placements;
      if (!m.decided) {
        ++near;
        continue;
      }
      ++decided;
      const bool expected = m.min < 0;
      (expected ? hits : misses) += 1;
      const bool got = set.intersects(ids[qi], X);
      if (got != expected) {
        ++failures;
        ADD_FAILURE() << "seed " << seed << ", chain " << chain << ", placement " << k << ", query "
                      << qi << ": intersects() = " << got << " but the exact distance is "
                      << (m.min < 0 ? "inside" : "outside") << " the inflation by "
                      << std::abs(m.min) << " m\nX_W translation " << X.translation().transpose()
                      << "\nX_W rotation\n"
                      << X.linear();
      }
    }
  }
  std::cout << "[ info ] seed " << seed << ": " << placements << " placements, " << decided
            << " decided (" << hits << " intersecting, " << misses << " apart), " << near
            << " within " << kBand << " m of an inflated boundary\n";
  EXPECT_GE(decided, 1000);
  EXPECT_GE(hits, 200);
  EXPECT_GE(misses, 200);
  if (failures == 0) std::filesystem::remove_all(dir);
}

// Near the boundary: the query is slid along a line until its exact margin
// to the nearest inflated hull is a chosen value, from 1e-5 to 5e-3 m either
// side. intersects() must say "overlap" for every negative margin and "apart"
// for every positive one.
TEST(SweptVolumeSet, IntersectsResolvesOverlapsNearTheInflatedBoundary) {
  const std::uint32_t seed = 1807;
  std::mt19937 rng(seed);
  const auto dir = test::tempDir("swept_volume_set_near");
  int checked = 0, failures = 0;
  double worst_missed_overlap = 0.0, worst_false_overlap = 0.0;
  for (int chain = 0; chain < 6; ++chain) {
    RobotModel robot = loadRandomChain(rng, dir, chain);
    const std::vector<LinkArtifacts> links = computeLinkArtifacts(robot);
    const SweepBuilder builder(robot, links, SweepOptions{0.02, 4});
    std::vector<Eigen::VectorXd> path{randomConfig(robot, rng)};
    path.push_back(randomNext(robot, path.back(), rng));
    std::vector<SweptHull> vols;
    builder.sweepPath(path, nullptr, vols);
    std::vector<Polytope> hulls;
    for (const auto& v : vols) hulls.push_back(makePolytope(v.points));
    SweptVolumeSet set;
    set.add(vols);
    const TriangleMesh query = makeBox(Vec3(0.03, 0.02, 0.01));
    const int id = set.addQueryMesh(query);
    for (int k = 0; k < 24; ++k) {
      // From far outside towards a point of a volume.
      const SweptHull& target = vols[uniformInt(rng, 0, static_cast<int>(vols.size()) - 1)];
      const Vec3 goal =
          target.points[uniformInt(rng, 0, static_cast<int>(target.points.size()) - 1)];
      const Vec3 dir_out = randomUnit(rng);
      const Pose R = randomPose(rng, Vec3::Zero());
      auto poseAt = [&](double t) {
        Pose X = R;
        X.translation() = goal + t * dir_out;
        return X;
      };
      auto marginAt = [&](double t) {
        return exactMargin(hulls, vols, makePolytope(placed(query, poseAt(t))), 0.0).min;
      };
      double lo = 0.0, hi = 3.0;  // margin(lo) < 0 < margin(hi)
      if (!(marginAt(lo) < 0) || !(marginAt(hi) > 0)) continue;
      for (int it = 0; it < 44; ++it) {
        const double mid = 0.5 * (lo + hi);
        (marginAt(mid) < 0 ? lo : hi) = mid;
      }
      // The margin grows at most one-for-one with t (|dir_out| = 1), so a
      // step of delta beyond the boundary moves the margin by at most delta;
      // the exact margin is recomputed and is what decides.
      for (double delta : {1e-5, 1e-4, 1e-3, 5e-3}) {
        for (double sign : {-1.0, 1.0}) {
          double t = sign < 0 ? lo - delta : hi + delta;
          if (t < 0) continue;
          const double margin = marginAt(t);
          if (std::abs(margin) < 1e-6) continue;
          ++checked;
          const bool got = set.intersects(id, poseAt(t));
          if (got != (margin < 0)) {
            if (margin < 0)
              worst_missed_overlap = std::max(worst_missed_overlap, -margin);
            else
              worst_false_overlap = std::max(worst_false_overlap, margin);
            if (++failures <= 5)
              ADD_FAILURE() << "seed " << seed << ", chain " << chain << ", line " << k
                            << ": intersects() = " << got
                            << " for a query whose exact margin to the inflated hulls is " << margin
                            << " m (negative: overlapping); translation "
                            << poseAt(t).translation().transpose();
          }
        }
      }
    }
  }
  std::cout << "[ info ] seed " << seed << ": " << checked << " near-boundary placements, "
            << failures << " wrong; largest overlap reported apart " << worst_missed_overlap
            << " m, largest gap reported overlapping " << worst_false_overlap << " m\n";
  EXPECT_GE(checked, 500);
  if (failures == 0) std::filesystem::remove_all(dir);
}

// The planar arm of the paper's Fig. 7 sweeping two paths on opposite sides.
class PlanarSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = RobotModel::loadUrdf(test::scenesDir() / "planar_cubicle" / "robot" / "planar3.urdf");
    links_ = computeLinkArtifacts(robot_);
    const SweepBuilder builder(robot_, links_, SweepOptions{0.02, 16});
    Eigen::VectorXd a(3), b(3), c(3), d(3);
    a << -0.2, 0.3, 0.3;
    b << 0.2, 0.1, -0.2;
    c << M_PI - 0.2, 0.3, 0.3;
    d << M_PI - 0.1, -0.2, 0.4;
    builder.sweepPath({a, b}, nullptr, path_a_);
    builder.sweepPath({c, d}, nullptr, path_b_);
    ASSERT_FALSE(path_a_.empty());
    ASSERT_FALSE(path_b_.empty());
    for (const auto& v : path_a_) hulls_a_.push_back(makePolytope(v.points));
    for (const auto& v : path_b_) hulls_b_.push_back(makePolytope(v.points));
  }

  // The volume of `vols` with the largest inflation.
  static size_t mostInflated(const std::vector<SweptHull>& vols) {
    size_t best = 0;
    for (size_t i = 0; i < vols.size(); ++i)
      if (vols[i].inflation > vols[best].inflation) best = i;
    return best;
  }

  // A pose for the query (a small cube) centred `dist` outside the plain
  // hull of volume i of `vols`, straight out from the middle of its largest face.
  static Pose outsideFace(const Polytope& P, double dist) {
    size_t best = 0;
    double best_area = -1;
    for (size_t f = 0; f < P.mesh.triangles.size(); ++f) {
      const auto& t = P.mesh.triangles[f];
      const double area = (P.mesh.vertices[t[1]] - P.mesh.vertices[t[0]])
                              .cross(P.mesh.vertices[t[2]] - P.mesh.vertices[t[0]])
                              .norm();
      if (area > best_area) best_area = area, best = f;
    }
    const auto& t = P.mesh.triangles[best];
    const Vec3 c = (P.mesh.vertices[t[0]] + P.mesh.vertices[t[1]] + P.mesh.vertices[t[2]]) / 3.0;
    Pose X = Pose::Identity();
    X.translation() = c + P.normal[best] * dist;
    return X;
  }

  RobotModel robot_;
  std::vector<LinkArtifacts> links_;
  std::vector<SweptHull> path_a_, path_b_;
  std::vector<Polytope> hulls_a_, hulls_b_;
};

TEST_F(PlanarSweep, QueryInsideAVolumeIntersectsAndFarAwayDoesNot) {
  SweptVolumeSet set;
  EXPECT_EQ(set.size(), 0u);
  const double h = 0.004;  // query cube half size
  const TriangleMesh cube = makeBox(Vec3::Constant(2 * h));
  const int id = set.addQueryMesh(cube);
  // Nothing to intersect yet.
  EXPECT_FALSE(set.intersects(id, Pose::Identity()));
  set.add(path_a_);
  ASSERT_EQ(set.size(), path_a_.size());
  for (size_t i = 0; i < path_a_.size(); ++i) {
    EXPECT_EQ(set.volume(i).points, path_a_[i].points);
    EXPECT_EQ(set.volume(i).inflation, path_a_[i].inflation);
    EXPECT_EQ(set.volume(i).link, path_a_[i].link);
    // At the centroid of a volume's points: inside.
    Vec3 c = Vec3::Zero();
    for (const auto& p : path_a_[i].points) c += p;
    c /= static_cast<double>(path_a_[i].points.size());
    Pose X = Pose::Identity();
    X.translation() = c;
    EXPECT_TRUE(set.intersects(id, X)) << "volume " << i;
  }
  // 5 m away from everything the arm (reach 1.2 m) can sweep.
  Pose far = Pose::Identity();
  far.translation() = Vec3(5, 5, 0.05);
  EXPECT_FALSE(set.intersects(id, far));

  // Just outside the plain hull but within the inflation: intersects; beyond
  // the inflation by a clear margin (checked exactly): apart.
  const size_t i = mostInflated(path_a_);
  const double infl = path_a_[i].inflation;
  ASSERT_GT(infl, 0.004) << "the test needs a volume grown by more than a few millimetres";
  const Pose in_band = outsideFace(hulls_a_[i], h + 0.5 * infl);
  EXPECT_LE(pointPolytopeDistance(hulls_a_[i], in_band.translation()), h + 0.5 * infl + 1e-9);
  EXPECT_TRUE(set.intersects(id, in_band)) << "inflation " << infl << " is not used";
  const Pose beyond = outsideFace(hulls_a_[i], h + infl + 0.003);
  const Polytope Q = makePolytope(placed(cube, beyond));
  const Margin m = exactMargin(hulls_a_, path_a_, Q, 1e-6);
  ASSERT_GT(m.min, 0.001) << "the placement must be clear of every inflated hull";
  EXPECT_FALSE(set.intersects(id, beyond));
  // A margin grows the query by a ball. `beyond` is at most 3 mm clear of
  // volume i (the cube's centre is 3 mm + h beyond its inflated face) and at
  // least 1 mm clear of every volume (m.min covers the volumes whose boxes
  // come within 1 mm): a 6 mm margin meets volume i, 0.5 mm meets nothing.
  EXPECT_TRUE(set.intersects(id, beyond, 0.006));
  EXPECT_FALSE(set.intersects(id, beyond, 0.0005));
}

TEST_F(PlanarSweep, TruncateDropsLaterVolumesAndKeepsQueryMeshes) {
  SweptVolumeSet set;
  const int id = set.addQueryMesh(makeBox(Vec3::Constant(0.01)));
  set.add(path_a_);
  const size_t n_a = set.size();
  set.add(path_b_);
  ASSERT_EQ(set.size(), n_a + path_b_.size());

  auto centreOf = [](const SweptHull& v) {
    Vec3 c = Vec3::Zero();
    for (const auto& p : v.points) c += p;
    Pose X = Pose::Identity();
    X.translation() = c / static_cast<double>(v.points.size());
    return X;
  };
  // A point of path B's outermost link is far from all of path A (opposite sides).
  const size_t b_last = path_b_.size() - 1;
  const Pose in_b = centreOf(path_b_[b_last]);
  const Polytope Qb = makePolytope(placed(makeBox(Vec3::Constant(0.01)), in_b));
  ASSERT_GT(exactMargin(hulls_a_, path_a_, Qb, 1e-6).min, 0.01);
  const Pose in_a = centreOf(path_a_.back());
  EXPECT_TRUE(set.intersects(id, in_b));
  EXPECT_TRUE(set.intersects(id, in_a));

  set.truncate(n_a + 10 * path_b_.size());  // beyond the end: no change
  EXPECT_EQ(set.size(), n_a + path_b_.size());
  set.truncate(n_a);
  EXPECT_EQ(set.size(), n_a);
  EXPECT_FALSE(set.intersects(id, in_b)) << "a truncated volume still counts";
  EXPECT_TRUE(set.intersects(id, in_a)) << "query mesh or earlier volumes lost by truncate()";
  EXPECT_EQ(set.volume(n_a - 1).points, path_a_.back().points);

  // Backtracking and re-adding gives the same answers.
  set.add(path_b_);
  EXPECT_TRUE(set.intersects(id, in_b));
  set.truncate(0);
  EXPECT_EQ(set.size(), 0u);
  EXPECT_FALSE(set.intersects(id, in_a));
  // A query mesh added after truncation still works.
  const int id2 = set.addQueryMesh(makeBox(Vec3::Constant(0.02)));
  EXPECT_NE(id2, id);
  set.add(path_a_);
  EXPECT_TRUE(set.intersects(id2, in_a));
  EXPECT_TRUE(set.intersects(id, in_a));
}

}  // namespace
}  // namespace rsc
