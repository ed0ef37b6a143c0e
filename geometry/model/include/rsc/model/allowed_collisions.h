#pragma once
// Which bodies may touch which, and how deeply: the one allowed-collision
// mechanism of rsc (MoveIt's AllowedCollisionMatrix, with a depth per entry).
//
// Every pair of bodies (link-link, link-static, link-movable, movable-static,
// movable-movable) has one entry:
//   kForbidden  (the default)  the pair must stay apart; a padded world keeps
//                              them its padding apart;
//   d in [0, inf)              contact allowed, overlapping by at most d
//                              metres: tested on the exact geometry, without
//                              padding, and an overlap is measured;
//   kIgnored                   never tested (adjacent links, the gripper and
//                              the object it carries, a fixed base and the
//                              table it stands on).
// A scene's matrix is built once (fromScene); the search changes entries of
// its own copy per query (a grasp approach, a carry) and restores them.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rsc/model/collision_types.h"
#include "rsc/model/self_collision.h"

namespace rsc {

struct Scene;

class AllowedCollisions {
 public:
  static constexpr float kForbidden = -1.0f;
  static constexpr float kIgnored = std::numeric_limits<float>::infinity();
  // Contact of the gripper with the object it approaches or leaves (DESIGN.md
  // "Validity"): 2 mm.
  static constexpr double kContactDepth = 0.002;

  AllowedCollisions() = default;
  AllowedCollisions(int num_links, int num_statics, int num_movables);

  // The scene's standing entries: adjacent links (RobotModel::adjacent),
  // links whose relative pose never changes (RobotModel::relativelyFixed)
  // and robot.disable_collisions pairs ignored, and the pairs of the
  // scene's self-collision matrix as `use` says; links that no planning
  // joint moves ignored against every static (they never move, so the
  // answer never changes: a mounted base may rest on its table); the
  // scene's allowed_contacts (link, static) pairs ignored.
  static AllowedCollisions fromScene(const Scene& scene,
                                     SelfCollisionUse use = SelfCollisionUse::kSkipAll);

  int numLinks() const { return num_links_; }
  int numStatics() const { return num_statics_; }
  int numMovables() const { return num_movables_; }

  // The entry of a pair (symmetric). Throws std::out_of_range for a body
  // outside the matrix.
  float get(const BodyRef& a, const BodyRef& b) const {
    return values_[static_cast<std::size_t>(slot(a)) * static_cast<std::size_t>(n_) +
                   static_cast<std::size_t>(slot(b))];
  }
  void set(const BodyRef& a, const BodyRef& b, float max_depth);
  // The same entry for each of `links` with `other`.
  void setLinks(const std::vector<int>& links, const BodyRef& other, float max_depth);

  static bool ignored(float v) { return v == kIgnored; }
  static bool forbidden(float v) { return v < 0.0f; }

  // A carry: the gripper links ignore the held object.
  void allowCarry(const std::vector<int>& gripper_links, int movable) {
    setLinks(gripper_links, {BodyRef::Kind::Movable, movable}, kIgnored);
  }
  // A straight approach to (or retreat from) a grasp of `movable`: the
  // gripper links may overlap it by at most `depth`.
  void allowApproach(const std::vector<int>& gripper_links, int movable,
                     double depth = kContactDepth) {
    setLinks(gripper_links, {BodyRef::Kind::Movable, movable}, static_cast<float>(depth));
  }

  // Entries changed for a while: every set() through a Scope is undone,
  // in reverse order, when the scope ends (a carry, an approach, a lift).
  class Scope {
   public:
    explicit Scope(AllowedCollisions& acm) : acm_(acm) {}
    ~Scope() {
      for (auto it = saved_.rbegin(); it != saved_.rend(); ++it) acm_.set(it->a, it->b, it->value);
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    void set(const BodyRef& a, const BodyRef& b, float max_depth) {
      saved_.push_back({a, b, acm_.get(a, b)});
      acm_.set(a, b, max_depth);
    }
    void setLinks(const std::vector<int>& links, const BodyRef& other, float max_depth) {
      for (int l : links) set({BodyRef::Kind::RobotLink, l}, other, max_depth);
    }

   private:
    struct Saved {
      BodyRef a, b;
      float value;
    };
    AllowedCollisions& acm_;
    std::vector<Saved> saved_;
  };

  // Links whose entry with every static is kIgnored (they are never tested
  // against statics).
  bool ignoresAllStatics(int link) const;

 private:
  // Row of a body: links, then statics, then movables (inline: one lookup
  // per pair in every collision query).
  int slot(const BodyRef& b) const {
    const int k = static_cast<int>(b.kind);
    if (static_cast<unsigned>(b.index) >= static_cast<unsigned>(count_[k])) outOfRange(b);
    return offset_[k] + b.index;
  }
  [[noreturn]] void outOfRange(const BodyRef& b) const;
  std::size_t index(const BodyRef& a, const BodyRef& b) const {
    return static_cast<std::size_t>(slot(a)) * static_cast<std::size_t>(n_) +
           static_cast<std::size_t>(slot(b));
  }
  int offset_[3] = {0, 0, 0}, count_[3] = {0, 0, 0};  // by BodyRef::Kind

  int num_links_ = 0, num_statics_ = 0, num_movables_ = 0, n_ = 0;
  std::vector<float> values_;  // n_ x n_, symmetric
};

// The scene's robot.gripper_links as link indices.
std::vector<int> gripperLinks(const Scene& scene);

// Links on no path from the root through a planning joint: a fixed base and
// everything welded to it.
std::vector<int> linksFixedToWorld(const Scene& scene);

}  // namespace rsc
