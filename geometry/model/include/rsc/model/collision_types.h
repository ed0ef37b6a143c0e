#pragma once
// Names of bodies in a collision world, and what a query found.
#include <utility>
#include <vector>

namespace rsc {

// A body in the world.
struct BodyRef {
  enum class Kind { RobotLink, Static, Movable };
  Kind kind = Kind::Static;
  int index = -1;  // link index, or index into Scene::statics / Scene::movables
  bool operator==(const BodyRef& o) const { return kind == o.kind && index == o.index; }
};

struct CollisionReport {
  // Colliding pairs found, each once: (link, static / movable / held object),
  // (link, link) for self-collision, (held or queried object, static / movable).
  std::vector<std::pair<BodyRef, BodyRef>> pairs;
  // Per pair: the measured overlap depth (metres) for a pair whose contact
  // is allowed up to a depth and that overlapped deeper; NaN where no depth
  // was measured (a forbidden pair is a collision at any depth).
  std::vector<double> depths;
  void clear() {
    pairs.clear();
    depths.clear();
  }
};

}  // namespace rsc
