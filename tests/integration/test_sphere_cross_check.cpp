// The two-level collision check (sphere filter, then exact) gives the exact
// check's answers on every shipped scene: 20,000 states per scene (uniform
// and near the obstacles), at the planning padding, the grasp clearance and
// 0, with and without movables and a held object (rsc/bench/sphere_check.h;
// rsc-sphere-check runs the 10^6-state version).
#include <gtest/gtest.h>

#include <string>

#include "rsc/bench/sphere_check.h"
#include "rsc/model/scene.h"
#include "test_support.h"

namespace rsc {
namespace {

class SphereFilterCrossCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(SphereFilterCrossCheck, AgreesWithTheExactCheck) {
  const Scene scene = loadScene(test::scenesDir() / GetParam());
  bench::SphereCheckConfig config;
  config.states = 20000;
  const bench::SphereCheckResult r = bench::crossCheckSpheres(scene, config);
  long long asked = 0, cleared = 0, colliding = 0;
  for (const auto& row : r.rows) {
    EXPECT_EQ(row.disagreements, 0) << row.config << ": " << row.first_disagreement;
    asked += row.filter_asked;
    cleared += row.filter_cleared;
    colliding += row.colliding;
  }
  EXPECT_GE(r.states(), config.states);
  // Not vacuous: both verdicts occur, and the filter decides some pairs.
  EXPECT_GT(colliding, 0);
  EXPECT_LT(colliding, r.states());
  EXPECT_GT(cleared, 0) << "the filter proved no pair apart (" << asked << " asked)";
}

INSTANTIATE_TEST_SUITE_P(ShippedScenes, SphereFilterCrossCheck,
                         ::testing::Values("planar_cubicle", "planar_swap", "tools", "workshop",
                                           "panda_table", "panda_rearrange", "pr2_kitchen",
                                           "ur5_shelf", "crowd_k08"));

}  // namespace
}  // namespace rsc
