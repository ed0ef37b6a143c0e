#pragma once
// Minkowski Portal Refinement (libccd) on convex shapes given by their
// support functions: the one place that sets libccd up, for the collision
// world's convex parts (collision.cpp) and the planner's swept volumes
// (swept_volume.cpp). No libccd type crosses this header, so a library that
// calls it links rsc::collision, not libccd.
namespace rsc::mpr {

// A convex shape: `data` is passed back to both functions.
struct Shape {
  const void* data;
  // The point of the shape furthest along dir (dir need not be unit length).
  void (*support)(const void* data, const double dir[3], double out[3]);
  // A point inside the shape.
  void (*center)(const void* data, double out[3]);
};

// Whether the two shapes overlap (touching may count either way).
bool intersect(const Shape& a, const Shape& b);
// Their penetration depth, 0 when they do not overlap.
double penetration(const Shape& a, const Shape& b);

}  // namespace rsc::mpr
