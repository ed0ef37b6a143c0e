#pragma once
// The crowd family of rsc-make-clutter (issue 25): the Panda on a table takes
// a can that stands in the middle of a crowd of k cans and boxes, grasping it
// from the side only. tools/scenegen/src/crowd.cpp says how a scene is built and why
// its minimum number of moves is what the scene's `x-min-moves` says.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rsc/model/scene.h"
#include "rsc/proximity/collision.h"

namespace rsc::crowd {

// Crowd sizes the layout has cells for (rows -2..1 by columns -4..4 around
// the target, less the target's own cell).
inline constexpr int kMaxObjects = 35;

// The scene's name for k crowd objects: crowd_k08.
std::string sceneName(int k);

struct Written {
  std::filesystem::path dir;
  int min_moves = 0;                  // x-min-moves: the corridor objects and the target
  std::vector<std::string> corridor;  // the crowd objects that must be moved, outermost first
  int attempts = 0;                   // layouts drawn until one passed every check
};

// Writes OUT_DIR/crowd_kKK (scene.yaml and meshes/) for k crowd objects
// (1..kMaxObjects) from `seed`, with the Panda description copied to
// OUT_DIR/common/panda_description when it is not there yet (the scene names
// it as ../common/panda_description, as the shipped Panda scenes do).
// `panda_dir` is the panda_description folder to copy. The scene is written
// beside its folder first and moved into place only when every check of the
// construction passed, so a failure leaves an earlier scene as it was.
// Throws InputError on bad arguments or when no layout passes.
Written writeCrowdScene(const std::filesystem::path& out_dir, int k, std::uint64_t seed,
                        const std::filesystem::path& panda_dir);

// The robot links rigidly attached to the end effector (their pose relative
// to it does not depend on the planning joints): for the Panda, link7, the
// hand and both fingers. With their poses relative to the end effector.
struct RigidGripper {
  std::vector<int> links;
  std::vector<Pose> X_EL;
};
RigidGripper rigidGripper(const Scene& scene);

// The movables (indices, ascending) that the rigid gripper links meet, in
// `world` (its padding and its object poses), at grasp `grasp` of movable
// `object` at its pose in `world`, or anywhere on the straight approach to
// it (the scene's approach axis and length, sampled every `step` metres).
// Only the movables listed in `present` are checked; `object` is skipped.
std::vector<int> graspBlockers(const Scene& scene, const CollisionWorld& world,
                               const RigidGripper& gripper, int object, int grasp,
                               const std::vector<int>& present, double step = 0.002);

}  // namespace rsc::crowd
