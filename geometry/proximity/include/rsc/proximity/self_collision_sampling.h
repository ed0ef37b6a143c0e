#pragma once
// The sampled part of the self-collision matrix (rsc/model/self_collision.h
// holds its data and the reasons the model alone decides): exact collision
// checks of the robot's links in its default state and in random
// configurations, as MoveIt Setup Assistant computes them.
#include "rsc/model/self_collision.h"

namespace rsc {

class CollisionWorld;

// Classifies every pair of links with collision geometry of the world's
// robot: the model's and the scene's reasons, then the default state, then
// params.samples random configurations (exact geometry). The world must be
// built with SelfCollisionUse::kNone or on a scene without a matrix.
// Deterministic for params. Throws std::invalid_argument for a negative
// sample count or a fraction outside (0, 1].
SelfCollisionMatrix computeSelfCollisionMatrix(const CollisionWorld& world,
                                               const SelfCollisionParams& params);

// For one pair only, as computeSelfCollisionMatrix would decide it among
// Default / Always (same samples, same rule): kDefault, kAlways, or kNever
// for "neither" (the pair must be tested). Lets a checker (the validator)
// recognise a pair that may touch without computing the whole matrix.
SelfCollisionReason classifySampledPair(const CollisionWorld& world, int link_a, int link_b,
                                        const SelfCollisionParams& params);

}  // namespace rsc
