#!/usr/bin/env bash
# Installs what the tests need (Debian) and runs every test; CI runs exactly this.
#   scripts/test.sh           everything (8 to 11 minutes on 2 cores):
#     0.   the header and single_include/ are parts/ assembled (no part over 1,200 lines, no
#          function over 80), and every C++ file formatted (.clang-format)
#     1.   the suite with g++ (doctest, no-exception TU, header-alone builds, CMake consumers,
#          examples, command-line contract, and the TOSCA reference check when the data is
#          there); it also builds the evaluation tools and the SI-HKS baseline with its tests,
#          and runs the GNU parallel collection recipe on watertight10 when the data is there
#     2.   the suite with clang++ under AddressSanitizer + UndefinedBehaviorSanitizer
#     3.   tests, tools and examples built with -fno-exceptions -fno-rtti, on a library built
#          with BILATERAL_MAP_NO_THREADS (g++ -O1)
#     4.   the Python module: installed by pip into a virtual environment (Debian's python3,
#          with its packages) and tested with pytest from the repository root
#     5.   each libFuzzer target for a short smoke time (FUZZ_SECONDS, default 10), two at once
#   scripts/test.sh --quick   the inner loop (about 2 minutes from nothing, seconds when warm):
#     the library's doctest suite and the command-line contract, g++ only, in build-quick/
# Both print each stage's seconds at the end, and the test counts.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
case "${1:-}" in
  --quick) quick=1 ;;
  "") ;;
  *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
esac

# Where the time goes: every stage's seconds, printed at the end whether the run passes or not.
stage_names=()
stage_seconds=()
counts=()
run_start=$(date +%s)
report() {
  local status=$?
  echo "== where the time went (seconds)"
  local i
  for i in "${!stage_names[@]}"; do printf '  %-28s %5d\n' "${stage_names[$i]}" "${stage_seconds[$i]}"; done
  printf '  %-28s %5d\n' "total" "$(($(date +%s) - run_start))"
  [ ${#counts[@]} -eq 0 ] || printf '  tests: %s\n' "${counts[*]}"
  [ $status -eq 0 ] && echo "== all passed" || echo "== FAILED (exit $status)"
}
trap report EXIT
stage() {  # stage NAME COMMAND...: runs and times the command
  local name="$1" t0
  shift
  t0=$(date +%s)
  "$@"
  stage_names+=("$name")
  stage_seconds+=("$(($(date +%s) - t0))")
}

install_packages() {
  local need=() pkg
  local packages=(cmake ninja-build g++ doctest-dev python3)
  if [ $quick -eq 0 ]; then
    packages+=(clang clang-format libclang-rt-14-dev python3 python3-dev python3-venv python3-pip
               python3-setuptools python3-wheel python3-numpy python3-pytest pybind11-dev
               python3-pybind11 libeigen3-dev libspectra-dev libmeshoptimizer-dev parallel)
  fi
  for pkg in "${packages[@]}"; do
    dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
  done
  if [ ${#need[@]} -gt 0 ]; then
    echo "installing: ${need[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}" >/dev/null
  fi
}
stage "install" install_packages

jobs=$(nproc 2>/dev/null || echo 2)
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
# Optimised as RelWithDebInfo (-O2, NDEBUG), but with debug information only where a report
# needs line numbers (the sanitizers): without -g, g++ compiles the tests 39% faster.
optimised=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -DNDEBUG")

configure() {  # configure DIR CXX [cmake args...]
  local dir="$1" cxx="$2"
  shift 2
  cmake "${generator[@]}" -S . -B "$dir" -DCMAKE_CXX_COMPILER="$cxx" -DBILATERAL_MAP_BUILD_TESTS=ON \
        -DBILATERAL_MAP_BUILD_TOOLS=ON "$@" >/dev/null
}
run_ctest() {  # run_ctest DIR NAME: the suite's tests; keeps the count for the report
  local log
  log=$(mktemp)
  if ! ctest --test-dir "$1" --output-on-failure --no-tests=error -j "$jobs" > "$log" 2>&1; then
    cat "$log"
    rm -f "$log"
    return 1
  fi
  grep -E "tests passed|Total Test time" "$log"
  counts+=("$2 $(grep -o 'out of [0-9]*' "$log" | grep -o '[0-9]*')")
  rm -f "$log"
}
suite() {  # suite NAME CXX [cmake args...]: configure, build, test
  local name="$1" cxx="$2"
  shift 2
  echo "== $name"
  stage "$name: configure" configure "build-test-$name" "$cxx" -DBILATERAL_MAP_BUILD_EXAMPLES=ON "$@"
  stage "$name: build" cmake --build "build-test-$name" -j "$jobs"
  stage "$name: tests" run_ctest "build-test-$name" "$name"
}

if [ $quick -eq 1 ]; then
  # One compiler, the library's tests and the command-line contract: a build that stays warm.
  quick_tests() {
    local log
    log=$(mktemp)
    if ! build-quick/tests/bilateral_map_tests > "$log" 2>&1; then
      cat "$log"
      return 1
    fi
    tail -3 "$log"
    counts+=("doctest $(grep -o 'test cases: *[0-9]*' "$log" | grep -o '[0-9]*$')")
    tests/cli_test.sh build-quick/tools > "$log" 2>&1 || { cat "$log"; return 1; }
    counts+=("command-line $(grep -c '^ok:' "$log")")
    rm -f "$log"
  }
  echo "== quick (g++: the doctest suite and the command-line contract)"
  stage "quick: configure" configure build-quick g++ "${optimised[@]}" -DBILATERAL_MAP_BUILD_EXAMPLES=OFF \
        -DBILATERAL_MAP_BUILD_EVALUATION=OFF -DBILATERAL_MAP_WITH_SPECTRA=OFF
  stage "quick: build" cmake --build build-quick -j "$jobs" --target bilateral_map_tests bilateral_descriptors \
        bilateral_distances bilateral_match bilateral_retrieve
  stage "quick: tests" quick_tests
  exit 0
fi

check_sources() {
  scripts/assemble.py --check
  scripts/format.sh --check
}
echo "== the header assembled from parts/, and format (clang-format, .clang-format)"
stage "assembled, format" check_sources

suite gcc g++ "${optimised[@]}"
# The evaluation tools (no test runs them) and the SI-HKS baseline (Eigen and Spectra, slow to
# compile; tested by bilateral_map_tests_sihks) are compiled in the gcc suite only.
# Two compilers and the two reduced builds in three suites: clang compiles with the
# sanitizers (and the warnings, -Werror, of both compilers hold), and the build without
# exceptions is also the build without threads (BILATERAL_MAP_NO_THREADS), so that each
# side of every `#if` of the header is compiled and tested. A fourth suite, clang at -O2
# without threads, cost 85 s of the run; what it alone tested was clang's optimiser at -O2,
# whose surprises come from undefined behaviour, which the sanitized suite reports.
# The TOSCA reference check compares every map with an independent implementation: 12
# features per mesh in the gcc suite, 4 under the sanitizers (memory errors on real meshes: the
# same code as at 6, where its oriented run took 27 s of one core instead of 10) and where the
# build differs only in threads and exceptions.
# -O1 as the sanitizers' authors advise (a third less to compile than -O2), and line tables,
# all their reports need (file and line of every frame).
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
suite sanitizers clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
      -DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
      -DBILATERAL_MAP_BUILD_EVALUATION=OFF -DBILATERAL_MAP_WITH_SPECTRA=OFF -DBILATERAL_MAP_REFERENCE_FEATURES=4
# -O1: what this suite tests is the build without exceptions, RTTI and threads; g++ at -O2 is
# the gcc suite's, and -O1 compiles in 30% less time (the larger test unit: 14.9 s against 21.3 s).
suite no-exceptions g++ -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -DNDEBUG" \
      -DBILATERAL_MAP_NO_EXCEPTIONS=ON -DBILATERAL_MAP_NO_THREADS=ON -DBILATERAL_MAP_BUILD_EVALUATION=OFF \
      -DBILATERAL_MAP_REFERENCE_FEATURES=4

python_tests() {
  local python=/usr/bin/python3  # Debian's interpreter, whatever python3 comes first on PATH
  rm -rf build-test-python
  "$python" -m venv --system-site-packages build-test-python/venv
  build-test-python/venv/bin/pip install --no-build-isolation --no-index -q .
  local log
  log=$(mktemp)
  if ! BILATERAL_MAP_TOOLS=build-test-gcc/tools build-test-python/venv/bin/python -m pytest -q \
        -p no:cacheprovider > "$log" 2>&1; then
    cat "$log"
    return 1
  fi
  tail -1 "$log"
  rm -f "$log"
}
# The Python stage (pip compiles the module on one core) runs beside the fuzz smoke; its
# output, seconds and count are reported when both are done.
echo "== python (pip install into a virtual environment, pytest from the repository root), beside:"
python_log=$(mktemp)
(
  t0=$(date +%s)
  python_tests || exit 1
  echo "python seconds: $(($(date +%s) - t0))"
) > "$python_log" 2>&1 &
python_job=$!
echo "== fuzz smoke"
stage "fuzz smoke" scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
if ! wait "$python_job"; then
  cat "$python_log"
  echo "python: FAILED"
  exit 1
fi
grep -v '^python seconds: ' "$python_log"
stage_names+=("python (beside fuzz smoke)")
stage_seconds+=("$(grep -o '^python seconds: [0-9]*' "$python_log" | grep -o '[0-9]*$')")
counts+=("pytest $(grep -o '[0-9]* passed' "$python_log" | grep -o '[0-9]*')")
rm -f "$python_log"
