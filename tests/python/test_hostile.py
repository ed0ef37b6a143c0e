"""Hostile arguments to every public rsc function and method (issue 23): None,
wrong types, nan, inf and out-of-range values. Each is a Python exception
(TypeError, ValueError / rsc.InputError, or OSError for a path the system
refuses) whose message names the argument; nothing crashes (a segfault
kills this pytest process, so the CTest test fails). Plan and validation
options are refused with the same message as rsc-plan's and rsc-validate's
command lines, which are built from the same option tables."""
import math
import os
import pathlib
import random
import subprocess

import numpy as np
import pytest

import rsc

# --- fixtures ------------------------------------------------------------------


@pytest.fixture(scope="module")
def world(scenes_dir, tmp_path_factory):
    """planar_cubicle (a fast plan), its cache and a plan; tools and a plan of it."""
    tmp = tmp_path_factory.mktemp("hostile")
    scene = rsc.load_scene(scenes_dir / "planar_cubicle")
    art = rsc.load_or_build_artifacts(scene, cache=tmp / "cubicle.rsccache")
    result = rsc.plan(scene, art, seed=1, time_limit=30)
    assert result.solved, result.message
    other = rsc.load_scene(scenes_dir / "tools")
    other_art = rsc.load_or_build_artifacts(other, cache=tmp / "tools.rsccache")
    other_plan = rsc.plan(other, other_art, seed=1, time_limit=30)
    assert other_plan.solved, other_plan.message
    plan_file = tmp / "plan.json"
    result.plan.save(plan_file)
    return dict(scene=scene, art=art, plan=result.plan, tmp=tmp, other=other, other_art=other_art,
                other_plan=other_plan.plan, plan_file=plan_file, cache=tmp / "cubicle.rsccache")


# What a call may raise (a valid value may still be refused: a stale cache, an
# unknown object name, a file that is not there).
ALLOWED = (TypeError, ValueError, OSError, LookupError)


def refused(call, *names):
    """call() raises TypeError or ValueError naming every one of `names`; returns the exception."""
    with pytest.raises((TypeError, ValueError)) as e:
        call()
    for n in names:
        assert n in str(e.value), f"{n!r} not named in: {e.value}"
    return e.value


# --- None where a Scene, Artifacts or Plan is expected (items 2, 3) -------------


def test_none_is_a_type_error_naming_the_argument(world, tmp_path):
    s, a, p = world["scene"], world["art"], world["plan"]
    html = tmp_path / "x.html"
    cases = [
        (lambda: rsc.plan(None, None), "scene"),
        (lambda: rsc.plan(s, None), "artifacts"),
        (lambda: rsc.plan(None, a), "scene"),
        (lambda: rsc.plan(s, s), "artifacts"),
        (lambda: rsc.plan(a, a), "scene"),
        (lambda: rsc.validate(s, None), "plan"),
        (lambda: rsc.validate(None, p), "scene"),
        (lambda: rsc.validate(s, a), "plan"),
        (lambda: rsc.view(s, None, str(html)), "plan"),
        (lambda: rsc.view(None, p, str(html)), "scene"),
        (lambda: rsc.view(s, p, None), "html"),
        (lambda: rsc.view(s, p, str(html), frames=3), "frames"),
        (lambda: rsc.load_or_build_artifacts(None), "scene"),
        (lambda: rsc.load_or_build_artifacts(p), "scene"),
        (lambda: rsc.load_or_build_artifacts(s, cache=1.5), "cache"),
        (lambda: rsc.load_or_build_artifacts(s, policy=None), "policy"),
        (lambda: rsc.load_scene(None), "scene_dir"),
        (lambda: rsc.read_plan(None), "path"),
        (lambda: p.save(None), "path"),
        (lambda: p.save(str(tmp_path / "p.json"), reproducible=None), "reproducible"),
        (lambda: p.to_json(reproducible=None), "reproducible"),
        (lambda: s.movable_pose(None), "name"),
        (lambda: rsc.plan(s, a, cancel=a), "cancel"),
        (lambda: rsc.plan(s, a, progress=3), "progress"),
        (lambda: rsc.plan(s, a, goals=3), "goals"),
    ]
    for call, name in cases:
        e = refused(call, name)
        assert isinstance(e, TypeError), f"{name}: {type(e).__name__}: {e}"
    assert not html.exists()


def test_padding_1e308_is_a_value_error(world):
    e = refused(lambda: rsc.plan(world["scene"], world["art"], padding=1e308), "padding")
    assert isinstance(e, rsc.InputError) and "[0, 1]" in str(e) and "1 m" in str(e)


# --- the option tables: Python refuses what the command line refuses (item 4) ----

# (keyword, value, rsc-plan flag, its text, a part of the bound the message names)
PLAN_CASES = [
    ("time_limit", float("nan"), "--time-limit", "nan", "> 0"),
    ("time_limit", -1.0, "--time-limit", "-1", "> 0"),
    ("time_limit", 0, "--time-limit", "0", "> 0"),
    ("time_limit", float("inf"), "--time-limit", "inf", "> 0"),
    ("padding", 2.0, "--padding", "2.0", "[0, 1]"),
    ("padding", 1e100, "--padding", "1e100", "[0, 1]"),
    ("padding", -0.5, "--padding", "-0.5", "[0, 1]"),
    ("rrt_iterations", 0, "--rrt-iterations", "0", "[1, 1e+09]"),
    ("rrt_iterations", -3, "--rrt-iterations", "-3", "[1, 1e+09]"),
    ("rrt_iterations", 2**40, "--rrt-iterations", str(2**40), "[1, 1e+09]"),
    ("planner", "nope", "--planner", "nope", "rsc, rsc-buffers"),
]


@pytest.mark.parametrize("keyword,value,flag,text,bound", PLAN_CASES)
def test_plan_options_are_refused_as_on_the_command_line(world, bin_dir, scenes_dir, keyword, value, flag,
                                                         text, bound):
    e = refused(lambda: rsc.plan(world["scene"], world["art"], **{keyword: value}), keyword, bound)
    assert isinstance(e, rsc.InputError) and e.element == keyword
    run = subprocess.run([bin_dir / "planner" / "rsc-plan", scenes_dir / "planar_cubicle", "--cache",
                          world["cache"], flag, text, "-q"], capture_output=True, text=True)
    assert run.returncode == 2, run.stdout + run.stderr
    # The same sentence after each interface's own spelling of the option.
    assert e.reason in run.stderr, (e.reason, run.stderr)
    assert flag in run.stderr


@pytest.mark.parametrize("value,text", [(-1.0, "-1"), (0.0, "0"), (float("nan"), "nan"), (5.0, "5")])
def test_validate_resolution_is_refused_as_by_rsc_validate(world, bin_dir, scenes_dir, value, text):
    e = refused(lambda: rsc.validate(world["scene"], world["plan"], resolution=value), "resolution", "(0, 1]")
    assert isinstance(e, rsc.InputError) and "million states" not in str(e)
    run = subprocess.run([bin_dir / "tools" / "rsc-validate", scenes_dir / "planar_cubicle", world["plan_file"],
                          "--resolution", text], capture_output=True, text=True)
    assert run.returncode == 2 and e.reason in run.stderr and "--resolution" in run.stderr, run.stderr


def test_goal_translation_out_of_bounds_is_refused(world):
    s, a = world["scene"], world["art"]
    name, pose = s.goals[0]
    for x in (1e308, -2000.0):
        far = pose.copy()
        far[0, 3] = x
        e = refused(lambda: rsc.plan(s, a, goals=[(name, far)]), "goals", name, "1 km")
        assert isinstance(e, rsc.InputError)
    refused(lambda: rsc.plan(s, a, goals=[]), "goals")
    refused(lambda: rsc.plan(s, a, goals=[(name, pose), (name, pose)]), "goals", "two goals")
    refused(lambda: rsc.plan(s, a, goals=[(name, "pose")]), "goals[0][1]")
    refused(lambda: rsc.plan(s, a, goals=[(3, pose)]), "goals[0][0]")
    refused(lambda: rsc.plan(s, a, goals=[name]), "goals[0]")


def test_custom_goals_go_through_the_feasibility_check(world):
    """The one checked entry: a request's goal out of reach fails before any search (as rsc-plan's
    feasibility check would for the same goal in the scene file), unless feasibility_check=False."""
    s, a = world["scene"], world["art"]
    name, pose = s.goals[0]
    far = pose.copy()
    far[0, 3] += 50.0
    r = rsc.plan(s, a, goals=[(name, far)], time_limit=2)
    assert r.status == rsc.PlanStatus.infeasible
    assert r.message.startswith("infeasible, found before searching"), r.message
    assert r.stats.rounds == 0
    r = rsc.plan(s, a, goals=[(name, far)], time_limit=1, feasibility_check=False)
    assert not r.message.startswith("infeasible, found before searching"), r.message


def test_every_plan_keyword_is_a_command_line_option(world, bin_dir):
    """The keywords and rsc-plan's flags come from one table: every row is in --help."""
    rows = rsc.plan_options()
    names = [r["name"] for r in rows]
    assert names[:5] == ["planner", "seed", "time_limit", "padding", "rrt_iterations"]
    assert "feasibility_check" in names
    help_text = subprocess.run([bin_dir / "planner" / "rsc-plan", "--help"], capture_output=True,
                               text=True).stdout
    for r in rows:
        assert r["flag"] in help_text, r
        assert r["name"] in rsc.plan.__doc__
    defaults = {r["name"]: r["default"] for r in rows}
    assert defaults["time_limit"] == 30 and defaults["planner"] == "rsc-buffers" and defaults["simplify"] is True
    with pytest.raises(TypeError, match="unexpected keyword argument 'time_limt'"):
        rsc.plan(world["scene"], world["art"], time_limt=3)
    assert [r["name"] for r in rsc.validate_options()] == ["resolution", "stop_at_first"]


def test_readme_bounds_table_matches_the_option_tables(source_dir):
    text = (source_dir / "README.md").read_text()
    for r in rsc.plan_options() + rsc.validate_options():
        row = [line for line in text.splitlines() if line.startswith(f"| `{r['name']}`")]
        assert len(row) == 1, f"README has no (single) bounds-table row for {r['name']}"
        cells = [c.strip() for c in row[0].strip("|").split("|")]
        assert cells[1] == f"`{r['flag']}`", (r, cells)
        assert cells[2] == r["bounds"], (r, cells)
        assert cells[3] == f"`{r['default']!r}`", (r, cells)


# --- the seeded property test (item "fuzz") ---------------------------------------

HOSTILE = [None, float("nan"), float("inf"), -float("inf"), -1, 0, 1, 2**64, -2**63 - 1, 10**400, 1e308, -1e308,
           1.5, -0.0, "", "x", "\0", b"", b"\0", [], {}, (1, 2), object(), True, False, np.float64("nan"),
           np.int64(-5), np.float32(0.5), np.bool_(True), np.array([1.0]), np.zeros((4, 4)), 3 + 4j,
           "/nonexistent/dir/x", pathlib.Path("/proc/self")]


def valid(kind, v):
    """Whether value v is acceptable for an argument of this kind (the documented bounds, written
    independently of the module's tables)."""
    is_int = isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_))
    is_real = (is_int or isinstance(v, (float, np.floating))) and not isinstance(v, (bool, np.bool_))
    if is_real:
        try:
            x = float(v)
        except OverflowError:
            x = math.inf
    if kind == "bool":
        return isinstance(v, (bool, np.bool_))
    if kind == "seed":
        return is_int and 0 <= int(v) < 2**64
    if kind == "iterations":
        return is_int and 1 <= int(v) <= 10**9
    if kind == "placements":
        return is_int and 0 <= int(v) < 2**31
    if kind == "time_limit":
        return is_real and math.isfinite(x) and x > 0
    if kind == "padding":
        return is_real and math.isfinite(x) and 0 <= x <= 1
    if kind == "resolution":
        return is_real and math.isfinite(x) and 0 < x <= 1
    if kind == "planner":
        return isinstance(v, str) and v in ("rsc", "rsc-buffers")
    if kind == "policy":
        return isinstance(v, str) and v in ("build", "load", "rebuild")
    if kind in ("path", "optpath"):
        if kind == "optpath" and v is None:
            return True
        if not isinstance(v, (str, bytes, os.PathLike)):
            return False
        b = os.fsencode(v)
        return b != b"" and b"\0" not in b
    if kind == "str":
        return isinstance(v, str)
    return False  # scene, artifacts, plan: none of HOSTILE is one


def check(call, name, kind, v):
    try:
        call()
    except ALLOWED as e:
        if not valid(kind, v):
            assert name in str(e), f"{name}={v!r}: {type(e).__name__} does not name it: {e}"
            assert isinstance(e, (TypeError, ValueError)), f"{name}={v!r}: {type(e).__name__}: {e}"
        return
    assert valid(kind, v), f"{name}={v!r} was accepted"


def test_seeded_hostile_arguments_to_every_function(world, tmp_path):
    s, a, p, other_plan = world["scene"], world["art"], world["plan"], world["other_plan"]
    cache = world["cache"]
    out = tmp_path / "out"
    out.mkdir()
    # Every public function and method: (name, [(argument, kind, call with that argument)]).
    targets = {
        "load_scene": [("scene_dir", "path", lambda v: rsc.load_scene(v))],
        "load_or_build_artifacts": [
            ("scene", "scene", lambda v: rsc.load_or_build_artifacts(v, cache=cache, policy="load")),
            ("cache", "optpath", lambda v: rsc.load_or_build_artifacts(s, cache=v, policy="load")),
            ("policy", "policy", lambda v: rsc.load_or_build_artifacts(s, cache=cache, policy=v)),
            ("placements", "placements", lambda v: rsc.load_or_build_artifacts(s, cache=cache, policy="load", placements=v)),
            ("seed", "seed", lambda v: rsc.load_or_build_artifacts(s, cache=cache, policy="load", seed=v)),
            ("rejection_sampler", "bool",
             lambda v: rsc.load_or_build_artifacts(s, cache=cache, policy="load", rejection_sampler=v)),
        ],
        "plan": [
            ("scene", "scene", lambda v: rsc.plan(v, a)),
            ("artifacts", "artifacts", lambda v: rsc.plan(s, v)),
            ("planner", "planner", lambda v: rsc.plan(s, a, planner=v, time_limit=5)),
            ("seed", "seed", lambda v: rsc.plan(s, a, seed=v, time_limit=5)),
            ("time_limit", "time_limit", lambda v: rsc.plan(s, a, time_limit=v)),
            ("padding", "padding", lambda v: rsc.plan(s, a, padding=v, time_limit=2)),
            ("rrt_iterations", "iterations", lambda v: rsc.plan(s, a, rrt_iterations=v, time_limit=2)),
        ] + [(f, "bool", (lambda f: lambda v: rsc.plan(s, a, time_limit=2, **{f: v}))(f))
             for f in ("simplify", "prefer_free_paths", "discrete_swept_volume", "approach_prefilter", "fcl_only",
                       "feasibility_check")],
        "validate": [
            ("scene", "scene", lambda v: rsc.validate(v, p)),
            ("plan", "plan", lambda v: rsc.validate(s, v)),
            ("resolution", "resolution", lambda v: rsc.validate(s, p, resolution=max(v, 0.01) if valid("resolution", v) else v)),
            ("stop_at_first", "bool", lambda v: rsc.validate(s, p, stop_at_first=v)),
        ],
        "view": [
            ("scene", "scene", lambda v: rsc.view(v, p, out / "a.html")),
            ("plan", "plan", lambda v: rsc.view(s, v, out / "b.html")),
            ("html", "path", lambda v: rsc.view(s, p, v)),
            ("frames", "optpath", lambda v: rsc.view(s, p, out / "c.html", frames=v)),
        ],
        "read_plan": [("path", "path", lambda v: rsc.read_plan(v))],
        "Plan.save": [("path", "path", lambda v: p.save(v)),
                      ("reproducible", "bool", lambda v: p.save(out / "p.json", reproducible=v))],
        "Plan.to_json": [("reproducible", "bool", lambda v: p.to_json(reproducible=v))],
        "Scene.movable_pose": [("name", "str", lambda v: s.movable_pose(v))],
    }
    rng = random.Random(23)
    for fn, args in targets.items():
        for name, kind, call in args:
            # Every hostile value once, in a seeded order, then a seeded sample again.
            values = HOSTILE[:]
            rng.shuffle(values)
            for v in values + rng.sample(HOSTILE, 5):
                if kind in ("path", "optpath") and valid(kind, v) and fn in ("view", "Plan.save"):
                    continue  # a valid path would write there
                check(lambda: call(v), name, kind, v)

    # Plans and scenes that do not belong together: exceptions, no crash.
    for call in (lambda: rsc.view(s, other_plan, out / "o.html"), lambda: rsc.plan(s, world["other_art"])):
        with pytest.raises(ALLOWED):
            call()
    report = rsc.validate(s, other_plan)
    assert not report.valid
    # Unknown keywords are TypeErrors naming them.
    refused(lambda: rsc.plan(s, a, bogus=1), "bogus")
    refused(lambda: rsc.validate(s, p, bogus=1), "bogus")


def test_seeded_hostile_goals(world):
    s, a = world["scene"], world["art"]
    name, pose = s.goals[0]
    rng = random.Random(5)
    for _ in range(60):
        bad = pose.copy()
        r, c = rng.randrange(4), rng.randrange(4)
        bad[r, c] = rng.choice([float("nan"), float("inf"), -float("inf"), 1e308, -1e5, 7.0])
        try:
            rsc.plan(s, a, goals=[(name, bad)], time_limit=1)
        except ValueError as e:
            assert "goals" in str(e), e
        else:
            # Accepted only as a rigid transform within 1 km.
            assert r < 3 and c == 3 and abs(bad[r, c]) <= 1000, (r, c, bad[r, c])
    for shape in [(3, 3), (4,), (4, 4, 1), (0,)]:
        refused(lambda: rsc.plan(s, a, goals=[(name, np.zeros(shape))]), "goals")
