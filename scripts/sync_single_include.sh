#!/usr/bin/env bash
# Keeps single_include/bilateral_map/bilateral_map.hpp identical to the root header.
#   scripts/sync_single_include.sh          copy the root header over
#   scripts/sync_single_include.sh --check  exit 1 if the copy differs
set -euo pipefail
cd "$(dirname "$0")/.."
src=bilateral_map.hpp
dst=single_include/bilateral_map/bilateral_map.hpp
if [ "${1:-}" = "--check" ]; then
  if ! cmp -s "$src" "$dst"; then
    echo "$dst differs from $src: run scripts/sync_single_include.sh" >&2
    exit 1
  fi
  exit 0
fi
mkdir -p "$(dirname "$dst")"
cp "$src" "$dst"
