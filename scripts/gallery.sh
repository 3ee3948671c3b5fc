#!/usr/bin/env bash
# Regenerates the README gallery in docs/gallery/ from the project's own commands.
#   scripts/gallery.sh [BUILD_DIR]    (needs ../shared/data/tosca5k for the retrieval picture)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=docs/gallery
mkdir -p "$out"
cmake --build "$build" --target bilateral_demo bilateral_plot bilateral_retrieve
"$build/examples/bilateral_demo" -o "$out"
rm -f "$out/map.ply"  # the PLY is for MeshLab; the gallery shows the SVGs
"$build/examples/bilateral_plot" results -o "$out"
D=../shared/data/tosca5k
"$build/examples/bilateral_retrieve" --svg "$out/retrieval.svg" --svg-rows 6 \
  $D/cat0.off $D/david0.off $D/horse0.off $D/centaur0.off $D/wolf0.off $D/victoria0.off $D/cat2.off $D/david10.off \
  $D/horse5.off $D/centaur2.off $D/wolf1.off $D/victoria2.off $D/dog0.off $D/michael0.off $D/dog2.off $D/michael2.off > /dev/null
ls -la "$out"
