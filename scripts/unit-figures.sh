#!/bin/sh
# Regenerates the compare grids of docs/unit.md ("The unit, figure by
# figure") in docs/unit-figures/. Each line is the command docs/unit.md
# shows beside its picture; tests/compare.rs re-renders mach-bands.png and
# fails when it is out of step with the code.
set -eu
cd "$(dirname "$0")/.."
cargo build --release --quiet
tiler=target/release/tiler
f=docs/unit-figures
$tiler compare $f/mach-bands.sdl --vary shape=sphere,buckyball --vary shading=flat,gouraud,phong --size 240x180 -o $f/mach-bands.png
$tiler compare $f/specular.sdl --vary shading=gouraud,phong --vary specularExponent=2,10,50,200 --size 240x180 -o $f/specular.png
$tiler compare $f/spotlight.sdl --vary spot.cutoff=15,30,45 --vary spot.exponent=0,8,32 --size 240x180 -o $f/spotlight.png
$tiler compare $f/ambient.sdl --vary globalAmbient=0x0x0,.2x.2x.2,.6x.6x.6 --size 240x180 -o $f/ambient.png
$tiler compare $f/perspective.sdl --vary perspectiveCorrect=F,T --size 240x180 -o $f/perspective.png
$tiler compare $f/tessellation.sdl --vary tessellation=6x3,12x6,48x24 --vary shading=flat,gouraud --size 240x180 -o $f/tessellation.png
$tiler compare $f/texture-mode.sdl --vary textureMode=replace,modulate --vary shading=gouraud,phong --size 240x180 -o $f/texture-mode.png
$tiler compare $f/shadows.sdl --vary shadows=none,projected,buffer --size 240x180 -o $f/shadows.png
$tiler compare $f/csg.sdl --vary tessellation=8x4,48x24 --vary op=union,intersection,difference --size 240x180 -o $f/csg.png
