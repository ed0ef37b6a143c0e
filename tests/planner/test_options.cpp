// Options declared once (issue 24): the planning and validation option tables
// check what the command lines and the Python keywords accept; the CLI11
// options built from them refuse the same values with the same words.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rsc/common/error.h"
#include "rsc/plan/cli_options.h"
#include "rsc/plan/option_table.h"
#include "rsc/planner/options.h"
#include "rsc/validate/validator.h"
#include "test_support.h"

namespace rsc {
namespace {

// The InputError checkPlanOptions throws for `o`, or "" when it accepts it.
std::string refusal(const PlannerOptions& o, std::string* element = nullptr) {
  try {
    checkPlanOptions(o);
  } catch (const InputError& e) {
    if (element) *element = e.element();
    return e.what();
  }
  return {};
}

// What a command line built from the table says about `args` ("" when parsed).
std::string cliError(const std::vector<std::string>& args) {
  CLI::App app{"test"};
  PlannerOptions o;
  cli::addTableOptions(app, o, planOptionTable());
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return {};
}

TEST(Options, EveryDefaultIsWithinItsOwnBounds) {
  const PlannerOptions plan_defaults;
  for (const auto& spec : planOptionTable())
    EXPECT_EQ(optionProblem(spec, plan_defaults), "") << spec.name;
  const ValidateOptions validate_defaults;
  for (const auto& spec : validateOptionTable())
    EXPECT_EQ(optionProblem(spec, validate_defaults), "") << spec.name;
  EXPECT_EQ(refusal(plan_defaults), "");
}

TEST(Options, OutOfBoundsValuesAreRefusedNamingTheOptionAndTheBound) {
  struct Case {
    void (*set)(PlannerOptions&);
    const char* element;
    const char* bound;
  };
  const std::vector<Case> cases = {
      {[](PlannerOptions& o) { o.time_limit = std::nan(""); }, "time_limit", "> 0"},
      {[](PlannerOptions& o) { o.time_limit = 0; }, "time_limit", "> 0"},
      {[](PlannerOptions& o) { o.time_limit = -1; }, "time_limit", "> 0"},
      {[](PlannerOptions& o) { o.time_limit = std::numeric_limits<double>::infinity(); },
       "time_limit", "> 0"},
      {[](PlannerOptions& o) { o.padding = 2.0; }, "padding", "[0, 1]"},
      {[](PlannerOptions& o) { o.padding = 1e308; }, "padding", "[0, 1]"},
      {[](PlannerOptions& o) { o.rrt_iterations = 0; }, "rrt_iterations", "[1, 1e+09]"},
      {[](PlannerOptions& o) { o.planner = "bogus"; }, "planner", "rsc-buffers"},
      {[](PlannerOptions& o) { o.check_step = 0; }, "check_step", "(0, 1]"},
      {[](PlannerOptions& o) { o.rrt_range = -0.1; }, "rrt_range", "[0, 100]"},
      {[](PlannerOptions& o) { o.rrt_range = std::nan(""); }, "rrt_range", "[0, 100]"},
      {[](PlannerOptions& o) { o.ik_solutions = -1; }, "ik_solutions", "[1, 1000]"},
  };
  for (const Case& c : cases) {
    PlannerOptions o;
    c.set(o);
    std::string element;
    const std::string what = refusal(o, &element);
    EXPECT_EQ(element, c.element) << what;
    EXPECT_TRUE(contains(what, c.bound)) << what;
  }
  ValidateOptions v;
  for (double bad : {-1.0, 0.0, std::nan(""), 5.0}) {
    v.resolution = bad;
    EXPECT_THROW(checkOptions(v, validateOptionTable()), InputError) << bad;
  }
}

TEST(Options, TheCommandLineBuiltFromTheTableRefusesTheSameValuesInTheSameWords) {
  EXPECT_EQ(cliError({"--time-limit", "5", "--padding", "0.5", "--no-simplify", "--seed", "7"}),
            "");
  const std::vector<std::pair<std::vector<std::string>, void (*)(PlannerOptions&)>> cases = {
      {{"--time-limit", "0"}, [](PlannerOptions& o) { o.time_limit = 0; }},
      {{"--time-limit", "nan"}, [](PlannerOptions& o) { o.time_limit = std::nan(""); }},
      {{"--padding", "2"}, [](PlannerOptions& o) { o.padding = 2; }},
      {{"--rrt-iterations", "0"}, [](PlannerOptions& o) { o.rrt_iterations = 0; }},
      {{"--planner", "bogus"}, [](PlannerOptions& o) { o.planner = "bogus"; }},
  };
  for (const auto& [args, set] : cases) {
    PlannerOptions o;
    set(o);
    std::string element;
    const std::string library = refusal(o, &element);
    const std::string reason = library.substr(element.size() + 2);  // after "ELEMENT: "
    const std::string cli = cliError(args);
    EXPECT_TRUE(contains(cli, args[0])) << cli;
    EXPECT_TRUE(contains(cli, reason)) << cli << " vs " << reason;
  }
  // A flag whose default is on is the one that switches it off.
  CLI::App app{"test"};
  PlannerOptions o;
  cli::addTableOptions(app, o, planOptionTable());
  app.parse(std::vector<std::string>{"--no-feasibility-check", "--fcl-only"});
  EXPECT_FALSE(o.feasibility_check);
  EXPECT_TRUE(o.fcl_only);
  EXPECT_TRUE(o.simplify);
  // Library-only rows are on no command line.
  EXPECT_THROW(app.parse(std::vector<std::string>{"--check-step", "0.1"}), CLI::ParseError);
}

}  // namespace
}  // namespace rsc
