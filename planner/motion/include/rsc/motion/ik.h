#pragma once
// Inverse kinematics of the end effector of a RobotModel: a damped-least-squares
// solver with random restarts for any serial chain, and a closed-form solver for
// planar arms (2 or 3 revolute joints about parallel axes). makeIkSolver picks
// the closed form when it applies.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/model/robot.h"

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
  // Per planning joint, the cost of moving it in the damped-least-squares
  // step (which minimises sum_i (w_i dq_i)^2 among the steps that reduce the
  // error): a joint weighted 10 moves about a tenth as far as one weighted 1
  // would. Empty: all ones. Used to make a heavy mobile base move less than
  // the arm on the way from the seed.
  Eigen::VectorXd joint_weights;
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

  // The first of solveAll's solutions, in its order, that `accept` takes
  // (nullopt when it takes none). A solver that finds its solutions one at a
  // time (damped least squares) stops at the accepted one, so the solutions
  // after it cost nothing: for callers that use one solution and look at the
  // next only when the first fails their checks.
  virtual std::optional<Eigen::VectorXd> firstAccepted(
      const Pose& X_WE_target, const Eigen::VectorXd& seed, std::mt19937_64& rng, int max_solutions,
      const std::function<bool(const Eigen::VectorXd&)>& accept) const;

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
  std::optional<Eigen::VectorXd> firstAccepted(
      const Pose& X_WE_target, const Eigen::VectorXd& seed, std::mt19937_64& rng, int max_solutions,
      const std::function<bool(const Eigen::VectorXd&)>& accept) const override;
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
  std::vector<Eigen::VectorXd> solutions(const Pose& X_WE_target,
                                         const Eigen::VectorXd& seed) const;

  const RobotModel& robot_;
  IkOptions options_;
  int n_ = 0;                                   // 2 or 3 joints
  Eigen::Vector3d origin_B_, u_B_, v_B_, n_B_;  // plane frame in the root frame
  std::vector<Eigen::Vector2d> d_;  // in-plane links at q = 0: axis->axis, last axis->EE
  std::vector<double> sign_;        // +1 if the joint axis is along n, -1 if against
  Eigen::Matrix3d R_BE0_;           // EE orientation in the root frame at q = 0
};

// The first that applies: the mobile spherical-wrist closed form, the analytic
// planar solver, else damped least squares.
std::unique_ptr<IkSolver> makeIkSolver(const RobotModel& robot, const IkOptions& options = {});

// ---------------------------------------------------------------------------
// Closed form for PUMA-type arms, optionally on a mobile base (issue 5).

// How MobileSphericalWristIkSolver picks base positions when the seed's own
// base position gives no solution.
struct MobileBaseSampling {
  // Base positions drawn in the annulus around the target where the wrist
  // centre is reachable, after the seed's base, the seed's base moved
  // radially onto that annulus, and (for a side approach) the base behind the
  // approach direction. 0 tries the seed's base position only.
  int base_samples = 64;
  // Draws per base sample that may fall outside the base joint limits before
  // the sample counts as spent (bounds the time for far-away targets).
  int draws_per_sample = 4;
  // Fraction of the annulus' radial band trimmed at each edge for the chosen
  // (non-random) base positions: keeps the arm away from full stretch and
  // from the folded inner boundary, both singular. Random draws use the whole
  // band, so that targets reachable only near its edges are still found.
  double annulus_margin = 0.1;
  // solveAll takes at most this many solutions (the closest to the seed) from
  // any one base position, so that a goal set for multi-goal planning spans
  // several base positions (and, beyond the first few, draws from the rng, so
  // that repeated calls differ). 8 gives every branch of the seed's base.
  int max_solutions_per_base = 1;
};

// Closed-form inverse kinematics of a 6R arm with a spherical wrist (axes 4-6
// through one point) whose joints 2 and 3 are parallel and perpendicular to
// joint 1 (PUMA 560 type), behind optional leading prismatic joints (a mobile
// base). For a given base position the arm has up to 8 solutions (shoulder
// left/right x elbow up/down x wrist flip); the base redundancy is resolved by
// trying the seed's base position, then base positions sampled from the rng
// (deterministically) in the annulus around the target where the wrist centre
// is reachable (needs prismatic axes spanning the plane perpendicular to joint
// 1; otherwise uniformly within the base limits). Joint 1 need not be
// vertical. Every solution is checked by forward kinematics against the
// tolerances and lies within the joint limits. The structure is detected from
// the model at q = 0 in the root frame (not from names), so the base pose may
// change later; it is read at every call. Masked task components (zero
// weights) are not supported: tryCreate returns null for them.
class MobileSphericalWristIkSolver : public IkSolver {
 public:
  // Null when the robot does not have that structure (or options mask a
  // component).
  static std::unique_ptr<MobileSphericalWristIkSolver> tryCreate(const RobotModel& robot,
                                                                 IkOptions options = {},
                                                                 MobileBaseSampling sampling = {});

  std::optional<Eigen::VectorXd> solve(const Pose& X_WE_target, const Eigen::VectorXd& seed,
                                       std::mt19937_64& rng) const override;
  // Distinct solutions closest to the seed first, gathered from the seed's
  // base position first, then from sampled ones until max_solutions are found
  // (at most MobileBaseSampling::max_solutions_per_base from each).
  std::vector<Eigen::VectorXd> solveAll(const Pose& X_WE_target, const Eigen::VectorXd& seed,
                                        std::mt19937_64& rng, int max_solutions) const override;
  const char* name() const override { return "mobile_spherical_wrist"; }

  // Every verified solution with the base joints at `base` (size
  // numBaseJoints()), closest to the seed first: up to 8 for a generic target.
  std::vector<Eigen::VectorXd> armSolutions(const Pose& X_WE_target, const Eigen::VectorXd& base,
                                            const Eigen::VectorXd& seed) const;

  // Leading prismatic joints (0 for a fixed-base arm).
  int numBaseJoints() const { return num_base_; }
  // The wrist centre (where joint axes 4-6 meet) in the end-effector frame.
  const Eigen::Vector3d& wristCentreInEndEffector() const { return p_Ew_; }

 private:
  MobileSphericalWristIkSolver(const RobotModel& robot, IkOptions options,
                               MobileBaseSampling sampling);
  // Appends the candidates of one base position (unverified: raw closed form).
  void armCandidates(const Pose& X_BT, const Eigen::VectorXd& base, const Eigen::VectorXd& seed,
                     std::vector<Eigen::VectorXd>& out) const;
  // Moves revolute joints by whole turns into their limits, nearest the seed;
  // false if some joint cannot be.
  bool fitLimits(Eigen::VectorXd& q, const Eigen::VectorXd& seed) const;
  // Checks by forward kinematics (polishing tiny residuals with a few DLS
  // steps); nullopt if it fails.
  std::optional<Eigen::VectorXd> verify(Eigen::VectorXd q, const Pose& X_WE_target) const;
  // The first max_count verified distinct solutions at one base position,
  // closest to the seed first (candidates are sorted before the costlier
  // forward-kinematics check, so solve() usually checks one).
  std::vector<Eigen::VectorXd> solutionsAt(const Pose& X_WE_target, const Eigen::VectorXd& base,
                                           const Eigen::VectorXd& seed, int max_count) const;
  // Base positions to try after the seed's, in order (drawn from rng); calls
  // `visit` on each until it returns true.
  template <typename Visit>
  void forEachBaseSample(const Pose& X_BT, const Eigen::VectorXd& seed_base, std::mt19937_64& rng,
                         Visit&& visit) const;
  void checkSeed(const Eigen::VectorXd& seed) const;

  const RobotModel& robot_;
  IkOptions options_;
  MobileBaseSampling sampling_;
  DlsIkSolver polish_;
  int num_base_ = 0;
  Eigen::VectorXd lower_, upper_;
  // Everything below in the root frame B at q = 0.
  Eigen::MatrixXd A_B_;               // 3 x num_base_: prismatic axes
  bool annulus_ = false;              // A_B_ spans the plane perpendicular to joint 1
  Eigen::MatrixXd A_uv_pinv_;         // num_base_ x 2: pseudo-inverse of A_B_ in (u, v)
  Eigen::Vector3d o1_, z1_, u_, v_;   // joint 1 axis (point, direction); (u, v, z1) right-handed
  double d_ = 0.0;                    // shoulder offset: wrist centre along u
  Eigen::Vector2d off_, l2_, l3_;     // (v, z1)-plane: o1 -> j2, j2 -> j3, j3 -> wrist
  double sign2_ = 1.0, sign3_ = 1.0;  // joint 2/3 axis along +u or -u
  Eigen::Vector3d axis_[6];           // revolute axes
  Eigen::Matrix3d R_BE0_;             // end-effector orientation
  Eigen::Vector3d p_Ew_;
};

}  // namespace rsc
