#pragma once
// Small rigid-transform kernels for the collision-check hot path (forward
// kinematics, box updates, support functions), written on the raw storage of
// Eigen's Isometry3d: a column-major 4x4 matrix, rotation (r, c) at [4c + r],
// translation r at [12 + r]. At -O2 GCC does not inline Eigen's fixed-size
// block products, and these run millions of times per plan. Private to
// geometry/src.
#include <Eigen/Core>
#include <cmath>

#include "rsc/common/pose.h"

namespace rsc::kernels {

// C = P * J for two rigid transforms (C must not be P or J). Unrolled by
// hand: -O2 does not unroll these loops.
inline void compose(const Pose& P, const Pose& J, Pose& C) {
  const double* p = P.data();
  const double* j = J.data();
  double* c = C.data();
#define RSC_COMPOSE_COLUMN(col)                                                   \
  {                                                                               \
    const double j0 = j[4 * (col)], j1 = j[4 * (col) + 1], j2 = j[4 * (col) + 2]; \
    c[4 * (col) + 0] = p[0] * j0 + p[4] * j1 + p[8] * j2;                         \
    c[4 * (col) + 1] = p[1] * j0 + p[5] * j1 + p[9] * j2;                         \
    c[4 * (col) + 2] = p[2] * j0 + p[6] * j1 + p[10] * j2;                        \
  }
  RSC_COMPOSE_COLUMN(0)
  RSC_COMPOSE_COLUMN(1)
  RSC_COMPOSE_COLUMN(2)
  RSC_COMPOSE_COLUMN(3)
#undef RSC_COMPOSE_COLUMN
  c[12] += p[12];
  c[13] += p[13];
  c[14] += p[14];
  c[3] = c[7] = c[11] = 0.0;
  c[15] = 1.0;
}

// C = P^-1 * J for two rigid transforms (C must not be P or J).
inline void inverseCompose(const Pose& P, const Pose& J, Pose& C) {
  const double* p = P.data();
  const double* j = J.data();
  double* c = C.data();
  for (int col = 0; col < 4; ++col) {
    const double* jc = j + 4 * col;
    // Translation: P_R^T (J_t - P_t); rotation columns: P_R^T J_c.
    const double j0 = col == 3 ? jc[0] - p[12] : jc[0];
    const double j1 = col == 3 ? jc[1] - p[13] : jc[1];
    const double j2 = col == 3 ? jc[2] - p[14] : jc[2];
    c[4 * col + 0] = p[0] * j0 + p[1] * j1 + p[2] * j2;
    c[4 * col + 1] = p[4] * j0 + p[5] * j1 + p[6] * j2;
    c[4 * col + 2] = p[8] * j0 + p[9] * j1 + p[10] * j2;
  }
  c[3] = c[7] = c[11] = 0.0;
  c[15] = 1.0;
}

// C.linear() = C.linear() * M for a 3x3 rotation M (row-major m[3r + c]).
inline void rotateRight(Pose& C, const double* m) {
  double* c = C.data();
  const double r0[3] = {c[0], c[4], c[8]}, r1[3] = {c[1], c[5], c[9]}, r2[3] = {c[2], c[6], c[10]};
#define RSC_ROTATE_COLUMN(col)                                                     \
  c[4 * (col) + 0] = r0[0] * m[col] + r0[1] * m[3 + (col)] + r0[2] * m[6 + (col)]; \
  c[4 * (col) + 1] = r1[0] * m[col] + r1[1] * m[3 + (col)] + r1[2] * m[6 + (col)]; \
  c[4 * (col) + 2] = r2[0] * m[col] + r2[1] * m[3 + (col)] + r2[2] * m[6 + (col)];
  RSC_ROTATE_COLUMN(0)
  RSC_ROTATE_COLUMN(1)
  RSC_ROTATE_COLUMN(2)
#undef RSC_ROTATE_COLUMN
}

// C.linear() = C.linear() * Rot(axis, angle) for axis 0, 1 or 2 (x, y, z),
// given cos and sin of the angle.
inline void rotateAboutUnitAxis(Pose& C, int axis, double c, double s) {
  double* m = C.data();
  // Rot_z mixes columns 0 and 1, Rot_x columns 1 and 2, Rot_y columns 2 and 0.
  const int a = axis == 2 ? 0 : axis == 0 ? 1 : 2;
  const int b = axis == 2 ? 1 : axis == 0 ? 2 : 0;
  double* ca = m + 4 * a;
  double* cb = m + 4 * b;
  for (int r = 0; r < 3; ++r) {
    const double x = ca[r], y = cb[r];
    ca[r] = c * x + s * y;
    cb[r] = c * y - s * x;
  }
}

// X * p.
inline Eigen::Vector3d apply(const Pose& X, const Eigen::Vector3d& p) {
  const double* x = X.data();
  return {x[0] * p.x() + x[4] * p.y() + x[8] * p.z() + x[12],
          x[1] * p.x() + x[5] * p.y() + x[9] * p.z() + x[13],
          x[2] * p.x() + x[6] * p.y() + x[10] * p.z() + x[14]};
}

// X.linear() * d.
inline Eigen::Vector3d rotate(const Pose& X, const Eigen::Vector3d& d) {
  const double* x = X.data();
  return {x[0] * d.x() + x[4] * d.y() + x[8] * d.z(), x[1] * d.x() + x[5] * d.y() + x[9] * d.z(),
          x[2] * d.x() + x[6] * d.y() + x[10] * d.z()};
}

// X.linear().transpose() * d.
inline Eigen::Vector3d rotateInverse(const Pose& X, const Eigen::Vector3d& d) {
  const double* x = X.data();
  return {x[0] * d.x() + x[1] * d.y() + x[2] * d.z(), x[4] * d.x() + x[5] * d.y() + x[6] * d.z(),
          x[8] * d.x() + x[9] * d.y() + x[10] * d.z()};
}

// X.linear().cwiseAbs() * h: half-sizes of the world box around a rotated box.
inline Eigen::Vector3d rotateAbs(const Pose& X, const Eigen::Vector3d& h) {
  const double* x = X.data();
  return {std::fabs(x[0]) * h.x() + std::fabs(x[4]) * h.y() + std::fabs(x[8]) * h.z(),
          std::fabs(x[1]) * h.x() + std::fabs(x[5]) * h.y() + std::fabs(x[9]) * h.z(),
          std::fabs(x[2]) * h.x() + std::fabs(x[6]) * h.y() + std::fabs(x[10]) * h.z()};
}

}  // namespace rsc::kernels
