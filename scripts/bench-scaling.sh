#!/bin/bash
# scripts/bench-scaling.sh — how much faster 2 threads are than 1, and how
# much faster this machine lets them be. For each repetition and scene,
# interleaved: `tiler bench --threads 1` alone, then two such processes at
# once (the host's ceiling: two cores' worth of the same work with nothing
# shared between them), then `--threads 2`. Prints per scene the wall
# medians (ms per frame), the speed-up (1 thread / 2 threads), the ceiling
# (2 × 1 thread alone / the pair's mean) and the share of it reached.
#
#   scripts/bench-scaling.sh [REPS] [SCENE:SIZE:FRAMES...]
#
# Default: 3 repetitions of the bench suite's three 1M-triangle scenes
# (makes the generated OBJ scene, scripts/make-bench-mesh.py, if missing).
# A virtual machine's cores can be slower when both are busy (its host's
# other guests): the ceiling tells that part from tiler's own.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
reps=${1:-3}
shift || true
scenes=("$@")
if [ "${#scenes[@]}" -eq 0 ]; then
    scenes=(target/bench/obj_1m.sdl:1920x1080:6
        tests/scenes/bench/gouraud_1m.sdl:640x480:10
        tests/scenes/bench/tiny_2m.sdl:640x480:10)
fi
[ -f target/bench/obj_1m.sdl ] || python3 scripts/make-bench-mesh.py >/dev/null
cargo build --release --quiet
tiler=$root/target/release/tiler
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
bench() { # scene size frames threads
    "$tiler" bench "$1" --size "$2" --frames "$3" --threads "$4"
}
for rep in $(seq "$reps"); do
    for s in "${scenes[@]}"; do
        IFS=: read -r scene size frames <<<"$s"
        echo "rep $rep: $scene" >&2
        printf '1\t%s\t%s\n' "$scene" "$(bench "$scene" "$size" "$frames" 1)" >>"$out/runs.tsv"
        bench "$scene" "$size" "$frames" 1 >"$out/a" &
        bench "$scene" "$size" "$frames" 1 >"$out/b" &
        wait
        printf 'pair\t%s\t%s\n' "$scene" "$(cat "$out/a")" >>"$out/runs.tsv"
        printf 'pair\t%s\t%s\n' "$scene" "$(cat "$out/b")" >>"$out/runs.tsv"
        printf '2\t%s\t%s\n' "$scene" "$(bench "$scene" "$size" "$frames" 2)" >>"$out/runs.tsv"
    done
done
python3 - "$out/runs.tsv" "$(git rev-parse --short HEAD)" "$reps" <<'PY'
import json, statistics, sys
runs = {}
for line in open(sys.argv[1]):
    how, scene, js = line.rstrip("\n").split("\t", 2)
    runs.setdefault(scene, {}).setdefault(how, []).append(json.loads(js)["ms_per_frame_median"])
print(f"2 threads against 1 on commit `{sys.argv[2]}`, {sys.argv[3]} repetitions, interleaved")
print("(wall medians, ms per frame; the pair: two 1-thread processes at once, their mean).\n")
print("| scene | 1 thread | pair | 2 threads | speed-up | ceiling | share of the ceiling |")
print("|---|---|---|---|---|---|---|")
for scene, r in runs.items():
    one, pair, two = (statistics.median(r[k]) for k in ("1", "pair", "2"))
    speed, ceiling = one / two, 2 * one / pair
    print(f"| `{scene.split('/')[-1]}` | {one:.1f} | {pair:.1f} | {two:.1f} | {speed:.2f} | {ceiling:.2f} | {speed / ceiling:.2f} |")
PY
