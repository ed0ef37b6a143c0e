// Inverse kinematics: damped least squares with restarts, and the closed form
// of planar 2R/3R arms.
#include "rsc/motion/ik.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rsc {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Uniform in [0, 1) from the top 53 bits: the same numbers on every standard
// library, unlike std::uniform_real_distribution.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

bool isRotational(JointType t) { return t == JointType::Revolute || t == JointType::Continuous; }

// The value q + 2*pi*k within [lo, hi] closest to `near`; nullopt if none.
// A prismatic joint only has q itself.
std::optional<double> wrapIntoLimits(double q, double near, double lo, double hi, bool rotational,
                                     double tolerance = 1e-12) {
  if (!std::isfinite(q)) return std::nullopt;
  if (!rotational) {
    if (q >= lo - tolerance && q <= hi + tolerance) return std::clamp(q, lo, hi);
    return std::nullopt;
  }
  // The candidate nearest to `near`, then step outwards until inside.
  const double base = near + std::remainder(q - near, kTwoPi);
  std::optional<double> best;
  for (int k = 0; k <= 64; ++k) {
    for (int sgn : {1, -1}) {
      if (k == 0 && sgn < 0) continue;
      const double c = base + sgn * k * kTwoPi;
      if (c >= lo - tolerance && c <= hi + tolerance) {
        const double v = std::clamp(c, lo, hi);
        if (!best || std::abs(v - near) < std::abs(*best - near)) best = v;
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

// Joint-wise clamp into [lo, hi] (continuous joints have infinite limits).
void clampToLimits(Eigen::VectorXd& q, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  q = q.cwiseMax(lo).cwiseMin(hi);
}

bool isDistinct(const Eigen::VectorXd& q, const std::vector<Eigen::VectorXd>& found, double tol) {
  for (const auto& f : found) {
    if ((f - q).cwiseAbs().maxCoeff() <= tol) return false;
  }
  return true;
}

Eigen::Vector2d rotate2(double angle, const Eigen::Vector2d& d) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * d.x() - s * d.y(), s * d.x() + c * d.y()};
}

}  // namespace

Eigen::Matrix<double, 6, 1> poseError(const Pose& X_WE, const Pose& X_WT) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = X_WT.translation() - X_WE.translation();
  const Eigen::AngleAxisd aa(X_WT.linear() * X_WE.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

namespace {

// Norms of the unmasked position and orientation error components.
std::pair<double, double> maskedErrorNorms(const Eigen::Matrix<double, 6, 1>& e,
                                           const Eigen::Matrix<double, 6, 1>& w) {
  double p = 0.0, r = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (w[i] != 0.0) p += e[i] * e[i];
    if (w[i + 3] != 0.0) r += e[i + 3] * e[i + 3];
  }
  return {std::sqrt(p), std::sqrt(r)};
}

}  // namespace

bool poseWithinTolerance(const Pose& X_WE, const Pose& X_WT, const IkOptions& options) {
  const auto [p, r] = maskedErrorNorms(poseError(X_WE, X_WT), options.weights);
  return p <= options.position_tolerance && r <= options.orientation_tolerance;
}

std::optional<Eigen::VectorXd> IkSolver::firstAccepted(
    const Pose& X_WE_target, const Eigen::VectorXd& seed, std::mt19937_64& rng, int max_solutions,
    const std::function<bool(const Eigen::VectorXd&)>& accept) const {
  for (Eigen::VectorXd& q : solveAll(X_WE_target, seed, rng, max_solutions))
    if (accept(q)) return std::move(q);
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Damped least squares

DlsIkSolver::DlsIkSolver(const RobotModel& robot, IkOptions options)
    : robot_(robot), options_(options), lower_(robot.lowerLimits()), upper_(robot.upperLimits()) {
  if (robot_.dof() == 0) throw std::invalid_argument("DlsIkSolver: robot has no planning joints");
  if ((options_.weights.array() < 0.0).any() || options_.weights.isZero()) {
    throw std::invalid_argument("DlsIkSolver: task weights must be >= 0 and not all zero");
  }
  const Eigen::VectorXd& jw = options_.joint_weights;
  if (jw.size() != 0 && (jw.size() != robot_.dof() || !jw.allFinite() || (jw.array() <= 0.0).any()))
    throw std::invalid_argument(
        "DlsIkSolver: joint weights must be one finite value > 0 per "
        "planning joint");
}

Eigen::VectorXd DlsIkSolver::randomConfiguration(std::mt19937_64& rng) const {
  Eigen::VectorXd q(robot_.dof());
  for (int i = 0; i < q.size(); ++i) {
    // Continuous joints (infinite limits) restart within one turn.
    const double lo = std::isfinite(lower_[i]) ? lower_[i] : -M_PI;
    const double hi = std::isfinite(upper_[i]) ? upper_[i] : M_PI;
    q[i] = lo + (hi - lo) * uniform01(rng);
  }
  return q;
}

std::optional<Eigen::VectorXd> DlsIkSolver::descend(const Pose& X_WE_target,
                                                    Eigen::VectorXd q0) const {
  const int dof = robot_.dof();
  if (q0.size() != dof) {
    throw std::invalid_argument("DlsIkSolver: seed has " + std::to_string(q0.size()) +
                                " values, robot has " + std::to_string(dof) + " planning joints");
  }
  const Eigen::Matrix<double, 6, 1>& w = options_.weights;
  std::vector<int> rows;
  for (int i = 0; i < 6; ++i) {
    if (w[i] != 0.0) rows.push_back(i);
  }
  const int m = static_cast<int>(rows.size());
  const double lambda2 = options_.damping * options_.damping;
  // A bound on one step (radians / metres) keeps the linearisation honest far
  // from the solution.
  constexpr double kMaxStep = 0.5;

  Eigen::VectorXd q = q0;
  for (int i = 0; i < dof; ++i) {
    if (!std::isfinite(q[i])) q[i] = 0.0;
  }
  clampToLimits(q, lower_, upper_);

  auto weightedError = [&](const Eigen::VectorXd& qq, Eigen::VectorXd& em) {
    const Eigen::Matrix<double, 6, 1> e = poseError(robot_.endEffectorPose(qq), X_WE_target);
    em.resize(m);
    for (int r = 0; r < m; ++r) em[r] = w[rows[r]] * e[rows[r]];
    return e;
  };

  Eigen::VectorXd em, em_new;
  Eigen::Matrix<double, 6, 1> e = weightedError(q, em);
  Eigen::MatrixXd Jm(m, dof);
  // A descent that no longer halves its error every kWindow iterations is
  // creeping (along a limit, into a local minimum): a restart does better.
  constexpr int kWindow = 25;
  double err_mark = em.norm();
  for (int it = 0; it < options_.max_iterations; ++it) {
    if (it > 0 && it % kWindow == 0) {
      if (em.norm() > 0.5 * err_mark) break;
      err_mark = em.norm();
    }
    const auto [ep, er] = maskedErrorNorms(e, w);
    if (ep <= options_.position_tolerance && er <= options_.orientation_tolerance) return q;

    const Eigen::MatrixXd J = robot_.jacobian(q);
    for (int r = 0; r < m; ++r) Jm.row(r) = w[rows[r]] * J.row(rows[r]);
    // Joint weights W: the step in y = W dq, dq = W^-1 y (the least-norm y).
    const bool joint_weighted = options_.joint_weights.size() == dof;
    if (joint_weighted) Jm = Jm * options_.joint_weights.cwiseInverse().asDiagonal();
    // A joint at a limit that the step would push further is left out of the
    // step (its column zeroed) and the step solved again, so that the other
    // joints take up the motion instead of the clamp cancelling it.
    Eigen::VectorXd dq;
    for (int pass = 0; pass < 3; ++pass) {
      const Eigen::MatrixXd A = Jm * Jm.transpose() + lambda2 * Eigen::MatrixXd::Identity(m, m);
      dq = Jm.transpose() * A.partialPivLu().solve(em);
      if (joint_weighted) dq = dq.cwiseQuotient(options_.joint_weights);
      bool blocked = false;
      for (int i = 0; i < dof; ++i) {
        if ((q[i] <= lower_[i] && dq[i] < 0.0) || (q[i] >= upper_[i] && dq[i] > 0.0)) {
          if (Jm.col(i).any()) blocked = true;
          Jm.col(i).setZero();
        }
      }
      if (!blocked) break;
    }
    const double norm = dq.norm();
    if (!std::isfinite(norm)) return std::nullopt;
    if (norm > kMaxStep) dq *= kMaxStep / norm;

    // Halve the step while the weighted error grows (a crude line search).
    const double err0 = em.norm();
    Eigen::VectorXd q_new;
    Eigen::Matrix<double, 6, 1> e_new;
    bool improved = false;
    for (int halving = 0; halving < 6; ++halving) {
      q_new = q + dq;
      clampToLimits(q_new, lower_, upper_);
      e_new = weightedError(q_new, em_new);
      if (em_new.norm() < err0) {
        improved = true;
        break;
      }
      dq *= 0.5;
    }
    if (!improved) {
      // Stuck against a limit or in a local minimum: let a restart handle it.
      break;
    }
    q = q_new;
    e = e_new;
    em = em_new;
  }
  const auto [ep, er] = maskedErrorNorms(e, w);
  if (ep <= options_.position_tolerance && er <= options_.orientation_tolerance) return q;
  return std::nullopt;
}

namespace {

// Rotational joints of a solution moved by whole turns as close to the seed as
// the limits allow (the pose is unchanged).
Eigen::VectorXd nearSeed(const RobotModel& robot, Eigen::VectorXd q, const Eigen::VectorXd& seed) {
  for (int i = 0; i < q.size(); ++i) {
    const Joint& j = robot.joint(robot.planningJoints()[i]);
    if (!isRotational(j.type) || !std::isfinite(seed[i])) continue;
    if (auto v = wrapIntoLimits(q[i], seed[i], j.lower, j.upper, true)) q[i] = *v;
  }
  return q;
}

}  // namespace

std::optional<Eigen::VectorXd> DlsIkSolver::solve(const Pose& X_WE_target,
                                                  const Eigen::VectorXd& seed,
                                                  std::mt19937_64& rng) const {
  if (auto q = descend(X_WE_target, seed)) return nearSeed(robot_, *q, seed);
  for (int r = 0; r < options_.restarts; ++r) {
    if (auto q = descend(X_WE_target, randomConfiguration(rng))) return nearSeed(robot_, *q, seed);
  }
  return std::nullopt;
}

std::vector<Eigen::VectorXd> DlsIkSolver::solveAll(const Pose& X_WE_target,
                                                   const Eigen::VectorXd& seed,
                                                   std::mt19937_64& rng, int max_solutions) const {
  std::vector<Eigen::VectorXd> found;
  firstAccepted(X_WE_target, seed, rng, max_solutions, [&](const Eigen::VectorXd& q) {
    found.push_back(q);
    return false;
  });
  return found;
}

std::optional<Eigen::VectorXd> DlsIkSolver::firstAccepted(
    const Pose& X_WE_target, const Eigen::VectorXd& seed, std::mt19937_64& rng, int max_solutions,
    const std::function<bool(const Eigen::VectorXd&)>& accept) const {
  std::vector<Eigen::VectorXd> found;
  if (max_solutions <= 0) return std::nullopt;
  // Each new distinct solution goes to `accept` as soon as it is found.
  auto consider = [&](const std::optional<Eigen::VectorXd>& q) {
    if (!q) return false;
    Eigen::VectorXd v = nearSeed(robot_, *q, seed);
    if (!isDistinct(v, found, options_.distinct_tolerance)) return false;
    found.push_back(std::move(v));
    return accept(found.back());
  };
  if (consider(descend(X_WE_target, seed))) return found.back();
  for (int r = 0; r < options_.restarts && static_cast<int>(found.size()) < max_solutions; ++r) {
    if (consider(descend(X_WE_target, randomConfiguration(rng)))) return found.back();
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Closed-form planar arm

AnalyticPlanarIkSolver::AnalyticPlanarIkSolver(const RobotModel& robot, IkOptions options)
    : robot_(robot), options_(options) {}

std::unique_ptr<IkSolver> AnalyticPlanarIkSolver::tryCreate(const RobotModel& robot,
                                                            IkOptions options) {
  const int n = robot.dof();
  if (n != 2 && n != 3) return nullptr;
  for (int j : robot.planningJoints()) {
    if (!isRotational(robot.joint(j).type)) return nullptr;
  }
  // Geometry at q = 0 in the root frame B, so that a later base pose applies.
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n);
  const Pose X_BW = robot.basePose().inverse();
  std::vector<Eigen::Vector3d> p_B(n), a_B(n);
  for (int i = 0; i < n; ++i) {
    const Joint& j = robot.joint(robot.planningJoints()[i]);
    const Pose X_BJ = X_BW * robot.linkPose(q0, j.parent_link) * j.X_PJ;
    p_B[i] = X_BJ.translation();
    a_B[i] = (X_BJ.linear() * j.axis).normalized();
  }
  const Eigen::Vector3d n_B = a_B[0];
  std::unique_ptr<AnalyticPlanarIkSolver> s(new AnalyticPlanarIkSolver(robot, options));
  s->n_ = n;
  s->sign_.resize(n);
  for (int i = 0; i < n; ++i) {
    // Parallel axes stay parallel under rotations about them: then the arm is
    // planar in every configuration, not only at q = 0.
    if (a_B[i].cross(n_B).norm() > 1e-9) return nullptr;
    s->sign_[i] = a_B[i].dot(n_B) > 0 ? 1.0 : -1.0;
  }
  s->n_B_ = n_B;
  // Any in-plane basis (u, v) with u x v = n.
  const Eigen::Vector3d helper =
      std::abs(n_B.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  s->u_B_ = (helper - helper.dot(n_B) * n_B).normalized();
  s->v_B_ = n_B.cross(s->u_B_);
  s->origin_B_ = p_B[0];
  const Pose X_BE0 = X_BW * robot.endEffectorPose(q0);
  s->R_BE0_ = X_BE0.linear();
  auto project = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - s->origin_B_;
    return Eigen::Vector2d(d.dot(s->u_B_), d.dot(s->v_B_));
  };
  std::vector<Eigen::Vector2d> c(n);
  for (int i = 0; i < n; ++i) c[i] = project(p_B[i]);
  s->d_.resize(n);
  for (int i = 0; i + 1 < n; ++i) s->d_[i] = c[i + 1] - c[i];
  s->d_[n - 1] = project(X_BE0.translation()) - c[n - 1];
  // The two links of the elbow must have length; the 3R wrist offset may not.
  constexpr double kMinLink = 1e-9;
  if (s->d_[0].norm() < kMinLink || s->d_[1].norm() < kMinLink) return nullptr;
  return s;
}

namespace {

// Joint angles (theta0, theta1) with R(t0) d0 + R(t0 + t1) d1 = w (elbow both ways).
std::vector<std::pair<double, double>> solveTwoLink(const Eigen::Vector2d& d0,
                                                    const Eigen::Vector2d& d1,
                                                    const Eigen::Vector2d& w) {
  std::vector<std::pair<double, double>> out;
  const double L0 = d0.norm(), L1 = d1.norm();
  const double a0 = std::atan2(d0.y(), d0.x()), a1 = std::atan2(d1.y(), d1.x());
  double c = (w.squaredNorm() - L0 * L0 - L1 * L1) / (2.0 * L0 * L1);
  // Beyond reach, with a little slack for targets exactly on the boundary.
  constexpr double kSlack = 1e-10;
  if (!std::isfinite(c) || c > 1.0 + kSlack || c < -1.0 - kSlack) return out;
  c = std::clamp(c, -1.0, 1.0);
  const double g = std::acos(c);
  const double phi = std::atan2(w.y(), w.x());
  for (double gs : {g, -g}) {
    const double a = phi - std::atan2(L1 * std::sin(gs), L0 + L1 * std::cos(gs));
    const double t0 = a - a0;
    const double t1 = (a + gs) - a1 - t0;
    out.emplace_back(t0, t1);
    if (g == 0.0 || g == M_PI) break;  // one solution at full stretch / fold
  }
  return out;
}

}  // namespace

std::vector<Eigen::VectorXd> AnalyticPlanarIkSolver::solutions(const Pose& X_WE_target,
                                                               const Eigen::VectorXd& seed) const {
  if (seed.size() != n_) {
    throw std::invalid_argument("AnalyticPlanarIkSolver: seed has " + std::to_string(seed.size()) +
                                " values, robot has " + std::to_string(n_) + " planning joints");
  }
  const Pose X_BT = robot_.basePose().inverse() * X_WE_target;
  const Eigen::Vector3d d = X_BT.translation() - origin_B_;
  const Eigen::Vector2d pt(d.dot(u_B_), d.dot(v_B_));
  // Yaw of the target about n relative to the EE orientation at q = 0.
  const Eigen::Matrix3d M = X_BT.linear() * R_BE0_.transpose();
  const Eigen::Vector3d Mu = M * u_B_;
  const double yaw_target = std::atan2(Mu.dot(v_B_), Mu.dot(u_B_));

  // The yaw is free when every orientation component along the axis is masked.
  const Eigen::Vector3d n_W = robot_.basePose().linear() * n_B_;
  const bool yaw_free = options_.weights.tail<3>().cwiseProduct(n_W).norm() < 1e-12;

  std::vector<std::vector<double>> thetas;  // per candidate, theta_i = angle about n
  if (n_ == 2) {
    for (auto [t0, t1] : solveTwoLink(d_[0], d_[1], pt)) thetas.push_back({t0, t1});
  } else {
    std::vector<double> yaws;
    if (yaw_free) {
      double seed_yaw = 0.0;
      for (int i = 0; i < 3; ++i) seed_yaw += sign_[i] * (std::isfinite(seed[i]) ? seed[i] : 0.0);
      // The seed's yaw first, then outwards in both directions.
      constexpr int kSteps = 36;
      yaws.push_back(seed_yaw);
      for (int k = 1; k <= kSteps / 2; ++k) {
        yaws.push_back(seed_yaw + k * kTwoPi / kSteps);
        if (k < kSteps / 2) yaws.push_back(seed_yaw - k * kTwoPi / kSteps);
      }
    } else {
      yaws.push_back(yaw_target);
    }
    for (double psi : yaws) {
      const Eigen::Vector2d wrist = pt - rotate2(psi, d_[2]);
      for (auto [t0, t1] : solveTwoLink(d_[0], d_[1], wrist)) {
        thetas.push_back({t0, t1, psi - t0 - t1});
      }
    }
  }

  std::vector<Eigen::VectorXd> out;
  for (const auto& th : thetas) {
    Eigen::VectorXd q(n_);
    bool ok = true;
    for (int i = 0; i < n_ && ok; ++i) {
      const Joint& j = robot_.joint(robot_.planningJoints()[i]);
      const double near = std::isfinite(seed[i]) ? seed[i] : 0.0;
      // A rotation by q about the joint axis is one by sign * q about n.
      const auto v = wrapIntoLimits(sign_[i] * th[i], near, j.lower, j.upper, true);
      if (!v)
        ok = false;
      else
        q[i] = *v;
    }
    if (!ok) continue;
    // Forward kinematics decides: it also checks the components out of the
    // plane (height along the axis, tilt) that the closed form cannot reach.
    if (!poseWithinTolerance(robot_.endEffectorPose(q), X_WE_target, options_)) continue;
    if (isDistinct(q, out, options_.distinct_tolerance)) out.push_back(q);
  }
  std::stable_sort(out.begin(), out.end(), [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return (a - seed).squaredNorm() < (b - seed).squaredNorm();
  });
  return out;
}

std::optional<Eigen::VectorXd> AnalyticPlanarIkSolver::solve(const Pose& X_WE_target,
                                                             const Eigen::VectorXd& seed,
                                                             std::mt19937_64& /*rng*/) const {
  auto all = solutions(X_WE_target, seed);
  if (all.empty()) return std::nullopt;
  return all.front();
}

std::vector<Eigen::VectorXd> AnalyticPlanarIkSolver::solveAll(const Pose& X_WE_target,
                                                              const Eigen::VectorXd& seed,
                                                              std::mt19937_64& /*rng*/,
                                                              int max_solutions) const {
  auto all = solutions(X_WE_target, seed);
  if (max_solutions >= 0 && static_cast<int>(all.size()) > max_solutions) all.resize(max_solutions);
  return all;
}

std::unique_ptr<IkSolver> makeIkSolver(const RobotModel& robot, const IkOptions& options) {
  if (auto s = MobileSphericalWristIkSolver::tryCreate(robot, options)) return s;
  if (auto s = AnalyticPlanarIkSolver::tryCreate(robot, options)) return s;
  return std::make_unique<DlsIkSolver>(robot, options);
}

}  // namespace rsc
