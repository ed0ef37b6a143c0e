#pragma once
// Sphere models of rigid bodies (issue 26, point 1): a set of spheres whose
// union covers a triangle mesh's surface, for a fast first-level collision
// test (not used by the planner yet), plus one bounding sphere.
//
// What is guaranteed: every point of every triangle of the mesh lies inside
// some sphere of the cover (and inside the bounding sphere), up to rounding
// (1e-9 m is added to every radius to absorb it). How: space is cut into
// closed cubes of side `voxel`; every triangle is clipped to every cube it
// meets (Sutherland-Hodgman), so that each of its points lies in some clipped
// piece, a convex polygon; a sphere is only ever credited with a piece when
// it contains all of the piece's vertices, hence (a ball being convex) the
// whole piece. Nothing is claimed about the mesh's interior: for a closed
// mesh the surface is what a collision test needs (an obstacle inside a link
// without crossing its surface is what the exact test below it catches).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rsc/mesh/mesh.h"

namespace rsc {

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  bool contains(const Eigen::Vector3d& p) const {
    return (p - center).squaredNorm() <= radius * radius;
  }
};

struct SphereCoverParams {
  // Side of the cubes the surface is cut into (metres).
  double voxel = 0.01;
  // How far a sphere may reach beyond the convex hull (metres): a candidate
  // centred at depth d inside the hull has radius d + margin.
  double margin = 0.01;
};

struct SphereCover {
  std::vector<Sphere> spheres;  // body frame; empty for a mesh without triangles
  Sphere bounding;              // contains every vertex (and so every triangle)
};

// Throws std::invalid_argument for non-positive parameters. `hull` is the
// mesh's convex hull (closed, outward; it places the candidate centres and
// sizes the candidates, it decides nothing about coverage). Deterministic.
SphereCover coverWithSpheres(const TriangleMesh& mesh, const TriangleMesh& hull,
                             const SphereCoverParams& params = {});

// Is p inside one of the spheres?
bool insideSomeSphere(const std::vector<Sphere>& spheres, const Eigen::Vector3d& p);

// Volume of the spheres' union, estimated from `samples` points uniform in
// their common bounding box (seeded; the standard error is about
// box_volume * sqrt(f (1 - f) / samples), f the fraction inside).
double sphereUnionVolume(const std::vector<Sphere>& spheres, int samples = 200000,
                         std::uint64_t seed = 1);

// Sum of the spheres' volumes.
double sphereVolumeSum(const std::vector<Sphere>& spheres);

}  // namespace rsc
