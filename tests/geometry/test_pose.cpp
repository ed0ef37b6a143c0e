#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rsc/common/error.h"
#include "rsc/common/pose.h"

namespace rsc {
namespace {

TEST(Pose, RpyIsFixedAxisZYX) {
  // URDF: roll about x first, then pitch about fixed y, then yaw about fixed z.
  const Eigen::Matrix3d R = rotationFromRpy({M_PI / 2, 0, 0});
  EXPECT_TRUE((R * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  const Eigen::Matrix3d R2 = rotationFromRpy({M_PI / 2, 0, M_PI / 2});
  // y -> z by roll, then yaw leaves z alone.
  EXPECT_TRUE((R2 * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // x -> x by roll, then yaw turns it into y.
  EXPECT_TRUE((R2 * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(Pose, RpyRoundTripRandom) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0), p(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d rpy(u(rng), p(rng), u(rng));
    const Eigen::Matrix3d R = rotationFromRpy(rpy);
    const Eigen::Matrix3d R2 = rotationFromRpy(rpyFromRotation(R));
    EXPECT_LT(rotationDistance(R, R2), 1e-9) << "seed 7, sample " << i;
  }
}

TEST(Pose, RotationDistance) {
  EXPECT_NEAR(rotationDistance(Eigen::Matrix3d::Identity(), rotationFromRpy({0, 0, 0.3})), 0.3,
              1e-12);
}

TEST(InputErrorTest, MessageNamesFileLineElement) {
  InputError e("scene.yaml", "expected a sequence", 12, "robot.start");
  EXPECT_STREQ(e.what(), "scene.yaml:12: robot.start: expected a sequence");
  InputError f("a.stl", "no triangles");
  EXPECT_STREQ(f.what(), "a.stl: no triangles");
}

}  // namespace
}  // namespace rsc
