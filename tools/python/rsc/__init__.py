"""rsc: manipulation planning among movable obstacles (Stilman et al., ICRA 2007).

    import rsc
    scene = rsc.load_scene("scenes/tools")
    art = rsc.load_or_build_artifacts(scene)
    result = rsc.plan(scene, art, seed=3, time_limit=10)
    print(result.status, result.objects_moved, result.stats.t_total)
    report = rsc.validate(scene, result.plan)
    result.plan.save("plan.json"); rsc.view(scene, result.plan, "plan.html")

plan(), validate() and load_or_build_artifacts() release the GIL, so a thread
pool plans several seeds at once. Errors: rsc.InputError (file, line, element,
reason) and its subclass rsc.CacheError (kind); an argument of the wrong type
is a TypeError naming it. plan() and validate() take rsc-plan's and
rsc-validate's options as keywords, from the same tables (plan_options(),
validate_options()) and with the same bounds; Ctrl-C during plan() raises
KeyboardInterrupt.
"""
from ._rsc import (  # noqa: F401
    Artifacts,
    CacheError,
    CancelToken,
    InputError,
    Plan,
    PlanResult,
    PlanStats,
    PlanStatus,
    PlanStep,
    Progress,
    Scene,
    ValidationReport,
    load_or_build_artifacts,
    load_scene,
    plan,
    plan_options,
    planners,
    read_plan,
    validate,
    validate_options,
    view,
)

__all__ = [
    "Artifacts", "CacheError", "CancelToken", "InputError", "Plan", "PlanResult", "PlanStats",
    "PlanStatus", "PlanStep", "Progress", "Scene", "ValidationReport", "load_or_build_artifacts",
    "load_scene", "plan", "plan_options", "planners", "read_plan", "validate", "validate_options", "view",
]
