#!/bin/bash
# scripts/bench-vs-mesa.sh — tiler against Mesa's llvmpipe on the whole
# bench suite (tests/scenes/bench/manifest.tsv), interleaved in one run:
# for each repetition, each thread count and each scene, `tiler bench`
# then `glref --frames` with LP_NUM_THREADS set alike. Writes
# docs/benchmarks-suite.md (wall median, min and CPU per frame, and the
# ratios llvmpipe/tiler: above 1, tiler is faster) and prints it.
#
#   scripts/bench-vs-mesa.sh [REPS] [THREADS...]     (default: 3 reps, 1 and 2 threads)
#
# Needs ../shared/glref (setup.sh installs Mesa and builds it) and python3;
# makes the generated OBJ scene (scripts/make-bench-mesh.py) if missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
reps=${1:-3}
shift || true
threads=("${@:-1 2}")
[ "${#threads[@]}" -eq 1 ] && read -r -a threads <<<"${threads[0]}"
glref=${GLREF:-$root/../shared/glref/glref}
[ -x "$glref" ] || { echo "bench-vs-mesa: $glref not found (run shared/glref/setup.sh)" >&2; exit 1; }
[ -f target/bench/obj_1m.sdl ] || python3 scripts/make-bench-mesh.py >/dev/null
cargo build --release --quiet
tiler=$root/target/release/tiler
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
commit=$(git rev-parse --short HEAD)
for rep in $(seq "$reps"); do
    for t in "${threads[@]}"; do
        tail -n +2 tests/scenes/bench/manifest.tsv | while IFS=$'\t' read -r scene size frames class purpose; do
            [ -n "$scene" ] || continue
            path=tests/scenes/bench/$scene
            [[ $scene == target/* ]] && path=$scene
            echo "rep $rep, $t threads: $scene" >&2
            line=$("$tiler" bench "$path" --size "$size" --frames "$frames" --threads "$t")
            printf 'tiler\t%s\t%s\t%s\t%s\n' "$rep" "$t" "$scene" "$line" >>"$out/runs.tsv"
            # glref draws no booleans: the csg scenes are timed against their
            # plain twin (csg_plain) instead
            [ "$class" = csg ] && continue
            line=$(LP_NUM_THREADS=$t "$glref" "$path" -o "$out/g.png" --size "$size" \
                --frames "$frames" 2>/dev/null | tail -n 1)
            printf 'llvmpipe\t%s\t%s\t%s\t%s\n' "$rep" "$t" "$scene" "$line" >>"$out/runs.tsv"
        done
    done
done
python3 - "$out/runs.tsv" "$commit" "$reps" <<'PY' | tee docs/benchmarks-suite.md
import json, statistics, sys
rows = {}
for line in open(sys.argv[1]):
    who, rep, t, scene, js = line.rstrip("\n").split("\t", 4)
    d = json.loads(js)
    rows.setdefault((scene, int(t)), {}).setdefault(who, []).append(d)
manifest = [l.rstrip("\n").split("\t") for l in open("tests/scenes/bench/manifest.tsv")][1:]
print("# The bench suite against Mesa's llvmpipe\n")
print(f"Made by `scripts/bench-vs-mesa.sh` on commit `{sys.argv[2]}`: {sys.argv[3]} repetitions of the")
print("whole suite, tiler and llvmpipe interleaved scene by scene, `tiler bench --threads N`")
print("against `LP_NUM_THREADS=N`. Per frame, in ms: the median of the repetitions' medians,")
print("the smallest frame, the median CPU time (all threads). Ratio = llvmpipe / tiler")
print("(above 1: tiler is faster), on wall medians and on CPU.\n")
print("| scene | size | threads | tiler wall | tiler min | tiler CPU | llvmpipe wall | llvmpipe min | llvmpipe CPU | ratio wall | ratio CPU |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
ratios = {}
for m in manifest:
    scene, size = m[0], m[1]
    for (s, t), who in sorted(rows.items(), key=lambda kv: kv[0][1]):
        if s != scene or "tiler" not in who or "llvmpipe" not in who:
            continue
        def fig(runs):
            return (statistics.median(r["ms_per_frame_median"] for r in runs),
                    min(r["ms_per_frame_min"] for r in runs),
                    statistics.median(r["cpu_ms_per_frame"] for r in runs))
        a, b = fig(who["tiler"]), fig(who["llvmpipe"])
        rw, rc = b[0] / a[0], b[2] / a[2]
        ratios.setdefault(t, []).append(rw)
        print(f"| `{scene}` | {size} | {t} | {a[0]:.2f} | {a[1]:.2f} | {a[2]:.1f} | {b[0]:.2f} | {b[1]:.2f} | {b[2]:.1f} | {rw:.2f} | {rc:.2f} |")
print()
for t, r in sorted(ratios.items()):
    g = statistics.geometric_mean(r)
    print(f"- {t} thread(s): geometric mean of the wall ratios {g:.2f}, lowest {min(r):.2f}, highest {max(r):.2f}")
PY
