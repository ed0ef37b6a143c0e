#!/usr/bin/env python3
"""PNG of a tools/scripts/run-clutter-scaling.sh run (needs matplotlib): median and p95 t_total of
the solved trials against k, per family (crowd, planar) and build (old, new); a cell with
under half its trials solved is drawn as an open marker at that build's time limit.

    plot-clutter-scaling.py RUN_DIR OUT.png [--old-limit S] [--new-limit S]
"""
import argparse, json, math, os, re, sys

def family_k(name):
    m = re.match(r"crowd_k(\d+)$", name)
    if m:
        return "crowd", int(m.group(1))
    m = re.match(r"clutter_m(\d+)_k(\d+)$", name)
    return ("planar", int(m.group(2))) if m else (None, 0)

def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("out")
    ap.add_argument("--old-limit", type=float, default=30.0)
    ap.add_argument("--new-limit", type=float, default=30.0)
    a = ap.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot-clutter-scaling.py: matplotlib is not installed for %s" % sys.executable)
    cells = {}
    for label in ("old", "new"):
        d = os.path.join(a.run_dir, label)
        if not os.path.isdir(d):
            sys.exit("plot-clutter-scaling.py: %s: no such folder (not a run-clutter-scaling.sh run?)" % d)
        for name in sorted(os.listdir(d)):
            fam, k = family_k(name)
            path = os.path.join(d, name, "bench.json")
            if fam is None or not os.path.exists(path):
                continue
            ts = json.load(open(path)).get("trials_detail", [])
            t = sorted(x["t_total"] for x in ts if x.get("status") == "solved" and x.get("t_total") is not None)
            n = len(t)
            med = (t[n // 2] if n % 2 else 0.5 * (t[n // 2 - 1] + t[n // 2])) if n else None
            p95 = t[max(0, math.ceil(0.95 * n) - 1)] if n else None
            cells[(fam, label, k)] = (med, p95, n, len(ts))
    fams = [f for f in ("crowd", "planar") if any(c[0] == f for c in cells)]
    fig, axes = plt.subplots(1, len(fams), figsize=(5.2 * len(fams), 3.6), squeeze=False)
    style = {"old": ("#888888", "start-of-issue build (38bb8fa)"), "new": ("#1f77b4", "this build")}
    for ax, fam in zip(axes[0], fams):
        for label in ("old", "new"):
            limit = a.old_limit if label == "old" else a.new_limit
            color, text = style[label]
            ks = sorted(k for (f, l, k) in cells if f == fam and l == label)
            ok = [k for k in ks if cells[(fam, label, k)][0] is not None and 2 * cells[(fam, label, k)][2] > cells[(fam, label, k)][3]]
            bad = [k for k in ks if k not in ok]
            ax.plot(ok, [cells[(fam, label, k)][0] for k in ok], "o-", color=color, label=text + ": median")
            ax.plot(ok, [cells[(fam, label, k)][1] for k in ok], "^--", color=color, alpha=0.6, label=text + ": p95")
            if bad:
                ax.plot(bad, [limit] * len(bad), "o", mfc="white", color=color,
                        label=text + ": under half solved (at its %g s limit)" % limit)
        ax.set_yscale("log")
        ax.set_xlabel("k (crowd objects)" if fam == "crowd" else "k (blockers, m = 16)")
        ax.set_ylabel("t_total of solved trials (s)")
        ax.set_title("%s family, seeds 1-20" % fam)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6.5, loc="upper left")
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    print("wrote %s (%d bytes)" % (a.out, os.path.getsize(a.out)))

if __name__ == "__main__":
    main()
