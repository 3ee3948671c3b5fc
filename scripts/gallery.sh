#!/usr/bin/env bash
# Regenerates the pictures of docs/gallery/ (README, docs/gallery.md) from the project's commands.
#   scripts/gallery.sh [BUILD_DIR]    (needs ../shared/data/watertight10 for the retrieval picture)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=docs/gallery
mkdir -p "$out"
cmake --build "$build" --target bilateral_demo bilateral_plot bilateral_retrieve
"$build/tools/bilateral_demo" -o "$out"
rm -f "$out/map.ply"  # the PLY is for MeshLab; the gallery shows the SVGs
"$build/tools/bilateral_plot" results -o "$out"
# Retrieval on watertight10 (hub-aware ranking, the tool's default): one query per class.
W=../shared/data/watertight10
"$build/tools/bilateral_retrieve" --threads 2 --save "$build/watertight10.bmc" "$W" > /dev/null
queries=()
for n in 001 021 041 061 081 101 121 141 161 181; do queries+=("$W/$n.off"); done
"$build/tools/bilateral_retrieve" --collection "$build/watertight10.bmc" --classes "$W/classes.txt" \
  --svg "$out/retrieval.svg" --svg-rows 10 "${queries[@]}" > /dev/null
ls -la "$out"
