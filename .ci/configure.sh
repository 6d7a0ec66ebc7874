#!/usr/bin/env bash
# Shared by the sanitizer stages: installs the Debian packages, then configures BUILD_DIR
# (RelWithDebInfo, -Werror, no Google Benchmark) with the extra CMake arguments given;
# the configure log is printed only when it fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$1
shift
"$root/scripts/install_deps.sh"
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPCL_GREENSEG_WERROR=ON \
  -DPCL_GREENSEG_BUILD_BENCHMARKS=OFF "$@" > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
