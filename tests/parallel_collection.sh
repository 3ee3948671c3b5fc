#!/usr/bin/env bash
# The GNU parallel recipe of docs/tools.md, on a dataset: one job per mesh writes its signature
# file, then one process assembles the collection from them (and again with the distances of
# its radii computed in 4 blocks by 4 jobs, then merged). Either assembled collection must be
# the very file (byte for byte, so it ranks exactly alike) that one process builds with --save
# from the same meshes in the same order.
# usage: parallel_collection.sh TOOLS_DIR DATA_DIR WORK_DIR
# 8-point signatures (56 maps) of every 5th mesh (on watertight10: 40 shapes, 4 of each class)
# keep this to seconds; the recipe depends on neither.
set -euo pipefail
bin="$1" all="$2" work="$3"
rm -rf "$work"
mkdir -p "$work/signatures" "$work/meshes"
data="$work/meshes"
k=0
for mesh in "$all"/*.off; do
  [ $((k % 5)) -eq 0 ] && ln -s "$(cd "$(dirname "$mesh")" && pwd)/$(basename "$mesh")" "$data/"
  k=$((k + 1))
done
parallel --will-cite --halt now,fail=1 \
  "$bin/bilateral_retrieve" --threads 1 --points 8 --signature {} -o "$work/signatures/{/.}.bms" \
  ::: "$data"/*.off
"$bin/bilateral_retrieve" --assemble -o "$work/assembled.bmc" "$work/signatures"
# The radii in 4 blocks, one job each, then merged.
mkdir -p "$work/blocks"
parallel --will-cite --halt now,fail=1 \
  "$bin/bilateral_retrieve" --threads 1 --assemble --block {}/4 -o "$work/blocks/{}.bmb" "$work/signatures" \
  ::: 1 2 3 4
"$bin/bilateral_retrieve" --assemble --merge "$work/blocks" -o "$work/merged.bmc" "$work/signatures"
"$bin/bilateral_retrieve" --threads 2 --points 8 --save "$work/one_process.bmc" "$data" > /dev/null
cmp "$work/assembled.bmc" "$work/one_process.bmc"
cmp "$work/merged.bmc" "$work/one_process.bmc"
echo "assembled from $(ls "$work/signatures" | wc -l) signature files, and with its radii in 4 blocks:" \
     "the same $(wc -c < "$work/assembled.bmc") bytes as one process"
