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
reason) and its subclass rsc.CacheError (kind).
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
    planners,
    read_plan,
    validate,
    view,
)

__all__ = [
    "Artifacts", "CacheError", "CancelToken", "InputError", "Plan", "PlanResult", "PlanStats",
    "PlanStatus", "PlanStep", "Progress", "Scene", "ValidationReport", "load_or_build_artifacts",
    "load_scene", "plan", "planners", "read_plan", "validate", "view",
]
