#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for SECONDS (default 60), as many at
# once as there are cores.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#     targets: fuzz_off fuzz_obj fuzz_ply fuzz_mesh fuzz_files fuzz_api (the API with mismatched
#     arguments)
# Crash inputs land in build-fuzz/artifacts/; copy each into fuzz/regressions/<format>/ (the
# test suite replays them) once fixed. Prints each target's execution count.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_off fuzz_obj fuzz_ply fuzz_mesh fuzz_files fuzz_api)
for pkg in clang libclang-rt-14-dev; do
  if ! dpkg -s "$pkg" >/dev/null 2>&1; then
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq clang libclang-rt-14-dev >/dev/null
    break
  fi
done
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
cmake "${generator[@]}" -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -DNDEBUG" -DBILATERAL_MAP_BUILD_FUZZERS=ON \
      -DBILATERAL_MAP_BUILD_TESTS=OFF -DBILATERAL_MAP_BUILD_EXAMPLES=OFF -DBILATERAL_MAP_BUILD_TOOLS=OFF >/dev/null
if ! cmake --build build-fuzz -j "$(nproc)" --target make_corpus "${targets[@]}" > build-fuzz/build.log 2>&1; then
  grep -E "error|Error" build-fuzz/build.log | head -20
  echo "fuzz: the targets do not build (build-fuzz/build.log)" >&2
  exit 1
fi
rm -rf build-fuzz/corpus && build-fuzz/fuzz/make_corpus build-fuzz/corpus
mkdir -p build-fuzz/artifacts
run() {  # run TARGET: one fuzzing session; its result line goes to build-fuzz/TARGET.result
  local target="$1" format="${1#fuzz_}"
  mkdir -p "build-fuzz/live/$format" "fuzz/regressions/$format"
  local log="build-fuzz/$target.log"
  if build-fuzz/fuzz/"$target" "build-fuzz/live/$format" "build-fuzz/corpus/$format" "fuzz/regressions/$format" \
       -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="build-fuzz/artifacts/$target-" > "$log" 2>&1; then
    local runs
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    echo "$target: ${seconds} s, $runs executions, no crash" > "build-fuzz/$target.result"
  else
    echo "$target: FAILED (see $log and build-fuzz/artifacts/)" > "build-fuzz/$target.result"
  fi
}
parallel=$(nproc 2>/dev/null || echo 1)
for target in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
  run "$target" &
done
wait
status=0
for target in "${targets[@]}"; do
  cat "build-fuzz/$target.result"
  if grep -q FAILED "build-fuzz/$target.result"; then
    tail -30 "build-fuzz/$target.log"
    status=1
  fi
done
exit $status
