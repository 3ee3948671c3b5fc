#!/usr/bin/env bash
# Formats every C++ file of the repository with clang-format and the project's .clang-format.
#   scripts/format.sh          format in place, then assemble the header from the parts
#   scripts/format.sh --check  exit 1, naming the files, if any file is not formatted
set -euo pipefail
cd "$(dirname "$0")/.."
# The generated header (bilateral_map.hpp, single_include/) is formatted through its parts.
mapfile -t files < <(git ls-files -co --exclude-standard '*.cpp' '*.hpp' | grep -v -e '^single_include/' -e '^bilateral_map.hpp$')
if [ "${1:-}" = "--check" ]; then
  bad=()
  for f in "${files[@]}"; do
    clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  done
  if [ ${#bad[@]} -gt 0 ]; then
    echo "not formatted (run scripts/format.sh): ${bad[*]}" >&2
    exit 1
  fi
  exit 0
fi
clang-format -i "${files[@]}"
scripts/assemble.py
