#!/bin/sh
# Fills fuzz/corpus/TARGET/ with the seeds of each target: the repository's
# scenes, tests/sdl-corpus/, the meshes, pictures and camera paths.
set -e
cd "$(dirname "$0")"
root=..
mkdir -p corpus/sdl corpus/render corpus/obj corpus/mesh3vn corpus/picture corpus/camera_path
find "$root/tests/scenes" "$root/examples" "$root/tests/sdl-corpus" \( -name '*.sdl' -o -name '*.dat' \) 2>/dev/null |
    while read -r f; do
        n=$(echo "$f" | sed 's|^\.\./||; s|/|_|g')
        cp "$f" "corpus/sdl/$n"
        cp "$f" "corpus/render/$n"
    done
cp "$root"/tests/assets/*.obj corpus/obj/
cp "$root"/tests/assets/*.3vn corpus/mesh3vn/
cp "$root"/tests/scenes/textures/assets/* corpus/picture/
cp "$root"/examples/*.path corpus/camera_path/
