// CollisionWorld (FCL) against an independent brute-force reference: exact
// triangle-triangle intersection and minimum distance over every triangle pair
// of the bodies' world meshes (MuJoCo's engine_collision_box_fuzz_test.cc idea).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/robot.h"
#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"
#include "rsc/surfaces/hull.h"
#include "test_support.h"

namespace rsc {
namespace {

using Eigen::Vector3d;

// Cases whose reference distance is this close to the decision threshold are
// numerically ambiguous and skipped.
constexpr double kBand = 1e-6;
// A crossing counts as certain only this far inside the triangle and this far
// off its plane.
constexpr double kRobustMargin = 1e-7;

// ---------------------------------------------------------------------------
// Brute-force reference (no FCL).

struct Tri {
  Vector3d v[3];
  Eigen::AlignedBox3d box;
};

struct RefBody {
  std::vector<Tri> tris;
  Eigen::AlignedBox3d box;
  // The mesh's vertex-connected parts, and whether every one is convex (its
  // volume is its CGAL hull's): then the world tests the body by its volume,
  // so that another body inside it collides (collision.h).
  std::vector<RefBody> components;
  bool volume = false;
};

RefBody trianglesOf(const TriangleMesh& mesh, const Pose& X_WB) {
  RefBody body;
  body.tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    Tri tri;
    for (int k = 0; k < 3; ++k) {
      tri.v[k] = X_WB * mesh.vertices[t[k]];
      tri.box.extend(tri.v[k]);
    }
    body.box.extend(tri.box);
    body.tris.push_back(tri);
  }
  return body;
}

RefBody worldBody(const TriangleMesh& mesh, const Pose& X_WB) {
  RefBody body = trianglesOf(mesh, X_WB);
  // Components by a flood over shared vertices.
  const int nv = static_cast<int>(mesh.vertices.size());
  std::vector<std::vector<int>> faces_of(nv);
  for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f)
    for (int k = 0; k < 3; ++k) faces_of[mesh.triangles[f][k]].push_back(f);
  std::vector<int> component(mesh.triangles.size(), -1);
  body.volume = !mesh.triangles.empty();
  for (int seed = 0; seed < static_cast<int>(mesh.triangles.size()); ++seed) {
    if (component[seed] >= 0) continue;
    TriangleMesh part;
    std::vector<int> stack{seed}, remap(nv, -1);
    component[seed] = seed;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      std::array<int, 3> tri{};
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[f][k];
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(part.vertices.size());
          part.vertices.push_back(mesh.vertices[v]);
        }
        tri[k] = remap[v];
        for (int g : faces_of[v])
          if (component[g] < 0) {
            component[g] = seed;
            stack.push_back(g);
          }
      }
      part.triangles.push_back(tri);
    }
    const double v = part.signedVolume(), h = convexHull(part).signedVolume();
    body.volume = body.volume && v > 0.0 && std::abs(h - v) <= 1e-9 * h;
    body.components.push_back(trianglesOf(part, X_WB));
  }
  return body;
}

double boxDistance(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Vector3d gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

// Ericson, Real-Time Collision Detection, 5.1.9.
double segmentSegmentDistance2(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2,
                               const Vector3d& q2) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= 1e-300 && e <= 1e-300) return r.squaredNorm();
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).squaredNorm();
}

// Ericson 5.1.5.
Vector3d closestPointOnTriangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Does segment pq cross triangle abc? With margin > 0 only when the crossing
// is at least `margin` off the plane at both ends and inside every edge.
bool segmentCrossesTriangle(const Vector3d& p, const Vector3d& q, const Tri& t, double margin) {
  const Vector3d& a = t.v[0];
  const Vector3d& b = t.v[1];
  const Vector3d& c = t.v[2];
  Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  if (len < 1e-300) return false;
  n /= len;
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if (margin > 0.0) {
    if (!(dp * dq < 0.0) || std::min(std::abs(dp), std::abs(dq)) <= margin) return false;
  } else {
    // Coplanar segments are left to the distance computation.
    if (dp * dq > 0.0 || (dp == 0.0 && dq == 0.0)) return false;
  }
  const Vector3d x = p + (q - p) * (dp / (dp - dq));
  const Vector3d* v[3] = {&a, &b, &c};
  for (int k = 0; k < 3; ++k) {
    const Vector3d& e0 = *v[k];
    const Vector3d& e1 = *v[(k + 1) % 3];
    const Vector3d e = e1 - e0;
    const double inside = e.cross(x - e0).dot(n) / e.norm();
    if (margin > 0.0 ? inside <= margin : inside < 0.0) return false;
  }
  return true;
}

// Non-coplanar triangles intersect iff an edge of one crosses the other.
bool trianglesCross(const Tri& s, const Tri& t, double margin) {
  for (int k = 0; k < 3; ++k) {
    if (segmentCrossesTriangle(s.v[k], s.v[(k + 1) % 3], t, margin)) return true;
    if (segmentCrossesTriangle(t.v[k], t.v[(k + 1) % 3], s, margin)) return true;
  }
  return false;
}

// Minimum distance between disjoint triangles: a vertex-face or an edge-edge pair.
double triangleDistance(const Tri& s, const Tri& t) {
  if (trianglesCross(s, t, 0.0)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      best = std::min(best,
                      segmentSegmentDistance2(s.v[i], s.v[(i + 1) % 3], t.v[j], t.v[(j + 1) % 3]));
    }
    best = std::min(
        best, (s.v[i] - closestPointOnTriangle(s.v[i], t.v[0], t.v[1], t.v[2])).squaredNorm());
    best = std::min(
        best, (t.v[i] - closestPointOnTriangle(t.v[i], s.v[0], s.v[1], s.v[2])).squaredNorm());
  }
  return std::sqrt(best);
}

struct PairEval {
  bool robust_hit = false;  // surfaces certainly cross
  double distance = 0.0;    // minimum distance, capped at the query's cap
  bool nested = false;      // a part of one inside a part of the other, a volume body
};

bool insideClosed(const Vector3d& p, const RefBody& body);

// A part of `inner` inside a part of `outer` (one vertex decides when the
// surfaces do not meet).
bool componentInside(const RefBody& inner, const RefBody& outer) {
  for (const RefBody& x : inner.components)
    for (const RefBody& y : outer.components)
      if (!x.tris.empty() && !y.tris.empty() && insideClosed(x.tris[0].v[0], y)) return true;
  return false;
}

PairEval evaluatePair(const RefBody& a, const RefBody& b, double cap) {
  PairEval out;
  out.nested = (b.volume && componentInside(a, b)) || (a.volume && componentInside(b, a));
  out.distance = cap;
  if (boxDistance(a.box, b.box) >= cap) return out;
  for (const Tri& s : a.tris) {
    // A triangle farther from b than the best distance can neither improve it
    // nor cross b (a crossing needs touching boxes).
    const double g_s = boxDistance(s.box, b.box);
    if (g_s > 0.0 && g_s >= out.distance) continue;
    for (const Tri& t : b.tris) {
      const double g = boxDistance(s.box, t.box);
      if (g == 0.0 && !out.robust_hit && trianglesCross(s, t, kRobustMargin)) {
        out.robust_hit = true;
        out.distance = 0.0;
        return out;
      }
      if (g < out.distance) out.distance = std::min(out.distance, triangleDistance(s, t));
    }
  }
  return out;
}

// Is `p` inside the closed mesh? Parity of crossings along a fixed oblique ray.
bool insideClosed(const Vector3d& p, const RefBody& body) {
  if (!body.box.contains(p)) return false;
  const Vector3d q = p + 10.0 * Vector3d(0.5773, 0.5779, 0.5768).normalized();
  int crossings = 0;
  for (const Tri& t : body.tris) crossings += segmentCrossesTriangle(p, q, t, 0.0);
  return crossings % 2 == 1;
}

// A closed part of `a` nested inside one of `b` without the surfaces meeting
// (tested by one vertex, enough when the surfaces do not cross).
bool nestedIn(const std::vector<RefBody>& a, const std::vector<RefBody>& b) {
  for (const RefBody& x : a) {
    for (const RefBody& y : b) {
      if (!x.tris.empty() && !y.tris.empty() && insideClosed(x.tris[0].v[0], y)) return true;
    }
  }
  return false;
}

enum class Expect { Free, Hit, Ambiguous };

// Padding 0: the surfaces intersect, or (not for two links) one body lies in
// a convex part of the other (collision.h). Padding p > 0: closer than p.
Expect classify(const PairEval& e, double padding) {
  if (padding <= 0.0) {
    if (e.robust_hit) return Expect::Hit;
    if (e.distance <= kBand) return Expect::Ambiguous;
    return e.nested ? Expect::Hit : Expect::Free;
  }
  if (e.robust_hit || e.distance < padding - kBand) return Expect::Hit;
  return e.distance > padding + kBand ? Expect::Free : Expect::Ambiguous;
}

using BodyPair = std::pair<BodyRef, BodyRef>;

std::string refName(const Scene& s, const BodyRef& b) {
  switch (b.kind) {
    case BodyRef::Kind::RobotLink:
      return "link " + s.robot_model.link(b.index).name;
    case BodyRef::Kind::Static:
      return "static " + s.statics[b.index].name;
    case BodyRef::Kind::Movable:
      return "movable " + s.movables[b.index].name;
  }
  return "?";
}

// Order-free key of a pair for set comparison.
std::pair<std::string, std::string> pairKey(const Scene& s, const BodyPair& p) {
  std::string a = refName(s, p.first), b = refName(s, p.second);
  if (b < a) std::swap(a, b);
  return {a, b};
}

struct Outcome {
  std::set<std::pair<std::string, std::string>> hits;
  std::vector<std::string> ambiguous;
};

// The brute-force world: link meshes in link frames, statics, and movables at
// poses the test keeps itself.
class Reference {
 public:
  explicit Reference(const Scene& scene) : scene_(scene) {
    const RobotModel& robot = scene.robot_model;
    link_meshes_.resize(robot.numLinks());
    for (int i = 0; i < robot.numLinks(); ++i) {
      for (const Shape& shape : robot.link(i).collision) link_meshes_[i].append(shape.toMesh());
    }
    for (const auto& s : scene.statics) statics_.push_back(worldBody(s.mesh, s.X_WO));
    for (const auto& m : scene.movables) poses_.push_back(m.X_WO);
    for (const auto& [a, b] : scene.robot.disable_collisions) {
      disabled_.insert({robot.linkIndex(a), robot.linkIndex(b)});
      disabled_.insert({robot.linkIndex(b), robot.linkIndex(a)});
    }
    for (const auto& g : scene.robot.gripper_links) gripper_.insert(robot.linkIndex(g));
  }

  void setObjectPose(int m, const Pose& X_WO) { poses_[m] = X_WO; }

  // Every pair a robot query checks, with its brute-force evaluation
  // (distances capped at `cap`).
  std::vector<std::pair<BodyPair, PairEval>> robotPairs(const Eigen::VectorXd& q,
                                                        const RobotQuery& query, double cap) const {
    const RobotModel& robot = scene_.robot_model;
    std::vector<Pose> X_WL;
    robot.forwardKinematics(q, X_WL);
    std::vector<RefBody> links;
    for (int i = 0; i < robot.numLinks(); ++i) links.push_back(worldBody(link_meshes_[i], X_WL[i]));
    const auto link = [](int i) { return BodyRef{BodyRef::Kind::RobotLink, i}; };
    const auto movable = [](int i) { return BodyRef{BodyRef::Kind::Movable, i}; };
    const auto stat = [](int i) { return BodyRef{BodyRef::Kind::Static, i}; };

    std::vector<std::pair<BodyPair, PairEval>> out;
    const auto check = [&](const RefBody& a, const RefBody& b, const BodyPair& pair) {
      if (a.tris.empty() || b.tris.empty()) return;
      PairEval e = evaluatePair(a, b, cap);
      // Link-link pairs count by their surfaces (collision.cpp testPair).
      if (pair.first.kind == BodyRef::Kind::RobotLink &&
          pair.second.kind == BodyRef::Kind::RobotLink)
        e.nested = false;
      out.emplace_back(pair, e);
    };
    for (int i = 0; i < robot.numLinks(); ++i) {
      if (query.statics) {
        for (std::size_t s = 0; s < statics_.size(); ++s)
          check(links[i], statics_[s], {link(i), stat(s)});
      }
      for (int m : query.movables) {
        if (m == query.held) continue;
        // A pair the query's matrix ignores (the gripper and an object it may touch).
        if (query.allowed && AllowedCollisions::ignored(query.allowed->get(link(i), movable(m))))
          continue;
        check(links[i], worldBody(scene_.movables[m].mesh, poses_[m]), {link(i), movable(m)});
      }
    }
    if (query.self) {
      for (int a = 0; a < robot.numLinks(); ++a) {
        for (int b = a + 1; b < robot.numLinks(); ++b) {
          if (robot.adjacent(a, b) || disabled_.count({a, b})) continue;
          check(links[a], links[b], {link(a), link(b)});
        }
      }
    }
    if (query.held >= 0) {
      const int h = query.held;
      const RefBody held =
          worldBody(scene_.movables[h].mesh, X_WL[robot.endEffector()] * query.X_EO);
      if (query.statics) {
        for (std::size_t s = 0; s < statics_.size(); ++s)
          check(held, statics_[s], {movable(h), stat(s)});
      }
      for (int m : query.movables) {
        if (m == h) continue;
        check(held, worldBody(scene_.movables[m].mesh, poses_[m]), {movable(h), movable(m)});
      }
      for (int i = 0; i < robot.numLinks(); ++i) {
        // The carried object against every link its query's matrix does not ignore.
        if (query.allowed && AllowedCollisions::ignored(query.allowed->get(link(i), movable(h))))
          continue;
        check(links[i], held, {link(i), movable(h)});
      }
    }
    return out;
  }

  // The closed parts of a body (each collision shape of a link) in the world.
  std::vector<RefBody> parts(const BodyRef& b, const Eigen::VectorXd& q,
                             const RobotQuery& query) const {
    std::vector<RefBody> out;
    std::vector<Pose> X_WL;
    scene_.robot_model.forwardKinematics(q, X_WL);
    switch (b.kind) {
      case BodyRef::Kind::RobotLink:
        for (const Shape& shape : scene_.robot_model.link(b.index).collision) {
          out.push_back(worldBody(shape.toMesh(), X_WL[b.index]));
        }
        break;
      case BodyRef::Kind::Static:
        out.push_back(statics_[b.index]);
        break;
      case BodyRef::Kind::Movable:
        out.push_back(worldBody(scene_.movables[b.index].mesh,
                                b.index == query.held
                                    ? X_WL[scene_.robot_model.endEffector()] * query.X_EO
                                    : poses_[b.index]));
        break;
    }
    return out;
  }

  Outcome robot(const Eigen::VectorXd& q, const RobotQuery& query, double padding) const {
    Outcome out;
    for (const auto& [pair, eval] : robotPairs(q, query, padding + 0.01)) {
      const Expect e = classify(eval, padding);
      if (e == Expect::Hit) out.hits.insert(pairKey(scene_, pair));
      if (e == Expect::Ambiguous) {
        out.ambiguous.push_back(refName(scene_, pair.first) + " / " + refName(scene_, pair.second));
      }
    }
    return out;
  }

  Outcome object(int movable, const Pose& X_WO, const ObjectQuery& query, double padding) const {
    Outcome out;
    const RefBody body = worldBody(scene_.movables[movable].mesh, X_WO);
    const BodyRef self{BodyRef::Kind::Movable, movable};
    const auto check = [&](const RefBody& other, const BodyRef& ref) {
      const Expect e = classify(evaluatePair(body, other, padding + 0.01), padding);
      if (e == Expect::Hit) out.hits.insert(pairKey(scene_, {self, ref}));
      if (e == Expect::Ambiguous) out.ambiguous.push_back(refName(scene_, ref));
    };
    if (query.statics) {
      for (std::size_t s = 0; s < statics_.size(); ++s) {
        check(statics_[s], {BodyRef::Kind::Static, static_cast<int>(s)});
      }
    }
    for (int m : query.movables) {
      if (m == movable) continue;
      check(worldBody(scene_.movables[m].mesh, poses_[m]), {BodyRef::Kind::Movable, m});
    }
    return out;
  }

 private:
  const Scene& scene_;
  std::vector<TriangleMesh> link_meshes_;
  std::vector<RefBody> statics_;
  std::vector<Pose> poses_;
  std::set<std::pair<int, int>> disabled_;
  std::set<int> gripper_;
};

// ---------------------------------------------------------------------------
// Helpers.

const Scene& testScene() {
  static const Scene scene = loadScene(test::dataDir() / "collision");
  return scene;
}

int linkIdx(const Scene& s, const std::string& name) {
  const int i = s.robot_model.linkIndex(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

// Copy-pasteable C++ for a failing case.
std::string poseCode(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "poseFromXyzQuat({%.17g, %.17g, %.17g}, Eigen::Quaterniond(%.17g, %.17g, %.17g, "
                "%.17g))",
                X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(),
                q.z());
  return buf;
}

std::string qCode(const Eigen::VectorXd& q) {
  std::ostringstream os;
  os.precision(17);
  os << "Eigen::VectorXd q(" << q.size() << "); q << ";
  for (int i = 0; i < q.size(); ++i) os << (i ? ", " : "") << q[i];
  os << ";";
  return os.str();
}

std::set<std::pair<std::string, std::string>> reportKeys(const Scene& s, const CollisionReport& r) {
  std::set<std::pair<std::string, std::string>> keys;
  for (const auto& p : r.pairs) keys.insert(pairKey(s, p));
  return keys;
}

std::string keysText(const std::set<std::pair<std::string, std::string>>& keys) {
  std::string out;
  for (const auto& [a, b] : keys) out += (out.empty() ? "" : ", ") + a + " vs " + b;
  return out.empty() ? "none" : out;
}

Pose randomPose(std::mt19937& rng, const Eigen::AlignedBox3d& region) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  const Vector3d p =
      region.min() + (region.max() - region.min()).cwiseProduct(Vector3d(u(rng), u(rng), u(rng)));
  return poseFromXyzQuat(p, q);
}

Eigen::VectorXd randomQ(std::mt19937& rng, const RobotModel& robot) {
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < q.size(); ++i) q[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
  return q;
}

RobotQuery everything() {
  RobotQuery q;
  q.movables = {0, 1};
  return q;
}

// Compares one robot query (early exit and all contacts) with the reference.
// Returns false for an ambiguous case; counts hits.
bool compareRobot(const CollisionWorld& world, const Reference& ref, const Eigen::VectorXd& q,
                  RobotQuery query, const std::string& context, Outcome* outcome = nullptr) {
  const Scene& s = world.scene();
  const Outcome expected = ref.robot(q, query, world.padding());
  if (outcome) *outcome = expected;
  if (!expected.ambiguous.empty()) return false;
  CollisionReport report;
  query.all_contacts = false;
  const bool hit = world.robotInCollision(q, query, &report);
  EXPECT_EQ(hit, !expected.hits.empty())
      << context << "\n  " << qCode(q) << "\n  expected: " << keysText(expected.hits)
      << "\n  got: " << world.describe(report);
  if (hit) {
    EXPECT_EQ(report.pairs.size(), 1u) << context << " (early exit reports one pair)";
    if (!report.pairs.empty()) {
      EXPECT_TRUE(expected.hits.count(pairKey(s, report.pairs[0])))
          << context << "\n  " << qCode(q) << "\n  reported " << world.describe(report)
          << ", expected one of " << keysText(expected.hits);
    }
  } else {
    EXPECT_TRUE(report.pairs.empty()) << context;
  }
  query.all_contacts = true;
  const bool hit_all = world.robotInCollision(q, query, &report);
  EXPECT_EQ(hit_all, hit) << context;
  EXPECT_EQ(reportKeys(s, report), expected.hits)
      << context << " (all_contacts)\n  " << qCode(q) << "\n  expected: " << keysText(expected.hits)
      << "\n  got: " << world.describe(report);
  EXPECT_EQ(report.pairs.size(), reportKeys(s, report).size()) << context << ": duplicate pairs";
  return true;
}

// ---------------------------------------------------------------------------
// Deterministic behaviour.

TEST(Collision, DescribeNamesBodies) {
  const Scene& s = testScene();
  const CollisionWorld world(s);
  EXPECT_EQ(world.describe(BodyRef{BodyRef::Kind::RobotLink, linkIdx(s, "forearm")}),
            "link 'forearm'");
  EXPECT_EQ(world.describe(BodyRef{BodyRef::Kind::Static, 0}), "static 'bench'");
  EXPECT_EQ(world.describe(BodyRef{BodyRef::Kind::Movable, 1}), "movable 'wedge'");
  CollisionReport r;
  EXPECT_EQ(world.describe(r), "no collision");
  r.pairs.push_back(
      {{BodyRef::Kind::RobotLink, linkIdx(s, "upper_arm")}, {BodyRef::Kind::Static, 0}});
  r.pairs.push_back({{BodyRef::Kind::RobotLink, linkIdx(s, "tool")}, {BodyRef::Kind::Movable, 0}});
  EXPECT_EQ(world.describe(r),
            "link 'upper_arm' vs static 'bench', link 'tool' vs movable 'block'");
}

TEST(Collision, StartConfigurationIsFree) {
  const Scene& s = testScene();
  const CollisionWorld world(s);
  RobotQuery query = everything();
  query.all_contacts = true;
  CollisionReport report;
  EXPECT_FALSE(world.robotInCollision(s.robot.start, query, &report)) << world.describe(report);
  EXPECT_TRUE(report.pairs.empty());
}

TEST(Collision, ReportIsResetBetweenQueries) {
  const Scene& s = testScene();
  const CollisionWorld world(s);
  const Reference ref(s);
  // Upper arm pitched down by 0.3: the forearm goes into the bench post.
  Eigen::VectorXd q(4);
  q << 0.0, 0.3, 0.0, 0.0;
  ASSERT_FALSE(ref.robot(q, everything(), 0.0).hits.empty()) << "fixture changed";
  CollisionReport report;
  EXPECT_TRUE(world.robotInCollision(q, everything(), &report));
  ASSERT_EQ(report.pairs.size(), 1u);
  EXPECT_EQ(report.pairs[0].second, (BodyRef{BodyRef::Kind::Static, 0}));
  EXPECT_FALSE(world.robotInCollision(s.robot.start, everything(), &report));
  EXPECT_TRUE(report.pairs.empty()) << world.describe(report);

  // The same for object queries.
  ObjectQuery oq;
  EXPECT_TRUE(world.objectInCollision(1, poseFromXyzRpy({0.5, 0, 0.2}, {0, 0, 0}), oq, &report));
  EXPECT_EQ(report.pairs.size(), 1u);
  EXPECT_FALSE(world.objectInCollision(1, poseFromXyzRpy({0, 0, 2}, {0, 0, 0}), oq, &report));
  EXPECT_TRUE(report.pairs.empty()) << world.describe(report);
}

TEST(Collision, AllContactsReportsEveryPair) {
  const Scene& s = testScene();
  CollisionWorld world(s);
  Reference ref(s);
  Eigen::VectorXd q(4);
  q << 0.0, 0.3, 0.0, 0.0;
  // Put both movables on the pitched-down arm.
  const std::vector<Pose> X_WL = [&] {
    std::vector<Pose> X;
    s.robot_model.forwardKinematics(q, X);
    return X;
  }();
  const Pose X_block = X_WL[linkIdx(s, "upper_arm")] * poseFromXyzRpy({0.15, 0, 0.03}, {0.3, 0, 0});
  const Pose X_wedge =
      X_WL[linkIdx(s, "upper_arm")] * poseFromXyzRpy({0.3, 0, -0.04}, {0, 0.2, 0.5});
  world.setObjectPose(0, X_block);
  world.setObjectPose(1, X_wedge);
  ref.setObjectPose(0, X_block);
  ref.setObjectPose(1, X_wedge);
  const Outcome expected = ref.robot(q, everything(), 0.0);
  ASSERT_TRUE(expected.ambiguous.empty());
  ASSERT_GE(expected.hits.size(), 3u) << keysText(expected.hits);

  RobotQuery query = everything();
  query.all_contacts = true;
  CollisionReport report;
  EXPECT_TRUE(world.robotInCollision(q, query, &report));
  EXPECT_EQ(reportKeys(s, report), expected.hits) << world.describe(report);
  query.all_contacts = false;
  EXPECT_TRUE(world.robotInCollision(q, query, &report));
  EXPECT_EQ(report.pairs.size(), 1u);

  // Without the movables in the query only the bench remains.
  query.movables.clear();
  query.all_contacts = true;
  EXPECT_TRUE(world.robotInCollision(q, query, &report));
  for (const auto& [a, b] : report.pairs) {
    EXPECT_NE(b.kind, BodyRef::Kind::Movable) << world.describe(report);
  }
  // Nothing but the movables.
  query = everything();
  query.statics = false;
  query.self = false;
  query.all_contacts = true;
  EXPECT_TRUE(world.robotInCollision(q, query, &report));
  for (const auto& [a, b] : report.pairs) {
    EXPECT_EQ(b.kind, BodyRef::Kind::Movable) << world.describe(report);
  }
}

TEST(Collision, DisabledPairIsSkipped) {
  const Scene& s = testScene();
  Scene all_pairs = s;  // same scene with every non-adjacent pair checked
  all_pairs.robot.disable_collisions.clear();
  const CollisionWorld world(s);
  const CollisionWorld strict(all_pairs);
  const Reference ref_strict(all_pairs);
  const int base = linkIdx(s, "base_link"), forearm = linkIdx(s, "forearm");
  const auto disabled_key =
      pairKey(s, {{BodyRef::Kind::RobotLink, base}, {BodyRef::Kind::RobotLink, forearm}});
  // Search (seeded) for a folded arm where the forearm hits the base and nothing else collides.
  const unsigned seed = 11;
  std::mt19937 rng(seed);
  RobotQuery query;
  query.all_contacts = true;
  int found = 0;
  for (int i = 0; i < 20000 && found < 5; ++i) {
    const Eigen::VectorXd q = randomQ(rng, s.robot_model);
    const Outcome o = ref_strict.robot(q, query, 0.0);
    if (!o.ambiguous.empty() || o.hits.size() != 1 || !o.hits.count(disabled_key)) continue;
    ++found;
    CollisionReport report;
    EXPECT_FALSE(world.robotInCollision(q, query, &report))
        << "seed " << seed << " " << qCode(q) << ": " << world.describe(report);
    EXPECT_TRUE(strict.robotInCollision(q, query, &report)) << "seed " << seed << " " << qCode(q);
    EXPECT_EQ(reportKeys(s, report).count(disabled_key), 1u) << world.describe(report);
  }
  EXPECT_EQ(found, 5) << "seed " << seed
                      << ": no configuration with only base_link/forearm touching";
}

TEST(Collision, HeldObjectMayTouchGripperOnly) {
  const Scene& s = testScene();
  Scene no_gripper = s;
  no_gripper.robot.gripper_links.clear();
  CollisionWorld world(s);
  const CollisionWorld strict(no_gripper);
  const Reference ref_strict(no_gripper);
  const Eigen::VectorXd q = s.robot.start;

  // The carry: the gripper links ignore the held object (none in `strict`).
  AllowedCollisions carry = world.allowed();
  carry.allowCarry(gripperLinks(s), 0);
  RobotQuery query;
  query.movables = {0, 1};
  query.held = 0;
  query.X_EO = poseFromXyzRpy({0.075, 0, 0}, {0, 0, 0});  // the block between the fingers
  query.all_contacts = true;
  const Outcome touching = ref_strict.robot(q, query, 0.0);
  ASSERT_TRUE(touching.ambiguous.empty());
  const auto finger_key =
      pairKey(s, {{BodyRef::Kind::RobotLink, linkIdx(s, "finger_l")}, {BodyRef::Kind::Movable, 0}});
  ASSERT_TRUE(touching.hits.count(finger_key)) << "fixture changed: " << keysText(touching.hits);

  CollisionReport report;
  RobotQuery strict_query = query;
  query.allowed = &carry;
  EXPECT_FALSE(world.robotInCollision(q, query, &report)) << world.describe(report);
  EXPECT_TRUE(strict.robotInCollision(q, strict_query, &report));
  EXPECT_EQ(reportKeys(s, report), touching.hits) << world.describe(report);

  // The held object's stored pose is ignored: put it across the upper arm.
  world.setObjectPose(0, s.robot_model.linkPose(q, linkIdx(s, "upper_arm")) *
                             poseFromXyzRpy({0.2, 0, 0}, {0, 0, 0}));
  EXPECT_FALSE(world.robotInCollision(q, query, &report)) << world.describe(report);
  RobotQuery not_held = query;
  not_held.held = -1;
  EXPECT_TRUE(world.robotInCollision(q, not_held, &report));
  EXPECT_EQ(world.describe(report), "link 'upper_arm' vs movable 'block'");

  // The held object against another movable: the wedge where the block is carried.
  world.resetObjectPoses();
  world.setObjectPose(1,
                      s.robot_model.endEffectorPose(q) * poseFromXyzRpy({0.1, 0, 0.03}, {0, 0, 0}));
  EXPECT_TRUE(world.robotInCollision(q, query, &report));
  EXPECT_EQ(reportKeys(s, report),
            (std::set<std::pair<std::string, std::string>>{
                pairKey(s, {{BodyRef::Kind::Movable, 0}, {BodyRef::Kind::Movable, 1}})}))
      << world.describe(report);
  query.movables = {0};  // the wedge is not listed: not checked
  EXPECT_FALSE(world.robotInCollision(q, query, &report)) << world.describe(report);
}

TEST(Collision, LinkPosesOverloadMatchesConfiguration) {
  const Scene& s = testScene();
  const CollisionWorld world(s, 0.01);
  const unsigned seed = 5;
  std::mt19937 rng(seed);
  RobotQuery query = everything();
  query.all_contacts = true;
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd q = randomQ(rng, s.robot_model);
    std::vector<Pose> X_WL;
    s.robot_model.forwardKinematics(q, X_WL);
    CollisionReport from_q, from_poses;
    const bool hit = world.robotInCollision(q, query, &from_q);
    EXPECT_EQ(world.robotInCollision(X_WL, query, &from_poses), hit)
        << "seed " << seed << " " << qCode(q);
    EXPECT_EQ(reportKeys(s, from_poses), reportKeys(s, from_q))
        << "seed " << seed << " " << qCode(q);
    hits += hit;
  }
  EXPECT_GT(hits, 20) << "seed " << seed;
  EXPECT_THROW(world.robotInCollision(std::vector<Pose>(2), query), std::invalid_argument);
}

TEST(Collision, GripperExemptMovableMayTouchGripperOnly) {
  const Scene& s = testScene();
  CollisionWorld world(s);
  Reference ref(s);
  const Eigen::VectorXd q = s.robot.start;
  // The block between the closing fingers: just grasped, not yet carried.
  const Pose X_grasped =
      s.robot_model.endEffectorPose(q) * poseFromXyzRpy({0.075, 0, 0}, {0, 0, 0});
  world.setObjectPose(0, X_grasped);
  ref.setObjectPose(0, X_grasped);
  RobotQuery query;
  query.movables = {0, 1};
  query.all_contacts = true;
  const Outcome touching = ref.robot(q, query, 0.0);
  ASSERT_TRUE(touching.ambiguous.empty());
  const auto finger_key =
      pairKey(s, {{BodyRef::Kind::RobotLink, linkIdx(s, "finger_r")}, {BodyRef::Kind::Movable, 0}});
  ASSERT_TRUE(touching.hits.count(finger_key)) << "fixture changed: " << keysText(touching.hits);
  CollisionReport report;
  EXPECT_TRUE(world.robotInCollision(q, query, &report));
  EXPECT_EQ(reportKeys(s, report), touching.hits) << world.describe(report);

  AllowedCollisions exempt = world.allowed();
  exempt.setLinks(gripperLinks(s), {BodyRef::Kind::Movable, 0}, AllowedCollisions::kIgnored);
  query.allowed = &exempt;
  ASSERT_TRUE(ref.robot(q, query, 0.0).hits.empty());
  EXPECT_FALSE(world.robotInCollision(q, query, &report)) << world.describe(report);

  // The other links are still checked: the block across the forearm, short of the tool.
  const Pose X_forearm =
      s.robot_model.linkPose(q, linkIdx(s, "forearm")) * poseFromXyzRpy({0.25, 0, 0}, {0, 0, 0});
  world.setObjectPose(0, X_forearm);
  EXPECT_TRUE(world.robotInCollision(q, query, &report));
  EXPECT_EQ(world.describe(report), "link 'forearm' vs movable 'block'");
}

TEST(Collision, InflatedLinkSwallowingAnObjectStillCollides) {
  const Scene& s = testScene();
  // The block sunk into the base box (top at z = 0.1) up to z = 0.11: inside the
  // base's inflated hull (top at z = 0.12), so no inflated surface meets it.
  const Pose X = poseFromXyzRpy({-0.08, -0.08, 0.07}, {0, 0, 0});
  const auto base_key = pairKey(
      s, {{BodyRef::Kind::RobotLink, linkIdx(s, "base_link")}, {BodyRef::Kind::Movable, 0}});
  RobotQuery query;
  query.movables = {0};
  query.all_contacts = true;
  for (const bool inflate : {false, true}) {
    CollisionWorld world(s, 0.02, inflate);
    world.setObjectPose(0, X);
    CollisionReport report;
    EXPECT_TRUE(world.robotInCollision(s.robot.start, query, &report)) << "inflate " << inflate;
    EXPECT_EQ(reportKeys(s, report).count(base_key), 1u)
        << "inflate " << inflate << ": " << world.describe(report);
  }
}

TEST(Collision, PaddingOnFaceToFaceGap) {
  const Scene& s = testScene();
  CollisionWorld world(s);
  // Block resting 0.01 above the bench foot (top at z = 0.08), clear of the post.
  const Pose X = poseFromXyzRpy({0.65, 0, 0.08 + 0.04 + 0.01}, {0, 0, 0});
  const ObjectQuery oq;
  EXPECT_FALSE(world.objectInCollision(0, X, oq));
  world.setPadding(0.005);
  EXPECT_FALSE(world.objectInCollision(0, X, oq));
  world.setPadding(0.02);
  EXPECT_EQ(world.padding(), 0.02);
  CollisionReport report;
  EXPECT_TRUE(world.objectInCollision(0, X, oq, &report));
  EXPECT_EQ(world.describe(report), "movable 'block' vs static 'bench'");
  world.setPadding(0.0);
  EXPECT_FALSE(world.objectInCollision(0, X, oq));
  // Movable against movable, the same gap.
  CollisionWorld padded(s, 0.02);
  padded.setObjectPose(1, poseFromXyzRpy({0, 0, 1}, {0, 0, 0}));
  ObjectQuery with_wedge;
  with_wedge.statics = false;
  with_wedge.movables = {1};
  // The wedge's bottom face (z = 0) spans x in [0, 0.1], y in [-0.04, 0.04]: 0.01 above the block.
  const Pose X_below = poseFromXyzRpy({0.05, 0, 1 - 0.04 - 0.01}, {0, 0, 0});
  EXPECT_TRUE(padded.objectInCollision(0, X_below, with_wedge));
  padded.setPadding(0.0);
  EXPECT_FALSE(padded.objectInCollision(0, X_below, with_wedge));
  EXPECT_THROW(padded.setPadding(-0.1), std::invalid_argument);
  EXPECT_THROW(CollisionWorld bad(s, std::nan("")), std::invalid_argument);
}

TEST(Collision, ObjectPosesAndMove) {
  const Scene& s = testScene();
  CollisionWorld world(s);
  EXPECT_EQ(&world.scene(), &s);
  EXPECT_TRUE(world.objectPose(1).isApprox(s.movables[1].X_WO));
  const Pose X = poseFromXyzRpy({0.1, 0, 0.22}, {0, 0, 0});
  world.setObjectPose(1, X);
  EXPECT_TRUE(world.objectPose(1).isApprox(X));
  // objectInCollision does not move the stored pose.
  ObjectQuery oq;
  world.objectInCollision(1, Pose::Identity(), oq);
  EXPECT_TRUE(world.objectPose(1).isApprox(X));
  // An object query never checks the object against itself.
  oq.movables = {0, 1};
  EXPECT_FALSE(world.objectInCollision(1, poseFromXyzRpy({0, 0, 2}, {0, 0, 0}), oq));

  RobotQuery rq;
  rq.movables = {1};
  rq.statics = false;
  rq.self = false;
  Eigen::VectorXd q(4);
  q << 0.0, 0.8, 0.0, 0.0;  // the pitched-down upper arm passes through where the wedge now is
  Reference ref(s);
  ref.setObjectPose(1, X);
  const bool expect_hit = !ref.robot(q, rq, 0.0).hits.empty();
  ASSERT_TRUE(expect_hit) << "fixture changed";
  EXPECT_EQ(world.robotInCollision(q, rq), expect_hit);

  CollisionWorld moved(std::move(world));
  EXPECT_EQ(&moved.scene(), &s);
  EXPECT_TRUE(moved.objectPose(1).isApprox(X));
  EXPECT_EQ(moved.robotInCollision(q, rq), expect_hit);
  CollisionWorld assigned(s, 0.01);
  assigned = std::move(moved);
  EXPECT_EQ(assigned.padding(), 0.0);
  EXPECT_EQ(assigned.robotInCollision(q, rq), expect_hit);
  assigned.resetObjectPoses();
  EXPECT_TRUE(assigned.objectPose(1).isApprox(s.movables[1].X_WO));

  EXPECT_THROW(assigned.setObjectPose(2, X), std::out_of_range);
  EXPECT_THROW(assigned.objectPose(-1), std::out_of_range);
  rq.movables = {5};
  EXPECT_THROW(assigned.robotInCollision(q, rq), std::out_of_range);
  EXPECT_THROW(assigned.objectInCollision(3, X, oq), std::out_of_range);
}

// ---------------------------------------------------------------------------
// Randomized comparison with the brute force.

void randomObjectCases(double padding, unsigned seed, int cases) {
  const Scene& s = testScene();
  CollisionWorld world(s, padding);
  Reference ref(s);
  // The block rests on the bench foot, so the wedge meets both bodies.
  const Pose X_block = poseFromXyzRpy({0.66, 0.05, 0.08 + 0.04}, {0, 0, 0.4});
  world.setObjectPose(0, X_block);
  ref.setObjectPose(0, X_block);
  Eigen::AlignedBox3d region = s.statics[0].mesh.transformed(s.statics[0].X_WO).bounds();
  region.extend(region.min() - Vector3d::Constant(0.08));
  region.extend(region.max() + Vector3d::Constant(0.08));

  ObjectQuery query;
  query.movables = {0, 1};
  std::mt19937 rng(seed);
  int hits = 0, frees = 0, skipped = 0;
  for (int i = 0; i < cases; ++i) {
    const Pose X = randomPose(rng, region);
    const Outcome expected = ref.object(1, X, query, padding);
    if (!expected.ambiguous.empty()) {
      ++skipped;
      continue;
    }
    const std::string context = "seed " + std::to_string(seed) + " case " + std::to_string(i) +
                                " padding " + std::to_string(padding) + " wedge at " + poseCode(X);
    CollisionReport report;
    query.all_contacts = false;
    const bool hit = world.objectInCollision(1, X, query, &report);
    ASSERT_EQ(hit, !expected.hits.empty()) << context << "\n  expected: " << keysText(expected.hits)
                                           << "\n  got: " << world.describe(report);
    EXPECT_EQ(report.pairs.size(), hit ? 1u : 0u) << context;
    query.all_contacts = true;
    world.objectInCollision(1, X, query, &report);
    ASSERT_EQ(reportKeys(s, report), expected.hits) << context << " (all_contacts)";
    (hit ? hits : frees)++;
  }
  std::printf("  seed %u, padding %g: %d colliding, %d free, %d ambiguous (skipped)\n", seed,
              padding, hits, frees, skipped);
  // Not a vacuous comparison: both outcomes occur often, few cases are ambiguous.
  EXPECT_GT(hits, cases / 5) << "seed " << seed;
  EXPECT_GT(frees, cases / 5) << "seed " << seed;
  EXPECT_LT(skipped, cases / 50) << "seed " << seed;
}

TEST(CollisionRandom, ObjectNearStaticMatchesBruteForce) { randomObjectCases(0.0, 1234, 1000); }

TEST(CollisionRandom, ObjectWithPaddingMatchesBruteForceDistance) {
  randomObjectCases(0.02, 4321, 1000);
}

void randomRobotCases(double padding, unsigned seed, int cases, bool held) {
  const Scene& s = testScene();
  CollisionWorld world(s, padding);
  Reference ref(s);
  RobotQuery query = everything();
  AllowedCollisions carry = world.allowed();
  if (held) {
    query.held = 0;
    query.X_EO = poseFromXyzRpy({0.075, 0, 0}, {0, 0, 0});
    carry.allowCarry(gripperLinks(s), 0);
    query.allowed = &carry;
  }
  std::mt19937 rng(seed);
  int hits = 0, frees = 0, skipped = 0, self_hits = 0, held_hits = 0;
  for (int i = 0; i < cases; ++i) {
    const Eigen::VectorXd q = randomQ(rng, s.robot_model);
    const std::string context = "seed " + std::to_string(seed) + " case " + std::to_string(i) +
                                " padding " + std::to_string(padding) + (held ? " held block" : "");
    Outcome o;
    if (!compareRobot(world, ref, q, query, context, &o)) {
      ++skipped;
      continue;
    }
    if (::testing::Test::HasFailure()) return;
    (o.hits.empty() ? frees : hits)++;
    for (const auto& [a, b] : o.hits) {
      if (a.rfind("link", 0) == 0 && b.rfind("link", 0) == 0) ++self_hits;
      if (a == "movable block" || b == "movable block") held_hits += held;
    }
  }
  std::printf(
      "  seed %u, padding %g%s: %d colliding (%d self pairs, %d held pairs), %d free, %d "
      "ambiguous (skipped)\n",
      seed, padding, held ? ", holding" : "", hits, self_hits, held_hits, frees, skipped);
  EXPECT_GT(hits, cases / 5) << "seed " << seed;
  EXPECT_GT(frees, cases / 10) << "seed " << seed;
  EXPECT_GT(self_hits, cases / 50) << "seed " << seed;
  if (held) {
    EXPECT_GT(held_hits, cases / 50) << "seed " << seed;
  }
  EXPECT_LT(skipped, cases / 50) << "seed " << seed;
}

TEST(CollisionRandom, RobotMatchesBruteForce) { randomRobotCases(0.0, 99, 600, false); }

TEST(CollisionRandom, RobotWithPaddingMatchesBruteForce) { randomRobotCases(0.02, 98, 300, false); }

TEST(CollisionRandom, RobotHoldingObjectMatchesBruteForce) { randomRobotCases(0.0, 97, 500, true); }

}  // namespace
}  // namespace rsc

namespace rsc {
namespace {

// With inflate_primitives, links made only of primitives (or nearly convex
// meshes) are grown by a cube
// of half-size `padding` and checked by boolean overlap: every pair closer
// than the padding is still found (conservative), and nothing is reported
// beyond sqrt(3) * padding per inflated body (the cube's corners). A convex
// movable is inflated the same way where it is carried.
// The same on a robot whose collision meshes sit at origins of their own
// (the Panda's URDF): a padded world (links grown as hulls of their shapes
// where they are posed in the link) finds every collision of the exact one.
TEST(CollisionRandom, InflatedMeshLinksAtShapeOriginsHoldTheExactLinks) {
  const Scene s = loadScene(test::scenesDir() / "panda_table");
  // Only the links with such a shape are tested.
  std::vector<char> offset(s.robot_model.numLinks(), 0);
  for (int i = 0; i < s.robot_model.numLinks(); ++i)
    for (const Shape& shape : s.robot_model.link(i).collision)
      offset[i] |= shape.kind == Shape::Kind::Mesh && !shape.X_LS.isApprox(Pose::Identity());
  ASSERT_NE(std::count(offset.begin(), offset.end(), 1), 0)
      << "the test needs a mesh shape at an origin of its own";
  const CollisionWorld exact(s, 0.0), padded(s, 0.01, /*inflate_primitives=*/true);
  std::mt19937 rng(21);
  RobotQuery query;
  query.self = false;
  query.links = &offset;
  for (int m = 0; m < static_cast<int>(s.movables.size()); ++m) query.movables.push_back(m);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::VectorXd q = randomQ(rng, s.robot_model);
    if (!exact.robotInCollision(q, query)) continue;
    ++hits;
    ASSERT_TRUE(padded.robotInCollision(q, query)) << "case " << i << " " << qCode(q);
  }
  EXPECT_GT(hits, 50);
}

TEST(CollisionRandom, InflatedPrimitiveLinksAreConservative) {
  const double p = 0.02;
  const Scene& s = testScene();
  const CollisionWorld world(s, p, /*inflate_primitives=*/true);
  const Reference ref(s);
  // Links of primitives and of meshes within a third of their hull's volume
  // (the forearm is a convex prism) are inflated as hulls.
  std::set<std::string> inflated;
  for (int i = 0; i < s.robot_model.numLinks(); ++i) {
    const Link& link = s.robot_model.link(i);
    bool hulls = !link.collision.empty();
    for (const Shape& shape : link.collision)
      hulls &= shape.kind != Shape::Kind::Mesh ||
               convexHull(*shape.mesh).signedVolume() <= 4.0 / 3.0 * shape.mesh->signedVolume();
    if (hulls) inflated.insert("link " + link.name);
  }
  ASSERT_EQ(inflated.count("link forearm"), 1u);
  ASSERT_EQ(inflated.size(), 7u);
  const std::string held_name = "movable " + s.movables[0].name;
  const TriangleMesh held_hull = convexHull(s.movables[0].mesh);
  ASSERT_NEAR(held_hull.signedVolume(), s.movables[0].mesh.signedVolume(), 1e-12)
      << "the held object of this test is convex";
  const double corner = std::sqrt(3.0) * p;

  const unsigned seed = 96;
  std::mt19937 rng(seed);
  int must_pairs = 0, extra_pairs = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::VectorXd q = randomQ(rng, s.robot_model);
    RobotQuery query = everything();
    query.all_contacts = true;
    if (i % 2) {
      query.held = 0;
      query.X_EO = poseFromXyzRpy({0.075, 0, 0}, {0, 0, 0});
    }
    CollisionReport report;
    const bool hit = world.robotInCollision(q, query, &report);
    const auto got = reportKeys(s, report);
    EXPECT_EQ(hit, !got.empty());
    const std::string context = "seed " + std::to_string(seed) + " case " + std::to_string(i) +
                                (query.held >= 0 ? " held block " : " ") + qCode(q);
    std::set<std::string> inflated_now = inflated;
    if (query.held >= 0) inflated_now.insert(held_name);
    for (const auto& [pair, eval] : ref.robotPairs(q, query, 2 * corner + 0.01)) {
      const auto key = pairKey(s, pair);
      const int n =
          static_cast<int>(inflated_now.count(key.first) + inflated_now.count(key.second));
      const double bound = n == 0 ? p : n * corner;
      const bool in1 = inflated_now.count(refName(s, pair.first)) > 0;
      const bool in2 = inflated_now.count(refName(s, pair.second)) > 0;
      const auto parts1 = ref.parts(pair.first, q, query);
      const auto parts2 = ref.parts(pair.second, q, query);
      // Nesting inside an inflated hull is detected; an inflated link nested
      // inside a mesh body is not (no surface meets; the same holds for every
      // mesh-surface check, padded or not), so such pairs are not required.
      const bool unseen =
          (in1 && !in2 && nestedIn(parts1, parts2)) || (in2 && !in1 && nestedIn(parts2, parts1));
      const bool must = eval.robust_hit || (eval.distance < p - kBand && !unseen);
      const bool may = eval.robust_hit || eval.distance < bound + kBand ||
                       nestedIn(parts1, parts2) || nestedIn(parts2, parts1);
      if (must) {
        ++must_pairs;
        EXPECT_TRUE(got.count(key)) << context << ": " << key.first << " vs " << key.second
                                    << " at distance " << eval.distance << " not reported";
      } else if (got.count(key)) {
        ++extra_pairs;
      }
      if (got.count(key)) {
        EXPECT_TRUE(may) << context << ": " << key.first << " vs " << key.second
                         << " reported at distance " << eval.distance << " > " << bound;
      }
    }
    if (::testing::Test::HasFailure()) return;
  }
  std::printf("  seed %u: %d pairs within padding, %d more reported by the inflated links\n", seed,
              must_pairs, extra_pairs);
  EXPECT_GT(must_pairs, 100);
}

// ---------------------------------------------------------------------------
// Object poses for one query (RobotQuery / ObjectQuery::object_poses) and the
// scoped override (ScopedObjectPose): no query writes the world's poses.

bool sameReport(const CollisionReport& a, const CollisionReport& b) {
  if (a.pairs != b.pairs || a.depths.size() != b.depths.size()) return false;
  for (std::size_t i = 0; i < a.depths.size(); ++i)
    if (!(a.depths[i] == b.depths[i]) && !(std::isnan(a.depths[i]) && std::isnan(b.depths[i])))
      return false;
  return true;
}

TEST(CollisionObjectPoses, OverridesAnswerAsSetObjectPose) {
  const Scene& s = testScene();
  const RobotModel& robot = s.robot_model;
  const Eigen::VectorXd lo = robot.lowerLimits(), hi = robot.upperLimits();
  const int n = static_cast<int>(s.movables.size());
  ASSERT_GE(n, 2);
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto randomPose = [&] {
    return poseFromXyzRpy({-0.6 + 1.2 * unit(rng), -0.6 + 1.2 * unit(rng), 0.6 * unit(rng)},
                          {3.0 * unit(rng), 3.0 * unit(rng), 3.0 * unit(rng)});
  };
  for (const double padding : {0.0, 0.01}) {
    CollisionWorld overridden(s, padding, padding > 0.0), moved(s, padding, padding > 0.0);
    const std::vector<Pose> stored = {overridden.objectPose(0), overridden.objectPose(1)};
    int robot_hits = 0, object_hits = 0;
    for (int k = 0; k < 3000; ++k) {
      Eigen::VectorXd q(robot.dof());
      for (int j = 0; j < robot.dof(); ++j) q[j] = lo[j] + (hi[j] - lo[j]) * unit(rng);
      // Object 1 (and sometimes 0) elsewhere; an entry listed twice counts
      // by its last pose.
      const Pose X1 = randomPose(), X0 = randomPose();
      RobotQuery rq;
      rq.movables = {0, 1};
      rq.all_contacts = true;
      rq.object_poses = {{1, randomPose()}, {1, X1}};
      moved.setObjectPose(1, X1);
      if (k % 2) {
        rq.object_poses.emplace_back(0, X0);
        moved.setObjectPose(0, X0);
      }
      if (k % 3 == 0) {  // a held object ignores its entry, as its stored pose
        rq.held = 0;
        rq.X_EO = poseFromXyzRpy({0.075, 0, 0}, {0, 0, 0});
      }
      CollisionReport a, b;
      const bool hit = overridden.robotInCollision(q, rq, &a);
      RobotQuery plain = rq;
      plain.object_poses.clear();
      EXPECT_EQ(hit, moved.robotInCollision(q, plain, &b)) << "case " << k;
      EXPECT_TRUE(sameReport(a, b))
          << "case " << k << ": " << overridden.describe(a) << " vs " << moved.describe(b);
      robot_hits += hit;

      ObjectQuery oq;
      oq.movables = {1};
      oq.all_contacts = true;
      oq.object_poses = rq.object_poses;
      const Pose X_block = randomPose();
      const bool ohit = overridden.objectInCollision(0, X_block, oq, &a);
      ObjectQuery oplain = oq;
      oplain.object_poses.clear();
      EXPECT_EQ(ohit, moved.objectInCollision(0, X_block, oplain, &b)) << "case " << k;
      EXPECT_TRUE(sameReport(a, b)) << "case " << k;
      object_hits += ohit;
      moved.resetObjectPoses();
      // The overriding world's stored poses never moved.
      ASSERT_TRUE(overridden.objectPose(0).isApprox(stored[0], 0.0));
      ASSERT_TRUE(overridden.objectPose(1).isApprox(stored[1], 0.0));
      if (::testing::Test::HasFailure()) return;
    }
    // Both answers occur.
    EXPECT_GT(robot_hits, 100);
    EXPECT_LT(robot_hits, 2900);
    EXPECT_GT(object_hits, 30);
    EXPECT_LT(object_hits, 2970);
  }
  CollisionWorld world(s);
  RobotQuery bad;
  bad.object_poses = {{n, Pose::Identity()}};
  EXPECT_THROW(world.robotInCollision(Eigen::VectorXd::Zero(robot.dof()), bad), std::out_of_range);
  ObjectQuery obad;
  obad.object_poses = {{-1, Pose::Identity()}};
  EXPECT_THROW(world.objectInCollision(0, Pose::Identity(), obad), std::out_of_range);
}

TEST(CollisionObjectPoses, ScopedOverrideRestoresOnException) {
  const Scene& s = testScene();
  CollisionWorld world(s);
  const Pose before = world.objectPose(1);
  const Pose there = poseFromXyzRpy({0.3, -0.2, 0.4}, {0.1, 0.2, 0.3});
  ObjectQuery oq;
  oq.movables = {1};
  // The block put where the wedge would be: a collision only while the
  // wedge is there.
  const Pose X_block = there;
  ASSERT_FALSE(world.objectInCollision(0, X_block, oq)) << "fixture changed";
  try {
    const ScopedObjectPose at(world, 1, there);
    EXPECT_TRUE(world.objectPose(1).isApprox(there, 0.0));
    EXPECT_TRUE(world.objectInCollision(0, X_block, oq));
    throw std::runtime_error("leaves the scope");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(world.objectPose(1).isApprox(before, 0.0));
  EXPECT_FALSE(world.objectInCollision(0, X_block, oq));
  {
    // Nested guards restore in turn.
    const ScopedObjectPose outer(world, 1, there);
    {
      const ScopedObjectPose inner(world, 1, Pose::Identity());
      EXPECT_TRUE(world.objectPose(1).isApprox(Pose::Identity(), 0.0));
    }
    EXPECT_TRUE(world.objectPose(1).isApprox(there, 0.0));
  }
  EXPECT_TRUE(world.objectPose(1).isApprox(before, 0.0));
  EXPECT_THROW(ScopedObjectPose(world, 5, there), std::out_of_range);
  EXPECT_TRUE(world.objectPose(1).isApprox(before, 0.0));
}

}  // namespace
}  // namespace rsc
