#!/usr/bin/env python3
"""Plans seeds 1..N of a scene in parallel threads (one process, the scene and
its cache loaded once) and plots t_total per seed to a PNG.

    PYTHONPATH=build/python python3 tools/examples/sweep.py scenes/tools --seeds 100 --threads 2 --out sweep.png

rsc.plan() releases the GIL, so the threads plan at the same time; every plan
is replayed by rsc.validate(). Exit codes: 0 every seed solved and valid,
1 some seed failed or a plan was invalid, 2 bad input.
"""
import argparse
import concurrent.futures
import pathlib
import statistics
import sys
import time

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

import rsc  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scene", type=pathlib.Path, help="scene directory (with scene.yaml)")
    ap.add_argument("--seeds", type=int, default=100, help="plan seeds 1..N (default 100)")
    ap.add_argument("--threads", type=int, default=2, help="planning threads (default 2)")
    ap.add_argument("--time-limit", type=float, default=30.0, help="seconds per plan (default 30)")
    ap.add_argument("--cache", type=pathlib.Path, help="cache file (default: SCENE/.rsc-cache/artifacts.rsccache)")
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("sweep.png"), help="PNG to write")
    ap.add_argument("--no-validate", action="store_true", help="skip replaying the plans")
    args = ap.parse_args(argv)
    if args.seeds < 1 or args.threads < 1:
        ap.error("--seeds and --threads must be at least 1")

    try:
        scene = rsc.load_scene(args.scene)
        art = rsc.load_or_build_artifacts(scene, cache=args.cache)
    except rsc.InputError as e:
        print(f"sweep.py: {e}", file=sys.stderr)
        return 2
    print(f"{scene.name}: cache {'built' if art.built else 'loaded'} in {art.seconds:.2f} s ({art.path})")

    def one(seed):
        r = rsc.plan(scene, art, seed=seed, time_limit=args.time_limit)
        valid = r.solved and (args.no_validate or rsc.validate(scene, r.plan).valid)
        return seed, r, valid

    t0 = time.perf_counter()
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.threads) as pool:
        for done, (seed, r, valid) in enumerate(pool.map(one, range(1, args.seeds + 1)), 1):
            results.append((seed, r, valid))
            if done % 10 == 0 or done == args.seeds:
                print(f"  {done}/{args.seeds} planned", file=sys.stderr)
    wall = time.perf_counter() - t0

    solved = [(s, r) for s, r, v in results if r.solved]
    invalid = [s for s, r, v in results if r.solved and not v]
    times = [r.stats.t_total for _, r in solved]
    print(f"{len(solved)}/{args.seeds} solved, {len(invalid)} invalid; wall {wall:.2f} s on {args.threads} thread(s)")
    if times:
        print(f"t_total: median {statistics.median(times):.4f} s, mean {statistics.mean(times):.4f} s, "
              f"max {max(times):.4f} s")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.scatter([s for s, _ in solved], times, s=12, color="tab:blue")
    failed = [s for s, r, _ in results if not r.solved]
    if failed:
        ax1.scatter(failed, [0] * len(failed), marker="x", color="tab:red", label="not solved")
        ax1.legend()
    ax1.set_xlabel("seed")
    ax1.set_ylabel("t_total [s]")
    ax1.set_title(f"{scene.name}: t_total per seed")
    ax2.hist(times, bins=min(30, max(5, len(times) // 3)), color="tab:blue")
    ax2.set_xlabel("t_total [s]")
    ax2.set_ylabel("seeds")
    ax2.set_title(f"{len(solved)}/{args.seeds} solved, {args.threads} thread(s), wall {wall:.1f} s")
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(args.out.name + ".tmp.png")
    fig.savefig(tmp, dpi=100)
    tmp.replace(args.out)
    print(f"plot written to {args.out}")
    return 0 if len(solved) == args.seeds and not invalid else 1


if __name__ == "__main__":
    sys.exit(main())
