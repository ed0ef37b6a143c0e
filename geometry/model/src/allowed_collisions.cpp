#include "rsc/model/allowed_collisions.h"

#include <stdexcept>

#include "rsc/model/robot.h"
#include "rsc/model/scene.h"

namespace rsc {

AllowedCollisions::AllowedCollisions(int num_links, int num_statics, int num_movables)
    : num_links_(num_links),
      num_statics_(num_statics),
      num_movables_(num_movables),
      n_(num_links + num_statics + num_movables),
      values_(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), kForbidden) {
  const int k_link = static_cast<int>(BodyRef::Kind::RobotLink);
  const int k_static = static_cast<int>(BodyRef::Kind::Static);
  const int k_movable = static_cast<int>(BodyRef::Kind::Movable);
  count_[k_link] = num_links;
  count_[k_static] = num_statics;
  count_[k_movable] = num_movables;
  offset_[k_link] = 0;
  offset_[k_static] = num_links;
  offset_[k_movable] = num_links + num_statics;
}

void AllowedCollisions::outOfRange(const BodyRef& b) const {
  throw std::out_of_range("AllowedCollisions: body index " + std::to_string(b.index) +
                          " out of range (" + std::to_string(count_[static_cast<int>(b.kind)]) +
                          " of its kind)");
}

void AllowedCollisions::set(const BodyRef& a, const BodyRef& b, float max_depth) {
  values_[index(a, b)] = max_depth;
  values_[index(b, a)] = max_depth;
}

void AllowedCollisions::setLinks(const std::vector<int>& links, const BodyRef& other,
                                 float max_depth) {
  for (int l : links) set({BodyRef::Kind::RobotLink, l}, other, max_depth);
}

bool AllowedCollisions::ignoresAllStatics(int link) const {
  for (int s = 0; s < num_statics_; ++s)
    if (!ignored(get({BodyRef::Kind::RobotLink, link}, {BodyRef::Kind::Static, s}))) return false;
  return true;
}

std::vector<int> gripperLinks(const Scene& scene) {
  std::vector<int> out;
  for (const auto& name : scene.robot.gripper_links) {
    const int i = scene.robot_model.linkIndex(name);
    if (i >= 0) out.push_back(i);
  }
  return out;
}

std::vector<int> linksFixedToWorld(const Scene& scene) {
  const RobotModel& robot = scene.robot_model;
  std::vector<int> fixed;
  for (int l = 0; l < robot.numLinks(); ++l)
    if (!robot.movedByPlanning(l)) fixed.push_back(l);
  return fixed;
}

AllowedCollisions AllowedCollisions::fromScene(const Scene& scene, SelfCollisionUse use) {
  const RobotModel& robot = scene.robot_model;
  AllowedCollisions acm(robot.numLinks(), static_cast<int>(scene.statics.size()),
                        static_cast<int>(scene.movables.size()));
  const auto link = [](int i) { return BodyRef{BodyRef::Kind::RobotLink, i}; };
  for (int a = 0; a < robot.numLinks(); ++a)
    for (int b = a + 1; b < robot.numLinks(); ++b)
      if (robot.adjacent(a, b) || robot.relativelyFixed(a, b)) acm.set(link(a), link(b), kIgnored);
  for (const auto& [a, b] : scene.robot.disable_collisions) {
    const int ia = robot.linkIndex(a), ib = robot.linkIndex(b);
    if (ia >= 0 && ib >= 0) acm.set(link(ia), link(ib), kIgnored);  // the loader names unknown ones
  }
  if (use != SelfCollisionUse::kNone) {
    for (const SelfCollisionPair& p : scene.self_collision.pairs) {
      if (use == SelfCollisionUse::kCheckNever && p.reason == SelfCollisionReason::kNever) continue;
      if (p.link_a < 0 || p.link_b >= robot.numLinks() || p.link_a >= p.link_b) continue;
      acm.set(link(p.link_a), link(p.link_b), kIgnored);
    }
  }
  for (int l : linksFixedToWorld(scene))
    for (int s = 0; s < acm.numStatics(); ++s)
      acm.set(link(l), {BodyRef::Kind::Static, s}, kIgnored);
  for (const auto& [l, s] : scene.allowed_contacts)
    acm.set(link(l), {BodyRef::Kind::Static, s}, kIgnored);
  return acm;
}

}  // namespace rsc
