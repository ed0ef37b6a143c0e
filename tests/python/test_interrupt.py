"""Ctrl-C during rsc.plan without a progress callback (issue 23, item 5): the
planner runs without the GIL, and its cancel hook runs the pending signal
handlers every 50 ms, so SIGINT raises KeyboardInterrupt at once instead of
when the plan ends (here: after its 300 s time limit)."""
import signal
import subprocess
import sys
import textwrap
import time

SCRIPT = textwrap.dedent("""
    import sys
    import rsc
    scene = rsc.load_scene(sys.argv[1])
    art = rsc.load_or_build_artifacts(scene, cache=sys.argv[2])
    # A request the search cannot solve and cannot prove impossible: the goal
    # object lifted out of reach, the feasibility check off. It would search
    # for the whole time limit.
    name, pose = scene.goals[0]
    pose[2, 3] += 0.6
    print("planning", flush=True)
    r = rsc.plan(scene, art, goals=[(name, pose)], time_limit=300, feasibility_check=False)
    print("returned", r.status, flush=True)
""")


def test_ctrl_c_during_plan_raises_keyboard_interrupt(scenes_dir, tmp_path):
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, str(scenes_dir / "planar_cubicle"),
                             str(tmp_path / "cubicle.rsccache")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "planning"
        time.sleep(1.0)
        assert proc.poll() is None, "the plan ended before the signal: " + proc.stderr.read()
        proc.send_signal(signal.SIGINT)
        # Generous: a behaviour test (seconds, not the 300 s of the plan).
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert "KeyboardInterrupt" in err, err
    assert "returned" not in out, out
    assert proc.returncode != 0
