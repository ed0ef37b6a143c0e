#pragma once
// Inverse kinematics of the end effector of a RobotModel: a damped-least-squares
// solver with random restarts for any serial chain, and a closed-form solver for
// planar arms (2 or 3 revolute joints about parallel axes). makeIkSolver picks
// the closed form when it applies.
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "rsc/geometry/pose.h"
#include "rsc/geometry/robot.h"

namespace rsc {

struct IkOptions {
  // Damped-least-squares iterations per attempt.
  int max_iterations = 200;
  // Attempts from random configurations after the one from the seed.
  int restarts = 20;
  // Metres, on the unmasked position components (Euclidean norm).
  double position_tolerance = 1e-5;
  // Radians, on the unmasked components of the world-frame rotation error vector.
  double orientation_tolerance = 1e-4;
  // Damping lambda of the least-squares step (Jacobian units).
  double damping = 1e-2;
  // Task weights [x, y, z, rx, ry, rz] in the world frame. A zero masks that
  // component: it is neither solved for nor checked (a planar arm in the xy
  // plane uses {1, 1, 0, 0, 0, 1}). Non-zero values scale the DLS step only.
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
  // solveAll: solutions closer than this (max joint difference, radians or
  // metres) to an earlier one are duplicates.
  double distinct_tolerance = 1e-3;
};

// Task-space error of the end effector at q for the target: rows 0-2 the
// position error p_WT - p_WE, rows 3-5 the rotation vector of R_WT * R_WE^T
// (world frame). Masked components are not zeroed here.
Eigen::Matrix<double, 6, 1> poseError(const Pose& X_WE, const Pose& X_WT);

// True when X_WE matches X_WT within the options' tolerances on the unmasked
// components.
bool poseWithinTolerance(const Pose& X_WE, const Pose& X_WT, const IkOptions& options);

class IkSolver {
 public:
  virtual ~IkSolver() = default;

  // A configuration within the joint limits whose end-effector pose matches
  // X_WE_target (world frame) within tolerance, or nullopt. Of several
  // solutions the one found from (or closest to) the seed is preferred.
  // Deterministic for a given rng state; the rng is advanced only as far as
  // the solver needs.
  virtual std::optional<Eigen::VectorXd> solve(const Pose& X_WE_target, const Eigen::VectorXd& seed,
                                               std::mt19937_64& rng) const = 0;

  // Up to max_solutions distinct solutions (see IkOptions::distinct_tolerance),
  // the seed's first; useful as a goal set for multi-goal planning.
  virtual std::vector<Eigen::VectorXd> solveAll(const Pose& X_WE_target,
                                                const Eigen::VectorXd& seed, std::mt19937_64& rng,
                                                int max_solutions) const = 0;

  virtual const char* name() const = 0;
};

// Damped least squares on RobotModel::jacobian, clamped to the joint limits,
// restarting from uniform random configurations (continuous joints in
// [-pi, pi]). Keeps a reference to the robot: the robot must outlive it (its
// base pose is read at every call).
class DlsIkSolver : public IkSolver {
 public:
  DlsIkSolver(const RobotModel& robot, IkOptions options = {});

  std::optional<Eigen::VectorXd> solve(const Pose& X_WE_target, const Eigen::VectorXd& seed,
                                       std::mt19937_64& rng) const override;
  std::vector<Eigen::VectorXd> solveAll(const Pose& X_WE_target, const Eigen::VectorXd& seed,
                                        std::mt19937_64& rng, int max_solutions) const override;
  const char* name() const override { return "dls"; }

  // One DLS descent from q0 (no restarts); the result if it converged.
  std::optional<Eigen::VectorXd> descend(const Pose& X_WE_target, Eigen::VectorXd q0) const;

 private:
  Eigen::VectorXd randomConfiguration(std::mt19937_64& rng) const;

  const RobotModel& robot_;
  IkOptions options_;
  Eigen::VectorXd lower_, upper_;
};

// Closed form for a planar arm: the planning joints are 2 or 3 revolute or
// continuous joints whose axes are parallel (hence stay parallel). Solves for
// the end-effector position in the plane and, with 3 joints, the yaw about the
// axis (elbow up and down); any other component is checked by forward
// kinematics against the tolerances. With 3 joints and the yaw masked, the yaw
// of the seed is kept when reachable. The plane is computed at construction in
// the robot's root frame; the base pose is read at every call.
class AnalyticPlanarIkSolver : public IkSolver {
 public:
  // Null when the robot is not such a planar arm.
  static std::unique_ptr<IkSolver> tryCreate(const RobotModel& robot, IkOptions options = {});

  std::optional<Eigen::VectorXd> solve(const Pose& X_WE_target, const Eigen::VectorXd& seed,
                                       std::mt19937_64& rng) const override;
  std::vector<Eigen::VectorXd> solveAll(const Pose& X_WE_target, const Eigen::VectorXd& seed,
                                        std::mt19937_64& rng, int max_solutions) const override;
  const char* name() const override { return "analytic_planar"; }

 private:
  AnalyticPlanarIkSolver(const RobotModel& robot, IkOptions options);
  // Every verified solution, closest to the seed first.
  std::vector<Eigen::VectorXd> solutions(const Pose& X_WE_target, const Eigen::VectorXd& seed) const;

  const RobotModel& robot_;
  IkOptions options_;
  int n_ = 0;                                 // 2 or 3 joints
  Eigen::Vector3d origin_B_, u_B_, v_B_, n_B_;  // plane frame in the root frame
  std::vector<Eigen::Vector2d> d_;             // in-plane links at q = 0: axis->axis, last axis->EE
  std::vector<double> sign_;                   // +1 if the joint axis is along n, -1 if against
  Eigen::Matrix3d R_BE0_;                      // EE orientation in the root frame at q = 0
};

// The analytic planar solver when it applies, else damped least squares.
std::unique_ptr<IkSolver> makeIkSolver(const RobotModel& robot, const IkOptions& options = {});

}  // namespace rsc
