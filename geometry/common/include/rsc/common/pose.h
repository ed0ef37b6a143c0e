#pragma once
// Rigid transforms. Names carry frames, Drake-style: X_WO is the pose of frame O
// in frame W, p_WP a point in W.
#include <Eigen/Geometry>

namespace rsc {

using Pose = Eigen::Isometry3d;

// URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) * Ry(pitch) * Rx(roll).
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy);
Eigen::Vector3d rpyFromRotation(const Eigen::Matrix3d& R);
Pose poseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);
Pose poseFromXyzQuat(const Eigen::Vector3d& xyz, const Eigen::Quaterniond& q);

// Angle of the rotation R_a^T R_b (radians, in [0, pi]).
double rotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace rsc
