#!/usr/bin/env bash
# Installs what the tests need (Debian) and runs every test: the doctest suite, the
# no-exception build, the header-alone builds and the CMake consumers, with g++ and clang++.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
for pkg in cmake g++ clang doctest-dev; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "installing: ${need[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}" >/dev/null
fi

scripts/sync_single_include.sh --check

jobs=$(nproc 2>/dev/null || echo 2)
for cxx in g++ clang++; do
  dir="build-test-$cxx"
  echo "== $cxx: configure, build, test"
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
        -DBILATERAL_MAP_BUILD_TESTS=ON -DBILATERAL_MAP_BUILD_EXAMPLES=ON >/dev/null
  cmake --build "$dir" -j "$jobs"
  ctest --test-dir "$dir" --output-on-failure --no-tests=error -j "$jobs"
done
