#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan; fuzz/) in their own build folder and
# runs each for SECONDS (default 60), one after the other, from the committed seed corpus.
# Prints per target: executions, coverage (cov: edges, ft: features) and crashes; crashing,
# leaking, timing-out and out-of-memory inputs are kept in $FUZZ_OUT/<target>/.
#   scripts/fuzz.sh [SECONDS]          FUZZ_BUILD (build-fuzz), FUZZ_OUT (out/fuzz),
#                                      FUZZ_TARGETS ("depth_png pcd ..." to run only those)
#   scripts/fuzz.sh -seeds             rewrites fuzz/corpus/ from the real files of data/
#   scripts/fuzz.sh -campaign          every target to FUZZ_RUNS executions (1000000) or
#                                      FUZZ_MAX_SECONDS (7200), whichever first, then merges the
#                                      inputs that add coverage into fuzz/corpus/<target>/ (the
#                                      seeds stay; libFuzzer's -merge=1 keeps only new features;
#                                      inputs of FUZZ_KEEP_BYTES (8192) or more are left out)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD:-$root/build-fuzz}
out=${FUZZ_OUT:-$root/out/fuzz}
targets=${FUZZ_TARGETS:-"depth_png depth_tiff intrinsics extrinsics parameters pcd bag bag_chunk pipeline"}

"$root/scripts/install_deps.sh"
# clang and its runtime libraries (libFuzzer, ASan, UBSan: libclang-rt-dev on Debian 12).
missing=()
for p in clang libclang-rt-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# No -Werror here: clang's -Wpedantic flags PCL's anonymous-union point macros, which gcc
# (CI's -Werror build) accepts.
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPCL_GREENSEG_WERROR=OFF -DPCL_GREENSEG_BUILD_FUZZERS=ON -DBUILD_SHARED_LIBS=OFF \
  -DPCL_GREENSEG_BUILD_TESTS=OFF -DPCL_GREENSEG_BUILD_TOOLS=OFF \
  -DPCL_GREENSEG_BUILD_BENCHMARKS=OFF >/dev/null

if [ "${1:-}" = "-seeds" ]; then
  cmake --build "$build" -j2 --target fuzz_make_seeds
  rm -rf "$root/fuzz/corpus"
  ASAN_OPTIONS=detect_leaks=0 "$build/fuzz/fuzz_make_seeds" "$root" \
    "$root/fuzz/corpus"
  du -sh "$root/fuzz/corpus"
  exit 0
fi
campaign=0
if [ "${1:-}" = "-campaign" ]; then
  campaign=1
  limit="-runs=${FUZZ_RUNS:-1000000} -max_total_time=${FUZZ_MAX_SECONDS:-7200}"
else
  limit="-max_total_time=${1:-60}"
fi
mkdir -p "$out"
cmake --build "$build" -j2 --target $(printf 'fuzz_%s ' $targets) >"$out/build.log" 2>&1 ||
  { tail -20 "$out/build.log" >&2; exit 1; }

printf '%-12s %12s %8s %8s %8s %10s\n' target executions cov ft crashes 'exec/s'
status=0
for t in $targets; do
  work="$out/$t"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  # The committed seeds stay as they are; new inputs go to the run's own corpus folder.
  log="$work/fuzz.log"
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} \
    "$build/fuzz/fuzz_$t" "$work/corpus" "$root/fuzz/corpus/$t" $limit \
    -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/" >"$log" 2>&1 || true
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | grep -o '[0-9]*' || echo 0)
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | grep -o '[0-9]*' || echo 0)
  crashes=$(find "$work/artifacts" -type f | wc -l)
  seconds=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o 'in [0-9]*' | grep -o '[0-9]*' || echo -)
  printf '%-12s %12s %8s %8s %8s %10s\n' "$t" "${runs:-0}" "${cov:-0}" "${ft:-0}" "$crashes" "${speed:-0}"
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$t" "${runs:-0}" "${cov:-0}" "${ft:-0}" "$crashes" \
    "${speed:-0}" "${seconds:-}" >>"$out/summary.tsv"
  [ "$crashes" -eq 0 ] || status=1
  if [ "$campaign" -eq 1 ] && [ "$crashes" -eq 0 ]; then
    # Seeds first, so that they keep their names; the run's inputs are added only where they
    # bring coverage the corpus did not have.
    # Inputs over FUZZ_KEEP_BYTES stay out of the repository: the corpus is kept small, and
    # the large ones mostly differ from the small ones only in how many points they carry.
    kept="$work/minimized" small="$work/small"
    rm -rf "$kept" "$small"
    cp -r "$root/fuzz/corpus/$t" "$kept"
    mkdir -p "$small"
    find "$work/corpus" -type f -size -"${FUZZ_KEEP_BYTES:-8192}"c -exec cp {} "$small/" \;
    ASAN_OPTIONS=detect_leaks=0 "$build/fuzz/fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 "$kept" "$small" >"$work/merge.log" 2>&1 &&
      { rm -rf "$root/fuzz/corpus/$t"; mv "$kept" "$root/fuzz/corpus/$t"; }
    echo "  $t: corpus $(find "$root/fuzz/corpus/$t" -type f | wc -l) files," \
      "$(du -sk "$root/fuzz/corpus/$t" | cut -f1) KB"
  fi
done
[ "$status" -eq 0 ] || echo "fuzz.sh: findings kept in $out/<target>/artifacts/ (logs: fuzz.log)" >&2
exit $status
