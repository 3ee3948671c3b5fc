#!/usr/bin/env bash
# Installs what the tests need (Debian) and runs every test:
#   0.   single_include/ in sync with the header, and every C++ file formatted (.clang-format)
#   1-2. the suite with g++, and with clang++ on a library built with BILATERAL_MAP_NO_THREADS
#        (doctest, no-exception TU, header-alone builds, CMake consumers, examples, command-line
#        contract, and the TOSCA reference check when the data is there);
#        g++ also builds the evaluation tools and the SI-HKS baseline with its tests
#   3.   the suite under clang's AddressSanitizer + UndefinedBehaviorSanitizer
#   4.   tests, tools and examples built with -fno-exceptions -fno-rtti (g++)
#   5.   the Python module: installed by pip into a virtual environment (Debian's python3, with
#        its packages) and tested with pytest from the repository root (the CMake build of it,
#        -DBILATERAL_MAP_BUILD_PYTHON=ON, runs the same tests as CTest python_module)
#   6.   each libFuzzer target for a short smoke time (FUZZ_SECONDS, default 10)
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
for pkg in cmake g++ clang clang-format libclang-rt-14-dev doctest-dev python3 python3-dev python3-venv python3-pip python3-setuptools \
           python3-wheel python3-numpy python3-pytest pybind11-dev python3-pybind11 libeigen3-dev libspectra-dev; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "installing: ${need[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}" >/dev/null
fi

scripts/sync_single_include.sh --check
echo "== format (clang-format, .clang-format)"
scripts/format.sh --check

jobs=$(nproc 2>/dev/null || echo 2)
suite() {  # suite NAME CXX [cmake args...]
  local name="$1" cxx="$2"
  shift 2
  echo "== $name"
  cmake -S . -B "build-test-$name" -DCMAKE_CXX_COMPILER="$cxx" -DBILATERAL_MAP_BUILD_TESTS=ON \
        -DBILATERAL_MAP_BUILD_TOOLS=ON -DBILATERAL_MAP_BUILD_EXAMPLES=ON "$@" >/dev/null
  cmake --build "build-test-$name" -j "$jobs"
  ctest --test-dir "build-test-$name" --output-on-failure --no-tests=error -j "$jobs"
}

# Optimised as RelWithDebInfo (-O2, NDEBUG), but with debug information only where a report
# needs line numbers (the sanitizers): without -g, g++ compiles the tests 39% faster.
optimised=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -DNDEBUG")
suite gcc g++ "${optimised[@]}"
# The evaluation tools (no test runs them) and the SI-HKS baseline (Eigen and Spectra, slow to
# compile; tested by bilateral_map_tests_sihks) are compiled in the gcc suite only.
# The clang suite also builds the library without threads (BILATERAL_MAP_NO_THREADS).
suite clang clang++ "${optimised[@]}" -DBILATERAL_MAP_BUILD_EVALUATION=OFF -DBILATERAL_MAP_WITH_SPECTRA=OFF -DBILATERAL_MAP_NO_THREADS=ON
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
suite sanitizers clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$sanitize" \
      -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DBILATERAL_MAP_BUILD_EVALUATION=OFF -DBILATERAL_MAP_WITH_SPECTRA=OFF \
      -DBILATERAL_MAP_REFERENCE_FEATURES=8
suite no-exceptions g++ "${optimised[@]}" -DBILATERAL_MAP_NO_EXCEPTIONS=ON -DBILATERAL_MAP_BUILD_EVALUATION=OFF
echo "== python (pip install into a virtual environment, pytest from the repository root)"
python=/usr/bin/python3  # Debian's interpreter, whatever python3 comes first on PATH
rm -rf build-test-python
"$python" -m venv --system-site-packages build-test-python/venv
build-test-python/venv/bin/pip install --no-build-isolation --no-index -q .
BILATERAL_MAP_TOOLS=build-test-gcc/tools build-test-python/venv/bin/python -m pytest -q -p no:cacheprovider
echo "== fuzz smoke"
scripts/fuzz.sh "${FUZZ_SECONDS:-10}"
