#!/bin/sh
# Runs every fuzz target for SECONDS each (default 60) on its corpus
# (fill it first with ./seed.sh), one after the other, and prints how many
# inputs each ran. Needs `cargo install cargo-fuzz` and the nightly
# toolchain; crashes go to fuzz/artifacts/TARGET/.
set -e
cd "$(dirname "$0")"
seconds=${1:-60}
shift 2>/dev/null || true
targets=${*:-"sdl render obj mesh3vn picture camera_path"}
# NOBUILD=1: the targets are already built
[ -n "$NOBUILD" ] || cargo +nightly fuzz build -s none
for t in $targets; do
    mkdir -p "corpus/$t" "artifacts/$t"
    log="artifacts/$t.log"
    "target/x86_64-unknown-linux-gnu/release/$t" "corpus/$t" \
        -artifact_prefix="artifacts/$t/" -max_total_time="$seconds" \
        -max_len=65536 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 >"$log" 2>&1 || true
    runs=$(grep -o 'Done [0-9]* runs' "$log" | tail -1)
    crashes=$(ls "artifacts/$t" | wc -l)
    echo "$t: $runs in ${seconds}s, $crashes artifacts"
done
