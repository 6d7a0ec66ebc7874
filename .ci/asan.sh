#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer (gcc), in its
# own build dir (default build-asan/). Any report fails: ASan aborts, UBSan halts, LSan
# reports leaks at exit. .ci/lsan.supp silences leaks inside system libraries only.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-asan}
# -O1: a usable speed for the real-data tests at half the compile time of -O2 with ASan;
# -g1: line tables for the stack traces.
"$root/.ci/configure.sh" "$build" "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1" -DPCL_GREENSEG_SANITIZE=ON
# Everything but pcl_greenseg_bench (EXCLUDE_FROM_ALL under PCL_GREENSEG_SANITIZE).
cmake --build "$build" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$root/.ci/lsan.supp:print_suppressions=0
cd "$build"
# samples_build_against_installed_package builds an uninstrumented program against the
# instrumented library, which ASan refuses ("runtime does not come first"); the first
# (plain) CI run covers packaging.
ctest --output-on-failure -j "$(nproc)" -E '^samples_build_against_installed_package$'
