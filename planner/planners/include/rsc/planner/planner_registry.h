#pragma once
// The planners, in one table (planner_registry.cpp): a row per planner with
// its name (rsc-plan --planner, rsc-bench planner:NAME, the Python keyword
// planner=), a one-line description (--help, the error for an unknown name),
// the properties that code outside the planner branches on, and a factory.
// Adding a planner is one header/source pair (a class derived from Planner,
// planner.h) and one row in that table; a program or a test may also add one
// at run time with registerPlanner (README "Adding a planner").
#include <memory>
#include <string>
#include <vector>

#include "rsc/plan/planner.h"

namespace rsc {

// What callers may rely on about a planner's plans, instead of testing its
// name.
struct PlannerProperties {
  // With several goals, objects (goal objects among them) may be put down at
  // intermediate placements and moved again, so a goal object may be
  // regrasped on the way: the feasibility check (feasibility.h) then asks
  // for a grasp at its start pose and one at its goal pose, not one grasp
  // for both. False: every object is moved at most once (monotone).
  bool may_park_objects = false;
};

struct PlannerInfo {
  std::string name;         // what Planner::name() returns
  std::string description;  // one line
  PlannerProperties properties;
  std::unique_ptr<Planner> (*make)() = nullptr;
};

// The factory of a planner class with a default constructor:
// {"name", "description", {}, &makeInstance<MyPlanner>}.
template <class P>
std::unique_ptr<Planner> makeInstance() {
  return std::make_unique<P>();
}

// Every planner, the built-in ones first (in the table's order), then those
// registered at run time. Not thread-safe against a concurrent registerPlanner.
const std::vector<PlannerInfo>& plannerRegistry();
// nullptr for an unknown name.
const PlannerInfo* findPlanner(const std::string& name);
// Adds a planner; std::invalid_argument for an empty or taken name or a
// null factory.
void registerPlanner(PlannerInfo info);
// "  NAME: DESCRIPTION" per planner, one per line (no trailing newline).
std::string plannerListing();

// The registry's names, in its order.
const std::vector<std::string>& plannerNames();
// A new planner of that name; nullptr for an unknown name.
std::unique_ptr<Planner> makePlanner(const std::string& name);

}  // namespace rsc
