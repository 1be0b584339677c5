#!/bin/bash
# make-singular-refs.sh - the Mesa references of tests/scenes/singular/.
#
#   scripts/make-singular-refs.sh
#
# glref refuses a zero scale factor ("a zero factor makes the
# transformation singular"), which OpenGL itself accepts: glScalef(1, 0, 1)
# flattens the shape, and Mesa then has no inverse for the normal matrix
# (it takes the identity, main/m_matrix.c). This script copies glref (found
# as make-refs.sh finds it) to a temporary folder, removes that one check
# from its reader, builds the copy, and runs make-refs.sh for the set
# "singular" with it. Nothing else of glref changes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
glref_dir=${GLREF_DIR:-}
if [ -z "$glref_dir" ]; then
    for d in "$root/../shared/glref" /work/shared/glref; do
        [ -x "$d/glref" ] && { glref_dir=$d; break; }
    done
fi
[ -n "$glref_dir" ] && [ -x "$glref_dir/glref" ] || { echo "make-singular-refs.sh: glref not found (set GLREF_DIR)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$glref_dir" "$tmp/glref"
chmod -R u+w "$tmp/glref"
rm -rf "$tmp/glref/build"
python3 - "$tmp/glref/src/glref.c" <<'PY'
import sys
path = sys.argv[1]
src = open(path).read()
check = ('    if (a->f[0] == 0 || a->f[1] == 0 || a->f[2] == 0)\n'
         '        die_at(a->stmt, "scale: a zero factor makes the transformation singular");\n')
if check not in src:
    sys.exit("make-singular-refs.sh: glref's zero-scale check not found (glref changed?)")
open(path, "w").write(src.replace(check, ""))
PY
make -s -C "$tmp/glref" >&2
GLREF_DIR="$tmp/glref" "$root/scripts/make-refs.sh" singular
