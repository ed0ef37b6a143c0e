#include "rsc/motion/swept_volume.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rsc/cache/artifacts.h"
#include "rsc/proximity/mpr.h"

namespace rsc {
namespace {

// A point set grown by a radius, for the support-function interface of mpr.h.
struct SupportSet {
  const Eigen::Vector3d* points;
  std::size_t count;
  double radius;
};

void support(const void* obj, const double dir[3], double out[3]) {
  const auto* s = static_cast<const SupportSet*>(obj);
  const Eigen::Vector3d d(dir[0], dir[1], dir[2]);
  std::size_t best = 0;
  double best_dot = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s->count; ++i) {
    const double v = s->points[i].dot(d);
    if (v > best_dot) {
      best_dot = v;
      best = i;
    }
  }
  Eigen::Vector3d p = s->points[best];
  const double n = d.norm();
  if (s->radius > 0 && n > 0) p += d * (s->radius / n);
  out[0] = p.x();
  out[1] = p.y();
  out[2] = p.z();
}

void center(const void* obj, double out[3]) {
  const auto* s = static_cast<const SupportSet*>(obj);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < s->count; ++i) c += s->points[i];
  c /= static_cast<double>(std::max<std::size_t>(1, s->count));
  out[0] = c.x();
  out[1] = c.y();
  out[2] = c.z();
}

Eigen::AlignedBox3d boxOf(const std::vector<Eigen::Vector3d>& pts, double grow) {
  Eigen::AlignedBox3d b;
  for (const auto& p : pts) b.extend(p);
  if (!b.isEmpty()) {
    b.min().array() -= grow;
    b.max().array() += grow;
  }
  return b;
}

// Per joint, the distance between consecutive joint origins along the chain
// from each planning joint to the end effector (prismatic travel included):
// a configuration-independent bound on how far the end effector is from the
// joint's axis.
Eigen::VectorXd chainReach(const RobotModel& robot) {
  const auto& pj = robot.planningJoints();
  Eigen::VectorXd reach = Eigen::VectorXd::Zero(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) {
    double r = 0.0;
    int link = robot.endEffector();
    while (link >= 0 && robot.link(link).parent_joint >= 0) {
      const int ji = robot.link(link).parent_joint;
      if (ji == pj[j]) break;
      const Joint& J = robot.joint(ji);
      r += J.X_PJ.translation().norm();
      if (J.type == JointType::Prismatic) r += std::max(std::abs(J.lower), std::abs(J.upper));
      link = J.parent_link;
    }
    reach[j] = r;
  }
  return reach;
}

}  // namespace

Eigen::VectorXd heldObjectLever(const RobotModel& robot, const TriangleMesh& held_hull_E) {
  double r_obj = 0.0;
  for (const auto& v : held_hull_E.vertices) r_obj = std::max(r_obj, v.norm());
  Eigen::VectorXd lever = chainReach(robot).array() + r_obj;
  const auto& pj = robot.planningJoints();
  for (int j = 0; j < robot.dof(); ++j)
    if (robot.joint(pj[j]).type == JointType::Prismatic) lever[j] = 1.0;
  return lever;
}

SweepBuilder::SweepBuilder(const RobotModel& robot, const std::vector<LinkArtifacts>& links,
                           SweepOptions options)
    : robot_(robot), links_(links), options_(options) {
  chains_.resize(robot_.numLinks());
  for (int i = 0; i < robot_.numLinks() && i < static_cast<int>(links_.size()); ++i) {
    const LinkArtifacts& la = links_[i];
    if (la.hull.vertices.empty()) continue;
    // lever[j] bounds the distance from joint j's origin for the joints above
    // the link's own; for its own joint (whose origin is the link frame's)
    // it bounds the distance from the axis only, the radius the rest.
    double radius = 0.0;
    for (const auto& v : la.hull.vertices) radius = std::max(radius, v.norm());
    std::vector<double> reach(la.lever.begin(), la.lever.end());
    reach.resize(robot_.dof(), 0.0);
    for (double& r : reach) r = std::max(r, radius);
    chains_[i] = chainOf(i, reach);
  }
}

SweepBuilder::Chain SweepBuilder::chainOf(int link, const std::vector<double>& reach) const {
  const auto& pj = robot_.planningJoints();
  Chain c;
  for (int cur = link; cur >= 0 && robot_.link(cur).parent_joint >= 0;) {
    const int ji = robot_.link(cur).parent_joint;
    const Joint& J = robot_.joint(ji);
    const auto it = std::find(pj.begin(), pj.end(), ji);
    if (it != pj.end() && J.type != JointType::Fixed) {
      const int j = static_cast<int>(it - pj.begin());
      c.joints.push_back(j);
      c.revolute.push_back(J.type == JointType::Prismatic ? 0 : 1);
      c.reach.push_back(j < static_cast<int>(reach.size()) ? reach[j] : 0.0);
    }
    cur = J.parent_link;
  }
  std::reverse(c.joints.begin(), c.joints.end());
  std::reverse(c.revolute.begin(), c.revolute.end());
  std::reverse(c.reach.begin(), c.reach.end());
  return c;
}

// Bound on |p''(t)| for every point p of a body along q(t) = q_a + t dq,
// t in [0, 1], where L bounds |p'(t)|. With u_j the velocity of p per unit
// of joint j (w_j x (p - o_j) about axis w_j through o_j, or w_j when
// prismatic), p' = sum_j dq_j u_j and p'' = sum_j dq_j u_j'. For a revolute
// j, u_j' = w_j' x (p - o_j) + w_j x (p' - o_j'), where |w_j'| <= A_j, the
// sum of |dq_i| over the revolute joints i above j; |p - o_j| <= R_j (reach);
// and p' - o_j' sums w_i x (p - o_j) dq_i over the revolute i above j (the
// prismatic ones move p and o_j alike) and u_i dq_i over i from j down, so
// |p' - o_j'| <= A_j R_j + L. Hence |u_j'| <= 2 A_j R_j + L; prismatic:
// |u_j'| = |w_j'| <= A_j.
double SweepBuilder::secondDerivativeBound(const Chain& c, const Eigen::VectorXd& dq, double L) {
  double a = 0.0, A = 0.0;
  for (std::size_t e = 0; e < c.joints.size(); ++e) {
    const double d = std::abs(dq[c.joints[e]]);
    a += c.revolute[e] ? d * (2.0 * A * c.reach[e] + L) : d * A;
    if (c.revolute[e]) A += d;
  }
  return a;
}

void SweepBuilder::sweepPath(const std::vector<Eigen::VectorXd>& path,
                             const TriangleMesh* held_hull_E, std::vector<SweptHull>& out) const {
  if (path.empty()) return;
  const int n_links = robot_.numLinks();
  const Eigen::VectorXd held_lever =
      held_hull_E ? heldObjectLever(robot_, *held_hull_E) : Eigen::VectorXd();
  // The held object's lever is a distance from each joint's origin already.
  const Chain held_chain =
      held_hull_E
          ? chainOf(robot_.endEffector(),
                    std::vector<double>(held_lever.data(), held_lever.data() + held_lever.size()))
          : Chain();
  std::vector<Pose> X_a, X_b;
  auto emit = [&](const std::vector<Eigen::Vector3d>& local, const Pose& A, const Pose& B,
                  double inflation, int link) {
    SweptHull h;
    h.points.reserve(2 * local.size());
    for (const auto& p : local) h.points.push_back(A * p);
    for (const auto& p : local) h.points.push_back(B * p);
    h.inflation = inflation;
    h.link = link;
    h.box = boxOf(h.points, inflation);
    out.push_back(std::move(h));
  };
  // Per body (links, then the held object): bounds over the whole segment on
  // the path length L of any of its points and on |p''| (a). Over one of k
  // equal pieces, a point strays from its chord between the piece's end
  // poses (which the hull contains) by at most min(L / (2k), a / (8k^2)):
  // it ends within half its path length of one end, and linear
  // interpolation errs by at most max |p''| / 8.
  std::vector<double> length(n_links + 1, 0.0), accel(n_links + 1, 0.0);
  const double budget = std::max(1e-9, options_.max_inflation);
  auto deviation = [](double L, double a, int k) {
    return std::min(0.5 * L / k, a / (8.0 * k * k));
  };
  // Pieces that bring a body's deviation within the budget.
  auto pieces_for = [&](double L, double a) {
    return std::min(std::ceil(0.5 * L / budget), std::ceil(std::sqrt(a / (8.0 * budget))));
  };
  // A single configuration still occupies space: sweep a zero-length segment.
  const std::size_t segments = std::max<std::size_t>(1, path.size() - 1);
  for (std::size_t s = 0; s < segments; ++s) {
    const Eigen::VectorXd& qa = path[s];
    const Eigen::VectorXd& qb = path.size() > 1 ? path[s + 1] : path[s];
    const Eigen::VectorXd dq = (qb - qa).cwiseAbs();
    double pieces = 1.0;
    for (int i = 0; i < n_links; ++i) {
      if (links_[i].hull.vertices.empty()) continue;
      const auto& lever = links_[i].lever;
      double L = 0.0;
      for (int j = 0; j < dq.size() && j < static_cast<int>(lever.size()); ++j)
        L += lever[j] * dq[j];
      length[i] = L;
      accel[i] = secondDerivativeBound(chains_[i], dq, L);
      pieces = std::max(pieces, pieces_for(L, accel[i]));
    }
    if (held_hull_E) {
      length[n_links] = held_lever.dot(dq);
      accel[n_links] = secondDerivativeBound(held_chain, dq, length[n_links]);
      pieces = std::max(pieces, pieces_for(length[n_links], accel[n_links]));
    }
    const int k = static_cast<int>(
        std::min(pieces, static_cast<double>(std::max(1, options_.max_subdivisions))));
    robot_.forwardKinematics(qa, X_a);
    for (int piece = 0; piece < k; ++piece) {
      const Eigen::VectorXd q1 = qa + (qb - qa) * (static_cast<double>(piece + 1) / k);
      robot_.forwardKinematics(q1, X_b);
      for (int i = 0; i < n_links; ++i) {
        if (links_[i].hull.vertices.empty()) continue;
        emit(links_[i].hull.vertices, X_a[i], X_b[i], deviation(length[i], accel[i], k), i);
      }
      if (held_hull_E) {
        const int ee = robot_.endEffector();
        emit(held_hull_E->vertices, X_a[ee], X_b[ee], deviation(length[n_links], accel[n_links], k),
             -1);
      }
      std::swap(X_a, X_b);
    }
  }
}

struct SweptVolumeSet::Impl {
  std::vector<SweptHull> volumes;
  std::vector<std::vector<Eigen::Vector3d>> queries;  // hull vertices, own frame
  mutable std::vector<Eigen::Vector3d> scratch;
};

SweptVolumeSet::SweptVolumeSet() : impl_(std::make_unique<Impl>()) {}
SweptVolumeSet::~SweptVolumeSet() = default;
SweptVolumeSet::SweptVolumeSet(SweptVolumeSet&&) noexcept = default;
SweptVolumeSet& SweptVolumeSet::operator=(SweptVolumeSet&&) noexcept = default;

std::size_t SweptVolumeSet::size() const { return impl_->volumes.size(); }

void SweptVolumeSet::add(std::vector<SweptHull> hulls) {
  for (auto& h : hulls) impl_->volumes.push_back(std::move(h));
}

void SweptVolumeSet::truncate(std::size_t n) {
  if (n < impl_->volumes.size()) impl_->volumes.resize(n);
}

int SweptVolumeSet::addQueryMesh(const TriangleMesh& mesh) {
  impl_->queries.push_back(mesh.vertices);
  return static_cast<int>(impl_->queries.size()) - 1;
}

const SweptHull& SweptVolumeSet::volume(std::size_t i) const { return impl_->volumes.at(i); }

bool SweptVolumeSet::intersects(int query_mesh, const Pose& X_W, double margin) const {
  margin = std::max(0.0, margin);
  const auto& local = impl_->queries.at(query_mesh);
  auto& pts = impl_->scratch;
  pts.resize(local.size());
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < local.size(); ++i) {
    pts[i] = X_W * local[i];
    box.extend(pts[i]);
  }
  // The margin grows the query; both tests below see it.
  box.min().array() -= margin;
  box.max().array() += margin;
  const SupportSet q{pts.data(), pts.size(), margin};
  const mpr::Shape query{&q, support, center};
  for (const SweptHull& v : impl_->volumes) {
    if (!v.box.intersects(box)) continue;
    const SupportSet s{v.points.data(), v.points.size(), v.inflation};
    if (mpr::intersect({&s, support, center}, query)) return true;
  }
  return false;
}

}  // namespace rsc
