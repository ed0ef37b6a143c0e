// Interval forward kinematics: a conservative box of everything a link can
// reach within the joint limits. Each joint's motion is an interval rotation
// (R = I + sin(q) K + (1 - cos(q)) K^2 with sin and cos bounded separately)
// or an interval translation, composed with interval matrix arithmetic. The
// boxes are loose in general (the wrapping effect), but exact in the
// coordinates a chain never changes: rotations about z leave z untouched, so
// a planar arm's links keep their height and a mobile base its floor gap.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "rsc/model/robot.h"

namespace rsc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Interval {
  double lo = 0.0, hi = 0.0;
};

// x * y with 0 * inf = 0 (an exact zero coefficient times an unbounded range).
double mulZero(double x, double y) { return (x == 0.0 || y == 0.0) ? 0.0 : x * y; }

Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
Interval operator*(Interval a, Interval b) {
  const double p[4] = {mulZero(a.lo, b.lo), mulZero(a.lo, b.hi), mulZero(a.hi, b.lo),
                       mulZero(a.hi, b.hi)};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
Interval point(double x) { return {x, x}; }

// Range of cos over [lo, hi] (sin via cos(x - pi/2)).
Interval cosRange(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi - lo >= 2.0 * M_PI) return {-1.0, 1.0};
  Interval r{std::min(std::cos(lo), std::cos(hi)), std::max(std::cos(lo), std::cos(hi))};
  // Extrema at multiples of pi inside the range.
  for (double k = std::ceil(lo / M_PI); k * M_PI <= hi; k += 1.0) {
    const bool even = std::fmod(std::fabs(k), 2.0) == 0.0;
    if (even)
      r.hi = 1.0;
    else
      r.lo = -1.0;
  }
  // Rounding of cos at the ends.
  r.lo = std::max(-1.0, r.lo - 1e-12);
  r.hi = std::min(1.0, r.hi + 1e-12);
  return r;
}

using IMat = std::array<std::array<Interval, 3>, 3>;
using IVec = std::array<Interval, 3>;

struct IPose {
  IMat R;
  IVec t;
};

IMat mul(const IMat& A, const IMat& B) {
  IMat C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Interval s = point(0.0);
      for (int k = 0; k < 3; ++k) s = s + A[i][k] * B[k][j];
      C[i][j] = s;
    }
  return C;
}
IVec mul(const IMat& A, const IVec& v) {
  IVec out;
  for (int i = 0; i < 3; ++i) {
    Interval s = point(0.0);
    for (int k = 0; k < 3; ++k) s = s + A[i][k] * v[k];
    out[i] = s;
  }
  return out;
}
IPose compose(const IPose& a, const IPose& b) {
  IPose c;
  c.R = mul(a.R, b.R);
  const IVec Rt = mul(a.R, b.t);
  for (int i = 0; i < 3; ++i) c.t[i] = a.t[i] + Rt[i];
  return c;
}
IPose exact(const Pose& X) {
  IPose p;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) p.R[i][j] = point(X.linear()(i, j));
    p.t[i] = point(X.translation()[i]);
  }
  return p;
}

// The motion of a joint over the values [lo, hi] it takes, in the joint frame.
IPose jointRange(const Joint& joint, double lo, double hi) {
  IPose m = exact(Pose::Identity());
  const Eigen::Vector3d& k = joint.axis;
  switch (joint.type) {
    case JointType::Fixed:
      break;
    case JointType::Prismatic:
      for (int i = 0; i < 3; ++i) m.t[i] = point(k[i]) * Interval{lo, hi};
      break;
    case JointType::Revolute:
    case JointType::Continuous: {
      const Interval s = cosRange(lo - M_PI / 2, hi - M_PI / 2);
      const Interval c = cosRange(lo, hi);
      const Interval one_minus_c{1.0 - c.hi, 1.0 - c.lo};
      Eigen::Matrix3d K;
      K << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
      const Eigen::Matrix3d K2 = K * K;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          m.R[i][j] =
              point(i == j ? 1.0 : 0.0) + point(K(i, j)) * s + point(K2(i, j)) * one_minus_c;
      break;
    }
  }
  return m;
}

}  // namespace

std::vector<Eigen::AlignedBox3d> reachableBoxes(
    const RobotModel& robot, const std::vector<std::vector<Eigen::Vector3d>>& points_L) {
  const int n = robot.numLinks();
  std::vector<IPose> X(n);
  X[robot.rootLink()] = exact(robot.basePose());
  // Joint order is topological: every parent before its child.
  for (int j = 0; j < robot.numJoints(); ++j) {
    const Joint& joint = robot.joint(j);
    // Off-chain joints at their fixed values, mimics over their master's range.
    const auto [lo, hi] = robot.jointValueRange(j);
    X[joint.child_link] =
        compose(compose(X[joint.parent_link], exact(joint.X_PJ)), jointRange(joint, lo, hi));
  }
  std::vector<Eigen::AlignedBox3d> boxes(n);  // empty (null) boxes
  for (int l = 0; l < n && l < static_cast<int>(points_L.size()); ++l) {
    for (const Eigen::Vector3d& p : points_L[l]) {
      IVec v{point(p.x()), point(p.y()), point(p.z())};
      const IVec w = mul(X[l].R, v);
      Eigen::Vector3d lo, hi;
      for (int i = 0; i < 3; ++i) {
        const Interval c = w[i] + X[l].t[i];
        lo[i] = std::isnan(c.lo) ? -kInf : c.lo;
        hi[i] = std::isnan(c.hi) ? kInf : c.hi;
      }
      boxes[l].extend(lo);
      boxes[l].extend(hi);
    }
  }
  return boxes;
}

}  // namespace rsc
