#pragma once
// Conservative swept volumes (paper Sec. VII-A, C_V): per joint-space path
// segment, the convex hull of each link hull (and of the held object's hull)
// at both ends of the segment, grown by a proven bound on how far the true
// sweep strays from the chord; segments are subdivided until that bound is
// within the budget. The set of volumes answers "does this object, at this
// pose, intersect C_V?": axis-aligned boxes first, then MPR on the volume's
// support function (in the .cpp). C_V is a stack that grows and shrinks with
// the search, and holds a few thousand volumes at most, so a linear scan of
// boxes beats maintaining a broadphase tree (FCL's) through every truncation.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "rsc/common/pose.h"
#include "rsc/mesh/mesh.h"
#include "rsc/model/robot.h"

namespace rsc {

struct LinkArtifacts;

struct SweepOptions {
  // Largest growth (metres) a hull may get; a segment whose deviation bound
  // exceeds it is subdivided.
  double max_inflation = 0.01;
  // Hard cap on subdivisions of one segment.
  int max_subdivisions = 64;
};

// One convex volume of C_V, in world coordinates: the convex hull of `points`
// grown by `inflation` in every direction (a Minkowski sum with a ball). It is
// kept implicit: collision tests use the support function of that set (GJK),
// so no hull is built at plan time; convexHull(points) gives it as a mesh.
struct SweptHull {
  std::vector<Eigen::Vector3d> points;
  double inflation = 0.0;
  int link = -1;            // robot link, or -1 for the held object
  Eigen::AlignedBox3d box;  // of the grown set

  SweptHull() = default;
  SweptHull(const SweptHull&) = default;
  SweptHull& operator=(const SweptHull&) = default;
  // noexcept, so that growing a std::vector<SweptHull> moves rather than
  // copies its points (Eigen::AlignedBox declares no noexcept move).
  SweptHull(SweptHull&&) noexcept = default;
  SweptHull& operator=(SweptHull&&) noexcept = default;
};
static_assert(std::is_nothrow_move_constructible_v<SweptHull>);

// Per planning joint, a bound on the distance from that joint's axis of any
// point of a body held rigidly by the end effector, whose hull (end-effector
// frame) is given; 1 for prismatic joints. Valid for every configuration.
Eigen::VectorXd heldObjectLever(const RobotModel& robot, const TriangleMesh& held_hull_E);

class SweepBuilder {
 public:
  // `links`: per robot link, its hull (link frame) and lever bounds. Both
  // must outlive the builder.
  SweepBuilder(const RobotModel& robot, const std::vector<LinkArtifacts>& links,
               SweepOptions options = {});

  // Appends the conservative swept hulls of every link with geometry (and of
  // `held_hull_E`, a hull in the end-effector frame, when not null) along the
  // piecewise-linear joint-space path.
  void sweepPath(const std::vector<Eigen::VectorXd>& path, const TriangleMesh* held_hull_E,
                 std::vector<SweptHull>& out) const;

 private:
  // A body's planning joints from the root down: what its second-order
  // deviation bound needs (see sweepPath in the .cpp).
  struct Chain {
    std::vector<int> joints;     // planning joint indices, root first
    std::vector<char> revolute;  // revolute or continuous (else prismatic)
    std::vector<double> reach;   // bound on the distance of any body point from the joint's origin
  };
  Chain chainOf(int link, const std::vector<double>& reach) const;
  // Bound on |p''| of every point p of the body along q_a + t dq, t in [0, 1],
  // given a bound L on |p'|.
  static double secondDerivativeBound(const Chain& chain, const Eigen::VectorXd& dq, double L);

  const RobotModel& robot_;
  const std::vector<LinkArtifacts>& links_;
  SweepOptions options_;
  std::vector<Chain> chains_;  // per link
};

// C_V: an append-only stack of volumes with truncation for backtracking.
class SweptVolumeSet {
 public:
  SweptVolumeSet();
  ~SweptVolumeSet();
  SweptVolumeSet(SweptVolumeSet&&) noexcept;
  SweptVolumeSet& operator=(SweptVolumeSet&&) noexcept;

  std::size_t size() const;
  void add(std::vector<SweptHull> hulls);
  // Drops everything added after the set had `n` volumes.
  void truncate(std::size_t n);
  // Registers a query mesh (in its own frame) once, building its BVH; returns
  // its id. Query meshes survive truncate().
  int addQueryMesh(const TriangleMesh& mesh);
  // Whether query mesh `id` placed at X_W, grown by `margin` (metres), intersects
  // any volume (boolean overlap; touching may count either way).
  bool intersects(int query_mesh, const Pose& X_W, double margin = 0.0) const;
  const SweptHull& volume(std::size_t i) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rsc
