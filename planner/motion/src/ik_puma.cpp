// Closed-form inverse kinematics of PUMA-type arms (6R: joints 2 and 3
// parallel and perpendicular to joint 1, spherical wrist) behind optional
// prismatic base joints, with base positions sampled where the wrist centre is
// reachable (issue 5, item 1).
//
// Kinematics are written as a product of exponentials about the joint axes at
// q = 0 in the root frame B, so no DH convention is assumed of the URDF:
//   wrist centre  w(q) = o1 + Rot(z1, t1) [d u + planar(t2, t3)] + A s
//   orientation   R(q) = Rot(a1, t1) ... Rot(a6, t6) R_BE0
// The position of the wrist centre fixes t1 (two shoulder choices) and t2, t3
// (two elbow choices, a planar two-link problem in the plane normal to joint
// 2); t4, t5, t6 then follow from the orientation as Paden-Kahan subproblems
// 2 and 1 (two wrist choices).
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "rsc/motion/ik.h"

namespace rsc {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kTwoPi = 2.0 * M_PI;
// Structure tolerance at q = 0 (unit-vector products, metres): URDFs write
// pi/2 with 9 or 10 digits, so exact zeros cannot be expected. Residuals this
// small are removed by a few DLS steps after the closed form.
constexpr double kStructureTol = 1e-6;
// Below this the closed form is trusted to within the DLS polish's basin.
constexpr double kPolishPosition = 1e-3, kPolishRotation = 1e-2;

// Uniform in [0, 1) from the top 53 bits: the same numbers on every standard
// library (as in ik.cpp).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

bool isRotational(JointType t) { return t == JointType::Revolute || t == JointType::Continuous; }

double finiteOr(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

// q + 2 pi k within [lo, hi] closest to `near`; nullopt if none. Closed
// form: a loop over k costs more than the whole arm solution when no turn fits.
std::optional<double> wrapNear(double q, double near, double lo, double hi) {
  constexpr double kTol = 1e-12;
  if (!std::isfinite(q)) return std::nullopt;
  if (!std::isfinite(lo) && !std::isfinite(hi)) return near + std::remainder(q - near, kTwoPi);
  double first, last;  // the lowest and highest turns of q inside the limits
  if (std::isfinite(lo)) {
    first = q + kTwoPi * std::ceil((lo - kTol - q) / kTwoPi);
    if (first > hi + kTol) return std::nullopt;
    last = std::isfinite(hi) ? first + kTwoPi * std::floor((hi + kTol - first) / kTwoPi)
                             : std::numeric_limits<double>::infinity();
  } else {
    last = q + kTwoPi * std::floor((hi + kTol - q) / kTwoPi);
    first = -std::numeric_limits<double>::infinity();
  }
  // The turn nearest to `near`, kept between first and last.
  const double anchor = std::isfinite(first) ? first : last;
  double v = anchor + kTwoPi * std::round((near - anchor) / kTwoPi);
  v = std::clamp(v, first, last);
  return std::clamp(v, lo, hi);
}

Matrix3d rot(const Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

// Paden-Kahan subproblem 1: the angle about unit w taking p to q, from their
// projections onto the plane normal to w; nullopt when p's projection vanishes
// (the angle is free).
std::optional<double> subproblem1(const Vector3d& w, const Vector3d& p, const Vector3d& q,
                                  double eps = 1e-12) {
  const Vector3d pp = p - w * w.dot(p), qq = q - w * w.dot(q);
  if (pp.norm() < eps || qq.norm() < eps) return std::nullopt;
  return std::atan2(w.dot(pp.cross(qq)), pp.dot(qq));
}

// Midpoint of the closest points of two lines and their distance; false when
// the lines are parallel.
bool closestPoints(const Vector3d& p1, const Vector3d& d1, const Vector3d& p2, const Vector3d& d2,
                   Vector3d& mid, double& dist) {
  const Vector3d w0 = p1 - p2;
  const double b = d1.dot(d2), d = d1.dot(w0), e = d2.dot(w0);
  const double den = 1.0 - b * b;
  if (den < 1e-12) return false;
  const double s = (b * e - d) / den, t = (e - b * d) / den;
  const Vector3d c1 = p1 + s * d1, c2 = p2 + t * d2;
  mid = 0.5 * (c1 + c2);
  dist = (c1 - c2).norm();
  return true;
}

double distanceToLine(const Vector3d& x, const Vector3d& p, const Vector3d& d) {
  const Vector3d r = x - p;
  return (r - d * d.dot(r)).norm();
}

// Angles (a, b) with Rot(a) l0 + Rot(a + b) l1 = g in the plane: elbow both
// ways, one solution at full stretch or fold.
void solveTwoLink(const Vector2d& l0, const Vector2d& l1, const Vector2d& g,
                  std::vector<std::pair<double, double>>& out) {
  out.clear();
  const double L0 = l0.norm(), L1 = l1.norm();
  double c = (g.squaredNorm() - L0 * L0 - L1 * L1) / (2.0 * L0 * L1);
  // A little slack for targets exactly on the boundary of the workspace.
  constexpr double kSlack = 1e-10;
  if (!std::isfinite(c) || c > 1.0 + kSlack || c < -1.0 - kSlack) return;
  c = std::clamp(c, -1.0, 1.0);
  const double gam = std::acos(c);
  const double phi = std::atan2(g.y(), g.x());
  const double a0 = std::atan2(l0.y(), l0.x()), a1 = std::atan2(l1.y(), l1.x());
  for (double gs : {gam, -gam}) {
    // Direction of l0 after the rotation, then the relative angle of l1.
    const double a = phi - std::atan2(L1 * std::sin(gs), L0 + L1 * std::cos(gs));
    out.emplace_back(a - a0, (a + gs - a1) - (a - a0));
    if (gam == 0.0 || gam == M_PI) break;
  }
}

bool isDistinct(const VectorXd& q, const std::vector<VectorXd>& found, double tol) {
  for (const auto& f : found) {
    if ((f - q).cwiseAbs().maxCoeff() <= tol) return false;
  }
  return true;
}

IkOptions polishOptions(IkOptions o) {
  o.max_iterations = 10;
  o.restarts = 0;
  return o;
}

}  // namespace

MobileSphericalWristIkSolver::MobileSphericalWristIkSolver(const RobotModel& robot,
                                                           IkOptions options,
                                                           MobileBaseSampling sampling)
    : robot_(robot),
      options_(options),
      sampling_(sampling),
      polish_(robot, polishOptions(options)),
      lower_(robot.lowerLimits()),
      upper_(robot.upperLimits()) {
  sampling_.annulus_margin = std::clamp(sampling_.annulus_margin, 0.0, 0.49);
  sampling_.draws_per_sample = std::max(sampling_.draws_per_sample, 1);
  sampling_.max_solutions_per_base = std::max(sampling_.max_solutions_per_base, 1);
}

std::unique_ptr<MobileSphericalWristIkSolver> MobileSphericalWristIkSolver::tryCreate(
    const RobotModel& robot, IkOptions options, MobileBaseSampling sampling) {
  // The closed form solves all six components; masks need the general solver.
  if (!(options.weights.array() > 0.0).all()) return nullptr;
  const int n = robot.dof();
  const std::vector<int>& pj = robot.planningJoints();
  int k = 0;
  while (k < n && robot.joint(pj[k]).type == JointType::Prismatic) ++k;
  if (n - k != 6) return nullptr;
  for (int i = k; i < n; ++i) {
    if (!isRotational(robot.joint(pj[i]).type)) return nullptr;
  }

  // Joint origins and axes at q = 0 in the root frame B.
  const VectorXd q0 = VectorXd::Zero(n);
  const Pose X_BW = robot.basePose().inverse();
  std::vector<Vector3d> p(n), a(n);
  for (int i = 0; i < n; ++i) {
    const Joint& j = robot.joint(pj[i]);
    const Pose X_BJ = X_BW * robot.linkPose(q0, j.parent_link) * j.X_PJ;
    p[i] = X_BJ.translation();
    a[i] = (X_BJ.linear() * j.axis).normalized();
  }
  const Vector3d* ax = a.data() + k;  // the six arm axes
  const Vector3d* pt = p.data() + k;

  const Vector3d z1 = ax[0], o1 = pt[0];
  // Joint 2 perpendicular to joint 1, joint 3 parallel to joint 2.
  if (std::abs(ax[1].dot(z1)) > kStructureTol) return nullptr;
  const Vector3d u = (ax[1] - z1 * z1.dot(ax[1])).normalized();
  if (ax[2].cross(u).norm() > kStructureTol) return nullptr;
  // Spherical wrist: axes 4, 5, 6 through one point, 5 parallel to neither.
  Vector3d w;
  double dist = 0.0;
  if (!closestPoints(pt[3], ax[3], pt[4], ax[4], w, dist) || dist > kStructureTol) return nullptr;
  if (distanceToLine(w, pt[5], ax[5]) > kStructureTol) return nullptr;
  if (ax[4].cross(ax[5]).norm() < 1e-3) return nullptr;

  std::unique_ptr<MobileSphericalWristIkSolver> s(
      new MobileSphericalWristIkSolver(robot, options, sampling));
  s->num_base_ = k;
  s->z1_ = z1;
  s->o1_ = o1;
  s->u_ = u;
  s->v_ = z1.cross(u);
  s->sign2_ = ax[1].dot(u) > 0 ? 1.0 : -1.0;
  s->sign3_ = ax[2].dot(u) > 0 ? 1.0 : -1.0;
  for (int i = 0; i < 6; ++i) s->axis_[i] = ax[i];
  // The two-link mechanism of joints 2 and 3 in the (v, z1) plane.
  auto planar = [&](const Vector3d& x) { return Vector2d(x.dot(s->v_), x.dot(z1)); };
  s->off_ = planar(pt[1] - o1);
  s->l2_ = planar(pt[2] - pt[1]);
  s->l3_ = planar(w - pt[2]);
  if (s->l2_.norm() < kStructureTol || s->l3_.norm() < kStructureTol) return nullptr;
  s->d_ = (w - o1).dot(u);
  const Pose X_BE0 = X_BW * robot.endEffectorPose(q0);
  s->R_BE0_ = X_BE0.linear();
  s->p_Ew_ = X_BE0.inverse() * w;

  s->A_B_.resize(3, k);
  for (int i = 0; i < k; ++i) s->A_B_.col(i) = a[i];
  if (k >= 2) {
    // Base motion in the plane normal to joint 1: the annulus can be reached
    // when it spans that plane.
    Eigen::MatrixXd A_uv(2, k);
    A_uv.row(0) = u.transpose() * s->A_B_;
    A_uv.row(1) = s->v_.transpose() * s->A_B_;
    const Eigen::Matrix2d G = A_uv * A_uv.transpose();
    if (std::abs(G.determinant()) > 1e-6) {
      s->annulus_ = true;
      s->A_uv_pinv_ = A_uv.transpose() * G.inverse();
    }
  }
  return s;
}

void MobileSphericalWristIkSolver::checkSeed(const VectorXd& seed) const {
  if (seed.size() != robot_.dof()) {
    throw std::invalid_argument("MobileSphericalWristIkSolver: seed has " +
                                std::to_string(seed.size()) + " values, robot has " +
                                std::to_string(robot_.dof()) + " planning joints");
  }
}

void MobileSphericalWristIkSolver::armCandidates(const Pose& X_BT, const VectorXd& base,
                                                 const VectorXd& seed,
                                                 std::vector<VectorXd>& out) const {
  const int k = num_base_;
  const Vector3d p_w = X_BT * p_Ew_;
  const Vector3d r = p_w - o1_ - A_B_ * base;
  const double ru = r.dot(u_), rv = r.dot(v_), rz = r.dot(z1_);
  const double rh2 = ru * ru + rv * rv;
  const double hh = rh2 - d_ * d_;
  // Inside the cylinder of radius |d| about joint 1 (scaled slack for roundoff).
  if (hh < -1e-12 * std::max(1.0, rh2)) return;

  // Shoulder: Rot(z1, t1) (d u + h v) = (ru, rv), h = +-sqrt(rh2 - d^2).
  std::pair<double, double> shoulders[2];
  int num_shoulders = 0;
  if (rh2 < 1e-20) {
    // The wrist centre on the joint 1 axis (d = 0): t1 is free, keep the seed's.
    shoulders[num_shoulders++] = {finiteOr(seed[k], 0.0), 0.0};
  } else {
    const double h = std::sqrt(std::max(hh, 0.0));
    for (double sh : {h, -h}) {
      shoulders[num_shoulders++] = {std::atan2(rv, ru) - std::atan2(sh, d_), sh};
      if (h == 0.0) break;
    }
  }

  const Matrix3d R_rel = X_BT.linear() * R_BE0_.transpose();
  const Vector3d &a4 = axis_[3], &a5 = axis_[4], &a6 = axis_[5];
  const Vector3d a45 = a4.cross(a5);
  const double c45 = a4.dot(a5);
  const Vector3d perp6 = a6.unitOrthogonal();
  std::vector<std::pair<double, double>> elbows;
  elbows.reserve(2);
  for (int si = 0; si < num_shoulders; ++si) {
    const auto [t1, h] = shoulders[si];
    solveTwoLink(l2_, l3_, Vector2d(h, rz) - off_, elbows);
    for (const auto& [alpha, beta] : elbows) {
      const double t2 = sign2_ * alpha, t3 = sign3_ * beta;
      const Matrix3d R03 = rot(axis_[0], t1) * rot(axis_[1], t2) * rot(axis_[2], t3);
      // Rot(a4, t4) Rot(a5, t5) Rot(a6, t6) = M.
      const Matrix3d M = R03.transpose() * R_rel;
      // Subproblem 2: Rot(a4, t4) Rot(a5, t5) a6 = M a6 through z = Rot(a5, t5) a6.
      const Vector3d pv = a6, qv = M * a6;
      const double den = c45 * c45 - 1.0;
      const double al = (c45 * a5.dot(pv) - a4.dot(qv)) / den;
      const double be = (c45 * a4.dot(qv) - a5.dot(pv)) / den;
      double g2 = (1.0 - al * al - be * be - 2.0 * al * be * c45) / a45.squaredNorm();
      if (g2 < -1e-9) continue;  // orientation outside this wrist's reach
      const double g = std::sqrt(std::max(g2, 0.0));
      for (double gs : {g, -g}) {
        const Vector3d z = al * a4 + be * a5 + gs * a45;
        const auto t5 = subproblem1(a5, pv, z);
        if (!t5) continue;
        // z along a4 is the wrist singularity: t4 is free, keep the seed's.
        const double t4 = subproblem1(a4, z, qv, 1e-9).value_or(finiteOr(seed[k + 3], 0.0));
        const Matrix3d N = rot(a5, *t5).transpose() * rot(a4, t4).transpose() * M;
        const double t6 = subproblem1(a6, perp6, N * perp6).value_or(0.0);
        VectorXd q(k + 6);
        q.head(k) = base;
        q.tail<6>() << t1, t2, t3, t4, *t5, t6;
        out.push_back(std::move(q));
        if (g == 0.0) break;
      }
    }
  }
}

bool MobileSphericalWristIkSolver::fitLimits(VectorXd& q, const VectorXd& seed) const {
  for (int i = 0; i < q.size(); ++i) {
    if (i < num_base_) {
      if (!(q[i] >= lower_[i] - 1e-12 && q[i] <= upper_[i] + 1e-12)) return false;
      q[i] = std::clamp(q[i], lower_[i], upper_[i]);
    } else {
      const auto v = wrapNear(q[i], finiteOr(seed[i], 0.0), lower_[i], upper_[i]);
      if (!v) return false;
      q[i] = *v;
    }
  }
  return true;
}

std::optional<VectorXd> MobileSphericalWristIkSolver::verify(VectorXd q,
                                                             const Pose& X_WE_target) const {
  const Pose X_WE = robot_.endEffectorPose(q);
  if (poseWithinTolerance(X_WE, X_WE_target, options_)) return q;
  // The structure holds to kStructureTol only: a few DLS steps remove the rest.
  const auto e = poseError(X_WE, X_WE_target);
  if (e.head<3>().norm() < kPolishPosition && e.tail<3>().norm() < kPolishRotation) {
    return polish_.descend(X_WE_target, std::move(q));
  }
  return std::nullopt;
}

std::vector<VectorXd> MobileSphericalWristIkSolver::solutionsAt(const Pose& X_WE_target,
                                                                const VectorXd& base,
                                                                const VectorXd& seed,
                                                                int max_count) const {
  const Pose X_BT = robot_.basePose().inverse() * X_WE_target;
  std::vector<VectorXd> candidates;
  candidates.reserve(8);
  armCandidates(X_BT, base, seed, candidates);
  std::vector<std::pair<double, int>> order;
  order.reserve(candidates.size());
  for (int i = 0; i < static_cast<int>(candidates.size()); ++i) {
    if (fitLimits(candidates[i], seed)) order.push_back({(candidates[i] - seed).squaredNorm(), i});
  }
  std::sort(order.begin(), order.end());
  std::vector<VectorXd> out;
  for (const auto& [dist, i] : order) {
    if (static_cast<int>(out.size()) >= max_count) break;
    auto q = verify(std::move(candidates[i]), X_WE_target);
    if (q && isDistinct(*q, out, options_.distinct_tolerance)) out.push_back(std::move(*q));
  }
  // A polished solution may have moved a little: keep the promise exactly.
  std::stable_sort(out.begin(), out.end(), [&](const VectorXd& x, const VectorXd& y) {
    return (x - seed).squaredNorm() < (y - seed).squaredNorm();
  });
  return out;
}

std::vector<VectorXd> MobileSphericalWristIkSolver::armSolutions(const Pose& X_WE_target,
                                                                 const VectorXd& base,
                                                                 const VectorXd& seed) const {
  checkSeed(seed);
  if (base.size() != num_base_) {
    throw std::invalid_argument("MobileSphericalWristIkSolver: base has " +
                                std::to_string(base.size()) + " values, robot has " +
                                std::to_string(num_base_) + " base joints");
  }
  return solutionsAt(X_WE_target, base, seed, std::numeric_limits<int>::max());
}

template <typename Visit>
void MobileSphericalWristIkSolver::forEachBaseSample(const Pose& X_BT, const VectorXd& seed_base,
                                                     std::mt19937_64& rng, Visit&& visit) const {
  const int k = num_base_;
  if (k == 0 || sampling_.base_samples <= 0) return;
  auto inLimits = [&](const VectorXd& s) {
    for (int i = 0; i < k; ++i) {
      if (!(s[i] >= lower_[i] && s[i] <= upper_[i])) return false;
    }
    return true;
  };

  if (!annulus_) {
    // No plane to place the base in: uniform within the (finite) base limits.
    for (int n = 0; n < sampling_.base_samples; ++n) {
      VectorXd s = seed_base;
      for (int i = 0; i < k; ++i) {
        if (std::isfinite(lower_[i]) && std::isfinite(upper_[i]))
          s[i] = lower_[i] + (upper_[i] - lower_[i]) * uniform01(rng);
      }
      if (visit(s)) return;
    }
    return;
  }

  // The wrist centre relative to joint 1 with the base at s is c - A s; its
  // height along z1 stays the seed's (exactly so for a horizontal base).
  const Vector3d c = X_BT * p_Ew_ - o1_;
  const Vector2d c_uv(c.dot(u_), c.dot(v_));
  const Vector2d t_seed(u_.dot(A_B_ * seed_base), v_.dot(A_B_ * seed_base));
  const double gz = c.dot(z1_) - z1_.dot(A_B_ * seed_base) - off_.y();
  const double L2 = l2_.norm(), L3 = l3_.norm();
  const double rho_max = L2 + L3, rho_min = std::abs(L2 - L3);
  // Out of reach in height: no base position helps.
  if (gz * gz >= rho_max * rho_max) return;
  // In-plane offset h of the wrist from joint 2's plane: |(h, gz) - off| within
  // [rho_min, rho_max], i.e. h in off_v +- [h_lo, h_hi]; the radius of the
  // annulus is sqrt(d^2 + h^2).
  const double h_hi = std::sqrt(rho_max * rho_max - gz * gz);
  const double h_lo = std::sqrt(std::max(0.0, rho_min * rho_min - gz * gz));
  // Full band for the random draws; trimmed for the chosen candidates.
  const double lo[2] = {off_.x() + h_lo, off_.x() - h_hi};
  const double hi[2] = {off_.x() + h_hi, off_.x() - h_lo};
  const double trim = sampling_.annulus_margin * (h_hi - h_lo);
  const double lo_in[2] = {lo[0] + trim, lo[1] + trim};
  const double hi_in[2] = {hi[0] - trim, hi[1] - trim};
  auto radius = [&](double h) { return std::sqrt(d_ * d_ + h * h); };
  // The base position that puts joint 1 at distance R from the wrist centre
  // in direction phi, changing the seed's base as little as possible.
  auto baseFor = [&](double R, double phi) {
    const Vector2d t_uv = c_uv - R * Vector2d(std::cos(phi), std::sin(phi));
    return VectorXd(seed_base + A_uv_pinv_ * (t_uv - t_seed));
  };

  // First the seed's base moved radially onto the annulus (least driving).
  {
    const Vector2d r_seed = c_uv - t_seed;
    const double R_seed = r_seed.norm();
    const double phi = R_seed > 1e-12 ? std::atan2(r_seed.y(), r_seed.x()) : 0.0;
    double best_R = radius(0.5 * (lo[0] + hi[0])),
           best_gap = std::numeric_limits<double>::infinity();
    constexpr int kScan = 9;
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < kScan; ++i) {
        const double R = radius(lo_in[side] + (hi_in[side] - lo_in[side]) * i / (kScan - 1));
        if (std::abs(R - R_seed) < best_gap) {
          best_gap = std::abs(R - R_seed);
          best_R = R;
        }
      }
    }
    const VectorXd s = baseFor(best_R, phi);
    if (inLimits(s) && (s - seed_base).cwiseAbs().maxCoeff() > 1e-9 && visit(s)) return;
  }
  // Then the arm reaching along a side approach, from mid-band: the wrist then
  // bends least (its range, not the reach, is what usually fails).
  {
    const Vector3d n = X_BT.linear() * (R_BE0_.transpose() * axis_[5]);
    const Vector2d n_uv(n.dot(u_), n.dot(v_));
    if (n_uv.norm() > 0.3) {
      const VectorXd s = baseFor(radius(0.5 * (lo[0] + hi[0])), std::atan2(n_uv.y(), n_uv.x()));
      if (inLimits(s) && visit(s)) return;
    }
  }
  // Then uniform in the radial band (both sides of joint 2's plane) and in angle.
  for (int n = 0; n < sampling_.base_samples; ++n) {
    for (int draw = 0; draw < sampling_.draws_per_sample; ++draw) {
      const int side = uniform01(rng) < 0.5 ? 0 : 1;
      const double h = lo[side] + (hi[side] - lo[side]) * uniform01(rng);
      const double phi = kTwoPi * uniform01(rng);
      const VectorXd s = baseFor(radius(h), phi);
      if (!inLimits(s)) continue;
      if (visit(s)) return;
      break;
    }
  }
}

std::optional<VectorXd> MobileSphericalWristIkSolver::solve(const Pose& X_WE_target,
                                                            const VectorXd& seed,
                                                            std::mt19937_64& rng) const {
  checkSeed(seed);
  VectorXd seed_base(num_base_);
  for (int i = 0; i < num_base_; ++i)
    seed_base[i] = std::clamp(finiteOr(seed[i], 0.0), lower_[i], upper_[i]);
  auto all = solutionsAt(X_WE_target, seed_base, seed, 1);
  if (!all.empty()) return all.front();
  std::optional<VectorXd> result;
  const Pose X_BT = robot_.basePose().inverse() * X_WE_target;
  forEachBaseSample(X_BT, seed_base, rng, [&](const VectorXd& s) {
    auto sols = solutionsAt(X_WE_target, s, seed, 1);
    if (sols.empty()) return false;
    result = std::move(sols.front());
    return true;
  });
  return result;
}

std::vector<VectorXd> MobileSphericalWristIkSolver::solveAll(const Pose& X_WE_target,
                                                             const VectorXd& seed,
                                                             std::mt19937_64& rng,
                                                             int max_solutions) const {
  checkSeed(seed);
  if (max_solutions <= 0) return {};
  VectorXd seed_base(num_base_);
  for (int i = 0; i < num_base_; ++i)
    seed_base[i] = std::clamp(finiteOr(seed[i], 0.0), lower_[i], upper_[i]);
  const int per_base = std::min(max_solutions, sampling_.max_solutions_per_base);
  std::vector<VectorXd> found = solutionsAt(X_WE_target, seed_base, seed, per_base);
  const auto full = [&] { return static_cast<int>(found.size()) >= max_solutions; };
  if (!full()) {
    const Pose X_BT = robot_.basePose().inverse() * X_WE_target;
    forEachBaseSample(X_BT, seed_base, rng, [&](const VectorXd& s) {
      for (VectorXd& q : solutionsAt(X_WE_target, s, seed, per_base)) {
        if (isDistinct(q, found, options_.distinct_tolerance)) found.push_back(std::move(q));
      }
      return full();
    });
  }
  std::stable_sort(found.begin(), found.end(), [&](const VectorXd& x, const VectorXd& y) {
    return (x - seed).squaredNorm() < (y - seed).squaredNorm();
  });
  if (static_cast<int>(found.size()) > max_solutions) found.resize(max_solutions);
  return found;
}

}  // namespace rsc
