// rsc-validate SCENE_DIR plan.json: independent replay of a plan. Exit codes:
// 0 valid, 2 bad input (including an invalid plan: the message names the step,
// the point on the path and the rule), 1 internal error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "rsc/common/cli_checks.h"
#include "rsc/common/error.h"
#include "rsc/model/scene.h"
#include "rsc/plan/cli_options.h"
#include "rsc/plan/plan.h"
#include "rsc/validate/validator.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Replays a plan independently and checks every validity rule of the plan contract.\n"
      "Exit codes: 0 valid, 2 bad input or an invalid plan, 1 internal error."};
  std::string scene_dir, plan_path;
  rsc::ValidateOptions opt;
  bool quiet = false;
  app.add_option("SCENE_DIR", scene_dir, "scene directory (with scene.yaml)")->required();
  app.add_option("PLAN", plan_path, "plan file (JSON)")->required();
  // --resolution and --all from the table rsc.validate's keywords come from.
  rsc::cli::addTableOptions(app, opt, rsc::validateOptionTable());
  app.add_flag("-q,--quiet", quiet, "print only violations");
  if (const auto code = rsc::cli::parse(app, argc, argv)) return *code;
  return rsc::cli::run("rsc-validate", [&]() -> int {
    const rsc::Scene scene = rsc::loadScene(scene_dir);
    const rsc::Plan plan = rsc::readPlan(plan_path);
    rsc::ValidationResult r;
    try {
      r = rsc::validatePlan(scene, plan, opt);
    } catch (const rsc::InputError& e) {
      // The validator does not know the file: name the plan (and the option).
      throw rsc::InputError(plan_path, e.reason(), e.line(), "--" + e.element());
    }
    if (r.valid) {
      if (!quiet)
        std::printf("%s: valid (%zu steps, %lld states checked)\n", plan_path.c_str(),
                    plan.steps.size(), r.states_checked);
      return rsc::kExitOk;
    }
    for (const auto& v : r.violations)
      std::fprintf(stderr, "rsc-validate: %s: %s\n", plan_path.c_str(),
                   rsc::describe(v, plan).c_str());
    return rsc::kExitBadInput;
  });
}
