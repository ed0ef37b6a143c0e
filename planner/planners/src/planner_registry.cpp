// planner_registry.h: the table of planners, and the unchecked entry points
// of rsc.h that run one of them.
#include "rsc/planner/planner_registry.h"

#include <algorithm>
#include <stdexcept>

#include "rsc/common/error.h"
#include "rsc/planner/rsc.h"
#include "rsc/planner/rsc_buffers_planner.h"
#include "rsc/planner/rsc_planner.h"
#include "rsc/search/search.h"

namespace rsc {
namespace {

// The built-in planners: one row each (name, description, properties, factory).
std::vector<PlannerInfo> builtInPlanners() {
  return {
      {"rsc",
       "the paper's monotone RSC: goals in turn, every object moved at most once",
       {false},
       &makeInstance<RscPlanner>},
      {"rsc-buffers",
       "monotone RSC first, then objects parked at intermediate placements and moved again",
       {true},
       &makeInstance<RscBuffersPlanner>},
  };
}

struct Registry {
  std::vector<PlannerInfo> planners = builtInPlanners();
  std::vector<std::string> names;
  Registry() {
    for (const PlannerInfo& p : planners) names.push_back(p.name);
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

const std::vector<PlannerInfo>& plannerRegistry() { return registry().planners; }

const std::vector<std::string>& plannerNames() { return registry().names; }

const PlannerInfo* findPlanner(const std::string& name) {
  for (const PlannerInfo& p : registry().planners)
    if (p.name == name) return &p;
  return nullptr;
}

void registerPlanner(PlannerInfo info) {
  if (info.name.empty()) throw std::invalid_argument("registerPlanner: a planner needs a name");
  if (!info.make)
    throw std::invalid_argument("registerPlanner: planner '" + info.name + "' has no factory");
  if (findPlanner(info.name))
    throw std::invalid_argument("registerPlanner: a planner named '" + info.name +
                                "' exists already");
  Registry& r = registry();
  r.names.push_back(info.name);
  r.planners.push_back(std::move(info));
}

std::string plannerListing() {
  std::string out;
  for (const PlannerInfo& p : registry().planners)
    out += (out.empty() ? "  " : "\n  ") + p.name + ": " + p.description;
  return out;
}

std::unique_ptr<Planner> makePlanner(const std::string& name) {
  const PlannerInfo* info = findPlanner(name);
  return info ? info->make() : nullptr;
}

PlanResult planRequest(const Scene& scene, const SceneArtifacts& artifacts,
                       const PlannerOptions& options, const PlanRequest& request) {
  std::unique_ptr<Planner> planner = makePlanner(options.planner);
  if (!planner) {
    std::string known;
    for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("planner", "unknown planner '" + options.planner + "' (known: " + known +
                                    "):\n" + plannerListing());
  }
  const SearchContext context(scene, artifacts, options);
  Workspace ws(context);
  return planner->solve(request, ws);
}

PlanResult planRsc(const Scene& scene, const SceneArtifacts& artifacts,
                   const PlannerOptions& options) {
  return planRequest(scene, artifacts, options, PlanRequest::fromScene(scene));
}

}  // namespace rsc
