#!/bin/bash
# make-csg-refs.sh - reference pictures of the booleans from a real geometry
# kernel: for every row (scene, size, purpose) of tests/scenes/csg/manifest.tsv,
#
#   1. `tiler export` writes the scene's tessellated shapes (world
#      coordinates, normals, texture coordinates, the booleans as comments);
#   2. scripts/csg_refs.py computes each boolean of those same solids exactly
#      with Manifold (`pip install manifold3d`) and writes the scene back as
#      plain meshes of the result, every leaf's triangles with its own
#      material and texture;
#   3. glref (Mesa llvmpipe) renders that scene into tests/ref/csg/NAME.png,
#      and softpipe into a temporary folder for the noise floor
#      (tests/ref/csg/noise.tsv).
#
#   scripts/make-csg-refs.sh
#
# The kernel's scenes and meshes are left in target/csg-refs/. The tests
# never need Manifold nor glref: the pictures are committed. glref is found
# at $GLREF_DIR, else ../shared/glref beside the repository, else
# /work/shared/glref; tiler at $TILER, else target/release/tiler (built).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scenes="$root/tests/scenes/csg"
refs="$root/tests/ref/csg"
work="$root/target/csg-refs"
glref_dir=${GLREF_DIR:-}
if [ -z "$glref_dir" ]; then
    for d in "$root/../shared/glref" /work/shared/glref; do
        [ -x "$d/glref" ] && { glref_dir=$d; break; }
    done
fi
[ -n "$glref_dir" ] && [ -x "$glref_dir/glref" ] || { echo "make-csg-refs.sh: glref not found (set GLREF_DIR)" >&2; exit 2; }
python3 -c "import manifold3d" 2>/dev/null || { echo "make-csg-refs.sh: python3 -m pip install manifold3d" >&2; exit 2; }
tiler=${TILER:-}
if [ -z "$tiler" ]; then
    (cd "$root" && cargo build --release --quiet)
    tiler="$root/target/release/tiler"
fi
G="$glref_dir/glref" D="$glref_dir/imgdiff"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$refs" "$work"
field() { python3 -c "import json,sys; d=json.loads(sys.stdin.read()); v=d.get('$1'); print('inf' if v is None else v)"; }
noise="$tmp/noise.tsv"
printf 'scene\tsize\tpsnr_db\tmae_mean\tmax_abs\tfrac_gt8\tfrac_gt32\n' > "$noise"
tail -n +2 "$scenes/manifest.tsv" | while IFS=$'\t' read -r scene size _purpose; do
    [ -n "$scene" ] || continue
    n=${scene%.sdl}
    "$tiler" export "$scenes/$scene" -o "$work/$n.export.obj" --quiet
    python3 "$root/scripts/csg_refs.py" "$scenes/$scene" "$work/$n.export.obj" "$work"
    (cd "$work" && "$G" "$n.sdl" -o "$refs/$n.png" --size "$size" 2>"$tmp/stderr") || { cat "$tmp/stderr" >&2; exit 1; }
    (cd "$work" && "$G" "$n.sdl" -o "$tmp/$n.softpipe.png" --size "$size" --driver softpipe 2>/dev/null)
    d=$("$D" "$refs/$n.png" "$tmp/$n.softpipe.png")
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$size" "$(echo "$d" | field psnr_db)" "$(echo "$d" | field mae_mean)" \
        "$(echo "$d" | field max_abs)" "$(echo "$d" | field frac_gt8)" "$(echo "$d" | field frac_gt32)" >> "$noise"
    echo "$n: $size" >&2
done
cp "$noise" "$refs/noise.tsv"
column -t -s $'\t' "$refs/noise.tsv"
