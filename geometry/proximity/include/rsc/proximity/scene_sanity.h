#pragma once
// Scene sanity report (issue #18, item 13): what a loaded scene says that
// cannot be physically meant, named per object. Run by rsc-preprocess and by
// rsc-plan at load. Errors make the programs exit 2; warnings are doubtful
// cases that are printed, and that --strict turns into errors.
//
//   error    start state in collision (checkStartState: an object sunk into
//            the table, embedded in a wall, two objects at one pose)
//   error    a movable's centre of gravity outside its convex hull
//   error    a movable without volume (its hull thinner than 0.1 mm)
//   warning  a movable floating: nothing within 2 mm below it
//   warning  a movable whose mesh is not watertight (open edges)
//   warning  an object implausibly large for the robot's reach (a mesh in
//            millimetres read as metres)
//
// Exact FCL geometry and the project's mesh and hull code only: no CGAL (the
// hulls are passed in: rsc-plan has them from the cache).
#include <string>
#include <vector>

#include "rsc/mesh/mesh.h"

namespace rsc {

class CollisionWorld;
class RobotModel;

struct SanityFinding {
  enum class Severity { Warning, Error };
  Severity severity = Severity::Warning;
  std::string object;   // "movable 'box'", "static 'table'"
  std::string message;  // what is wrong, without the object's name
  // "movable 'box': floats 500.0 mm above ..."
  std::string text() const;
};

struct SanityOptions {
  // Include checkStartState's pairs (the programs check the start first,
  // with its own message, and switch this off).
  bool start_state = true;
  // Resting contact and support gap, metres (DESIGN.md "Scene directory").
  double contact_tolerance = 0.002;
  // A centre of gravity this far outside its hull is outside.
  double cog_tolerance = 0.001;
  // A hull thinner than this (twice its volume over its area) has no volume.
  double min_thickness = 1e-4;
  // An object whose bounding box diagonal exceeds this many times the
  // robot's reach (and 10 m) is implausible.
  double size_factor = 20.0;
};

// The robot's reach for plausibility tests: the length of its kinematic tree
// (every joint offset plus every bounded prismatic travel), at least 0.5 m.
double robotReach(const RobotModel& robot);

// Every finding, errors first, then by object in scene order.
// `object_hulls[i]`: convex hull of movable i in its frame (the cache's
// ObjectArtifacts::hull, or convexHull(mesh)); when its size differs from
// the number of movables the hull tests are skipped. The world must have its
// movables at their initial poses.
std::vector<SanityFinding> checkSceneSanity(const CollisionWorld& world,
                                            const std::vector<TriangleMesh>& object_hulls,
                                            const SanityOptions& options = {});

// Throws InputError(scene.file, "scene sanity: <findings>") when there is an
// error, or with `strict` a warning ("(--strict)" said); otherwise returns the
// warnings' texts for the program to print.
std::vector<std::string> requireSaneScene(const CollisionWorld& world,
                                          const std::vector<TriangleMesh>& object_hulls,
                                          bool strict, const SanityOptions& options = {});

}  // namespace rsc
