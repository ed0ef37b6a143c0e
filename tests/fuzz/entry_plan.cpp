// Entry of the plan reader (planner/plan/src/plan.cpp): a plan file as
// rsc-validate and rsc-view read it.
#include "fuzz_entries.h"
#include "fuzz_util.h"
#include "rsc/common/error.h"
#include "rsc/plan/plan.h"

namespace rsc::fuzz {

bool fuzzPlan(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = workDir() / "plan.json";
  writeBytes(file, data, size);
  return accepted([&] { (void)readPlan(file); });
}

void writePlanSeed(const std::filesystem::path& file) {
  Plan plan;
  plan.scene = "planar_cubicle";
  plan.joints = {"j1", "j2", "j3"};
  PlanStep nav;
  nav.path = {Eigen::Vector3d(-1.2, 0.5, 0.5), Eigen::Vector3d(0.1, 0.2, 0.3)};
  nav.approach_from = 1;
  PlanStep carry;
  carry.op = PlanStep::Op::Manipulate;
  carry.object = "box1";
  carry.grasp = 2;
  carry.path = {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.4, -0.2, 0.1)};
  carry.final_pose.translation() = Eigen::Vector3d(0.5, 0.6, 0.051);
  plan.steps = {nav, carry};
  plan.objects_moved = {"box1"};
  plan.stats.seed = 7;
  writePlan(file, plan);
}

}  // namespace rsc::fuzz
