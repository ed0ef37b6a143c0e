#!/usr/bin/env bash
# The clutter scaling study of issue 25: two builds of rsc, back to back in one
# run, on
#   - the crowd family (rsc-make-clutter --crowd: the Panda takes a can from a
#     crowd of k cans and boxes), k = 4, 8, 16, 32 by default, and
#   - the planar family (rsc-make-clutter --m M --k K: the paper's planar arm,
#     k blockers), k = 1..10, m = 16 by default,
# with rsc-plan's default options (rsc-bench --mode fast; every solved plan
# replayed by rsc-validate), seeds 1..N. Every scene is generated once, by the NEW build's
# rsc-make-clutter, and each scene is run by the old build, then the new one,
# before the next scene, so that both see the same machine load.
#
#   tools/scripts/run-clutter-scaling.sh --old BUILD_DIR --new BUILD_DIR [--trials N] [--time-limit T]
#       [--old-time-limit T] [--crowd-k LIST] [--planar-k LIST] [--m M] [--seed S] [--jobs J]
#       [--out DIR]
#       [--plan-arg ARG]...
#
# --old-time-limit: the old build's limit per trial instead (default: --time-limit), for
# an old build known to fail the deep scenes (its unsolved cells cost the limit each).
# Defaults: 20 trials, 30 s, --crowd-k 4,8,16,32, --planar-k 1,2,...,10, m = 16,
# scene seed 1, J = number of cores, OUT = scaling-run. BUILD_DIR is a build
# folder (with tools/rsc-bench and planner/rsc-plan). An empty list skips that
# family. Writes OUT/scaling.md (the table: scene, k, build, trials, solved,
# valid, median and p95 of t_total over solved trials, objects moved mean
# against the construction's minimum) and OUT/scaling.svg (median t_total
# against k per family and build; unsolved cells drawn at the time limit);
# every trial stays in OUT/<build>/<scene>/bench.json.
# The construction's minimum is the scene's x-min-moves (crowd), or k + 1
# (planar: the k blockers and the goal box). Exit 0, 1 when a plan failed
# validation or a run failed, 2 on bad usage.
set -euo pipefail

old="" new="" trials=20 time_limit=30 old_time_limit="" crowd_k="4,8,16,32" planar_k="1,2,3,4,5,6,7,8,9,10" m=16 seed=1
jobs=$(nproc) out=scaling-run
plan_args=()
usage() { sed -n '2,27p' "$0"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --old) old=${2-}; shift ;;
    --new) new=${2-}; shift ;;
    --trials) trials=${2-}; shift ;;
    --time-limit) time_limit=${2-}; shift ;;
    --old-time-limit) old_time_limit=${2-}; shift ;;
    --crowd-k) crowd_k=${2-}; shift ;;
    --planar-k) planar_k=${2-}; shift ;;
    --m) m=${2-}; shift ;;
    --seed) seed=${2-}; shift ;;
    --jobs) jobs=${2-}; shift ;;
    --out) out=${2-}; shift ;;
    --plan-arg) plan_args+=(--plan-arg "${2-}"); shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run-clutter-scaling.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
die() { echo "run-clutter-scaling.sh: $*" >&2; exit 2; }
[ -n "$old" ] || die "--old BUILD_DIR is required"
[ -n "$new" ] || die "--new BUILD_DIR is required"
for b in "$old" "$new"; do
  [ -x "$b/tools/rsc-bench" ] || die "$b: no tools/rsc-bench (not a build folder?)"
done
[ -x "$new/tools/rsc-make-clutter" ] || die "$new: no tools/rsc-make-clutter"
[[ "$trials" =~ ^[1-9][0-9]*$ ]] || die "--trials: '$trials' is not a positive whole number"
[[ "$time_limit" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--time-limit: '$time_limit' is not a number of seconds"
[ -n "$old_time_limit" ] || old_time_limit=$time_limit
[[ "$old_time_limit" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--old-time-limit: '$old_time_limit' is not a number of seconds"
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || die "--jobs: '$jobs' is not a positive whole number"
[[ "$crowd_k" =~ ^([0-9]+(,[0-9]+)*)?$ ]] || die "--crowd-k: '$crowd_k' is not a comma-separated list"
[[ "$planar_k" =~ ^([0-9]+(,[0-9]+)*)?$ ]] || die "--planar-k: '$planar_k' is not a comma-separated list"
[ -n "$crowd_k$planar_k" ] || die "both families are empty"

mkdir -p "$out/scenes" "$out/old" "$out/new"
status=0
scenes=()
if [ -n "$crowd_k" ]; then
  "$new/tools/rsc-make-clutter" "$out/scenes" --crowd --k "$crowd_k" --seed "$seed" -q || die "rsc-make-clutter --crowd failed"
  for k in ${crowd_k//,/ }; do scenes+=("$out/scenes/$(printf 'crowd_k%02d' "$k")"); done
fi
if [ -n "$planar_k" ]; then
  "$new/tools/rsc-make-clutter" "$out/scenes" --m "$m" --k "$planar_k" --seed "$seed" -q || die "rsc-make-clutter --m $m failed"
  for k in ${planar_k//,/ }; do scenes+=("$out/scenes/$(printf 'clutter_m%02d_k%d' "$m" "$k")"); done
fi

start=$(date +%s)
for s in "${scenes[@]}"; do
  name=$(basename "$s")
  for label in old new; do
    b=$old limit=$old_time_limit
    [ "$label" = new ] && b=$new limit=$time_limit
    echo "== $name, $label build ($trials trials, $limit s)" >&2
    rc=0
    "$b/tools/rsc-bench" "$s" --mode fast --trials "$trials" --time-limit "$limit" --jobs "$jobs" \
        --out "$out/$label/$name" ${plan_args[@]+"${plan_args[@]}"} >"$out/$label/$name.log" 2>&1 || rc=$?
    if [ "$rc" -ne 0 ]; then
      echo "   rsc-bench exited $rc (see $out/$label/$name.log)" >&2
      status=1
    fi
  done
done

python3 - "$out" "$old" "$new" "$time_limit" "$trials" "$old_time_limit" "$(( $(date +%s) - start ))" "${scenes[@]}" <<'EOF' || status=1
import json, math, os, re, sys

out, old, new, limit, trials, old_limit, wall = (sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]),
                                                 int(sys.argv[5]), float(sys.argv[6]), int(sys.argv[7]))
scenes = sys.argv[8:]

def min_moves(scene_dir):
    text = open(os.path.join(scene_dir, "scene.yaml")).read()
    m = re.search(r"^x-min-moves:\s*(\d+)", text, re.M)
    if m:
        return int(m.group(1))
    m = re.search(r"^x-clutter:\s*\{[^}]*\bk:\s*(\d+)", text, re.M)
    return int(m.group(1)) + 1 if m else None

def family_k(name):
    m = re.match(r"crowd_k(\d+)$", name)
    if m:
        return "crowd", int(m.group(1))
    m = re.match(r"clutter_m(\d+)_k(\d+)$", name)
    return ("planar", int(m.group(2))) if m else ("other", 0)

def percentile(v, p):
    # Nearest rank, as rsc-bench's summaries.
    v = sorted(v)
    return v[max(0, math.ceil(p / 100.0 * len(v)) - 1)]

rows = []
for s in scenes:
    name = os.path.basename(s)
    fam, k = family_k(name)
    mm = min_moves(s)
    for label in ("old", "new"):
        path = os.path.join(out, label, name, "bench.json")
        row = dict(scene=name, family=fam, k=k, build=label, min=mm, trials=0, solved=0, valid=0,
                   median=None, p95=None, moved=None, missing=not os.path.exists(path))
        if not row["missing"]:
            data = json.load(open(path))
            ts = data.get("trials_detail", [])
            row["trials"] = len(ts)
            solved = [t for t in ts if t.get("status") == "solved"]
            row["solved"] = len(solved)
            row["valid"] = sum(1 for t in solved if t.get("validated"))
            times = [t["t_total"] for t in solved if t.get("t_total") is not None]
            if times:
                times.sort()
                n = len(times)
                row["median"] = times[n // 2] if n % 2 else 0.5 * (times[n // 2 - 1] + times[n // 2])
                row["p95"] = percentile(times, 95)
            moved = [t["objects_moved"] for t in solved if t.get("objects_moved") is not None]
            if moved:
                row["moved"] = sum(moved) / len(moved)
        rows.append(row)

def sec(v):
    return "–" if v is None else ("%.3f" % v if v < 10 else "%.1f" % v)

md = []
md.append("# Clutter scaling: %s (old) vs %s (new)\n" % (old, new))
md.append("rsc-bench --mode fast (rsc-plan's default options), seeds 1-%d, time limit %g s per trial, every solved plan "
          "replayed by rsc-validate%s; each scene ran on the old build, then the new one. Times in seconds over "
          "solved trials (p95: nearest rank). *moved*: objects moved per solved plan (the goal object "
          "included), mean; *min*: the construction's minimum (crowd: the scene's x-min-moves; planar: "
          "k + 1). Wall time of the whole run: %d s.\n" % (
              trials, limit, "" if old_limit == limit else " (the old build: %g s)" % old_limit, wall))
md.append("| scene | k | build | trials | solved | valid | median t_total | p95 t_total | moved | min | moved / min |")
md.append("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|")
for r in rows:
    if r["missing"]:
        md.append("| %s | %d | %s | – | no result (see %s/%s/%s.log) | | | | | | |" % (r["scene"], r["k"], r["build"], out, r["build"], r["scene"]))
        continue
    ratio = "–" if r["moved"] is None or not r["min"] else "%.2f" % (r["moved"] / r["min"])
    md.append("| %s | %d | %s | %d | %d | %d | %s | %s | %s | %s | %s |" % (
        r["scene"], r["k"], r["build"], r["trials"], r["solved"], r["valid"], sec(r["median"]), sec(r["p95"]),
        "–" if r["moved"] is None else "%.2f" % r["moved"], "–" if r["min"] is None else r["min"], ratio))
md.append("\nPlot: scaling.svg (median t_total against k; an open marker at the time limit: under half "
          "the trials solved).\n")
open(os.path.join(out, "scaling.md"), "w").write("\n".join(md) + "\n")

# SVG: one panel per family, median t_total (log scale) against k, a line per build.
fams = [f for f in ("crowd", "planar") if any(r["family"] == f for r in rows)]
W, H, PW, PH, L, T = 460 * len(fams), 340, 380, 240, 60, 40
lo, hi = 1e-3, max(limit, 1.0)
colors = {"old": "#888888", "new": "#1f77b4"}
svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="12">' % (W, H),
       '<rect width="100%" height="100%" fill="white"/>']
def ymap(v):
    v = min(max(v, lo), hi)
    return T + PH - (math.log10(v) - math.log10(lo)) / (math.log10(hi) - math.log10(lo)) * PH
for i, fam in enumerate(fams):
    x0 = L + i * 460
    fr = [r for r in rows if r["family"] == fam]
    ks = sorted({r["k"] for r in fr})
    kmin, kmax = min(ks), max(ks)
    def xmap(k):
        return x0 + (0.5 if kmax == kmin else (k - kmin) / (kmax - kmin)) * PW
    svg.append('<text x="%d" y="20" font-weight="bold">%s family: median t_total (s) against k</text>' % (x0, fam))
    svg.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="black"/>' % (x0, T, PW, PH))
    e = math.floor(math.log10(lo))
    while 10 ** e <= hi * 1.0001:
        y = ymap(10 ** e)
        svg.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (x0, y, x0 + PW, y))
        svg.append('<text x="%d" y="%.1f" text-anchor="end">%g</text>' % (x0 - 4, y + 4, 10 ** e))
        e += 1
    y = ymap(limit)
    svg.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="red" stroke-dasharray="4,3"/>' % (x0, y, x0 + PW, y))
    svg.append('<text x="%d" y="%.1f" fill="red" text-anchor="end">limit</text>' % (x0 + PW - 2, y - 3))
    for k in ks:
        svg.append('<text x="%.1f" y="%d" text-anchor="middle">%d</text>' % (xmap(k), T + PH + 16, k))
    svg.append('<text x="%.1f" y="%d" text-anchor="middle">k</text>' % (x0 + PW / 2, T + PH + 32))
    for j, label in enumerate(("old", "new")):
        pts = []
        for r in sorted((r for r in fr if r["build"] == label), key=lambda r: r["k"]):
            ok = r["median"] is not None and r["solved"] * 2 > r["trials"]
            pts.append((xmap(r["k"]), ymap(r["median"] if ok else limit), ok))
        if len(pts) > 1:
            svg.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (
                colors[label], " ".join("%.1f,%.1f" % (x, y) for x, y, _ in pts)))
        for x, y, ok in pts:
            svg.append('<circle cx="%.1f" cy="%.1f" r="4" fill="%s" stroke="%s"/>' % (
                x, y, colors[label] if ok else "white", colors[label]))
        svg.append('<text x="%d" y="%d" fill="%s">%s build</text>' % (x0 + 10, T + 16 + 16 * j, colors[label], label))
svg.append("</svg>")
open(os.path.join(out, "scaling.svg"), "w").write("\n".join(svg) + "\n")
invalid = sum(r["solved"] - r["valid"] for r in rows)
missing = sum(1 for r in rows if r["missing"])
print("wrote %s and %s (%d cells, %d unvalidated plans, %d cells without result)" % (
    os.path.join(out, "scaling.md"), os.path.join(out, "scaling.svg"), len(rows), invalid, missing))
sys.exit(1 if invalid or missing else 0)
EOF
exit "$status"
