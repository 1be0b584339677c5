#!/bin/bash
# make-refs.sh - regenerate the Mesa reference pictures of a test scene set.
#
#   scripts/make-refs.sh [SET]        (SET defaults to "foundation")
#
# For every row (scene, size, purpose) of tests/scenes/SET/manifest.tsv,
# renders the scene with glref (Mesa llvmpipe) into tests/ref/SET/NAME.png,
# and with softpipe into a temporary folder, and writes the imgdiff of the
# two Mesa drivers (the noise floor between two correct OpenGL
# implementations) into tests/ref/SET/noise.tsv.
#
# A scene OpenGL cannot draw as written (more than GL_MAX_LIGHTS lights) may
# have an equivalent stand-in tests/scenes/SET/equiv/NAME.sdl: Mesa renders
# that one instead. glref is found at $GLREF_DIR, else ../shared/glref beside
# the repository, else /work/shared/glref. The tests never need glref: the
# pictures are committed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
set_name=${1:-foundation}
scenes="$root/tests/scenes/$set_name"
refs="$root/tests/ref/$set_name"
[ -f "$scenes/manifest.tsv" ] || { echo "make-refs.sh: no $scenes/manifest.tsv" >&2; exit 2; }
glref_dir=${GLREF_DIR:-}
if [ -z "$glref_dir" ]; then
    for d in "$root/../shared/glref" /work/shared/glref; do
        [ -x "$d/glref" ] && { glref_dir=$d; break; }
    done
fi
[ -n "$glref_dir" ] && [ -x "$glref_dir/glref" ] || { echo "make-refs.sh: glref not found (set GLREF_DIR)" >&2; exit 2; }
G="$glref_dir/glref" D="$glref_dir/imgdiff"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$refs"
field() { python3 -c "import json,sys; d=json.loads(sys.stdin.read()); v=d.get('$1'); print('inf' if v is None else v)"; }
noise="$tmp/noise.tsv"
printf 'scene\tsize\tpsnr_db\tmae_mean\tmax_abs\tfrac_gt8\tfrac_gt32\n' > "$noise"
cd "$scenes"
tail -n +2 manifest.tsv | while IFS=$'\t' read -r scene size _purpose; do
    [ -n "$scene" ] || continue
    n=${scene%.sdl}
    src=$scene
    [ -f "equiv/$scene" ] && src="equiv/$scene"
    "$G" "$src" -o "$refs/$n.png" --size "$size" 2>"$tmp/stderr" || { cat "$tmp/stderr" >&2; exit 1; }
    "$G" "$src" -o "$tmp/$n.softpipe.png" --size "$size" --driver softpipe 2>/dev/null
    d=$("$D" "$refs/$n.png" "$tmp/$n.softpipe.png")
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$size" "$(echo "$d" | field psnr_db)" "$(echo "$d" | field mae_mean)" \
        "$(echo "$d" | field max_abs)" "$(echo "$d" | field frac_gt8)" "$(echo "$d" | field frac_gt32)" >> "$noise"
    echo "$n: $src $size" >&2
done
cp "$noise" "$refs/noise.tsv"
column -t -s $'\t' "$refs/noise.tsv"
