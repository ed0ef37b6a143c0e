"""The Python module rsc (issue 16): the README example on every shipped
scene, plans identical to rsc-plan's, errors as exceptions, threads, cancel
and progress, lifetimes, and the sweep example."""
import concurrent.futures
import gc
import subprocess
import sys

import numpy as np
import pytest

import rsc
from conftest import SHIPPED


def artifacts(scene, caches, **kw):
    return rsc.load_or_build_artifacts(scene, cache=caches / f"{scene.name}.rsccache", **kw)


@pytest.mark.parametrize("name", SHIPPED)
def test_readme_example_on_every_shipped_scene(name, scenes_dir, caches, bin_dir, tmp_path):
    scene = rsc.load_scene(scenes_dir / name)
    assert scene.name == name
    art = artifacts(scene, caches)
    assert art.regions > 0 and art.path.exists()
    result = rsc.plan(scene, art, seed=3, time_limit=30)
    assert result.status == rsc.PlanStatus.solved, result.message
    assert result.solved
    assert scene.goal_object in result.objects_moved
    assert result.stats.t_total > 0 and result.stats.seed == 3
    report = rsc.validate(scene, result.plan)
    assert report.valid, report.violations
    assert bool(report) and report.states_checked > 0

    plan_file, html = tmp_path / "plan.json", tmp_path / "plan.html"
    result.plan.save(plan_file)
    rsc.view(scene, result.plan, html)
    assert html.read_text().lstrip().lower().startswith("<!doctype html")
    # The plan planned in Python passes the independent rsc-validate program.
    run = subprocess.run([bin_dir / "tools" / "rsc-validate", scenes_dir / name, plan_file, "-q"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    back = rsc.read_plan(plan_file)
    assert back.objects_moved == result.plan.objects_moved
    assert [s.op for s in back.steps] == [s.op for s in result.plan.steps]
    for a, b in zip(back.steps, result.plan.steps):
        assert np.array_equal(a.path, b.path)
        assert np.allclose(a.final_pose, b.final_pose, atol=1e-12)


def test_planners_by_name_and_an_object_moved_twice(source_dir, caches):
    assert rsc.planners() == ["rsc", "rsc-buffers"]
    scene = rsc.load_scene(source_dir / "tests" / "data" / "rsc" / "swap")
    art = artifacts(scene, caches)
    monotone = rsc.plan(scene, art, planner="rsc", seed=1)
    assert monotone.status == rsc.PlanStatus.infeasible
    assert "(cycle 'box_a' -> 'box_b' -> 'box_a')" in monotone.message
    result = rsc.plan(scene, art, seed=1)
    assert result.solved, result.message
    moved = result.objects_moved
    assert max(moved.count("box_a"), moved.count("box_b")) >= 2, moved
    assert rsc.validate(scene, result.plan).valid
    with pytest.raises(rsc.InputError, match="unknown planner 'nope'"):
        rsc.plan(scene, art, planner="nope")
    # Another request on the same cache: box_a alone to box_b's place, so
    # box_b (no goal now) is moved out of the way once.
    target = dict(scene.goals)["box_a"]
    one = rsc.plan(scene, art, planner="rsc", seed=2, goals=[("box_a", target)])
    assert one.solved, one.message
    assert one.objects_moved == ["box_b", "box_a"]
    assert np.allclose(one.plan.steps[-1].final_pose, target)
    with pytest.raises(ValueError, match="unknown movable object 'mug'"):
        rsc.plan(scene, art, goals=[("mug", target)])
    with pytest.raises(ValueError, match="not a rigid transform"):
        rsc.plan(scene, art, goals=[("box_a", 2 * target)])


def test_paths_and_configurations_are_numpy_arrays(scenes_dir, caches):
    scene = rsc.load_scene(scenes_dir / "planar_cubicle")
    assert isinstance(scene.start, np.ndarray) and scene.start.shape == (scene.dof,)
    assert scene.goal_pose.shape == (4, 4)
    assert np.allclose(scene.goal_pose[3], [0, 0, 0, 1])
    result = rsc.plan(scene, artifacts(scene, caches), seed=1)
    steps = result.plan.steps
    assert steps and all(s.op in ("navigate", "manipulate") for s in steps)
    for s in steps:
        assert s.path.shape[1] == scene.dof and s.path.shape[0] >= 2
    assert np.allclose(steps[0].path[0], scene.start)
    with pytest.raises(KeyError, match="no_such_box"):
        scene.movable_pose("no_such_box")


def test_goals_lists_every_goal_in_file_order(scenes_dir, scene_copy):
    one = rsc.load_scene(scenes_dir / "planar_cubicle")
    assert len(one.goals) == 1
    (name, pose), = one.goals
    assert name == one.goal_object == "goal_box"
    assert isinstance(pose, np.ndarray) and pose.shape == (4, 4)
    assert np.array_equal(pose, one.goal_pose)

    d = scene_copy("planar_cubicle")
    text = (d / "scene.yaml").read_text()
    goal = "goal:\n  object: goal_box\n  pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}\n"
    assert goal in text
    (d / "scene.yaml").write_text(text.replace(goal, (
        "goals:\n"
        "  - {object: box5, pose: {xyz: [-0.6, -0.25, 0.051], rpy: [0, 0, 0]}}\n"
        "  - {object: goal_box, pose: {xyz: [0.050, 0.750, 0.051], rpy: [0, 0, 1.5708]}}\n")))
    two = rsc.load_scene(d)
    assert [g[0] for g in two.goals] == ["box5", "goal_box"]
    assert np.allclose(two.goals[0][1][:3, 3], [-0.6, -0.25, 0.051])
    assert np.allclose(two.goals[1][1], one.goal_pose)
    # goal_object / goal_pose are the first goal.
    assert two.goal_object == "box5"
    assert np.array_equal(two.goal_pose, two.goals[0][1])


def test_plan_is_byte_identical_to_rsc_plan(scenes_dir, bin_dir, tmp_path):
    scene_dir = scenes_dir / "tools"
    cache, cli_plan = tmp_path / "tools.rsccache", tmp_path / "cli.json"
    subprocess.run([bin_dir / "preprocess" / "rsc-preprocess", scene_dir, "--out", cache, "-q"], check=True)
    subprocess.run([bin_dir / "planner" / "rsc-plan", scene_dir, "--cache", cache, "--seed", "3",
                    "--reproducible", "-o", cli_plan, "-q"], check=True)
    scene = rsc.load_scene(scene_dir)
    art = rsc.load_or_build_artifacts(scene, cache=cache, policy="load")
    assert not art.built
    result = rsc.plan(scene, art, seed=3, time_limit=10)
    py_plan = tmp_path / "python.json"
    result.plan.save(py_plan, reproducible=True)
    assert py_plan.read_bytes() == cli_plan.read_bytes()


def test_bad_input_raises_input_error_with_file_and_line(tmp_path, scene_copy):
    with pytest.raises(rsc.InputError) as missing:
        rsc.load_scene(tmp_path / "no_such_scene")
    assert "no_such_scene" in missing.value.file

    scene_dir = scene_copy("planar_cubicle")
    yaml = scene_dir / "scene.yaml"
    lines = yaml.read_text().splitlines()
    lines.insert(3, "  : [unbalanced")
    yaml.write_text("\n".join(lines) + "\n")
    with pytest.raises(rsc.InputError) as bad:
        rsc.load_scene(scene_dir)
    assert bad.value.file.endswith("scene.yaml")
    assert isinstance(bad.value.line, int) and bad.value.line >= 1
    assert str(bad.value).startswith(bad.value.file)
    assert isinstance(bad.value, ValueError)

    garbage = tmp_path / "plan.json"
    garbage.write_text("{ not json")
    with pytest.raises(rsc.InputError, match="plan.json"):
        rsc.read_plan(garbage)


def test_cache_errors(scenes_dir, tmp_path):
    scene = rsc.load_scene(scenes_dir / "planar_cubicle")
    with pytest.raises(rsc.CacheError) as missing:
        rsc.load_or_build_artifacts(scene, cache=tmp_path / "none.rsccache", policy="load")
    assert missing.value.kind == "not-found"
    assert isinstance(missing.value, rsc.InputError)
    corrupt = tmp_path / "corrupt.rsccache"
    corrupt.write_bytes(b"RSC" + bytes(200))
    with pytest.raises(rsc.CacheError, match="corrupt.rsccache"):
        rsc.load_or_build_artifacts(scene, cache=corrupt, policy="load")
    # The default policy rebuilds it and says why.
    art = rsc.load_or_build_artifacts(scene, cache=corrupt)
    assert art.built and art.reason
    assert not rsc.load_or_build_artifacts(scene, cache=corrupt).built
    assert rsc.load_or_build_artifacts(scene, cache=corrupt, policy="rebuild").built
    with pytest.raises(ValueError, match="policy"):
        rsc.load_or_build_artifacts(scene, cache=corrupt, policy="sometimes")


def test_artifacts_of_another_scene_are_refused(scenes_dir, caches):
    cubicle = rsc.load_scene(scenes_dir / "planar_cubicle")
    panda = rsc.load_scene(scenes_dir / "panda_table")
    with pytest.raises(ValueError, match="belong to scene 'panda_table'"):
        rsc.plan(cubicle, artifacts(panda, caches))


def test_threads_give_the_same_plans_as_sequential(scenes_dir, caches):
    scene = rsc.load_scene(scenes_dir / "planar_cubicle")
    art = artifacts(scene, caches)
    seeds = range(1, 11)

    def one(seed):
        return rsc.plan(scene, art, seed=seed).plan.to_json(reproducible=True)

    sequential = [one(s) for s in seeds]
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        parallel = list(pool.map(one, seeds))
    assert parallel == sequential
    assert len(set(sequential)) > 1  # the seeds do differ


def test_cancel_and_progress(scenes_dir, caches):
    scene = rsc.load_scene(scenes_dir / "planar_cubicle")
    art = artifacts(scene, caches)
    token = rsc.CancelToken()
    token.cancel()
    r = rsc.plan(scene, art, seed=1, cancel=token)
    assert r.status == rsc.PlanStatus.cancelled and "cancelled" in r.message
    token.reset()
    seen = []
    r = rsc.plan(scene, art, seed=1, cancel=token, progress=seen.append)
    assert r.solved and seen and seen[0].round == 1 and seen[0].time_limit == 30

    def fail(_):
        raise RuntimeError("stop from the callback")
    with pytest.raises(RuntimeError, match="stop from the callback"):
        rsc.plan(scene, art, seed=1, progress=fail)


def test_objects_keep_what_they_refer_to_alive(scenes_dir, caches):
    art = artifacts(rsc.load_scene(scenes_dir / "planar_cubicle"), caches)
    gc.collect()
    scene = art.scene  # the artefacts kept their scene
    result = rsc.plan(scene, art, seed=2)
    plan = result.plan
    del result, scene, art
    gc.collect()
    assert plan.steps and plan.scene == "planar_cubicle"


def test_sweep_example_writes_its_plot(source_dir, scenes_dir, tmp_path):
    png = tmp_path / "sweep.png"
    run = subprocess.run([sys.executable, source_dir / "tools" / "examples" / "sweep.py",
                          scenes_dir / "planar_cubicle", "--seeds", "6", "--threads", "2",
                          "--cache", tmp_path / "c.rsccache", "--out", png],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "6/6 solved" in run.stdout
