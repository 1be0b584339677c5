#!/bin/sh
# Regenerates the README's gallery, docs/gallery/*.png, from the scenes in
# tests/scenes/gallery/ with `tiler compare` (one row of 240x180 cells per
# picture, one statement varied). tests/gallery.rs runs the same commands
# (the lines below, read from this file) and fails when a committed picture
# is out of step with the code.
set -eu
cd "$(dirname "$0")/.."
cargo build --release --quiet -p tiler
tiler=target/release/tiler
g=tests/scenes/gallery
o=docs/gallery
mkdir -p $o
$tiler compare $g/texture_mode.sdl --vary textureMode=modulate,replace --size 240x180 -o $o/texture_mode.png
$tiler compare $g/texture_filter.sdl --vary textureFilter=nearest,linear,mipmap --size 240x180 -o $o/texture_filter.png
$tiler compare $g/perspective.sdl --vary perspectiveCorrect=F,T --size 240x180 -o $o/perspective.png
$tiler compare $g/surface.sdl --vary "look=use plain,use bumped,use mirrored" --size 240x180 -o $o/surface.png
$tiler compare $g/shadows.sdl --vary "shadows=none,projected,buffer,buffer shadowSoftness 2" --size 240x180 -o $o/shadows.png
$tiler compare $g/shading.sdl --vary shading=flat,gouraud,phong --size 240x180 -o $o/shading.png
